/* The fuzzy-system panel: which system, its methods, membership functions and rules. */

import { el } from "./dom.js";
import { inputLabel } from "./model.js";
import { mfPlot } from "./plots.js";
import { tick } from "./format.js";

/** The built-in systems the chooser offers (its options' values). */
const BUILT_IN = (choice) => [...choice.options].filter((o) => !o.dataset.uploaded).map((o) => o.value);

/**
 * Draw the system panel.
 * @param {object} els `{source, methods, choice, plots, rules, warnings, warningsBox}`
 * @param {object} system the body of /api/system
 * @param {object} model
 */
export function renderSystemPanel(els, system, model) {
  const s = system;
  els.source.textContent = `${s.source} — ${s.name} (${s.type})`;
  els.source.dataset.source = s.source;
  const m = s.methods;
  els.methods.textContent = `AND ${m.and}, OR ${m.or}, implication ${m.implication}, aggregation ${m.aggregation}, defuzzification ${m.defuzzification}`;
  const choice = els.choice;
  for (const o of [...choice.options]) if (o.dataset.uploaded) o.remove();
  if (Array.isArray(s.available)) {
    for (const o of choice.options) o.disabled = !s.available.includes(o.value);
  }
  if (BUILT_IN(choice).includes(s.source)) choice.value = s.source;
  else {
    choice.appendChild(el("option", { value: s.source, "data-uploaded": "1" }, s.source));
    choice.value = s.source;
  }
  const plots = document.createDocumentFragment();
  const k = model.grade.output || 0;
  for (const v of [...s.inputs, ...s.outputs]) {
    const fig = el("figure", { class: "mf-fig", "data-variable": v.name });
    fig.appendChild(el("figcaption", {}, `${inputLabel(model, v.name)} [${v.range.map(tick).join(", ")}]`));
    fig.appendChild(mfPlot(v, { w: v === s.outputs[k] ? 520 : 250, h: 110 }));
    plots.appendChild(fig);
  }
  els.plots.replaceChildren(plots);
  els.rules.replaceChildren(...s.rules.map((r) => el("li", {}, r)));
  const more = (s.rules_total ?? s.rules.length) - s.rules.length;
  if (more > 0) els.rules.appendChild(el("li", { class: "muted", "data-more": more }, `… and ${more.toLocaleString("en")} more rules (download the .fis to see them all)`));
  renderWarnings(els, s.warnings);
}

/**
 * The system's warnings (a renamed input, parameters out of order, ...) as a visible list;
 * the list is hidden when there are none.
 * @param {{warnings: HTMLElement, warningsBox: HTMLElement}} els
 * @param {string[]|undefined} warnings
 */
export function renderWarnings(els, warnings) {
  const list = Array.isArray(warnings) ? warnings : [];
  if (!els.warnings) return;
  els.warnings.replaceChildren(...list.map((w) => el("li", {}, String(w))));
  if (els.warningsBox) els.warningsBox.hidden = list.length === 0;
}

/**
 * Whether a chooser value names a built-in system (not an uploaded one).
 * @param {HTMLSelectElement} choice
 * @param {string} value
 * @returns {boolean}
 */
export function isBuiltIn(choice, value) {
  return BUILT_IN(choice).includes(value);
}
