/* The physics chooser's parameters panel: one labelled number box per realistic parameter
 * (from GET /api/physics: path, label, unit, hint), its unit, a one-line hint and the server's
 * message when it refuses the value.
 */

import { el } from "./dom.js";
import { getPath, physicsModel } from "./physics.js";

const idOf = (path) => `phys-${path.replace(/\./g, "-")}`;

/**
 * Build the panel's boxes.
 * @param {{panel: HTMLDetailsElement, list: HTMLElement, error: HTMLElement}} els
 * @param {{models: object, parameters: object[]}} info the body of GET /api/physics
 * @param {(path: string, text: string) => void} onEdit called when a box's value is changed
 * @returns {{sync: (scene: object) => void, showError: (path: string|null, message: string) => boolean,
 *   clearErrors: () => void, input: (path: string) => HTMLInputElement|undefined}}
 */
export function createPhysicsPanel(els, info, onEdit) {
  const boxes = new Map();
  let filled = false;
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

  function clearErrors() {
    for (const { input, error } of boxes.values()) {
      error.textContent = "";
      input.setAttribute("aria-invalid", "false");
    }
    els.error.textContent = "";
  }

  return {
    /**
     * Show the scene's physics: the panel for realistic physics, each box its value. Under the
     * paper's physics the boxes keep what they held (the defaults at first), for a switch back.
     */
    sync(scene) {
      const realistic = physicsModel(scene) === "realistic";
      els.panel.hidden = !realistic;
      if (!realistic && filled) return;
      filled = true;
      const values = realistic ? scene.physics : info.models.realistic;
      for (const [path, { input }] of boxes) {
        const v = getPath(values, path);
        const fallback = getPath(info.models.realistic, path);
        const shown = v === undefined ? fallback : v;
        // a box being typed in keeps its text; null (a box left empty) shows empty
        if (document.activeElement !== input) input.value = typeof shown === "number" ? String(shown) : "";
      }
    },
    /**
     * Say the server's message beside the parameter it names (and in the panel's error line).
     * @returns {boolean} whether the message was about a parameter of the panel
     */
    showError(path, message) {
      const box = path === null ? undefined : boxes.get(path);
      els.error.textContent = message;
      if (!box) return path !== null;
      box.error.textContent = message;
      box.input.setAttribute("aria-invalid", "true");
      els.panel.open = true;
      return true;
    },
    clearErrors,
    input: (path) => (boxes.get(path) || {}).input,
  };
}
