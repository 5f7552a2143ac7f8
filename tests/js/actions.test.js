/* A plan's actions: passes, a shot and chips (actions.js). */

import { assert, test } from "./harness.js";
import { actionKey, actionKind, landingPoint, openInterval, sameAction, splitActions } from "/static/js/actions.js";

const pass = (receiver, grade) => ({ action: "pass", receiver, grade, pass_point: [0, 0] });

test("an option without an action is a pass", () => {
  assert.equal(actionKind({ receiver: 2 }), "pass");
  assert.equal(actionKind({ action: "chip", receiver: 2 }), "chip");
  assert.equal(actionKey({ action: "shot", receiver: null }), "shot");
  assert.equal(actionKey({ action: "chip", receiver: 3 }), "chip 3");
  assert.ok(sameAction({ receiver: 2 }, { action: "pass", receiver: 2 }));
  assert.ok(!sameAction({ action: "chip", receiver: 2 }, { action: "pass", receiver: 2 }));
});

test("splitActions keeps the passes as options and every action apart", () => {
  const shot = { action: "shot", receiver: null, grade: 19 };
  const chip = { action: "chip", receiver: 2, grade: 15 };
  const plan = splitActions({ options: [shot, chip, pass(2, 10), pass(3, 5)], best: shot });
  assert.equal(plan.actions.length, 4);
  assert.equal(plan.bestAction, shot);
  assert.deepEqual(plan.options.map((o) => o.receiver), [2, 3]);
  assert.equal(plan.best.receiver, 2);
  assert.equal(plan.best.action, "pass");
});

test("a plan without actions is unchanged", () => {
  const o = { receiver: 2, grade: 10 };
  const plan = splitActions({ options: [o], best: o });
  assert.equal(plan.best, o);
  assert.equal(plan.bestAction, o);
  assert.deepEqual(plan.options, [o]);
});

test("a chip lands on its line, never beyond the pass point", () => {
  assert.deepEqual(landingPoint({ x: -3, y: 0 }, [1, 0], 2.5), [-0.5, 0]);
  assert.deepEqual(landingPoint({ x: 0, y: 0 }, [1, 0], 3), [1, 0]);
});

test("the open interval is the aim's bearing plus and minus half the open angle on the goal line", () => {
  const [lo, hi] = openInterval({ x: 4, y: 0 }, [6, 0], 90);
  assert.ok(Math.abs(lo + 2) < 1e-9 && Math.abs(hi - 2) < 1e-9);
  assert.equal(openInterval({ x: 4, y: 0 }, [6, 0], 0), null);
});
