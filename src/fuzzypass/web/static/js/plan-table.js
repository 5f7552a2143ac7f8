/* The table of every teammate (the plan's options, best first): a row per receiver, one
 * column per input of the model (in its order); a click, Enter or Space on a row makes that
 * teammate the Destination. A plan with a shot or chips (plan.actions) has a row per action,
 * its kind in a badge ("shot": no teammate; "chip"); a shot's row chooses no Destination.
 * In a narrow box (a laptop's side column, a phone) the table shows its main columns (player,
 * grade, pass point, move); a button shows the rest, and a table wider than its box says that it
 * scrolls sideways (a note under it and a shadow at the hidden edge).
 */

import { actionKind, sameAction } from "./actions.js";
import { el } from "./dom.js";
import { fmt, fmtPoint, gradeText, tick } from "./format.js";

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
  const col = (text, title = null, cls = null) => {
    const th = el("th", cls ? { scope: "col", class: cls } : { scope: "col" }, text);
    if (title) th.title = title;
    tr.appendChild(th);
  };
  col("player");
  col(g, `dynamic ${g} (${tick(lo)}..${tick(hi)})`);
  col("static", `static ${g}: the pass to where the player stands`, "extra");
  col("pass point");
  col("move", "distance the receiver moves (m)");
  for (const v of model.inputs) {
    const th = el("th", { scope: "col", class: "extra", "data-input": v.name }, v.short || v.label || v.name);
    th.title = v.description || v.label || v.name;
    tr.appendChild(th);
  }
  thead.replaceChildren(tr);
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
  const best = plan.bestAction || plan.best;
  const rows = plan.actions || plan.options;
  const n = rows.length;
  // rows are kept and only their changed texts rewritten: a plan per drag frame then costs
  // little layout and paint, and a focused row keeps the keyboard focus
  while (body.rows.length > n) body.lastElementChild.remove();
  while (body.rows.length < n) body.appendChild(emptyRow(model));
  rows.forEach((o, i) => {
    const tr = body.rows[i];
    const kind = actionKind(o);
    const isBest = sameAction(o, best);
    const isDest = kind === "pass" && o.receiver === destination;
    if (kind === "shot") tr.removeAttribute("data-receiver");
    else setAttr(tr, "data-receiver", String(o.receiver));
    setAttr(tr, "data-action", kind);
    setAttr(tr, "class", `${isBest ? "best" : ""} ${isDest ? "dest" : ""}`.trim());
    if (isDest) setAttr(tr, "aria-current", "true");
    else tr.removeAttribute("aria-current");
    const [who, g, st, point, move, ...ins] = tr.cells;
    setText(who.firstChild, kind === "shot" ? "goal" : `me ${o.receiver}`);
    const badge = who.querySelector(".action-badge");
    badge.hidden = kind === "pass";
    setText(badge.firstChild, kind);
    who.querySelector(".dest-badge").hidden = !isDest;
    who.querySelector(".best-badge").hidden = !isBest;
    const sw = g.firstChild;
    const colour = ramp.css(o.grade);
    if (sw.dataset.colour !== colour) {
      sw.style.background = colour;
      sw.dataset.colour = colour;
    }
    setText(g.lastChild, gradeText(o.grade, o.refused));
    setText(st.firstChild, gradeText(o.static_grade, o.refused));
    setText(point.firstChild, fmtPoint(o.pass_point));
    setText(move.firstChild, fmt(o.move));
    const inputs = o.inputs || {};
    model.inputs.forEach((v, k) => setText(ins[k].firstChild, fmt(inputs[v.name])));
  });
}

/** A table row with its cells and badges, texts empty (filled by renderPlanRows). */
function emptyRow(model) {
  const text = () => document.createTextNode("");
  const tr = el("tr", { tabindex: "0" });
  const who = el("th", { scope: "row" });
  who.append(text(), el("span", { class: "badge dest-badge", title: "Destination" }, "DEST"));
  who.appendChild(el("span", { class: "badge best-badge", title: "best action" }, "best"));
  who.appendChild(el("span", { class: "badge action-badge", title: "the action: a shot on goal or a chip" }, "pass"));
  // data-label: the column's name, shown beside the value where the table is drawn as cards (phones)
  const g = el("td", { class: "num grade", "data-label": model.grade.label || "grade" });
  g.append(el("span", { class: "swatch" }), text());
  tr.append(who, g);
  for (const [cls, label] of [
    ["num extra", "static"],
    ["num point", "pass point"],
    ["num", "move"],
  ]) {
    tr.appendChild(el("td", { class: cls, "data-label": label })).appendChild(text());
  }
  for (const v of model.inputs) {
    const label = v.short || v.label || v.name;
    tr.appendChild(el("td", { class: "num extra", "data-input": v.name, "data-label": label })).appendChild(text());
  }
  return tr;
}

/** Write a text node only when its text changes (an unchanged text costs no layout). */
function setText(node, text) {
  if (node.nodeValue !== text) node.nodeValue = text;
}

function setAttr(node, name, value) {
  if (node.getAttribute(name) !== value) node.setAttribute(name, value);
}

/**
 * Make a row's teammate the Destination on a click, or on Enter or Space on a focused row
 * (tabindex 0; the row keeps the focus).
 * @param {HTMLTableElement} table
 * @param {(receiver: number) => void} choose
 */
export function wireRows(table, choose) {
  wireColumns(table);
  const body = table.tBodies[0];
  body.addEventListener("click", (ev) => {
    const tr = ev.target.closest("tr");
    if (tr && tr.dataset.receiver) choose(Number(tr.dataset.receiver));
  });
  body.addEventListener("keydown", (ev) => {
    if (ev.key !== "Enter" && ev.key !== " ") return;
    const tr = ev.target.closest("tr");
    if (!tr || !tr.dataset.receiver) return;
    ev.preventDefault();
    const receiver = Number(tr.dataset.receiver);
    choose(receiver);
    const again = body.querySelector(`tr[data-receiver="${receiver}"]`);
    if (again) again.focus();
  });
}

/**
 * The narrow box's button for the columns it leaves out, and the sign that the table scrolls:
 * `data-more` on the table's scroll box ("right", "left", "left right" or ""), a note under it.
 * Both are made here, beside the table (its card holds them; style.css shows them).
 * @param {HTMLTableElement} table
 */
export function wireColumns(table) {
  const wrap = table.parentElement;
  const card = table.closest(".card");
  if (!wrap || !card) return;
  const toggle = el("button", { type: "button", class: "columns-toggle", "data-testid": "columns-toggle", "aria-pressed": "false" }, "all columns");
  wrap.before(toggle);
  const hint = el("p", { class: "scroll-hint", "data-testid": "scroll-hint", "aria-hidden": "true" }, "more columns → scroll sideways");
  wrap.after(hint);
  const mark = () => {
    const more = [];
    if (wrap.scrollLeft > 1) more.push("left");
    if (wrap.scrollLeft + wrap.clientWidth < wrap.scrollWidth - 1) more.push("right");
    const v = more.join(" ");
    if (wrap.dataset.more !== v) wrap.dataset.more = v;
  };
  toggle.addEventListener("click", () => {
    const all = card.classList.toggle("all-columns");
    toggle.setAttribute("aria-pressed", String(all));
    toggle.textContent = all ? "fewer columns" : "all columns";
    mark();
  });
  wrap.addEventListener("scroll", mark, { passive: true });
  // the table's own size changes with its columns and rows; the box's with the window
  if (typeof ResizeObserver !== "undefined") {
    const ro = new ResizeObserver(mark);
    ro.observe(table);
    ro.observe(wrap);
  }
}
