/* The form controls: field preset and players, possessor and Destination, the sliders,
 * the Position Setting table, the grade legend, the kick options. Elements are passed in.
 */

import { el } from "./dom.js";
import { fmt, tick } from "./format.js";
import { presetLabel } from "./model.js";
import { parseCoordinate } from "./scene.js";
import { LABEL, SIDES, keyOf, players, robot } from "./state.js";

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
 * Choose a value of a select when it has such an option.
 * @param {HTMLSelectElement} select
 * @param {string} value
 * @returns {boolean} whether it did
 */
export function chooseIfPresent(select, value) {
  if (![...select.options].some((o) => o.value === value)) return false;
  select.value = value;
  return true;
}

/**
 * Rebuild the choosers that list players (possessor, slider player) and the sliders' ranges.
 * @param {object} els `{possessor, sliderPlayer, sliderX, sliderY}`
 * @param {object} state
 * @param {{length: number, width: number}} dims
 */
export function rebuildSelectors(els, state, dims) {
  els.possessor.replaceChildren(...players(state, "team").map((p) => el("option", { value: p.id }, `me ${p.id}`)));
  const groups = SIDES.map(([side, label]) => {
    const grp = el("optgroup", { label });
    for (const p of players(state, side)) grp.appendChild(el("option", { value: keyOf(side, p.id) }, `${label} ${p.id}`));
    return grp;
  });
  els.sliderPlayer.replaceChildren(...groups);
  els.sliderX.min = -dims.length / 2;
  els.sliderX.max = dims.length / 2;
  els.sliderY.min = -dims.width / 2;
  els.sliderY.max = dims.width / 2;
}

/**
 * Show the scene in the possessor and Destination choosers and the sliders.
 * @param {object} els `{possessor, destination, sliderPlayer, sliderX, sliderY, sliderXValue, sliderYValue}`
 * @param {object} state
 * @param {string} source what changed the scene ("slider" leaves the sliders' own value alone)
 */
export function syncChoosers(els, state, source) {
  const s = state.scene;
  els.possessor.value = String(s.possessor);
  const dest = els.destination;
  const want = players(state, "team")
    .filter((p) => p.id !== s.possessor)
    .map((p) => String(p.id));
  const have = [...dest.options].map((o) => o.value);
  if (want.join() !== have.join()) dest.replaceChildren(...want.map((id) => el("option", { value: id }, `me ${id}`)));
  if (state.destination !== null) dest.value = String(state.destination);
  syncSliders(els, state, source);
}

/**
 * Show the selected player on the sliders.
 * @param {object} els `{sliderPlayer, sliderX, sliderY, sliderXValue, sliderYValue}`
 * @param {object} state
 * @param {string} source
 */
export function syncSliders(els, state, source) {
  const sel = state.selected;
  if (!sel) return;
  const p = robot(state, sel.side, sel.id);
  if (!p) return;
  els.sliderPlayer.value = keyOf(sel.side, sel.id);
  if (source !== "slider") {
    els.sliderX.value = p.x;
    els.sliderY.value = p.y;
  }
  // the sliders' labels name the player ("x of me 3")
  const who = `${LABEL[sel.side]} ${sel.id}`;
  for (const [input, axis] of [
    [els.sliderX, "x"],
    [els.sliderY, "y"],
  ]) {
    const text = `${axis} of ${who}`;
    if (input.labels && input.labels[0] && input.labels[0].textContent !== text) input.labels[0].textContent = text;
  }
  els.sliderXValue.textContent = fmt(p.x);
  els.sliderYValue.textContent = fmt(p.y);
}

/**
 * The Position Setting: a box per coordinate, flagged beside it when wrong.
 * @param {object} els `{tables: {team: tbody, opponents: tbody}, status}`
 * @param {() => void} onEnter called when Enter is pressed in a box
 */
