/* State transitions (state.js): scene edits, the Destination, plan bookkeeping. */

import { assert, test } from "./harness.js";
import { planFor, servedModel, smallScene } from "./fixtures.js";
import * as S from "/static/js/state.js";

async function fresh(scene = smallScene(), destination = null) {
  const state = S.createState(await servedModel());
  S.installScene(state, scene, { source: "random", now: 1000, destination });
  return state;
}

test("installing a scene copies it, fills in the speeds and rebuilds the structure", async () => {
  const m = await servedModel();
  const state = S.createState(m);
  const { speeds, ...scene } = smallScene();
  assert.ok(speeds);
  const change = S.installScene(state, scene, { source: "random", now: 5 });
  assert.deepEqual(change, { version: 1, structureChanged: true });
  assert.notEqual(state.scene, scene, "a copy");
  assert.equal("speeds" in scene, false, "the argument is left alone");
  assert.deepEqual(state.scene.speeds, { ball: m.speeds.ball, robot: m.speeds.robot });
  assert.deepEqual(state.selected, { side: "team", id: 1 }, "the possessor is selected");
  assert.equal(state.destination, 2, "the first teammate until a plan says better");
  assert.equal(state.destinationAuto, true);
  assert.equal(state.changedAt, 5);
});

test("moving a robot moves it and bumps the version", async () => {
  const state = await fresh();
  const change = S.moveRobot(state, "team", 2, 1.5, -2.25, "drag", 2000);
  assert.deepEqual(change, { version: 2, structureChanged: false });
  assert.deepEqual(S.robot(state, "team", 2), { id: 2, x: 1.5, y: -2.25 });
  assert.equal(state.changeSource, "drag");
  assert.equal(state.changedAt, 2000);
});

test("a move stays on the field and is rounded to the millimetre", async () => {
  const state = await fresh();
  const dims = S.fieldOf(state);
  S.moveRobot(state, "opponents", 1, 100, -100, "drag", 1);
  assert.deepEqual(S.robot(state, "opponents", 1), { id: 1, x: dims.length / 2, y: -dims.width / 2 });
  S.moveRobot(state, "opponents", 1, 1.23456, -0.98765, "drag", 2);
  assert.deepEqual(S.robot(state, "opponents", 1), { id: 1, x: 1.235, y: -0.988 });
});

test("moving a robot that is not there changes nothing", async () => {
  const state = await fresh();
  assert.equal(S.moveRobot(state, "team", 9, 0, 0, "drag", 1), null);
  assert.equal(state.version, 1);
});

test("changing the possessor moves the Destination off it", async () => {
  const state = await fresh(smallScene(), 2);
  assert.equal(state.destination, 2);
  assert.equal(state.destinationAuto, false, "a kept Destination does not follow plans");
  const change = S.setPossessor(state, 2, 10);
  assert.equal(change.version, 2);
  assert.equal(state.scene.possessor, 2);
  assert.equal(state.destination, 1, "the first teammate that is not the possessor");
  assert.equal(state.destinationAuto, true);
  S.setPossessor(state, 3, 11);
  assert.equal(state.destination, 1, "a Destination that is still a receiver stays");
});

test("the Destination follows the best pass of the first plan", async () => {
  const state = await fresh();
  assert.equal(S.acceptPlan(state, planFor(3), state.version), true);
  assert.equal(state.destination, 3);
  assert.equal(state.destinationAuto, false);
  S.moveRobot(state, "team", 2, 0, 0, "drag", 1);
  S.acceptPlan(state, planFor(2), state.version);
  assert.equal(state.destination, 3, "once chosen it stays, though another pass is now best");
});

test("a Destination the user chose is not overridden by the plan", async () => {
  const state = await fresh();
  S.chooseDestination(state, 2);
  S.acceptPlan(state, planFor(3), state.version);
  assert.equal(state.destination, 2);
});

test("a new scene makes the Destination follow the best pass again", async () => {
  const state = await fresh();
  S.chooseDestination(state, 2);
  S.installScene(state, smallScene(), { source: "upload", now: 3 });
  assert.equal(state.destinationAuto, true);
  S.acceptPlan(state, planFor(3), state.version);
  assert.equal(state.destination, 3);
});

