/* The Position Setting panel: a box per coordinate of every robot, flagged beside it when wrong;
 * SET (or Enter in a box) moves the robots typed in, unless robots would overlap.
 */

import { el } from "./dom.js";
import { clone, overlapOf, overlapText, parseCoordinate } from "./scene.js";
import { SIDES, fieldOf, noteChange, players, robot } from "./state.js";

/**
 * A coordinate box with its error beside it, in a table cell.
 * @returns {{td: HTMLTableCellElement, box: object}} the cell and `{input, error, side, id, axis}`
 */
function coordinateBox(side, label, p, axis, onEnter) {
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
  return { td, box: { input, error, side, id: p.id, axis } };
}

/**
 * The boxes of the Position Setting, flagged beside them when wrong.
 * @param {object} els `{tables: {team: tbody, opponents: tbody}, status}`
 * @param {() => void} onEnter called when Enter is pressed in a box
 * @returns {object} `{rebuild(state), clear(), sync(state), read(dims), done(), refuse(robots, message)}`
 */
export function createPositionSetting(els, onEnter) {
  const ps = { els, boxes: [] }; // {input, error, side, id, axis}
  return {
    rebuild(state) {
      ps.boxes = [];
      for (const [side, label] of SIDES) {
        const rows = players(state, side).map((p) => {
          const tr = el("tr");
          tr.appendChild(el("th", { scope: "row", class: `ps-id ${label}` }, String(p.id)));
          for (const axis of ["x", "y"]) {
            const { td, box } = coordinateBox(side, label, p, axis, onEnter);
            tr.appendChild(td);
            ps.boxes.push(box);
          }
          return tr;
        });
        els.tables[side].replaceChildren(...rows);
      }
    },
    /** No editable scene (a game's frame is on the field): no boxes, nothing said. */
    clear() {
      ps.boxes = [];
      for (const [side] of SIDES) els.tables[side].replaceChildren();
      els.status.textContent = "";
    },
    sync(state) {
      for (const b of ps.boxes) {
        const p = robot(state, b.side, b.id);
        if (p && !b.input.dataset.dirty) b.input.value = String(Math.round(p[b.axis] * 1000) / 1000);
      }
    },
    read: (dims) => read(ps, dims),
    check: (input, dims) => check(ps, input, dims),
    done: () => done(ps),
    refuse: (robots, message) => refuse(ps, robots, message),
  };
}

/**
 * Check every box; flag the wrong ones.
 * @param {object} ps
 * @param {{length: number, width: number}} dims
 * @returns {Array[]|null} the edits `[side, id, axis, value]`, or null when a value is flagged
 */
function read(ps, dims) {
  const half = { x: dims.length / 2, y: dims.width / 2 };
  const updates = [];
  let bad = 0;
  for (const b of ps.boxes) {
    const { value, problem } = parseCoordinate(b.input.value, b.axis, half[b.axis]);
    b.error.textContent = problem;
    delete b.error.dataset.overlap;
    b.input.classList.toggle("invalid", !!problem);
    b.input.setAttribute("aria-invalid", problem ? "true" : "false");
    if (problem) bad += 1;
    else if (b.input.dataset.dirty) updates.push([b.side, b.id, b.axis, value]);
  }
  if (bad) {
    ps.els.status.textContent = `${bad} value${bad > 1 ? "s" : ""} flagged; the scene is unchanged.`;
    return null;
  }
  return updates;
}

/**
 * Check one box as it loses the focus (or is typed in while flagged): its problem is said beside
 * it, or a problem of its own value goes once mended (an overlap SET refused stays until SET).
 * @param {object} ps
 * @param {EventTarget} input
 * @param {{length: number, width: number}} dims
 */
function check(ps, input, dims) {
  const b = ps.boxes.find((q) => q.input === input);
  if (!b) return;
  const { problem } = parseCoordinate(b.input.value, b.axis, (b.axis === "x" ? dims.length : dims.width) / 2);
  if (!problem && b.error.dataset.overlap) return;
  b.error.textContent = problem;
  b.input.classList.toggle("invalid", !!problem);
  b.input.setAttribute("aria-invalid", problem ? "true" : "false");
}

/** The values read were applied: the boxes follow the scene again. */
function done(ps) {
  for (const b of ps.boxes) {
    delete b.input.dataset.dirty;
    b.input.classList.remove("dirty");
  }
  ps.els.status.textContent = "positions set.";
}

/**
 * Refuse the values read: flag the boxes of the given robots (the edited ones among them
 * when there are some) with the message; the boxes keep what was typed.
 * @param {object} ps
 * @param {Array<{side: string, id: number}>} robots
 * @param {string} message
 */
function refuse(ps, robots, message) {
  const of = (r) => ps.boxes.filter((b) => b.side === r.side && b.id === r.id);
  const edited = robots.filter((r) => of(r).some((b) => b.input.dataset.dirty));
  for (const r of edited.length ? edited : robots) {
    for (const b of of(r)) {
      b.error.textContent = b.axis === "x" ? message : "";
      b.error.dataset.overlap = "1";
      b.input.classList.add("invalid");
      b.input.setAttribute("aria-invalid", "true");
    }
  }
  ps.els.status.textContent = `${message}; the scene is unchanged.`;
}

/**
 * The panel: its boxes and SET.
 * @param {object} page the page (main.js): `els.position` (`{tables, status, set}`), `state`, `model`
 * @param {object} parts the page's parts: `editor` (the scene's changes)
 * @returns {object} the boxes (`rebuild`, `sync`, ...) and `apply()`
 */
export function createPositionPanel(page, parts) {
  const boxes = createPositionSetting(page.els.position, () => apply());
  /** SET: the values typed in move their robots, unless a value is wrong or robots would overlap. */
  function apply() {
    const { state, model } = page;
    const updates = boxes.read(fieldOf(state));
    if (updates === null) return false;
    const next = clone(state.scene);
    for (const [side, id, axis, v] of updates) next[side].find((p) => p.id === id)[axis] = v;
    const moved = updates.map(([side, id]) => ({ side, id }));
    const o = overlapOf(next, model.robot_radius, moved);
    if (o) {
      boxes.refuse([o.a, o.b], overlapText(o, model.robot_radius));
      return false;
    }
    boxes.done();
    for (const [side, id, axis, v] of updates) robot(state, side, id)[axis] = v;
    parts.editor.afterChange(noteChange(state, "set", performance.now()), "set");
    return true;
  }
  page.els.position.set.addEventListener("click", apply);
  // a box is checked as it loses the focus (Tab), and again as a flagged one is typed in
  for (const tbody of Object.values(page.els.position.tables)) {
    tbody.addEventListener("focusout", (ev) => boxes.check(ev.target, fieldOf(page.state)));
    tbody.addEventListener("input", (ev) => {
      if (ev.target.getAttribute("aria-invalid") === "true") boxes.check(ev.target, fieldOf(page.state));
    });
  }
  return { ...boxes, apply };
}
