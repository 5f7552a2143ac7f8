/* The replay's timeline: a canvas of three bands over the whole log (the stages on top, who had
 * the ball in the middle, the referee's commands at the bottom) with the cursor at the replay's
 * time; a click goes to the time under it. What is painted is a list of rectangles worked out
 * without the DOM (`timelineRects`); the canvas helpers here serve the grade strip too.
 */

import { clock, colourOf, possessionOfStrip, segments, timeOfX, valueAt, xOfTime } from "./games.js";

/** Colours of the middle band: no one known, our ball, theirs. */
const BAND = "#e6eaee";
export const OURS = "#1565c0"; // blue and orange: apart under protanopia, deuteranopia and tritanopia
export const THEIRS = "#e66100";
/** The referee's commands: a band of their colour at this opacity and a dark tick where each starts. */
const COMMAND_ALPHA = 0.55;
const COMMAND_TICK = "#1d232b";
/** The cursor at the replay's time. */
const CURSOR = "#111";

/**
 * Size a canvas's bitmap to its size on screen (device pixels).
 * @param {HTMLCanvasElement} canvas
 * @returns {number[]} `[width, height]` in bitmap pixels
 */
export function canvasSize(canvas) {
  const w = Math.max(1, Math.round(canvas.clientWidth * (window.devicePixelRatio || 1)));
  const h = Math.max(1, Math.round(canvas.clientHeight * (window.devicePixelRatio || 1)));
  if (canvas.width !== w) canvas.width = w;
  if (canvas.height !== h) canvas.height = h;
  return [w, h];
}

/**
 * Paint rectangles `{x, y, w, h, fill, alpha?}` in order.
 * @param {CanvasRenderingContext2D} ctx
 * @param {object[]} rects
 */
export function paint(ctx, rects) {
  for (const r of rects) {
    ctx.globalAlpha = r.alpha === undefined ? 1 : r.alpha;
    ctx.fillStyle = r.fill;
    ctx.fillRect(r.x, r.y, r.w, r.h);
  }
  ctx.globalAlpha = 1;
}

/**
 * The cursor at time t: a bar two pixels wide across the canvas.
 * @param {number} t
 * @param {number} w
 * @param {number} h
 * @param {number} duration
 * @returns {object} a rectangle
 */
export function cursorRect(t, w, h, duration) {
  return { x: Math.round(xOfTime(t, w, duration)) - 1, y: 0, w: 2, h, fill: CURSOR };
}

/** A span `[t0, t1]` as a rectangle at least a pixel wide. */
function span(t0, t1, w, d, y, h, fill) {
  const x = xOfTime(t0, w, d);
  return { x, y, w: Math.max(1, xOfTime(t1, w, d) - x), h, fill };
}

/**
 * The timeline's rectangles, back to front (the cursor not included).
 * @param {object} info the body of /api/replay/info (`duration`, `stages`, `commands`, `possession`)
 * @param {object[]} samples the grade strip's samples: who had the ball when the log does not say
 * @param {number} w
 * @param {number} h
 * @returns {object[]} `{x, y, w, h, fill, alpha?}`
 */
export function timelineRects(info, samples, w, h) {
  const d = info.duration;
  const band = Math.floor(h / 3);
  const rects = segments(info.stages, "stage", d).map((s) => span(s.t0, s.t1, w, d, 0, band, colourOf(s.value)));
  rects.push({ x: 0, y: band, w, h: band, fill: BAND });
  // where we had the ball: the log's own spans, else the strip's samples with a possessor of ours
  const spans = Array.isArray(info.possession) && info.possession.length ? info.possession : possessionOfStrip(samples, d);
  for (const p of spans) rects.push(span(p.t0, p.t1, w, d, band, band, p.ours ? OURS : THEIRS));
  for (const s of segments(info.commands, "command", d)) {
    const r = span(s.t0, s.t1, w, d, 2 * band, h - 2 * band, colourOf(s.value));
    rects.push({ ...r, alpha: COMMAND_ALPHA }, { x: Math.round(r.x), y: 2 * band, w: 1, h: h - 2 * band, fill: COMMAND_TICK });
  }
  return rects;
}

/**
 * The timeline's words for a screen reader at time t.
 * @param {object} info
 * @param {number} t
 * @returns {string}
 */
export function timelineLabel(info, t) {
  const stage = valueAt(info.stages, "stage", t);
  const command = valueAt(info.commands, "command", t);
  return `Timeline of the game: at ${clock(t)} the stage is ${stage || "unknown"} and the referee says ${command || "nothing"}. Click to go to a time.`;
}

/**
 * The time under a click on a canvas that spans the log.
 * @param {HTMLCanvasElement} canvas
 * @param {MouseEvent} ev
 * @param {number} duration
 * @returns {number}
 */
export function timeOfClick(canvas, ev, duration) {
  const r = canvas.getBoundingClientRect();
  return timeOfX(ev.clientX - r.left, r.width, duration);
}

/**
 * The timeline view.
 * @param {HTMLCanvasElement} canvas
 * @param {{seek: (t: number) => void, duration: () => number}} hooks a click seeks
 * @returns {{draw: (info: object, samples: object[], t: number) => void, label: (info: object, t: number) => void}}
 */
export function createTimeline(canvas, hooks) {
  canvas.addEventListener("click", (ev) => hooks.seek(timeOfClick(canvas, ev, hooks.duration())));
  return {
    draw(info, samples, t) {
      const [w, h] = canvasSize(canvas);
      const ctx = canvas.getContext("2d");
      ctx.clearRect(0, 0, w, h);
      paint(ctx, [...timelineRects(info, samples, w, h), cursorRect(t, w, h, info.duration)]);
    },
    label(info, t) {
      canvas.setAttribute("aria-label", timelineLabel(info, t));
    },
  };
}