test("a plan is current only for the scene version it was computed for", async () => {
  const state = await fresh();
  assert.equal(S.planCurrent(state), false, "no plan yet");
  const v = state.version;
  S.acceptPlan(state, planFor(2), v);
  assert.equal(S.planCurrent(state), true);
  S.moveRobot(state, "team", 3, 1, 1, "slider", 5);
  assert.equal(S.planCurrent(state), false, "the scene moved on: the plan is stale");
  assert.equal(state.planVersion, v);
  S.acceptPlan(state, planFor(2), state.version);
  assert.equal(S.planCurrent(state), true);
  S.invalidatePlan(state);
  assert.equal(S.planCurrent(state), false, "Calculate / another system: recompute");
  assert.ok(state.plan !== null, "the old plan is still shown meanwhile");
});

test("a plan older than the one shown is recognised as stale and dropped", async () => {
  const state = await fresh();
  const v1 = state.version;
  S.moveRobot(state, "team", 2, 0.5, 0.5, "drag", 2);
  const v2 = state.version;
  const newer = planFor(2);
  assert.equal(S.acceptPlan(state, newer, v2), true);
  assert.equal(S.acceptPlan(state, planFor(3), v1), false);
  assert.equal(state.plan, newer);
  assert.equal(state.planVersion, v2);
  assert.equal(state.renderedVersion, v2);
});

test("a failed plan clears the plan and answers the drag moves it covered", async () => {
  const state = await fresh();
  S.moveRobot(state, "team", 2, 0, 1, "drag", 100);
  S.recordDragMove(state, 90);
  const failed = state.version;
  S.moveRobot(state, "team", 2, 0, 2, "drag", 200);
  S.recordDragMove(state, null);
  S.acceptPlan(state, planFor(2), failed - 1);
  S.planFailed(state, failed, "boom");
  assert.equal(state.plan, null);
  assert.equal(state.planError, "boom");
  assert.deepEqual(state.pendingMoves, [{ v: failed + 1, t: 200 }]);
  assert.equal(S.acceptPlan(state, planFor(3), failed + 1), true);
  assert.equal(state.planError, null);
});

test("drag moves are timed from the event stamp until a plan covers them", async () => {
  const state = await fresh();
  S.moveRobot(state, "team", 2, 0, 1, "drag", 100);
  S.recordDragMove(state, 95); // stamped before the change was handled
  S.moveRobot(state, "team", 2, 0, 2, "drag", 120);
  S.recordDragMove(state, 500); // a stamp after the change is not believed
  S.moveRobot(state, "team", 2, 0, 3, "drag", 140);
  S.recordDragMove(state, 0);
  assert.deepEqual(S.answeredMoves(state, 3), [95, 120], "versions 2 and 3");
  assert.deepEqual(S.answeredMoves(state, 3), [], "answered once");
  assert.deepEqual(S.answeredMoves(state, 9), [140]);
});

test("a change of the players' list is a change of structure", async () => {
  const state = await fresh();
  state.scene.opponents.push({ id: 3, x: 2, y: 2 });
  assert.equal(S.noteChange(state, "set", 1).structureChanged, true);
  assert.equal(S.noteChange(state, "set", 2).structureChanged, false);
});

test("only a simulated pass keeps the trails", async () => {
  const state = await fresh();
  state.trails = { start: [0, 0], ball: [1, 1], outcome: "out", runs: [] };
  S.noteChange(state, "sim", 1);
  assert.ok(state.trails !== null);
  S.noteChange(state, "drag", 2);
  assert.equal(state.trails, null);
});

