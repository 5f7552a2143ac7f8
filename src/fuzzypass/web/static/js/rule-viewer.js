/* The Rule Viewer (the paper's Fig. 19): the inputs of one pass (the Destination's, POST
 * /api/pass) on their membership functions, every rule with its degrees and strength, and the
 * aggregated output; a note when a rule of the game refuses the pass. It is a big table: it
 * waits for the end of a drag, and follows at most every 150 ms. A scene the server refuses
 * clears it (the marks say what to fix): no pass of an earlier scene waits there for ever.
 * An interval type-2 system's pass (`explain.type2`) shows each set's and rule's [lower, upper]
 * degrees, the upper and lower aggregated curves and the type-reduced [y_l, y_r] beside the grade.
 */

import { api } from "./api.js";
import { el } from "./dom.js";
import { fmt, fmtPoint } from "./format.js";
import { inputLabel, refusalText } from "./model.js";
import { requestParts } from "./physics.js";
import { mfPlot, termName } from "./plots.js";
import { coalesced } from "./schedule.js";
import { sceneRefused } from "./stale-marks.js";
import * as S from "./state.js";
import { timed } from "./stats.js";

/** The Rule Viewer's pass is asked for at most this often (ms). */
export const PASS_INTERVAL_MS = 150;

/**
 * The pass-input name of the system's i-th input: its own name when the pass has such an
 * input, else the model's i-th input (an uploaded system may name its variables otherwise).
 * @param {object} model
 * @param {object} passInputs `inputs` of /api/pass
 * @param {{name: string}} variable
 * @param {number} i
 * @returns {string}
 */
export function passInputName(model, passInputs, variable, i) {
  if (passInputs && variable.name in passInputs) return variable.name;
  return model.inputs[i] ? model.inputs[i].name : variable.name;
}

/** One input of the pass: its value (and the value before clipping), its membership plot, its degrees. */
function inputFigure(e, model, v, i) {
  const x = e.explain;
  const fig = el("figure", { class: "rv-input", "data-input": v.name });
  const raw = e.inputs[passInputName(model, e.inputs, v, i)];
  const val = x.inputs[i];
  const cap = el("figcaption", {});
  cap.appendChild(el("strong", {}, inputLabel(model, v.name)));
  cap.appendChild(document.createTextNode(` = ${fmt(val)}`));
  if (raw === null || (raw !== undefined && Math.abs(raw - val) > 1e-9)) cap.appendChild(el("span", { class: "muted" }, ` (clipped from ${fmt(raw)})`));
  fig.appendChild(cap);
  fig.appendChild(mfPlot(v, { w: 200, h: 80, value: val, degrees: x.degrees[i], labels: false }));
  const degs = el("div", { class: "degrees" });
  v.terms.forEach((t, j) => {
    const d = x.degrees[i][j] ?? 0;
    const text = x.type2 ? `${t.name} ${intervalText(x.lower_degrees[i][j], d)}` : `${t.name} ${fmt(d)}`;
    degs.appendChild(el("span", { class: d > 0 ? "deg hot" : "deg" }, text));
  });
  fig.appendChild(degs);
  return fig;
}

/**
 * An interval as the Rule Viewer writes it: `[lower, upper]`, or one number when both ends agree.
 * @param {number|null} lower
 * @param {number|null} upper
 * @returns {string}
 */
export function intervalText(lower, upper) {
  const a = fmt(lower ?? 0);
  const b = fmt(upper ?? 0);
  return a === b ? a : `[${a}, ${b}]`;
}

/** The rules table's head: #, one column per input, the strength (a type-2 rule's firing interval), the consequent. */
function rulesHead(sys, model, type2) {
  const hr = el("tr");
  hr.appendChild(el("th", { scope: "col" }, "#"));
  for (const v of sys.inputs) hr.appendChild(el("th", { scope: "col" }, inputLabel(model, v.name)));
  hr.appendChild(el("th", { scope: "col" }, type2 ? "firing [lower, upper]" : "strength"));
  hr.appendChild(el("th", { scope: "col" }, "THEN"));
  return hr;
}

/** A type-2 rule's firing interval: a light bar to the upper end, a dark one to the lower, and the numbers. */
function firingInterval(fire, [lower, upper]) {
  const range = el("span", { class: "bar-range" });
  const up = el("span", { class: "bar bar-upper" });
  up.style.width = `${Math.round(upper * 100)}%`;
  const low = el("span", { class: "bar bar-lower" });
  low.style.width = `${Math.round(lower * 100)}%`;
  range.append(up, low);
  fire.dataset.lower = String(lower);
  fire.dataset.upper = String(upper);
  fire.append(range, el("span", { class: "bar-num" }, intervalText(lower, upper)));
}

