/* Pointer and keyboard on the field: turns events into the page's actions (drag a robot,
 * select, move by arrow keys, next/previous player, make a teammate the Destination).
 */

/** Arrow keys: direction on the field (y up). */
const ARROWS = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };

/**
 * Listen to the field's pointer and keyboard events.
 * @param {SVGSVGElement} root the field's `<svg>`
 * @param {object} view the field view (field.js): `toField`, `robotOfTarget`
 * @param {object} actions callbacks of the page:
 *   `busy()` (an animation runs), `position(side, id)` → `[x, y]`, `selected()` → `{side, id}|null`,
 *   `select(side, id)`, `grab(side, id)`, `move(side, id, x, y, source, stamp)`, `release()`,
 *   `step(dir)` (next +1 / previous -1 player), `activate(side, id)` (Enter or space on a robot)
 */
export function attachFieldInput(root, view, actions) {
  let drag = null; // {side, id, dx, dy, pointerId}

  root.addEventListener("pointerdown", (ev) => {
    if (actions.busy() || ev.button !== 0) return;
    const hit = view.robotOfTarget(ev.target);
    if (!hit) return;
    ev.preventDefault();
    const [px, py] = actions.position(hit.side, hit.id);
    const [x, y] = view.toField(ev);
    drag = { side: hit.side, id: hit.id, dx: px - x, dy: py - y, pointerId: ev.pointerId };
    root.setPointerCapture(ev.pointerId);
    hit.g.focus({ preventScroll: true });
    actions.grab(hit.side, hit.id);
    actions.select(hit.side, hit.id);
    root.classList.add("dragging");
  });
  // pointerrawupdate (Chromium, secure contexts such as localhost) arrives as soon as the
  // input does, not aligned to the next frame as pointermove is: the plan request leaves earlier
  const moveEvent = "onpointerrawupdate" in window ? "pointerrawupdate" : "pointermove";
  root.addEventListener(moveEvent, (ev) => {
    if (!drag || ev.pointerId !== drag.pointerId) return;
    const [x, y] = view.toField(ev);
    actions.move(drag.side, drag.id, x + drag.dx, y + drag.dy, "drag", ev.timeStamp);
  });
  const end = (ev) => {
    if (!drag || ev.pointerId !== drag.pointerId) return;
    drag = null;
    root.classList.remove("dragging");
    if (root.hasPointerCapture(ev.pointerId)) root.releasePointerCapture(ev.pointerId);
    actions.release();
  };
  root.addEventListener("pointerup", end);
  root.addEventListener("pointercancel", end);
  root.addEventListener("focusin", (ev) => {
    const hit = view.robotOfTarget(ev.target);
    const sel = actions.selected();
    if (hit && !(sel && sel.side === hit.side && sel.id === hit.id)) actions.select(hit.side, hit.id);
  });
  root.addEventListener("keydown", (ev) => {
    const sel = actions.selected();
    if (ev.key in ARROWS && sel && !actions.busy()) {
      ev.preventDefault();
      const step = ev.shiftKey ? 0.5 : ev.altKey ? 0.02 : 0.1;
      const [x, y] = actions.position(sel.side, sel.id);
      actions.move(sel.side, sel.id, x + ARROWS[ev.key][0] * step, y + ARROWS[ev.key][1] * step, "keyboard", null);
    } else if ((ev.key === "n" || ev.key === "p") && sel) {
      ev.preventDefault();
      actions.step(ev.key === "n" ? 1 : -1);
    } else if (ev.key === "Enter" || ev.key === " ") {
      const hit = view.robotOfTarget(ev.target);
      if (!hit) return;
      ev.preventDefault();
      actions.activate(hit.side, hit.id);
    }
  });
}
