/* The field's zoom and pan: which window of the drawing the field's box shows. Pure arithmetic
 * (viewWindow, startZoom) and a small controller that writes the root's viewBox. The box keeps its
 * own shape (a phone's is taller than the field), so the window takes the box's shape and the
 * rest of the surround shows round the field at the whole-field zoom.
 */

/** The zoom levels: 1 shows the whole field. */
export const ZOOM_MIN = 1;
export const ZOOM_MAX = 4;

/** Smallest size of a label on screen (px) that a narrow field starts at. */
export const LABEL_PX = 11;

/** A box narrower than this (px) starts zoomed in so that its labels reach LABEL_PX. */
export const NARROW_PX = 600;

const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));

/**
 * The window of the drawing a box shows at a zoom, centred as near `centre` as the drawing allows.
 * @param {{x: number, y: number, w: number, h: number}} full the whole drawing (field and margin, m)
 * @param {{w: number, h: number}} box the box on screen (px)
 * @param {number} zoom 1 (the whole field) to ZOOM_MAX
 * @param {number[]|null} centre the wanted centre `[x, y]` in drawing coordinates (null: the middle)
 * @returns {{x: number, y: number, w: number, h: number, zoom: number, scale: number, centre: number[]}}
 *   the window (m), the zoom used, px per metre and the centre used
 */
export function viewWindow(full, box, zoom, centre) {
  const z = clamp(Number.isFinite(zoom) ? zoom : 1, ZOOM_MIN, ZOOM_MAX);
  const scale = Math.min(box.w / full.w, box.h / full.h) * z;
  const w = box.w / scale;
  const h = box.h / scale;
  const mid = [full.x + full.w / 2, full.y + full.h / 2];
  const c = centre || mid;
  // a window wider than the drawing stays centred on it; a narrower one stays inside it
  const cx = w >= full.w ? mid[0] : clamp(c[0], full.x + w / 2, full.x + full.w - w / 2);
  const cy = h >= full.h ? mid[1] : clamp(c[1], full.y + h / 2, full.y + full.h - h / 2);
  return { x: cx - w / 2, y: cy - h / 2, w, h, zoom: z, scale, centre: [cx, cy] };
}

/**
 * The zoom a box starts at: 1, or in a narrow box (a phone) the zoom at which a label `labelM`
 * metres tall is at least LABEL_PX on screen (at most 3).
 * @param {{w: number, h: number}} full the whole drawing (m)
 * @param {{w: number, h: number}} box (px)
 * @param {number} labelM the smallest label's font size (m)
 * @returns {number}
 */
export function startZoom(full, box, labelM) {
  if (box.w >= NARROW_PX || !(labelM > 0)) return 1;
  const fit = Math.min(box.w / full.w, box.h / full.h);
  // a hair over LABEL_PX: the browser rounds the drawn size
  return clamp((LABEL_PX + 0.2) / (labelM * fit), ZOOM_MIN, 3);
}

/**
 * The zoom controller of a field's `<svg>`.
 * @param {SVGSVGElement} root
 * @param {{full: () => object, labelM: () => number, changed: () => void}} hooks the whole
 *   drawing (m), the smallest label (m), called after the window changed
 * @returns {object} `{apply, reset, zoomBy, zoomAt, panBy, follow, level, scale}`
 */
export function createZoom(root, hooks) {
  const z = { level: 1, centre: null, auto: true, scale: 1, box: null, window: null };
  const apply = () => {
    const box = { w: root.clientWidth, h: root.clientHeight };
    if (!(box.w > 0 && box.h > 0)) return;
    const full = hooks.full();
    if (z.auto) z.level = startZoom(full, box, hooks.labelM());
    const v = viewWindow(full, box, z.level, z.centre);
    Object.assign(z, { level: v.zoom, centre: v.centre, scale: v.scale, box, window: v });
    const vb = `${v.x} ${v.y} ${v.w} ${v.h}`;
    if (root.getAttribute("viewBox") !== vb) root.setAttribute("viewBox", vb);
    root.dataset.zoom = v.zoom.toFixed(3);
    hooks.changed();
  };
  /** Zoom by `factor` keeping the drawing point under the screen point (client px) where it is. */
  const zoomAt = (factor, clientX, clientY) => {
    if (!z.window) apply();
    const v = z.window;
    if (!v) return;
    const r = root.getBoundingClientRect();
    const p = [v.x + (clientX - r.left) / v.scale, v.y + (clientY - r.top) / v.scale];
    const level = clamp(z.level * factor, ZOOM_MIN, ZOOM_MAX);
    const k = z.level / level;
    z.auto = false;
    z.level = level;
    z.centre = [p[0] - (p[0] - v.centre[0]) * k, p[1] - (p[1] - v.centre[1]) * k];
    apply();
  };
  if (typeof ResizeObserver !== "undefined") new ResizeObserver(() => apply()).observe(root);
  return {
    apply,
    /** A new field: the start zoom again, centred. */
    reset() {
      Object.assign(z, { level: 1, centre: null, auto: true, window: null, placed: false });
      apply();
    },
    /** Zoom by `factor` about the window's centre (1 / ZOOM_MIN: the whole field). */
    zoomBy(factor) {
      const r = root.getBoundingClientRect();
      zoomAt(factor, r.left + r.width / 2, r.top + r.height / 2);
    },
    zoomAt,
    /** Whole field. */
    fit() {
      Object.assign(z, { level: 1, centre: null, auto: false });
      apply();
    },
    /** Move the window by a drag of (dx, dy) screen px. */
    panBy(dx, dy) {
      if (!z.window) return;
      z.centre = [z.centre[0] - dx / z.scale, z.centre[1] - dy / z.scale];
      apply();
    },
    /** Keep a drawing point (a moving ball) inside the middle of a zoomed window. */
    follow(x, y) {
      const v = z.window;
      if (!v || z.level <= 1) return;
      const mx = v.w * 0.2;
      const my = v.h * 0.2;
      if (x < v.x + mx || x > v.x + v.w - mx || y < v.y + my || y > v.y + v.h - my) {
        z.centre = [x, y];
        apply();
      }
    },
    /** Centre a window not yet placed by the user on a drawing point (the ball at the start). */
    centreOnce(x, y) {
      if (z.auto && z.level > 1 && !z.placed) {
        z.placed = true;
        z.centre = [x, y];
        apply();
      }
    },
    level: () => z.level,
    scale: () => z.scale,
  };
}