/** One rule: a cell per input (its set and degree), the firing strength, the output's set. */
function ruleRow(r, sys, out, k) {
  const tr = el("tr", { class: r.firing > 0 ? "fires" : "", title: r.text, "data-rule": r.index });
  tr.appendChild(el("td", { class: "num" }, String(r.index)));
  sys.inputs.forEach((v, i) => {
    const n = termName(v, r.antecedent[i]);
    const d = r.degrees[i];
    const td = el("td", { class: "ante" });
    if (n === null) td.textContent = "·";
    else {
      td.textContent = r.lower_degrees ? `${n} ${intervalText(r.lower_degrees[i], d)}` : `${n} ${fmt(d ?? 0)}`;
      td.style.background = `linear-gradient(90deg, rgba(33,145,140,0.35) ${Math.round((d ?? 0) * 100)}%, transparent 0)`;
    }
    tr.appendChild(td);
  });
  const fire = el("td", { class: "firing" });
  if (r.firing_interval) firingInterval(fire, r.firing_interval);
  else {
    const bar = el("span", { class: "bar" });
    bar.style.width = `${Math.round(r.firing * 100)}%`;
    fire.appendChild(bar);
    fire.appendChild(el("span", { class: "bar-num" }, fmt(r.firing)));
  }
  tr.appendChild(fire);
  tr.appendChild(el("td", {}, termName(out, r.consequent[k]) || "·"));
  return tr;
}

/** Every rule (only the firing ones when asked), and a row saying how many are not listed. */
function ruleRows(x, sys, out, k, onlyFiring) {
  const rows = document.createDocumentFragment();
  for (const r of x.rules) {
    if (onlyFiring && !(r.firing > 0)) continue;
    rows.appendChild(ruleRow(r, sys, out, k));
  }
  const hidden = (x.rules_total ?? x.rules.length) - x.rules.length;
  if (hidden > 0) {
    const tr = el("tr", { class: "more", "data-more": hidden });
    tr.appendChild(el("td", { colspan: String(sys.inputs.length + 3) }, `${x.rules.length} rules that fire most shown of ${x.rules_total.toLocaleString("en")}`));
    rows.appendChild(tr);
  }
  return rows;
}

/**
 * What the Rule Viewer says of a pass a rule of the game refuses, or "" when none does.
 * @param {object} model
 * @param {object|null} e the body of /api/pass
 * @returns {string}
 */
export function refusedNote(model, e) {
  if (!e || !e.refused) return "";
  return `Refused by the rules: ${refusalText(model, e.refused)}. The grade below is the fuzzy system's, but the planner never chooses this pass.`;
}

/** The refusal note of a pass (hidden when no rule refuses it). */
function showRefused(els, model, e) {
  const note = refusedNote(model, e);
  els.refused.textContent = note;
  els.refused.hidden = !note;
  if (e && e.refused) els.root.dataset.refused = e.refused;
  else delete els.root.dataset.refused;
}

/** Nothing for this scene: no pass of an older one stays on screen. */
function clearViewer(els) {
  showRefused(els, null, null);
  els.subject.textContent = "";
  els.inputs.replaceChildren();
  els.output.replaceChildren();
  els.grade.textContent = "";
  els.rules.tBodies[0].replaceChildren();
  delete els.root.dataset.grade;
  delete els.root.dataset.interval;
}

/**
 * Draw the Rule Viewer for one pass.
 * @param {object} els `{root, subject, refused, inputs, output, grade, rules}` (`rules`: the rules table)
 * @param {object} view `{explain, system, model, planPoint, onlyFiring}`: `explain` is the body
 *   of /api/pass; `planPoint` whether its pass point is the current plan's
 */
