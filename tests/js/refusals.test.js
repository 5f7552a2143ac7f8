/* A refused scene's words (stale-marks.js), the realistic speeds' sentences (physics.js,
 * speeds-panel.js): what the page says instead of results of a scene the server refuses.
 */

import { assert, test } from "./harness.js";
import { servedModel, smallScene } from "./fixtures.js";
import { parameterLabel, speedsText } from "/static/js/physics.js";
import { realisticSpeedsNote } from "/static/js/speeds-panel.js";
import { fixText, sceneRefused, staleMarks } from "/static/js/stale-marks.js";
import * as S from "/static/js/state.js";

const INFO = { parameters: [{ path: "robot.v_max", label: "robot top speed" }] };
const num = (v) => String(v);

test("a refused physics parameter is named by its label, with what to fix", () => {
  const labelOf = (path) => parameterLabel(INFO, path);
  assert.equal(fixText("physics.robot.v_max: 0.0 must be positive", labelOf), 'robot top speed is refused (0.0 must be positive): fix it under "physics parameters"');
  assert.equal(fixText("scenario.physics.robot.v_max: 0.0 must be positive", labelOf).split(" is refused")[0], "robot top speed");
  assert.ok(fixText("physics.ball.k_switch: too big", labelOf).startsWith("ball.k_switch is refused"));
  assert.ok(fixText("team: two robots overlap", labelOf).includes("the server refused the scene (team: two robots overlap)"));
  assert.equal(parameterLabel(null, "robot.v_max"), null);
});

test("a refused scene's marks say what to fix on every result, never 'recalculating'", () => {
  const m = { note: "out of date — recalculating…", planStale: true, hasPlan: false, rulesStale: true, dragging: false, mapStale: true, refused: "X is refused" };
  const marks = staleMarks(m);
  assert.equal(marks.best, "not calculated — X is refused");
  assert.equal(marks.table, "not calculated — X is refused");
  assert.equal(marks.rules, "no pass shown — X is refused");
  assert.equal(marks.heatmap, "heatmap not calculated — X is refused");
  assert.equal(staleMarks({ ...m, mapStale: false }).heatmap, "");
});

test("the scene is refused only when the current version's plan failed", async () => {
  const state = S.createState(await servedModel());
  S.installScene(state, smallScene(), { source: "test", now: 0 });
  assert.equal(sceneRefused(state), false);
  S.planFailed(state, state.version, "physics.robot.v_max: 0.0 must be positive");
  assert.equal(sceneRefused(state), true);
  S.noteChange(state, "physics", 1);
  assert.equal(sceneRefused(state), false);
});

test("the key's speeds: the paper's ball speed, or the realistic kick and top speed", () => {
  assert.equal(speedsText({ ball: 6, robot: 2 }, undefined, num), "Speeds: the ball travels at 6 m/s, robots run at 2 m/s (editable above; the ball must be faster).");
  const phys = { model: "realistic", robot: { v_max: 1.5 }, v_receive: 2.5, v_kick_max: 6.5 };
  const text = speedsText({ ball: 6, robot: 2 }, phys, num);
  assert.ok(!text.includes("travels at 6"), text);
  assert.ok(text.includes("arrives at 2.5 m/s") && text.includes("at most 6.5 m/s") && text.includes("up to 1.5 m/s"), text);
  assert.ok(speedsText({ ball: 6, robot: 2 }, { model: "realistic" }, num).includes("the value under physics parameters"));
  assert.ok(realisticSpeedsNote(phys).includes("robot top speed 1.5 m/s"));
  assert.ok(!realisticSpeedsNote({ model: "realistic", robot: { v_max: null } }).includes("top speed"));
});