test("the field: a preset's size, a custom field's, the model's default", async () => {
  const m = await servedModel();
  const state = await fresh();
  const paper = m.presets.paper;
  const none = { defense_width: 0, defense_depth: 0 }; // the paper's field has no defense areas
  assert.deepEqual(S.fieldOf(state), { length: paper.length, width: paper.width, goal_width: paper.goal_width, ...none });
  assert.equal(S.presetOf(state), "paper");
  state.scene.field = { length: "10", width: 8, goal_width: 1 };
  assert.deepEqual(S.fieldOf(state), { length: 10, width: 8, goal_width: 1, ...none });
  assert.equal(S.presetOf(state), null);
  delete state.scene.field;
  assert.equal(S.presetOf(state), m.default_preset);
  assert.equal(S.robotSpeed(state), 2.0, "the scene's speed");
  state.scene.speeds = {};
  assert.equal(S.robotSpeed(state), m.speeds.robot, "else the model's");
});

test("next and previous player wrap around both sides", async () => {
  const state = await fresh();
  S.selectRobot(state, "opponents", 2);
  assert.deepEqual(S.neighbour(state, 1), ["team", 1]);
  S.selectRobot(state, "team", 1);
  assert.deepEqual(S.neighbour(state, -1), ["opponents", 2]);
  assert.deepEqual(S.neighbour(state, 1), ["team", 2]);
});

test("a completed pass gives the ball to the receiver where it got it", async () => {
  const state = await fresh();
  const change = S.applySimulation(state, { outcome: "completed", receiver: 3, point: [4.12345, 20] }, 7);
  assert.ok(change !== null);
  assert.equal(state.scene.possessor, 3);
  assert.deepEqual(S.robot(state, "team", 3), { id: 3, x: 4.123, y: 5 });
  assert.equal(state.changeSource, "sim");
  const before = JSON.stringify(state.scene);
  assert.equal(S.applySimulation(state, { outcome: "intercepted", receiver: 2, point: [0, 0] }, 8), null);
  assert.equal(JSON.stringify(state.scene), before, "an intercepted pass changes no position");
});

test("the grade map depends on the possessor and the opponents, not on teammates", async () => {
  const state = await fresh();
  const k0 = S.gradeMapKey(state);
  S.moveRobot(state, "team", 2, 0, 0, "drag", 1);
  assert.equal(S.gradeMapKey(state), k0);
  S.moveRobot(state, "opponents", 1, 1, 1, "drag", 2);
  assert.notEqual(S.gradeMapKey(state), k0);
  const k1 = S.gradeMapKey(state);
  state.systemVersion += 1;
  assert.notEqual(S.gradeMapKey(state), k1);
});

test("a completed pass leaves the runners where they ran to, and can be undone once", async () => {
  const state = await fresh();
  const scene0 = JSON.parse(JSON.stringify(state.scene));
  const res = {
    outcome: "completed",
    receiver: 3,
    point: [3.5, 2.5],
    runs: [
      { side: "team", id: 3, start: [4, 3], target: [3.5, 2.5] },
      { side: "opponents", id: 2, start: [5.5, -1], target: [4, 1] },
    ],
  };
  const positions = new Map([
    ["me-3", [3.5, 2.5]],
    ["rival-2", [4.8, 0.2]],
  ]);
  assert.equal(S.canUndoPass(state), false);
  assert.ok(S.applySimulation(state, res, 7, positions));
  assert.deepEqual(S.robot(state, "opponents", 2), { id: 2, x: 4.8, y: 0.2 }, "the rival stays where it ran to");
  assert.deepEqual(S.robot(state, "team", 3), { id: 3, x: 3.5, y: 2.5 });
  assert.deepEqual(S.robot(state, "opponents", 1), scene0.opponents[0], "a robot that did not run stays");
  assert.equal(S.canUndoPass(state), true);
  const v = state.version;
  assert.ok(S.undoPass(state, 8));
  assert.deepEqual(state.scene, scene0, "the scene before the kick");
  assert.ok(state.version > v);
  assert.equal(S.canUndoPass(state), false, "one level");
  assert.equal(S.undoPass(state, 9), null);
  S.applySimulation(state, res, 10, positions);
  S.installScene(state, scene0, { source: "random", now: 11 });
  assert.equal(S.canUndoPass(state), false, "a new scene forgets the pass");
});