export function renderRuleViewer(els, { explain: e, system: sys, model, planPoint, onlyFiring }) {
  if (!e || !sys) {
    clearViewer(els);
    return;
  }
  const x = e.explain;
  const k = model.grade.output || 0;
  const out = sys.outputs[k] || sys.outputs[0];
  els.subject.textContent = `— pass to me ${e.receiver} at ${fmtPoint(e.pass_point)}${planPoint ? " (the plan's pass point)" : ""}`;
  showRefused(els, model, e);
  const figures = document.createDocumentFragment();
  sys.inputs.forEach((v, i) => figures.appendChild(inputFigure(e, model, v, i)));
  els.inputs.replaceChildren(figures);
  els.inputs.style.setProperty("--inputs", String(sys.inputs.length || 1));
  els.rules.tHead.replaceChildren(rulesHead(sys, model, !!x.type2));
  els.rules.tBodies[0].replaceChildren(ruleRows(x, sys, out, k, onlyFiring));
  const y = x.outputs[k];
  const interval = x.type2 ? x.intervals[k] : null;
  const plot = { w: 240, h: 80, value: y, labels: false, fillCurve: [x.samples[k], x.aggregated[k]], marker: "centroid-line" };
  if (interval) Object.assign(plot, { fillLower: [x.samples[k], x.aggregated_lower[k]], interval });
  const caption = interval
    ? `${out.name}: upper (light) and lower (dark) aggregated output, [y_l, y_r] marked, centroid in red`
    : `${out.name}: aggregated output, centroid in red`;
  els.output.replaceChildren(el("div", { class: "rv-out-cap" }, caption), mfPlot(out, plot));
  const [line, detail] = outputLine(x, k, out, e.grade);
  els.grade.textContent = line;
  if (detail) els.grade.appendChild(el("span", { class: "rv-interval" }, detail));
  els.root.dataset.grade = String(y);
  if (interval) els.root.dataset.interval = interval.join(" ");
  else delete els.root.dataset.interval;
}

/**
 * The Rule Viewer's grade line: the output, and for a type-2 output its interval and type reduction.
 * @param {object} x `explain` of /api/pass
 * @param {number} k the grade's output
 * @param {{name: string}} out that output's variable
 * @param {number} grade the pass's grade
 * @returns {[string, string]} the line and what follows it in small print ("" for type-1)
 */
export function outputLine(x, k, out, grade) {
  if (x.nothing_fired[k]) return ["no rule fires: the grade is the middle of the range", ""];
  const y = x.outputs[k];
  const line = `${out.name} = ${fmt(y)}${Math.abs((y ?? 0) - grade) > 1e-6 ? ` (pass grade ${fmt(grade)})` : ""}`;
  if (!x.type2) return [line, ""];
  const [yl, yr] = x.intervals[k];
  return [line, ` the middle of [y_l, y_r] = [${fmt(yl)}, ${fmt(yr)}] (${x.type_reduction} type reduction)`];
}

/**
 * The Rule Viewer panel: the Destination's pass, asked for and drawn.
 * @param {object} page the page (main.js): `els.ruleViewer`, `state`, `model`, `stats`
 * @param {object} parts the page's parts: `status` (errors), `stale`
 * @returns {{render: () => void, schedule: () => void, idle: () => Promise<void>}}
 */
export function createRuleViewerPanel(page, parts) {
  const els = page.els.ruleViewer;
  const viewer = { refused: null }; // {message, version, destination}: the server refused this pass
  /** The message of the server's refusal of the current scene's pass, or null. */
  const refusal = () => {
    const r = viewer.refused;
    const { state } = page;
    return r && state && r.version === state.version && r.destination === state.destination ? r.message : null;
  };
  const render = timed(page.stats, "renderRuleViewer", () => {
    const { state, model } = page;
    const e = sceneRefused(state) || refusal() !== null ? null : state.explain;
    const planPoint = !!e && !!S.optionOf(state, e.receiver) && S.planCurrent(state);
    renderRuleViewer(els, { explain: e, system: state.system, model, planPoint, onlyFiring: els.onlyFiring.checked });
    parts.stale.render();
  });
  const schedule = coalesced(() => runPass(page, viewer, render), { minInterval: PASS_INTERVAL_MS, onError: (e) => parts.status.report(e) });
  els.onlyFiring.addEventListener("change", render);
  return { render, schedule, idle: schedule.idle, refusal };
}

/**
 * Ask for the Destination's pass (after the drag, when one runs). A refusal (not a server that
 * does not answer) is kept for the scene it was asked for, and the viewer cleared.
 */
async function runPass(page, viewer, render) {
  const { state } = page;
  if (!state || !state.scene || state.destination === null) return;
  if (sceneRefused(state)) {
    render(); // the server refused the scene's plan: it would refuse its pass too; the marks say what to fix
    return;
  }
  if (state.dragging) {
    state.passAfterDrag = true;
    return;
  }
  const dest = state.destination;
  const v = state.version;
  const opt = S.planCurrent(state) ? S.optionOf(state, dest) : null;
  const body = { ...requestParts(state.scene), receiver: dest };
  if (opt) body.pass_point = opt.pass_point;
  try {
    state.explain = await api("/api/pass", body);
  } catch (e) {
    if (e.network) throw e;
    viewer.refused = { message: String(e.message), version: v, destination: dest };
    render();
    throw e;
  }
  viewer.refused = null;
  state.explainVersion = v;
  render();
}
