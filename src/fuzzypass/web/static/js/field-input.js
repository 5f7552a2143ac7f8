/* Pointer and keyboard on the field: turns events into the page's actions (drag a robot,
 * select, move by arrow keys, next/previous player, make a teammate the Destination), and into
 * the field's zoom: Ctrl + wheel (a touchpad's pinch) or a two-finger pinch zooms, a drag on the
 * empty pitch pans a zoomed field, + / − / 0 on the field zoom in, out and to the whole field.
 */

/** Arrow keys: direction on the field (y up). */
const ARROWS = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };

/**
 * Listen to the field's pointer and keyboard events.
 * @param {SVGSVGElement} root the field's `<svg>`
 * @param {object} view the field view (field.js): `toField`, `robotOfTarget`, `zoom` (optional,
 *   field-zoom.js: `zoomAt`, `zoomBy`, `fit`, `panBy`, `level`)
 * @param {object} actions callbacks of the page:
 *   `busy()` (an animation runs), `position(side, id)` → `[x, y]`, `selected()` → `{side, id}|null`,
 *   `select(side, id)`, `grab(side, id)`, `move(side, id, x, y, source, stamp)`, `release()`,
 *   `step(dir)` (next +1 / previous -1 player), `activate(side, id)` (Enter or space on a robot)
 */
export function attachFieldInput(root, view, actions) {
  let drag = null; // {side, id, dx, dy, pointerId}
  const pan = view.zoom ? attachZoomGestures(root, view.zoom) : null;

  root.addEventListener("pointerdown", (ev) => {
    if (ev.button !== 0) return;
    const hit = view.robotOfTarget(ev.target);
    if (!hit || (pan && pan.active())) {
      if (pan) pan.down(ev);
      return;
    }
    if (actions.busy()) return;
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
    if (view.zoom && zoomKey(view.zoom, ev)) return;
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

/** + / = zoom in, − / - zoom out, 0 the whole field; true when the key was one of them. */
function zoomKey(zoom, ev) {
  if (ev.ctrlKey || ev.metaKey || ev.altKey) return false;
  const act = { "+": () => zoom.zoomBy(1.5), "=": () => zoom.zoomBy(1.5), "-": () => zoom.zoomBy(1 / 1.5), "−": () => zoom.zoomBy(1 / 1.5), 0: () => zoom.fit() }[ev.key];
  if (!act) return false;
  ev.preventDefault();
  act();
  return true;
}

/**
 * The zoom's gestures on the field: Ctrl + wheel, and pointers on the empty pitch (one pans a
 * zoomed field, two pinch).
 * @param {SVGSVGElement} root
 * @param {object} zoom field-zoom.js's controller
 * @returns {{down: (ev: PointerEvent) => void, active: () => boolean}}
 */
function attachZoomGestures(root, zoom) {
  const pointers = new Map(); // pointerId -> [clientX, clientY], pointers on the empty pitch
  let pinch = null; // the two pointers' last distance and midpoint
  root.addEventListener(
    "wheel",
    (ev) => {
      if (!ev.ctrlKey) return; // a plain wheel scrolls the page
      ev.preventDefault();
      zoom.zoomAt(Math.exp(-ev.deltaY * 0.01), ev.clientX, ev.clientY);
    },
    { passive: false },
  );
  const spread = () => {
    const [a, b] = [...pointers.values()];
    return { d: Math.hypot(a[0] - b[0], a[1] - b[1]), mid: [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2] };
  };
  root.addEventListener("pointermove", (ev) => {
    const last = pointers.get(ev.pointerId);
    if (!last) return;
    pointers.set(ev.pointerId, [ev.clientX, ev.clientY]);
    if (pointers.size === 2 && pinch) {
      const now = spread();
      if (pinch.d > 0 && now.d > 0) zoom.zoomAt(now.d / pinch.d, now.mid[0], now.mid[1]);
      zoom.panBy(now.mid[0] - pinch.mid[0], now.mid[1] - pinch.mid[1]);
      pinch = now;
    } else if (pointers.size === 1 && zoom.level() > 1) {
      zoom.panBy(ev.clientX - last[0], ev.clientY - last[1]);
    }
  });
  const up = (ev) => {
    if (!pointers.delete(ev.pointerId)) return;
    pinch = pointers.size === 2 ? spread() : null;
    if (!pointers.size) root.classList.remove("panning");
  };
  root.addEventListener("pointerup", up);
  root.addEventListener("pointercancel", up);
  return {
    down(ev) {
      if (pointers.size >= 2) return;
      pointers.set(ev.pointerId, [ev.clientX, ev.clientY]);
      if (root.setPointerCapture) root.setPointerCapture(ev.pointerId);
      if (pointers.size === 2) pinch = spread();
      if (zoom.level() > 1 || pointers.size === 2) root.classList.add("panning");
    },
    active: () => pointers.size > 0,
  };
}
