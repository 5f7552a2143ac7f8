/* The physics chooser (the paper's or realistic) and its parameters panel: one labelled number
 * box per realistic parameter (from GET /api/physics: path, label, unit, hint), its unit, a
 * one-line hint and the server's message when it refuses the value. The scene keeps the choice in
 * its file's "physics"; every change re-plans.
 */

import { el } from "./dom.js";
import { getPath, parameterOf, parameterOfError, parameterValue, physicsModel, withParameter, withPath } from "./physics.js";
import * as S from "./state.js";

const idOf = (path) => `phys-${path.replace(/\./g, "-")}`;

/**
 * The realistic physics object of the boxes' values (the defaults where a box is empty).
 * @param {object} defaults the realistic defaults (GET /api/physics `models.realistic`)
 * @param {object[]} parameters `{path}` per box
 * @param {(path: string) => string|undefined} text a box's text
 * @returns {object}
 */
export function physicsOfBoxes(defaults, parameters, text) {
  let p = defaults;
  for (const q of parameters) {
    const t = text(q.path);
    if (t !== undefined && t.trim() !== "") p = withPath(p, q.path, parameterValue(t));
  }
  return p;
}

/** One labelled box per parameter; a changed value goes to `onEdit(path, text)`. */
function buildBoxes(els, info, onEdit) {
  const boxes = new Map();
  const rows = [];
  for (const p of info.parameters) {
    const id = idOf(p.path);
    const input = el("input", {
      type: "number",
      step: "any",
      id,
      "data-param": p.path,
      "data-testid": `param-${p.path}`,
      "aria-describedby": `${id}-hint ${id}-error`,
      "aria-invalid": "false",
    });
    const label = el("label", { for: id }, p.label);
    const unit = el("span", { class: "unit muted" }, p.unit);
    const hint = el("span", { id: `${id}-hint`, class: "param-hint muted small" }, p.hint);
    const error = el("span", { id: `${id}-error`, class: "field-error", "data-testid": `param-error-${p.path}` });
    input.addEventListener("change", () => onEdit(p.path, input.value));
    boxes.set(p.path, { input, error });
    rows.push(label, input, unit, hint, error);
  }
  els.list.replaceChildren(...rows);
  return boxes;
}

/**
 * The physics chooser and its panel.
 * @param {object} page the page (main.js): `els.physics` (`{chooser, panel, list, error, defaults}`),
 *   `physicsInfo` (the body of GET /api/physics), `state`
 * @param {object} parts the page's parts: `editor` (the scene's changes)
 * @returns {object} `{sync(scene), syncChooser(), showError(e), clearErrors()}`
 */
export function createPhysicsPanel(page, parts) {
  const { els, physicsInfo: info } = page;
  const panel = { els, info, filled: false, boxes: null };
  const changed = () => parts.editor.afterChange(S.noteChange(page.state, "physics", performance.now()), "physics");
  panel.boxes = buildBoxes(els.physics, info, (path, text) => {
    // a parameter box changed: the scene's physics object takes the value (the server checks it)
    page.state.scene.physics = withParameter(page.state.scene, info.models.realistic, path, parameterValue(text));
    clearErrors(panel);
    changed();
  });
  els.physics.chooser.addEventListener("change", () => {
    const { scene } = page.state;
    if (els.physics.chooser.value === "realistic") scene.physics = physicsOfBoxes(info.models.realistic, info.parameters, (path) => panel.boxes.get(path)?.input.value);
    else delete scene.physics; // the file's default: the paper's
    clearErrors(panel);
    sync(panel, scene);
    changed();
  });
  els.physics.defaults.addEventListener("click", () => {
    page.state.scene.physics = info.models.realistic;
    clearErrors(panel);
    sync(panel, page.state.scene);
    changed();
  });
  return {
    sync: (scene) => sync(panel, scene),
    /** The chooser and the panel show the scene's physics. */
    syncChooser() {
      const name = physicsModel(page.state.scene);
      if ([...els.physics.chooser.options].some((o) => o.value === name)) els.physics.chooser.value = name;
      sync(panel, page.state.scene);
    },
    /** The server refused a request: when it names a physics parameter, say so beside its box. */
    showError(e) {
      const path = parameterOfError(e && e.data ? e.data.field : null);
      if (path !== null) showParameterError(panel, path, String(e.message));
    },
    clearErrors: () => clearErrors(panel),
  };
}

function clearErrors({ els, boxes }) {
  for (const { input, error } of boxes.values()) {
    error.textContent = "";
    input.setAttribute("aria-invalid", "false");
  }
  els.physics.error.textContent = "";
}

/**
 * Show the scene's physics: the panel for realistic physics, each box its value. Under the
 * paper's physics the boxes keep what they held (the defaults at first), for a switch back.
 */
function sync(panel, scene) {
  const { els, info, boxes } = panel;
  const realistic = physicsModel(scene) === "realistic";
  els.physics.panel.hidden = !realistic;
  if (!realistic && panel.filled) return;
  panel.filled = true;
  const values = realistic ? scene.physics : info.models.realistic;
  for (const [path, { input }] of boxes) {
    const v = parameterOf(values, path); // an opponent limit the scene does not give is ours
    const shown = v === undefined ? getPath(info.models.realistic, path) : v;
    // a box being typed in keeps its text; null (a box left empty) shows empty
    if (document.activeElement !== input) input.value = typeof shown === "number" ? String(shown) : "";
  }
}

/** Say the server's message beside the parameter it names (and in the panel's error line). */
function showParameterError({ els, boxes }, path, message) {
  const box = boxes.get(path);
  els.physics.error.textContent = message;
  if (!box) return;
  box.error.textContent = message;
  box.input.setAttribute("aria-invalid", "true");
  els.physics.panel.open = true;
}
