/* The game's rules and the rivals on the page: the defense areas' rectangles, the words of a
 * refusal, a refused grade, the rivals' choices of a plan, their markers and labels, the Rule
 * Viewer's note, and a game frame's areas.
 */

import { assert, test } from "./harness.js";
import { servedModel } from "./fixtures.js";
import { rivalsText } from "/static/js/best-pass.js";
import { defenseAreas } from "/static/js/field-pitch.js";
import { RIVALS, labelAt, markerPath, rivalChoices } from "/static/js/field-rivals.js";
import { gradeText } from "/static/js/format.js";
import { frameScene, sameField } from "/static/js/games.js";
import { refusalText } from "/static/js/model.js";
import { refusedNote } from "/static/js/rule-viewer.js";
import * as S from "/static/js/state.js";

const PEERS = {
  thunderbots: { receiver: 4, pass_point: [1.5, -2] },
  tigers: { receiver: 7, pass_point: [-0.25, 3] },
};

test("a field's defense areas: one at each goal line, centred on the goal, depth into the field", () => {
  const areas = defenseAreas({ length: 12, width: 9, goal_width: 1.8, defense_width: 3.6, defense_depth: 1.8 });
  assert.deepEqual(areas, [
    { side: "own", x: -6, y: -1.8, width: 1.8, height: 3.6 },
    { side: "attack", x: 4.2, y: -1.8, width: 1.8, height: 3.6 },
  ]);
  assert.deepEqual(defenseAreas({ length: 9, width: 6, goal_width: 1 }), [], "none given: none drawn");
  assert.deepEqual(defenseAreas({ length: 9, width: 6, defense_width: 2, defense_depth: 0 }), [], "a zero size: none");
  const huge = defenseAreas({ length: 4, width: 3, defense_width: 10, defense_depth: 5 });
  assert.equal(huge[0].height, 3, "never wider than the field");
  assert.equal(huge[0].width, 2, "never deeper than half of it");
});

test("the field of a scene carries its defense areas: a preset's from the model, a custom field's own", async () => {
  const m = await servedModel();
  const state = S.createState(m);
  state.scene = { field: "ssl-a", team: [], opponents: [], possessor: null };
  const a = S.fieldOf(state);
  assert.equal(a.defense_width, m.presets["ssl-a"].defense_width);
  assert.equal(a.defense_depth, m.presets["ssl-a"].defense_depth);
  assert.ok(a.defense_width > 0 && a.defense_depth > 0, "the served ssl-a preset has its areas");
  state.scene.field = "paper";
  assert.equal(S.fieldOf(state).defense_width, 0, "the paper's field has none");
  state.scene.field = { length: 10, width: 8, goal_width: 1, defense_width: "2.5", defense_depth: 1 };
  assert.deepEqual(S.fieldOf(state), { length: 10, width: 8, goal_width: 1, defense_width: 2.5, defense_depth: 1 });
});

test("a refusal in words, by its code or its rule's key", async () => {
  const m = await servedModel();
  assert.equal(refusalText(m, 2), "in a defense area");
  assert.equal(refusalText(m, "defense_area"), "in a defense area");
  assert.equal(refusalText(m, "defense_area_run"), "run from or through a defense area");
  assert.equal(refusalText(m, 4), "blocked by a teammate");
  assert.equal(refusalText(m, 99), "99", "an unknown code: itself");
  assert.equal(refusalText({}, "teammate"), "teammate", "a model without the table: the key");
});

test("the Rule Viewer's note names the rule that refuses the pass, and is empty otherwise", async () => {
  const m = await servedModel();
  const note = refusedNote(m, { refused: "teammate" });
  assert.ok(note.startsWith("Refused by the rules: blocked by a teammate."), note);
  assert.ok(note.includes("never chooses"), note);
  assert.equal(refusedNote(m, { refused: null }), "");
  assert.equal(refusedNote(m, null), "");
});

test("the rivals' choices of a plan, in their fixed order, only the well-formed ones", () => {
  const got = rivalChoices({ peers: { tigers: PEERS.tigers, thunderbots: PEERS.thunderbots } });
  assert.deepEqual(got.map((c) => [c.name, c.label, c.receiver, c.point]), [
    ["thunderbots", "T", 4, [1.5, -2]],
    ["tigers", "TM", 7, [-0.25, 3]],
  ]);
  assert.deepEqual(rivalChoices({ peers: { tigers: { receiver: 7, pass_point: [null, 1] } } }), []);
  assert.deepEqual(rivalChoices({ options: [] }), [], "a plan asked for without the rivals");
  assert.deepEqual(rivalChoices(null), []);
  assert.deepEqual(RIVALS.map((r) => r.shape), ["diamond", "triangle"], "each rival its own marker");
});

test("the rivals in words beside the best pass", () => {
  assert.equal(rivalsText({ peers: PEERS }), "T me 4 at (1.50, −2.00) · TM me 7 at (−0.25, 3.00)");
  assert.equal(rivalsText({ peers: {} }), "");
});

test("the rivals' markers: a diamond and a triangle about the point, labels on either side below", () => {
  assert.equal(markerPath("diamond", 1, 2, 0.5), "M 1 1.5 L 1.5 2 L 1 2.5 L 0.5 2 Z");
  const tri = markerPath("triangle", 0, 0, 1).match(/-?[\d.]+(?:e-?\d+)?/g).map(Number);
  assert.equal(tri.length, 6);
  for (let i = 0; i < 6; i += 2) assert.close(Math.hypot(tri[i], tri[i + 1]), 1, 1e-9, "every corner 1 from the centre");
  const left = labelAt(0, 0, 0, 1);
  const right = labelAt(1, 0, 0, 1);
  assert.ok(left.x < 0 && left.anchor === "end" && right.x > 0 && right.anchor === "start", "the two labels apart");
  assert.ok(left.y > 1 && right.y > 1, "below the marker (drawing y grows down)");
});

test("a grade the rules left out is said as refused, a missing one otherwise as before", () => {
  assert.equal(gradeText(null, { defense_area: 3 }), "refused");
  assert.equal(gradeText(null, {}), "∞", "no rule refused it: nothing to say but the missing value");
  assert.equal(gradeText(12.5, { teammate: 2 }), "12.50", "a grade: itself, whatever was refused");
  assert.equal(gradeText(undefined, undefined), "∞");
});

test("a game's frame brings its field's defense areas to the drawing, when it has them", () => {
  const world = { team: [], opponents: [], possessor: null };
  const sized = { length: 12, width: 9, goal_width: 1.8, defense_width: 3.6, defense_depth: 1.8 };
  assert.deepEqual(frameScene({ world: { ...world, field: sized } }).field, sized);
  const bare = frameScene({ world: { ...world, field: { length: 12, width: 9, goal_width: 1.8 } } }).field;
  assert.deepEqual(bare, { length: 12, width: 9, goal_width: 1.8 }, "none given: none (as the frames of today)");
  assert.ok(!sameField(sized, bare), "other areas: the pitch is drawn again");
  assert.ok(sameField(bare, { ...bare, defense_width: 0, defense_depth: 0 }), "zero sizes are no areas");
});