export function createPositionSetting(els, onEnter) {
  let boxes = []; // {input, error, side, id, axis}

  function rebuild(state) {
    boxes = [];
    for (const [side, label] of SIDES) {
      const rows = players(state, side).map((p) => {
        const tr = el("tr");
        tr.appendChild(el("th", { scope: "row", class: `ps-id ${label}` }, String(p.id)));
        for (const axis of ["x", "y"]) {
          const id = `${label}-${p.id}-${axis}`;
          const input = el("input", {
            type: "text",
            id,
            "data-testid": id,
            inputmode: "decimal",
            size: "6",
            "aria-label": `${label} ${p.id} ${axis}`,
            "aria-describedby": `${id}-error`,
            "data-side": side,
            "data-id": p.id,
            "data-axis": axis,
          });
          input.addEventListener("input", () => {
            input.dataset.dirty = "1";
            input.classList.add("dirty");
          });
          input.addEventListener("keydown", (ev) => {
            if (ev.key === "Enter") {
              ev.preventDefault();
              onEnter();
            }
          });
          const error = el("span", { id: `${id}-error`, class: "field-error", "data-testid": `${id}-error` });
          const td = el("td");
          td.append(input, error);
          tr.appendChild(td);
          boxes.push({ input, error, side, id: p.id, axis });
        }
        return tr;
      });
      els.tables[side].replaceChildren(...rows);
    }
  }

  function sync(state) {
    for (const b of boxes) {
      const p = robot(state, b.side, b.id);
      if (p && !b.input.dataset.dirty) b.input.value = String(Math.round(p[b.axis] * 1000) / 1000);
    }
  }

  /**
   * Check every box; flag the wrong ones.
   * @param {{length: number, width: number}} dims
   * @returns {Array[]|null} the edits `[side, id, axis, value]`, or null when a value is flagged
   */
  function read(dims) {
    const half = { x: dims.length / 2, y: dims.width / 2 };
    const updates = [];
    let bad = 0;
    for (const b of boxes) {
      const { value, problem } = parseCoordinate(b.input.value, b.axis, half[b.axis]);
      b.error.textContent = problem;
      b.input.classList.toggle("invalid", !!problem);
      b.input.setAttribute("aria-invalid", problem ? "true" : "false");
      if (problem) bad += 1;
      else if (b.input.dataset.dirty) updates.push([b.side, b.id, b.axis, value]);
    }
    if (bad) {
      els.status.textContent = `${bad} value${bad > 1 ? "s" : ""} flagged; the scene is unchanged.`;
      return null;
    }
    return updates;
  }

  /** The values read were applied: the boxes follow the scene again. */
  function done() {
    for (const b of boxes) {
      delete b.input.dataset.dirty;
      b.input.classList.remove("dirty");
    }
    els.status.textContent = "positions set.";
  }

  /**
   * Refuse the values read: flag the boxes of the given robots (the edited ones among them
   * when there are some) with the message; the boxes keep what was typed.
   * @param {Array<{side: string, id: number}>} robots
   * @param {string} message
   */
  function refuse(robots, message) {
    const of = (r) => boxes.filter((b) => b.side === r.side && b.id === r.id);
    const edited = robots.filter((r) => of(r).some((b) => b.input.dataset.dirty));
    for (const r of edited.length ? edited : robots) {
      for (const b of of(r)) {
        b.error.textContent = b.axis === "x" ? message : "";
        b.input.classList.add("invalid");
        b.input.setAttribute("aria-invalid", "true");
      }
    }
    els.status.textContent = `${message}; the scene is unchanged.`;
  }

  return { rebuild, sync, read, done, refuse };
}

/**
 * The colour legend of the grade: the ramp's gradient and ticks over its range.
 * @param {object} els `{root, title, bar, ticks}`
 * @param {object} ramp from model.js makeRamp()
 * @param {string} label the grade's name
 */
export function renderLegend(els, ramp, label) {
  const [lo, hi] = ramp.range;
  els.root.setAttribute("aria-label", `Colour legend of the pass ${label}, ${tick(lo)} to ${tick(hi)}`);
  els.title.textContent = label;
  els.bar.style.background = ramp.gradient();
  els.ticks.replaceChildren(...ramp.ticks(5).map((t) => el("span", {}, tick(t))));
}

/**
 * Disable the controls that would disturb a running animation (or enable them again).
 * @param {HTMLElement[]} controls
 * @param {HTMLElement} body gets the class "animating"
 * @param {boolean} busy
 */
export function setBusy(controls, body, busy) {
  for (const c of controls) c.disabled = busy;
  body.classList.toggle("animating", busy);
}
