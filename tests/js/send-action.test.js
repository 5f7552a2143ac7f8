/* "send to best DEST" sends the best action (send-pass.js) and the page plays a shot or a chip back (simulation.js). */

import { assert, test } from "./harness.js";
import { passToSend } from "/static/js/send-pass.js";
import { animationAt, flightAt, outcomeText, runsOf, sendingText, simulateBody, trailsOf } from "/static/js/simulation.js";

const shot = { action: "shot", receiver: null, grade: 19, pass_point: [6, 0.2] };
const chip = { action: "chip", receiver: 2, grade: 15, pass_point: [1, 0], kick_speed: 5.156 };
const pass = { action: "pass", receiver: 3, grade: 10, pass_point: [3, -3] };
const kick = { seed: 7, sigma: { value: 2, defaulted: true } };
const parts = { scenario: { possessor: 1 }, physics: "realistic" };

test("send to best sends the best action; send to DEST stays the pass", () => {
  const state = { destination: 3, plan: null };
  assert.deepEqual(passToSend("best", { best: pass, bestAction: shot }, state), { action: "shot", receiver: null, passPoint: [6, 0.2] });
  assert.deepEqual(passToSend("best", { best: pass, bestAction: chip }, state), { action: "chip", receiver: 2, passPoint: [1, 0], kickSpeed: 5.156 });
  assert.deepEqual(passToSend("best", { best: pass, bestAction: pass }, state), { receiver: 3, passPoint: [3, -3] });
});

test("the request body names a shot or a chip and leaves a pass as it was", () => {
  assert.deepEqual(simulateBody({ action: "shot", receiver: null, passPoint: [6, 0.2] }, parts, kick), {
    ...parts, kick_sigma_deg: 2, action: "shot", pass_point: [6, 0.2], seed: 7,
  });
  assert.deepEqual(simulateBody({ action: "chip", receiver: 2, passPoint: [1, 0], kickSpeed: 5.156 }, parts, kick), {
    ...parts, kick_sigma_deg: 2, action: "chip", receiver: 2, pass_point: [1, 0], kick_speed: 5.156, seed: 7,
  });
  assert.deepEqual(simulateBody({ receiver: 3, passPoint: undefined }, parts, { seed: undefined, sigma: { value: 1 } }), {
    ...parts, kick_sigma_deg: 1, receiver: 3,
  });
  assert.equal(sendingText({ action: "shot", receiver: null }), "shooting at goal…");
  assert.equal(sendingText({ action: "chip", receiver: 2 }), "chipping to me 2…");
  assert.equal(sendingText({ receiver: 3 }), "sending to me 3…");
});

test("a chip's flight is its samples interpolated, clamped at both ends", () => {
  const path = [[0, 0, 0, 0], [0.5, 1, 0, 0.6], [1, 2, 0, 0], [2, 3, 1, 0]];
  assert.deepEqual(flightAt(path, -1), [0, 0, 0]);
  assert.deepEqual(flightAt(path, 0.5), [1, 0, 0.6]);
  const mid = flightAt(path, 0.75);
  assert.close(mid[0], 1.5);
  assert.close(mid[2], 0.3);
  assert.deepEqual(flightAt(path, 1.5), [2.5, 0.5, 0]);
  assert.deepEqual(flightAt(path, 9), [3, 1, 0]);
  const res = { start: [0, 0], velocity: [1, 0], path, runs: [], time: 2 };
  const at = animationAt(res, runsOf(res), 0.75, 1);
  assert.close(at.ball[0], 1.5);
  assert.close(at.height, 0.3);
});

test("a shot's outcome says goal, saved, wide; a chip's names the chip", () => {
  const base = { point: [6, 0.1], time: 0.31, kick_error_deg: 0.5, seed: 3, action: "shot", receiver: null };
  assert.ok(outcomeText({ ...base, outcome: "goal" }).startsWith("goal: the shot crossed the goal line at (6.00, 0.10)"));
  assert.ok(outcomeText({ ...base, outcome: "intercepted", interceptor: 1 }).startsWith("saved by rival 1 at"));
  assert.ok(outcomeText({ ...base, outcome: "out" }).startsWith("wide: the shot left the field"));
  assert.ok(outcomeText({ ...base, outcome: "blocked", blocker: 2 }).startsWith("shot blocked: the ball hit me 2"));
  const c = { ...base, action: "chip", receiver: 2, outcome: "completed" };
  assert.ok(outcomeText(c).startsWith("chip completed: me 2 received the ball"));
  assert.ok(outcomeText({ ...base, action: undefined, outcome: "completed", receiver: 2 }).startsWith("completed: me 2"));
  // a goal leaves no cross where the ball was lost
  assert.equal(trailsOf({ ...base, start: [4, 0], outcome: "goal", runs: [] }, new Map()).outcome, "completed");
  assert.equal(trailsOf({ ...base, start: [4, 0], outcome: "out", runs: [] }, new Map()).outcome, "out");
});
