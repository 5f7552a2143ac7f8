/* The Rule Viewer (the paper's Fig. 19): the inputs of one pass on their membership
 * functions, every rule with its degrees and strength, and the aggregated output.
 */

import { el } from "./dom.js";
import { fmt, fmtPoint } from "./format.js";
import { inputLabel } from "./model.js";
import { mfPlot, termName } from "./plots.js";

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

/**
 * Draw the Rule Viewer for one pass.
 * @param {object} els `{root, subject, inputs, output, grade, rules}` (`rules`: the rules table)
 * @param {object} view `{explain, system, model, planPoint, onlyFiring}`: `explain` is the body
 *   of /api/pass; `planPoint` whether its pass point is the current plan's
 */
export function renderRuleViewer(els, { explain: e, system: sys, model, planPoint, onlyFiring }) {
  if (!e || !sys) {
    // nothing for this scene: no pass of an older one stays on screen
    els.subject.textContent = "";
    els.inputs.replaceChildren();
    els.output.replaceChildren();
    els.grade.textContent = "";
    els.rules.tBodies[0].replaceChildren();
    delete els.root.dataset.grade;
    return;
  }
  const x = e.explain;
  const k = model.grade.output || 0;
  const out = sys.outputs[k] || sys.outputs[0];
  els.subject.textContent = `— pass to me ${e.receiver} at ${fmtPoint(e.pass_point)}${planPoint ? " (the plan's pass point)" : ""}`;
  const figures = document.createDocumentFragment();
  sys.inputs.forEach((v, i) => {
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
      degs.appendChild(el("span", { class: d > 0 ? "deg hot" : "deg" }, `${t.name} ${fmt(d)}`));
    });
    fig.appendChild(degs);
    figures.appendChild(fig);
  });
  els.inputs.replaceChildren(figures);
  els.inputs.style.setProperty("--inputs", String(sys.inputs.length || 1));
  // rules: one row per rule, a cell per input (its set and degree) and the firing strength
  const hr = el("tr");
  hr.appendChild(el("th", { scope: "col" }, "#"));
  for (const v of sys.inputs) hr.appendChild(el("th", { scope: "col" }, inputLabel(model, v.name)));
  hr.appendChild(el("th", { scope: "col" }, "strength"));
  hr.appendChild(el("th", { scope: "col" }, "THEN"));
  els.rules.tHead.replaceChildren(hr);
  const rows = document.createDocumentFragment();
  for (const r of x.rules) {
    if (onlyFiring && !(r.firing > 0)) continue;
    const tr = el("tr", { class: r.firing > 0 ? "fires" : "", title: r.text, "data-rule": r.index });
    tr.appendChild(el("td", { class: "num" }, String(r.index)));
    sys.inputs.forEach((v, i) => {
      const n = termName(v, r.antecedent[i]);
      const d = r.degrees[i];
      const td = el("td", { class: "ante" });
      if (n === null) td.textContent = "·";
      else {
        td.textContent = `${n} ${fmt(d ?? 0)}`;
        td.style.background = `linear-gradient(90deg, rgba(33,145,140,0.35) ${Math.round((d ?? 0) * 100)}%, transparent 0)`;
      }
      tr.appendChild(td);
    });
    const fire = el("td", { class: "firing" });
    const bar = el("span", { class: "bar" });
    bar.style.width = `${Math.round(r.firing * 100)}%`;
    fire.appendChild(bar);
    fire.appendChild(el("span", { class: "bar-num" }, fmt(r.firing)));
    tr.appendChild(fire);
    tr.appendChild(el("td", {}, termName(out, r.consequent[k]) || "·"));
    rows.appendChild(tr);
  }
  const hidden = (x.rules_total ?? x.rules.length) - x.rules.length;
  if (hidden > 0) {
    const tr = el("tr", { class: "more", "data-more": hidden });
    tr.appendChild(el("td", { colspan: String(sys.inputs.length + 3) }, `${x.rules.length} rules that fire most shown of ${x.rules_total.toLocaleString("en")}`));
    rows.appendChild(tr);
  }
  els.rules.tBodies[0].replaceChildren(rows);
  const y = x.outputs[k];
  els.output.replaceChildren(
    el("div", { class: "rv-out-cap" }, `${out.name}: aggregated output, centroid in red`),
    mfPlot(out, { w: 240, h: 80, value: y, labels: false, fillCurve: [x.samples[k], x.aggregated[k]], marker: "centroid-line" }),
  );
  els.grade.textContent = x.nothing_fired[k]
    ? "no rule fires: the grade is the middle of the range"
    : `${out.name} = ${fmt(y)}${Math.abs((y ?? 0) - e.grade) > 1e-6 ? ` (pass grade ${fmt(e.grade)})` : ""}`;
  els.root.dataset.grade = String(y);
}
