/* The plan: the Best Pass box and the table of every teammate. Columns of the model's
 * inputs come from the model (one per input, in its order).
 */

import { el } from "./dom.js";
import { fmt, fmtPoint, tick } from "./format.js";

/**
 * Build the table head: the page's own columns, then one per model input
 * (text: its `short`, title: its `description`).
 * @param {HTMLTableSectionElement} thead
 * @param {object} model
 * @param {object} ramp the grade ramp (its range goes in the grade column's title)
 */
export function renderPlanHead(thead, model, ramp) {
  const g = model.grade.label || "grade";
  const [lo, hi] = ramp.range;
  const tr = el("tr");
  const col = (text, title = null) => {
    const th = el("th", { scope: "col" }, text);
    if (title) th.title = title;
    tr.appendChild(th);
  };
  col("player");
  col(g, `dynamic ${g} (${tick(lo)}..${tick(hi)})`);
  col("static", `static ${g}: the pass to where the player stands`);
  col("pass point");
  col("move", "distance the receiver moves (m)");
  for (const v of model.inputs) {
    const th = el("th", { scope: "col", "data-input": v.name }, v.short || v.label || v.name);
    th.title = v.description || v.label || v.name;
    tr.appendChild(th);
  }
  thead.replaceChildren(tr);
}

/**
 * Fill the Best Pass box.
 * @param {object} els `{box, player, point, move, grade}`
 * @param {object} view `{plan, current, error, version, from}`: `from` is the best receiver's robot
 */
export function renderBestPass(els, { plan, current, error, version, from }) {
  els.box.classList.toggle("stale", !current);
  if (!plan) {
    for (const k of ["player", "point", "move", "grade"]) els[k].textContent = "—";
    delete els.box.dataset.receiver;
    if (error) els.player.textContent = error;
    return;
  }
  const b = plan.best;
  els.player.textContent = `me ${b.receiver}`;
  els.point.textContent = fmtPoint(b.pass_point);
  els.move.textContent =
    b.move > 1e-6 && from ? `${fmtPoint(b.pass_point)} — ${fmt(b.move)} m from ${fmtPoint([from.x, from.y])}` : `stays at ${fmtPoint(b.pass_point)}`;
  els.grade.textContent = `${fmt(b.grade)} (static ${fmt(b.static_grade)})`;
  Object.assign(els.box.dataset, { receiver: b.receiver, grade: b.grade, x: b.pass_point[0], y: b.pass_point[1], version });
}

/**
 * Fill the table: one row per option (best first), cells of the inputs keyed by the
 * model's input names (`options[i].inputs[name]`).
 * @param {HTMLTableElement} table
 * @param {object} view `{plan, current, destination, model, ramp}`
 */
export function renderPlanRows(table, { plan, current, destination, model, ramp }) {
  table.classList.toggle("stale", !current);
  const body = table.tBodies[0];
  if (!plan) {
    body.replaceChildren();
    return;
  }
  const best = plan.best;
  const rows = document.createDocumentFragment();
  for (const o of plan.options) {
    const isBest = best && o.receiver === best.receiver;
    const isDest = o.receiver === destination;
    const tr = el("tr", { "data-receiver": o.receiver, class: `${isBest ? "best" : ""} ${isDest ? "dest" : ""}`.trim(), tabindex: "0" });
    if (isDest) tr.setAttribute("aria-current", "true");
    const who = el("th", { scope: "row" }, `me ${o.receiver}`);
    if (isDest) who.appendChild(el("span", { class: "badge dest-badge", title: "Destination" }, "DEST"));
    if (isBest) who.appendChild(el("span", { class: "badge best-badge", title: "best pass" }, "best"));
    tr.appendChild(who);
    const g = el("td", { class: "num grade" });
    g.appendChild(el("span", { class: "swatch", style: `background:${ramp.css(o.grade)}` }));
    g.appendChild(document.createTextNode(fmt(o.grade)));
    tr.appendChild(g);
    tr.appendChild(el("td", { class: "num" }, fmt(o.static_grade)));
    tr.appendChild(el("td", { class: "num point" }, fmtPoint(o.pass_point)));
    tr.appendChild(el("td", { class: "num" }, fmt(o.move)));
    const inputs = o.inputs || {};
    for (const v of model.inputs) tr.appendChild(el("td", { class: "num", "data-input": v.name }, fmt(inputs[v.name])));
    rows.appendChild(tr);
  }
  body.replaceChildren(rows);
}
