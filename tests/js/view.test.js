/* Rendering modules fed with detached elements: the plan table's columns come from the
 * model (plan-table.js), the legend from the ramp (overlays-panel.js); and the simulation's
 * playback (simulation.js).
 */

import { assert, test } from "./harness.js";
import { planFor, servedModel } from "./fixtures.js";
import { renderLegend } from "/static/js/overlays-panel.js";
import { renderPlayersChoice, renderPresetChoice } from "/static/js/random-positioning.js";
import { makeRamp } from "/static/js/model.js";
import { renderPlanHead, renderPlanRows } from "/static/js/plan-table.js";
import { animationAt, outcomeText, runsOf } from "/static/js/simulation.js";

const grey = [
  [0, 0, 0],
  [255, 255, 255],
];

async function fiveInputs() {
  const m = JSON.parse(JSON.stringify(await servedModel()));
  m.inputs.push({ name: "keeper_distance", label: "keeper distance", short: "keep", description: "distance to their keeper (m)" });
  return m;
}

function table() {
  const t = document.createElement("table");
  t.append(document.createElement("thead"), document.createElement("tbody"));
  return t;
}

test("the table head has a column per model input: short text, description title", async () => {
  const m = await fiveInputs();
  const t = table();
  renderPlanHead(t.tHead, m, makeRamp(m.grade.ramp, m.grade.range));
  const ths = [...t.tHead.querySelectorAll("th")];
  assert.equal(ths.length, 5 + m.inputs.length);
  assert.deepEqual(ths.slice(5).map((th) => th.textContent), m.inputs.map((v) => v.short));
  assert.deepEqual(ths.slice(5).map((th) => th.title), m.inputs.map((v) => v.description));
  assert.deepEqual(ths.slice(5).map((th) => th.dataset.input), m.inputs.map((v) => v.name));
  assert.equal(ths[5].textContent, "dist");
  assert.equal(ths[ths.length - 1].textContent, "keep");
});

test("the grade column says the grade's name and range", async () => {
  const m = await servedModel();
  const t = table();
  renderPlanHead(t.tHead, m, makeRamp(m.grade.ramp, [0, 10]));
  const th = t.tHead.querySelectorAll("th")[1];
  assert.equal(th.textContent, m.grade.label);
  assert.equal(th.title, `dynamic ${m.grade.label} (0..10)`);
});

test("the rows' input cells are keyed by the model's names, in its order", async () => {
  const m = await fiveInputs();
  const t = table();
  const plan = planFor(3);
  plan.options[0].inputs.keeper_distance = 4.5;
  const ramp = makeRamp(grey, [0, 20]);
  renderPlanRows(t, { plan, current: true, destination: 2, model: m, ramp });
  const rows = [...t.tBodies[0].rows];
  assert.deepEqual(rows.map((r) => r.dataset.receiver), ["3", "2"]);
  const cells = [...rows[0].querySelectorAll("td")].map((td) => td.textContent);
  assert.deepEqual(cells.slice(4), ["3.00", "0.50", "1.00", "6.00", "4.50"]);
  assert.equal(rows[1].querySelectorAll("td")[8].textContent, "∞", "a value the plan lacks shows as missing");
  assert.ok(rows[1].classList.contains("dest") && rows[0].classList.contains("best"));
  assert.equal(rows[0].querySelector(".swatch").style.background, "rgb(191, 191, 191)", "the swatch: grade 15 on the ramp");
  assert.equal(t.classList.contains("stale"), false);
  renderPlanRows(t, { plan, current: false, destination: 2, model: m, ramp });
  assert.ok(t.classList.contains("stale"));
  renderPlanRows(t, { plan: null, current: false, destination: 2, model: m, ramp });
  assert.equal(t.tBodies[0].rows.length, 0);
});

test("the legend shows the ramp's colours and range", () => {
  const e = { root: document.createElement("div"), title: document.createElement("span"), bar: document.createElement("span"), ticks: document.createElement("span") };
  renderLegend(e, makeRamp(grey, [0, 1]), "grade");
  assert.deepEqual([...e.ticks.children].map((s) => s.textContent), ["0", "0.25", "0.5", "0.75", "1"]);
  assert.equal(e.title.textContent, "grade");
  assert.equal(e.root.getAttribute("aria-label"), "Colour legend of the pass grade, 0 to 1");
  assert.ok(e.bar.style.background.includes("rgb(255, 255, 255)"), e.bar.style.background);
});

test("the preset and players choosers come from the model", async () => {
  const m = await servedModel();
  const preset = document.createElement("select");
  renderPresetChoice(preset, m);
  assert.deepEqual([...preset.options].map((o) => o.value), Object.keys(m.presets));
  assert.equal(preset.value, m.default_preset);
  const players = document.createElement("select");
  const name = Object.keys(m.presets)[Object.keys(m.presets).length - 1];
  const p = m.presets[name];
  renderPlayersChoice(players, m, name, false);
  const values = [...players.options].map((o) => Number(o.value));
  assert.equal(values[0], m.min_players);
  assert.equal(values[values.length - 1], p.max_players);
  assert.equal(players.value, String(p.default_players));
  assert.ok(players.selectedOptions[0].textContent.endsWith("(default)"));
});

test("playback: the ball flies straight, runners stop at their target", () => {
  const res = {
    start: [0, 0],
    velocity: [3, 4],
    runs: [{ side: "team", id: 2, start: [1, 1], target: [4, 5] }],
  };
  const runs = runsOf(res);
  const a = animationAt(res, runs, 1, 2);
  assert.deepEqual(a.ball, [3, 4]);
  const p = a.positions.get("me-2");
  assert.close(p[0], 1 + 1.2);
  assert.close(p[1], 1 + 1.6);
  const end = animationAt(res, runs, 10, 2).positions.get("me-2");
  assert.close(end[0], 4, 1e-12, "x at the target");
  assert.close(end[1], 5, 1e-12, "y at the target");
});

test("the outcome sentence", () => {
  const base = { point: [1, -2], time: 1.5, kick_error_deg: -0.25, seed: 42 };
  assert.equal(
    outcomeText({ ...base, outcome: "completed", receiver: 3 }),
    "completed: me 3 received the ball at (1.00, −2.00) after 1.50 s — kick error −0.25°, seed 42",
  );
  assert.ok(outcomeText({ ...base, outcome: "intercepted", interceptor: 2 }).startsWith("intercepted by rival 2 at"));
  assert.ok(outcomeText({ ...base, outcome: "out" }).startsWith("out: the ball left the field"));
  assert.ok(outcomeText({ ...base, outcome: "blocked", blocker: 4 }).startsWith("blocked: the ball hit me 4, standing in its way, at"));
  assert.ok(outcomeText({ ...base, outcome: "illegal", receiver: 3 }).startsWith("illegal: me 3 received the ball in a defense area at"));
});

test("the outcome sentence says which kick error σ was used", () => {
  const res = { point: [1, -2], time: 1.5, kick_error_deg: 0.5, seed: 7, outcome: "out" };
  assert.ok(outcomeText(res, { value: 2, defaulted: true }).endsWith("kick error 0.50° (σ 2.00°, the default), seed 7"));
  assert.ok(outcomeText(res, { value: 0, defaulted: false }).endsWith("kick error 0.50° (σ 0.00°), seed 7"));
});
