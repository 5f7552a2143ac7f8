/* The page's panels: their pure parts (out-of-date marks, the pass to send, the choosers, the
 * heatmap's grid, the physics boxes' object).
 */

import { assert, test } from "./harness.js";
import { planFor, servedModel, smallScene } from "./fixtures.js";
import { HEATMAP_COLUMNS, heatmapGrid } from "/static/js/calculate.js";
import { physicsOfBoxes } from "/static/js/physics-panel.js";
import { destinationChoices } from "/static/js/possessor-panel.js";
import { NOT_SENT_OFFLINE, passToSend } from "/static/js/send-pass.js";
import { sliderRanges } from "/static/js/sliders-panel.js";
import { staleMarks, staleNote } from "/static/js/stale-marks.js";
import * as S from "/static/js/state.js";

async function stateWith(scene) {
  const state = S.createState(await servedModel());
  S.installScene(state, scene, { source: "test", now: 0 });
  return state;
}

test("the out-of-date note says why: no server, recalculating, or press Calculate", () => {
  assert.equal(staleNote(true, true), "out of date — the server is not answering");
  assert.equal(staleNote(false, true), "out of date — recalculating…");
  assert.equal(staleNote(false, false), "out of date — press Calculate");
});

test("out-of-date marks: the table only with a plan, the Rule Viewer waits for the drag's end", () => {
  const note = "N";
  const none = { note, planStale: false, hasPlan: true, rulesStale: false, dragging: false, mapStale: false };
  assert.deepEqual(staleMarks(none), { best: "", table: "", rules: "", heatmap: "" });
  assert.deepEqual(staleMarks({ ...none, planStale: true, hasPlan: false }), { best: "N", table: "", rules: "", heatmap: "" });
  assert.deepEqual(staleMarks({ ...none, planStale: true, rulesStale: true, mapStale: true }), {
    best: "N",
    table: "N",
    rules: "N",
    heatmap: "heatmap out of date — recalculating…",
  });
  assert.equal(staleMarks({ ...none, rulesStale: true, dragging: true }).rules, "out of date — follows when the drag ends");
});

test("the pass to send: the best pass needs a plan, the Destination's takes its pass point when planned", async () => {
  const state = await stateWith(smallScene());
  assert.deepEqual(passToSend("best", null, state), { problem: "Calculate first: there is no best pass." });
  const plan = planFor(3);
  S.acceptPlan(state, plan, state.version);
  assert.deepEqual(passToSend("best", plan, state), { receiver: 3, passPoint: [3, -3] });
  S.chooseDestination(state, 2);
  assert.deepEqual(passToSend("dest", plan, state), { receiver: 2, passPoint: [2, -2] });
  assert.deepEqual(passToSend("dest", null, state), { receiver: 2, passPoint: undefined });
  state.destination = null;
  assert.deepEqual(passToSend("dest", plan, state), { problem: "Choose a Destination first." });
  // no plan because the server did not answer: say so, not "Calculate first"
  state.offline = true;
  assert.deepEqual(passToSend("best", null, state), { problem: NOT_SENT_OFFLINE, offline: true });
  assert.deepEqual(passToSend("best", plan, state), { receiver: 3, passPoint: [3, -3] }); // a plan still sends
  assert.ok(NOT_SENT_OFFLINE.startsWith("nothing was sent — the server is not answering"));
});

test("the Destination chooser lists every teammate but the possessor, in order", async () => {
  const state = await stateWith(smallScene());
  assert.deepEqual(destinationChoices(state), ["2", "3"]);
  S.setPossessor(state, 2, 1);
  assert.deepEqual(destinationChoices(state), ["1", "3"]);
});

test("the sliders span the field, centred on the origin", () => {
  assert.deepEqual(sliderRanges({ length: 9, width: 6 }), { x: [-4.5, 4.5], y: [-3, 3] });
});

test("the heatmap's grid follows the field's shape, at least two rows", () => {
  assert.deepEqual(heatmapGrid({ length: 9, width: 6 }), { nx: HEATMAP_COLUMNS, ny: 80 });
  assert.deepEqual(heatmapGrid({ length: 100, width: 0.5 }), { nx: HEATMAP_COLUMNS, ny: 2 });
});

test("the physics boxes' object: typed values over the defaults, empty boxes keep the defaults", () => {
  const defaults = { ball: { mu: 0.1, v: 6 }, robot: { a: 3 } };
  const parameters = [{ path: "ball.mu" }, { path: "ball.v" }, { path: "robot.a" }, { path: "robot.b" }];
  const text = { "ball.mu": "0.25", "ball.v": "  ", "robot.a": "4" };
  const p = physicsOfBoxes(defaults, parameters, (path) => text[path]);
  assert.deepEqual(p, { ball: { mu: 0.25, v: 6 }, robot: { a: 4 } });
  assert.deepEqual(defaults, { ball: { mu: 0.1, v: 6 }, robot: { a: 3 } }, "the defaults are not changed");
});
