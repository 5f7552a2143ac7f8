/* The field: SVG drawing of the pitch with its defense areas (field-pitch.js), the robots and
 * the ball (field-robots.js), pass lines and disks (field-passes.js), the rivals' choices
 * (field-rivals.js), trails and the grade heatmap. Every element it draws into is passed in.
 */

import { svg } from "./dom.js";
import { drawPitch } from "./field-pitch.js";
import { createPasses } from "./field-passes.js";
import { createRivals } from "./field-rivals.js";
import { createRobots } from "./field-robots.js";
import { LABEL } from "./state.js";

/**
 * The field view.
 * @param {object} els `{svg, pitch, lines, heatmap, disks, passes, rivals, trails, hits, robots, ball, clipRect}`:
 *   the root `<svg>`, its layers and the clip rectangle
 * @param {{robotRadius: number, refusalText?: (code: number) => string}} options the robots' true
 *   radius (m); the words of a refused candidate's code
 */
export function createField(els, { robotRadius, refusalText = String }) {
  const f = { els, robotRadius, refusalText, dims: { length: 1, width: 1, goal_width: 0 } };
  /** Drawing radius of a robot: its true size, larger on big fields so it stays visible. */
  f.radius = () => Math.max(robotRadius, f.dims.length * 0.017);
  const robots = createRobots(f);
  const passes = createPasses(f);
  const rivals = createRivals(f);
  return {
    drawPitch(d) {
      f.dims = d;
      robots.invalidate();
      passes.reset();
      rivals.reset();
      drawPitch(els, d);
    },
    rebuildRobots: robots.rebuild,
    renderRobots: robots.render,
    renderBall: robots.ball,
    /** The plan's drawing: `view` as field-passes.js and field-rivals.js take it. */
    renderOverlays(view) {
      passes.render(view);
      rivals.render(view);
    },
    renderTrails: (tr) => renderTrails(f, tr),
    renderHeatmap: (map, ramp, version) => renderHeatmap(els.heatmap, map, ramp, version),
    toField: (ev) => toField(els.svg, ev),
    robotOfTarget: robots.ofTarget,
    robotElement: robots.element,
  };
}

/**
 * The ball's and the runners' trails of the last simulated pass (or none).
 * @param {object} f
 * @param {object|null} tr `{start, ball, outcome, runs: [{side, start, end}]}`
 */
function renderTrails(f, tr) {
  const layer = f.els.trails;
  layer.replaceChildren();
  if (!tr) return;
  const lw = Math.max(0.03, f.dims.length / 400);
  for (const run of tr.runs) {
    svg("line", { x1: run.start[0], y1: -run.start[1], x2: run.end[0], y2: -run.end[1], class: `run-trail ${LABEL[run.side]}`, "stroke-width": lw }, layer);
  }
  svg("line", { x1: tr.start[0], y1: -tr.start[1], x2: tr.ball[0], y2: -tr.ball[1], class: "ball-trail", "stroke-width": lw * 1.4 }, layer);
  const s = f.radius() * 0.6;
  const [x, y] = tr.ball;
  if (tr.outcome !== "completed") {
    svg("path", { d: `M ${x - s} ${-y - s} L ${x + s} ${-y + s} M ${x - s} ${-y + s} L ${x + s} ${-y - s}`, class: "trail-cross", "stroke-width": lw * 2 }, layer);
  }
}

/**
 * Show a grade map (the body of /api/grade_map) in the ramp's colours, or hide it (null).
 * @param {SVGImageElement} img
 * @param {object|null} map
 * @param {object} ramp from model.js makeRamp()
 * @param {number} version the scene version, recorded on the image
 */
function renderHeatmap(img, map, ramp, version) {
  if (!map) {
    img.setAttribute("visibility", "hidden");
    return;
  }
  const nx = map.x.length;
  const ny = map.y.length;
  const canvas = document.createElement("canvas");
  canvas.width = nx;
  canvas.height = ny;
  const ctx = canvas.getContext("2d");
  const data = ctx.createImageData(nx, ny);
  for (let j = 0; j < ny; j++) {
    const row = map.grades[j];
    const py = ny - 1 - j; // y grows upward on the field
    for (let i = 0; i < nx; i++) {
      const c = ramp.rgb(row[i]);
      const k = (py * nx + i) * 4;
      data.data[k] = c[0];
      data.data[k + 1] = c[1];
      data.data[k + 2] = c[2];
      data.data[k + 3] = 255;
    }
  }
  ctx.putImageData(data, 0, 0);
  img.setAttribute("href", canvas.toDataURL("image/png"));
  img.setAttribute("visibility", "visible");
  img.dataset.version = String(version);
}

/**
 * A pointer event's position in field metres (y up).
 * @param {SVGSVGElement} root
 * @param {PointerEvent} ev
 * @returns {number[]}
 */
function toField(root, ev) {
  const pt = root.createSVGPoint();
  pt.x = ev.clientX;
  pt.y = ev.clientY;
  const q = pt.matrixTransform(root.getScreenCTM().inverse());
  return [q.x, -q.y];
}
