/* The field: SVG drawing of the pitch with its defense areas (field-pitch.js), the robots and
 * the ball (field-robots.js), pass lines and disks (field-passes.js), the rivals' choices
 * (field-rivals.js), trails and the grade heatmap; its zoom and pan (field-zoom.js: the zoom
 * buttons, and the window follows the ball of a pass played while zoomed in). Every element it
 * draws into is passed in.
 */

import { svg } from "./dom.js";
import { MARGIN, drawPitch } from "./field-pitch.js";
import { createPasses } from "./field-passes.js";
import { createRivals } from "./field-rivals.js";
import { createRobots } from "./field-robots.js";
import { createZoom } from "./field-zoom.js";
import { LABEL } from "./state.js";

/**
 * The field view.
 * @param {object} els `{svg, pitch, lines, heatmap, disks, passes, rivals, trails, hits, robots, ball, clipRect,
 *   zoomIn?, zoomOut?, zoomFit?}`: the root `<svg>`, its layers, the clip rectangle and the zoom buttons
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
  let lastRobots = null; // the robots' last drawing: redrawn when the zoom changes their hit size
  const zoom = createZoom(els.svg, {
    full: () => ({ x: -f.dims.length / 2 - MARGIN, y: -f.dims.width / 2 - MARGIN, w: f.dims.length + 2 * MARGIN, h: f.dims.width + 2 * MARGIN }),
    // the smallest label drawn: the grade labels (field-passes.js: 1.1 drawing radii)
    labelM: () => f.radius() * 1.1,
    changed: () => {
      robots.invalidate();
      if (lastRobots) robots.render(...lastRobots);
    },
  });
  wireZoomButtons(els, zoom);
  return {
    drawPitch(d) {
      f.dims = d;
      robots.invalidate();
      passes.reset();
      rivals.reset();
      drawPitch(els, d);
      zoom.reset();
    },
    rebuildRobots: robots.rebuild,
    renderRobots(scene, view) {
      lastRobots = [scene, view];
      robots.render(scene, view);
    },
    renderBall(view) {
      robots.ball(view);
      // a pass played while zoomed in: the window follows the ball; else it starts on the ball
      if (view.anim && view.anim.ball) zoom.follow(view.anim.ball[0], -view.anim.ball[1]);
      else if (view.possessor) zoom.centreOnce(view.possessor.x, -view.possessor.y);
    },
    zoom,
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

/** The zoom buttons (when the page has them). */
function wireZoomButtons(els, zoom) {
  const on = (button, act) => button && button.addEventListener("click", act);
  on(els.zoomIn, () => zoom.zoomBy(1.5));
  on(els.zoomOut, () => zoom.zoomBy(1 / 1.5));
  on(els.zoomFit, () => zoom.fit());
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
