/* The Fuzzy system panel: which system (a built-in one, POST /api/system/choose, or an uploaded
 * .fis / .fll, POST /api/system/upload), its methods, membership functions, rules and warnings.
 * A new system brings its grade range: the colour ramp, the legend, the table head and the key
 * follow, and the plan is asked again. An interval type-2 system's sets are drawn as their
 * footprints of uncertainty (plots.js), and it has no .fll form (its link is hidden).
 */

import { api } from "./api.js";
import { el } from "./dom.js";
import { gradeRamp, inputLabel } from "./model.js";
import { renderPlanHead } from "./plan-table.js";
import { mfPlot } from "./plots.js";
import { tick } from "./format.js";
import * as S from "./state.js";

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
  els.source.textContent = `${s.source} — ${s.name} (${systemKind(s)})`;
  els.source.dataset.source = s.source;
  if (s.type2) els.source.dataset.type2 = "1";
  else delete els.source.dataset.type2;
  if (els.fllDownload) els.fllDownload.hidden = !!s.type2;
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
  if (s.type2) plots.appendChild(el("p", { class: "fou-note muted small" }, FOU_NOTE));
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

/** What the plots of a type-2 system show. */
export const FOU_NOTE = "Interval type-2: each set's shaded band is its footprint of uncertainty, from its lower membership function (dashed) up to its upper one (solid).";

/**
 * The kind of system the panel names: "mamdani", or "interval type-2 mamdani, karnikmendel type reduction".
 * @param {{type: string, type2?: boolean, type_reduction?: string}} s the body of /api/system
 * @returns {string}
 */
export function systemKind(s) {
  return s.type2 ? `interval type-2 ${s.type}, ${s.type_reduction} type reduction` : s.type;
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

/**
 * The panel.
 * @param {object} page the page (main.js): `els.system`, `els.passTable`, `state`, `model`, `ramp` (set here)
 * @param {object} parts the page's parts: `calculate`, `overlays` (the legend), `key`, `games`
 * @returns {{render: () => void, updateRamp: () => void}}
 */
export function createSystemPanel(page, parts) {
  const els = page.els.system;
  const panel = { page, parts, els };
  els.choice.addEventListener("change", (ev) => {
    const v = ev.target.value;
    if (isBuiltIn(els.choice, v)) chooseSystem(panel, v);
  });
  els.upload.addEventListener("change", async (ev) => {
    const f = ev.target.files[0];
    if (f) await uploadSystem(panel, f);
    ev.target.value = "";
  });
  return { render: () => render(panel), updateRamp: () => updateRamp(panel) };
}

function render({ page, els }) {
  if (page.state.system) renderSystemPanel(els, page.state.system, page.model);
}

/** A new grade ramp (the system's output range may differ): the legend and the table head follow. */
function updateRamp({ page, parts }) {
  const { state, model } = page;
  page.ramp = gradeRamp(model, state.system);
  renderPlanHead(page.els.passTable.tHead, model, page.ramp);
  if (state.scene) parts.key.render();
  parts.overlays.legend();
  if (parts.games) parts.games.redraw();
}

/** The session's system changed: the ramp, this panel, and a new plan (and heatmap). */
function systemChanged(panel, sys) {
  const { page, parts } = panel;
  const { state } = page;
  state.system = sys;
  state.systemVersion += 1;
  state.gradeKey = null;
  updateRamp(panel);
  render(panel);
  S.invalidatePlan(state);
  parts.calculate.plan();
  if (page.els.overlays.heatmap.checked) parts.calculate.gradeMap();
}

async function chooseSystem(panel, name) {
  const { els } = panel;
  els.error.textContent = "";
  try {
    systemChanged(panel, await api("/api/system/choose", { name }));
  } catch (e) {
    els.error.textContent = e.status === 404 ? `The ${name} system is not installed yet; the current system stays.` : e.message;
    render(panel);
  }
}

async function uploadSystem(panel, file) {
  const text = await file.text();
  const err = panel.els.error;
  err.textContent = "";
  delete err.dataset.line;
  try {
    // the upload answers a summary; the panel draws the whole system
    await api(`/api/system/upload?name=${encodeURIComponent(file.name)}`, text, { raw: true });
    systemChanged(panel, await api("/api/system"));
  } catch (e) {
    err.textContent = `${e.message} — the current system stays.`;
    if (e.data && e.data.line !== null && e.data.line !== undefined) err.dataset.line = e.data.line;
  }
}
