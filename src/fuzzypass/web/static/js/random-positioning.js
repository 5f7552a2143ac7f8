/* The Random Positioning panel: the field preset and players per side, the scene seed, and the
 * button that draws a new scene (POST /api/random); the line beside it says where the scene came from.
 */

import { api } from "./api.js";
import { checkOnBlur, chooseIfPresent, readSeed } from "./controls.js";
import { el } from "./dom.js";
import { tick } from "./format.js";
import { presetLabel } from "./model.js";
import { clone } from "./scene.js";

/** What the line beside the button says of a scene that was not drawn here. */
const SCENE_FROM = { upload: "uploaded scene", restore: "saved scene", game: "a game's frame" };

/**
 * Fill the preset chooser with the model's presets (the default one chosen).
 * @param {HTMLSelectElement} select
 * @param {object} model
 */
export function renderPresetChoice(select, model) {
  select.replaceChildren(...Object.entries(model.presets).map(([name, p]) => el("option", { value: name }, presetLabel(name, p))));
  select.value = model.default_preset;
}

/**
 * Show a scene's field in the preset chooser: its preset, or an extra option for a custom field
 * (value "", removed again when a preset scene comes).
 * @param {HTMLSelectElement} select
 * @param {object} model
 * @param {string|object|undefined} field the scene's `field`
 * @returns {string|null} the preset shown, or null for a custom field
 */
export function showSceneField(select, model, field) {
  for (const o of [...select.options]) if (o.dataset.sceneField) o.remove();
  const name = field === undefined || field === null ? model.default_preset : field;
  if (typeof name === "string" && model.presets[name]) {
    select.value = name;
    return name;
  }
  const label = typeof name === "object" ? `the scene's field ${tick(+name.length)} × ${tick(+name.width)}` : "the scene's field";
  const opt = el("option", { value: "", "data-scene-field": "1" }, label);
  select.appendChild(opt);
  select.value = "";
  return null;
}

/**
 * Fill the players-per-side chooser for a preset: the model's minimum to the preset's maximum.
 * @param {HTMLSelectElement} select
 * @param {object} model
 * @param {string} preset
 * @param {boolean} [keep=true] keep the current choice when the preset allows it
 */
export function renderPlayersChoice(select, model, preset, keep = true) {
  const p = model.presets[preset] || model.presets[model.default_preset];
  const prev = keep ? select.value : "";
  const options = [];
  for (let n = model.min_players; n <= p.max_players; n++) {
    options.push(el("option", { value: n }, n === p.default_players ? `${n} (default)` : String(n)));
  }
  select.replaceChildren(...options);
  select.value = prev && Number(prev) <= p.max_players && Number(prev) >= model.min_players ? prev : String(p.default_players);
}

/**
 * The panel.
 * @param {object} page the page (main.js): `els.random`, `els.outcome`, `model`, `state`
 * @param {object} parts the page's parts: `editor` (installs the scene), `status`
 * @returns {{draw: () => Promise<void>, showScene: (source: string) => void, showGame: (scene: object) => void}}
 */
export function createRandomPositioning(page, parts) {
  const { model } = page;
  const els = page.els.random;
  renderPresetChoice(els.preset, model);
  renderPlayersChoice(els.players, model, els.preset.value);
  els.preset.addEventListener("change", () => {
    els.presetError.textContent = "";
    renderPlayersChoice(els.players, model, els.preset.value || model.default_preset, false);
  });
  const draw = () => drawScene(page, parts);
  els.button.addEventListener("click", draw);
  checkOnBlur(els.seed, () => readSeed(els.seed, els.seedError)); // a wrong seed is said as the box loses the focus
  const show = (scene) => {
    const preset = showSceneField(els.preset, model, presetOfField(model, scene.field));
    els.presetError.textContent = "";
    renderPlayersChoice(els.players, model, preset || model.default_preset, false);
    chooseIfPresent(els.players, String(Math.max(scene.team.length, scene.opponents.length)));
  };
  return {
    draw,
    /** A new scene was installed: the choosers show its field and players, the line where it came from. */
    showScene(source) {
      show(page.state.scene);
      if (SCENE_FROM[source]) els.seedUsed.textContent = SCENE_FROM[source];
      if (parts.mode) parts.mode.refresh();
    },
    /** A game's frame is on the field: the choosers show its field and players (a draw on them leaves the game). */
    showGame(scene) {
      show(scene);
      els.seedUsed.textContent = "the game's field: a draw leaves the game";
    },
  };
}

/**
 * The preset a field is (same length, width and goal width), else the field itself.
 * @param {object} model
 * @param {string|object|undefined} field a scene's `field`: a preset's name or a custom field
 * @returns {string|object|undefined} the preset's name, or `field` as it was
 * @example
 * presetOfField({ presets: { "ssl-a": { length: 12, width: 9, goal_width: 1.8 } } }, { length: 12, width: 9, goal_width: 1.8 }); // "ssl-a"
 */
export function presetOfField(model, field) {
  if (!field || typeof field !== "object") return field;
  const same = (p) => ["length", "width", "goal_width"].every((k) => Math.abs(+p[k] - +field[k]) < 1e-6);
  const hit = Object.entries(model.presets).find(([, p]) => same(p));
  return hit ? hit[0] : field;
}

/** Draw a scene on the chosen preset (with the seed, when one is typed). */
async function drawScene(page, parts) {
  const els = page.els.random;
  els.presetError.textContent = "";
  if (!els.preset.value) {
    els.presetError.textContent = "choose a preset field: Random Positioning draws on presets only";
    return;
  }
  const seed = readSeed(els.seed, els.seedError);
  if (seed === null) return;
  const body = { preset: els.preset.value, players: Number(els.players.value) };
  if (seed !== undefined) body.seed = seed;
  try {
    const r = await api("/api/random", body);
    // a new layout keeps the physics chosen (the server's random scenes name none)
    const { state } = page;
    if (state.scene && state.scene.physics) r.scenario.physics = clone(state.scene.physics);
    els.seedUsed.textContent = `seed ${typeof seed === "string" ? seed : r.seed}`;
    page.els.outcome.textContent = "";
    delete page.els.outcome.dataset.outcome;
    parts.status.set("");
    parts.editor.setScene(r.scenario, "random");
  } catch (e) {
    parts.status.report(e);
  }
}
