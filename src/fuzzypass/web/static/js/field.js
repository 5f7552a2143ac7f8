/* The field: SVG drawing of the pitch, the robots, the ball, pass lines, disks, trails
 * and the grade heatmap. Every element it draws into is passed in.
 */

import { svg } from "./dom.js";
import { fmt } from "./format.js";
import { LABEL, SIDES, SIDE_OF_LABEL, keyOf } from "./state.js";

/** Metres drawn around the field. */
const MARGIN = 0.7;
/** Smallest touch target of a robot on screen (px across). */
export const HIT_PX = 36;

/**
 * The field view.
 * @param {object} els `{svg, pitch, lines, heatmap, disks, passes, trails, hits, robots, ball, clipRect}`:
 *   the root `<svg>`, its layers and the clip rectangle
 * @param {{robotRadius: number}} sizes the robots' true radius (m)
 */
export function createField(els, { robotRadius }) {
  let dims = { length: 1, width: 1, goal_width: 0 };
  const robotEls = new Map(); // key -> <g>
  const hitEls = new Map(); // key -> the robot's invisible hit circle (in the layer under every robot)
  let hitsDirty = true; // the hit circles need sizing (a new field, new robots or a new size on screen)
  const drawnLines = new Map(); // receiver id -> {key, g}: the pass lines drawn
  let drawnDisks = null; // {plan, ramp, radius} the disks layer shows: redrawn only when one changes

  /** Drawing radius of a robot: its true size, larger on big fields so it stays visible. */
  const radius = () => Math.max(robotRadius, dims.length * 0.017);

  function drawPitch(d) {
    dims = d;
    hitsDirty = true;
    drawnDisks = null;
    drawnLines.clear();
    els.passes.replaceChildren();
    const L = d.length;
    const W = d.width;
    els.svg.setAttribute("viewBox", `${-L / 2 - MARGIN} ${-W / 2 - MARGIN} ${L + 2 * MARGIN} ${W + 2 * MARGIN}`);
    const g = els.pitch;
    g.replaceChildren();
    svg("rect", { x: -L / 2 - MARGIN, y: -W / 2 - MARGIN, width: L + 2 * MARGIN, height: W + 2 * MARGIN, class: "surround" }, g);
    svg("rect", { x: -L / 2, y: -W / 2, width: L, height: W, class: "pitch" }, g);
    const lines = els.lines;
    lines.replaceChildren();
    const lw = Math.max(0.03, L / 400);
    const line = { class: "pitch-line", "stroke-width": lw };
    svg("rect", { x: -L / 2, y: -W / 2, width: L, height: W, ...line }, lines);
    svg("line", { x1: 0, y1: -W / 2, x2: 0, y2: W / 2, ...line }, lines);
    svg("circle", { cx: 0, cy: 0, r: Math.min(W, L) / 10, ...line }, lines);
    svg("circle", { cx: 0, cy: 0, r: lw * 1.5, class: "pitch-spot" }, lines);
    const gw = d.goal_width;
    const depth = Math.min(0.45, MARGIN * 0.6);
    // the goal we attack (right) and ours (left)
    svg("rect", { x: L / 2, y: -gw / 2, width: depth, height: gw, class: "goal attack", "stroke-width": lw }, lines);
    svg("rect", { x: -L / 2 - depth, y: -gw / 2, width: depth, height: gw, class: "goal own", "stroke-width": lw }, lines);
    const fs = Math.max(0.22, L / 55);
    const t = svg("text", { x: L / 2 - 0.1, y: -W / 2 - MARGIN * 0.3, class: "pitch-label", "font-size": fs, "text-anchor": "end" }, lines);
    t.textContent = "goal we attack →";
    const t2 = svg("text", { x: -L / 2 + 0.1, y: -W / 2 - MARGIN * 0.3, class: "pitch-label", "font-size": fs }, lines);
    t2.textContent = `${L} × ${W} m`;
    for (const x of [-L / 2, 0, L / 2]) {
      const tx = svg("text", { x, y: W / 2 + MARGIN * 0.65, class: "pitch-tick", "font-size": fs * 0.8, "text-anchor": "middle" }, lines);
      tx.textContent = `x ${x > 0 ? "+" : ""}${x}`;
    }
    for (const [k, v] of Object.entries({ x: -L / 2, y: -W / 2, width: L, height: W })) els.clipRect.setAttribute(k, v);
    const hm = els.heatmap;
    hm.setAttribute("x", -L / 2);
    hm.setAttribute("y", -W / 2);
    hm.setAttribute("width", L);
    hm.setAttribute("height", W);
  }

  function rebuildRobots(scene) {
    els.robots.replaceChildren();
    els.hits.replaceChildren();
    robotEls.clear();
    hitEls.clear();
    hitsDirty = true;
    const r = radius();
    for (const [side, label] of SIDES) {
      for (const p of scene[side]) {
        const g = svg(
          "g",
          {
            class: `robot ${label}`,
            id: `robot-${label}-${p.id}`,
            "data-testid": `robot-${label}-${p.id}`,
            "data-side": label,
            "data-id": p.id,
            tabindex: "-1",
            role: "button",
          },
          els.robots,
        );
        // an invisible hit circle, at least HIT_PX across on screen (touch, see fitHitTargets), in
        // a layer under every robot: it never covers a neighbour's body, so no robot hides
        const hit = svg("circle", { r: r * 1.45, class: "robot-hit", "data-side": label, "data-id": p.id }, els.hits);
        hitEls.set(keyOf(side, p.id), hit);
        svg("circle", { r: r * 1.45, class: "halo" }, g);
        // the selection ring: dashed and dark, unlike the possessor's solid yellow halo
        svg("circle", { r: r * 1.75, class: "sel-ring", "data-ring": "selection" }, g);
        // the teams differ in shape as well as colour: teammates circles, rivals squares
        if (side === "team") svg("circle", { r, class: "body", "data-shape": "circle" }, g);
        else svg("rect", { x: -r, y: -r, width: 2 * r, height: 2 * r, rx: r * 0.12, class: "body", "data-shape": "square" }, g);
        svg("circle", { r: robotRadius, class: "true-size" }, g);
        const t = svg("text", { class: "num", "font-size": r * 1.25, y: r * 0.43, "text-anchor": "middle" }, g);
        t.textContent = String(p.id);
        const title = svg("title", {}, g);
        title.textContent = `${label} ${p.id}`;
        robotEls.set(keyOf(side, p.id), g);
      }
    }
  }

  /**
   * Size the robots' invisible hit circles: the halo's size, or HIT_PX across on screen
   * when the field is drawn small (phones).
   */
  function fitHitTargets() {
    hitsDirty = false;
    const ctm = els.svg.getScreenCTM ? els.svg.getScreenCTM() : null;
    const scale = ctm && ctm.a > 0 ? ctm.a : 0;
    const hitR = Math.max(radius() * 1.45, scale ? HIT_PX / 2 / scale : 0);
    for (const hit of hitEls.values()) hit.setAttribute("r", hitR);
  }
  // reading the screen transform forces a layout: done once per new size, not on every frame of a drag
  if (typeof ResizeObserver !== "undefined") {
    new ResizeObserver(() => {
      hitsDirty = true;
    }).observe(els.svg);
  } else if (typeof window !== "undefined") {
    window.addEventListener("resize", () => {
      hitsDirty = true;
    });
  }

  /**
   * @param {object} scene
   * @param {{anim: object|null, destination: number|null, selected: object|null}} view
   */
  function renderRobots(scene, { anim, destination, selected }) {
    if (hitsDirty) fitHitTargets();
    const poss = scene.possessor;
    const at = [];
    for (const [side] of SIDES) {
      for (const p of scene[side]) {
        const a = anim ? anim.positions.get(keyOf(side, p.id)) : null;
        at.push(a || [p.x, p.y]);
      }
    }
    const scales = drawScales(at);
    let k = 0;
    for (const [side, label] of SIDES) {
      for (const p of scene[side]) {
        const [x, y] = at[k];
        const scale = scales[k++];
        const g = robotEls.get(keyOf(side, p.id));
        if (!g) continue;
        const isPoss = side === "team" && p.id === poss;
        g.setAttribute("transform", `translate(${x} ${-y}) scale(${scale})`);
        g.dataset.scale = String(scale);
        hitEls.get(keyOf(side, p.id)).setAttribute("transform", `translate(${x} ${-y})`);
        g.setAttribute("aria-label", `${label} ${p.id} at x ${fmt(p.x)}, y ${fmt(p.y)}${isPoss ? ", possessor" : ""}`);
        g.classList.toggle("possessor", isPoss);
        g.classList.toggle("dest", side === "team" && p.id === destination);
        const sel = !!selected && selected.side === side && selected.id === p.id;
        g.classList.toggle("selected", sel);
        g.setAttribute("tabindex", sel ? "0" : "-1"); // one tab stop on the field: the selected player
        g.dataset.x = p.x;
        g.dataset.y = p.y;
      }
    }
  }

  /**
   * How much each robot is drawn smaller than the drawing radius so that no drawn body covers
   * another's centre: a robot closer than two drawing radii to its nearest neighbour is drawn
   * with half that distance as radius, never below its true size (true bodies never overlap:
   * SET and Random Positioning refuse that). Only crowded robots shrink.
   * @param {number[][]} at positions (m), `[x, y]` per robot
   * @returns {number[]} scale per robot, in (0, 1]
   */
  function drawScales(at) {
    const R = radius();
    const least = Math.min(1, robotRadius / R);
    return at.map(([x, y], i) => {
      let d = Infinity;
      for (let j = 0; j < at.length; j++) if (j !== i) d = Math.min(d, Math.hypot(at[j][0] - x, at[j][1] - y));
      return Math.max(least, Math.min(1, d / 2 / R));
    });
  }

  /**
   * Draw the ball: where the animation has it, else at the front of the possessor, toward
   * `toward` (its pass point) or the goal we attack.
   * @param {{anim: object|null, possessor: object|undefined, toward: number[]|null}} view
   */
  function renderBall({ anim, possessor, toward }) {
    els.ball.replaceChildren();
    let bx;
    let by;
    if (anim) [bx, by] = anim.ball;
    else {
      if (!possessor) return;
      const r = radius();
      let dir = [1, 0];
      if (toward) {
        const dx = toward[0] - possessor.x;
        const dy = toward[1] - possessor.y;
        const n = Math.hypot(dx, dy);
        if (n > 1e-9) dir = [dx / n, dy / n];
      }
      bx = possessor.x + dir[0] * r * 0.95;
      by = possessor.y + dir[1] * r * 0.95;
    }
    svg("circle", { cx: bx, cy: -by, r: Math.max(0.06, radius() * 0.42), id: "ball", "data-testid": "ball", class: "ball" }, els.ball);
  }

  /**
   * Pass lines (with grades) and Apollonius disks with candidates.
   * @param {object} view `{plan, stale, possessor, destination, robotOf(id), linesOn, disksOn, ramp}`
   */
  function renderOverlays({ plan, stale, possessor, destination, robotOf, linesOn, disksOn, ramp }) {
    const passes = els.passes;
    const disks = els.disks;
    passes.setAttribute("visibility", linesOn ? "visible" : "hidden");
    disks.setAttribute("visibility", disksOn ? "visible" : "hidden");
    const r = radius();
    // hundreds of candidate dots: redrawn only for a new plan, ramp or size (not on every drag frame)
    const wanted = { plan: disksOn ? plan : null, ramp, radius: r };
    const redraw = !drawnDisks || drawnDisks.plan !== wanted.plan || drawnDisks.ramp !== ramp || drawnDisks.radius !== r;
    if (redraw) {
      disks.replaceChildren();
      drawnDisks = wanted;
    }
    if (!plan) {
      passes.replaceChildren();
      drawnLines.clear();
      return;
    }
    if (disksOn && redraw) {
      for (const rec of plan.receivers || []) {
        const d = rec.disk;
        if (rec.region && rec.region.length > 2) {
          // realistic physics: the reach region's edge along the candidate rays
          const points = rec.region.map(([x, y]) => `${x},${-y}`).join(" ");
          svg("polygon", { points, class: "disk", "data-receiver": rec.receiver }, disks);
        } else svg("circle", { cx: d.x, cy: -d.y, r: d.r, class: "disk", "data-receiver": rec.receiver }, disks);
        for (const c of rec.candidates) {
          // a dark casing and a light ring: one of them stands out on the pitch and on any heatmap colour
          svg("circle", { cx: c[0], cy: -c[1], r: r * 0.3, class: "candidate-casing" }, disks);
          svg("circle", { cx: c[0], cy: -c[1], r: r * 0.22, fill: ramp.css(c[2]), class: "candidate" }, disks);
        }
      }
    }
    const a = possessor;
    if (!(linesOn && a)) {
      passes.replaceChildren();
      drawnLines.clear();
      return;
    }
    const lw = Math.max(0.04, dims.length / 250);
    const ordered = [...plan.options].reverse(); // best drawn last (on top)
    const keep = new Set();
    let previous = null;
    for (const o of ordered) {
      const best = !!plan.best && o.receiver === plan.best.receiver;
      const b = robotOf(o.receiver);
      const dest = o.receiver === destination;
      // a pass's drawing is rebuilt only when something it shows changed: during a drag only the
      // dragged robot's lines are redrawn, not the whole field (software raster is the cost)
      const key = [a.x, a.y, b ? b.x : "", b ? b.y : "", o.pass_point[0], o.pass_point[1], o.grade, o.move, best, dest, stale, lw, r, ramp.range].join(" ");
      let entry = drawnLines.get(o.receiver);
      if (!entry || entry.key !== key) {
        const g = svg("g", { "data-pass": o.receiver });
        drawPass(g, { a, b, o, best, dest, stale, lw, r, ramp });
        if (entry) entry.g.replaceWith(g);
        entry = { key, g };
        drawnLines.set(o.receiver, entry);
      }
      keep.add(o.receiver);
      // order: best last; a node is moved only when it is out of place
      const want = previous ? previous.nextSibling : passes.firstChild;
      if (entry.g !== want) passes.insertBefore(entry.g, want);
      previous = entry.g;
    }
    for (const [rid, entry] of drawnLines) {
      if (!keep.has(rid)) {
        entry.g.remove();
        drawnLines.delete(rid);
      }
    }
  }

  /** One pass: casings, the line in its grade's colour, the receiver's run, the pass point, the grade label. */
  function drawPass(g, { a, b, o, best, dest, stale, lw, r, ramp }) {
    const c = o.pass_point;
    const colour = ramp.css(o.grade);
    const cls = `pass-line${best ? " best" : ""}${dest ? " dest" : ""}${stale ? " stale" : ""}`;
    // casings: dark outside, light inside, so the line stays >= 3:1 against the pitch and the heatmap
    svg("line", { x1: a.x, y1: -a.y, x2: c[0], y2: -c[1], class: "pass-casing dark", "stroke-width": lw * (best ? 3.2 : 2.5) }, g);
    svg("line", { x1: a.x, y1: -a.y, x2: c[0], y2: -c[1], class: "pass-casing light", "stroke-width": lw * (best ? 2.5 : 1.8) }, g);
    svg(
      "line",
      { x1: a.x, y1: -a.y, x2: c[0], y2: -c[1], class: cls, stroke: colour, "stroke-width": lw * (best ? 1.8 : 1.1), "data-receiver": o.receiver },
      g,
    );
    if (b && o.move > 1e-6) {
      svg("line", { x1: b.x, y1: -b.y, x2: c[0], y2: -c[1], class: "move-line", "stroke-width": lw * 0.7, "marker-end": "url(#arrow-head)" }, g);
    }
    svg("circle", { cx: c[0], cy: -c[1], r: r * 0.35, class: "pass-point", fill: colour }, g);
    if (b) {
      const text = fmt(o.grade);
      const fs = r * 1.1;
      // kept inside the drawing: clamped to the viewBox (width estimated from the text)
      const tw = text.length * fs * 0.62;
      const gx = Math.min(dims.length / 2 + MARGIN - tw - 0.02, Math.max(-dims.length / 2 - MARGIN + 0.02, b.x + r * 1.1));
      const gy = Math.min(dims.width / 2 + MARGIN - fs * 0.25, Math.max(-dims.width / 2 - MARGIN + fs, -b.y - r * 1.1));
      const t = svg("text", { x: gx, y: gy, class: "grade-label", "font-size": fs, "data-receiver": o.receiver }, g);
      t.textContent = text;
    }
  }

  /**
   * The ball's and the runners' trails of the last simulated pass (or none).
   * @param {object|null} tr `{start, ball, outcome, runs: [{side, start, end}]}`
   */
  function renderTrails(tr) {
    const layer = els.trails;
    layer.replaceChildren();
    if (!tr) return;
    const lw = Math.max(0.03, dims.length / 400);
    for (const run of tr.runs) {
      svg("line", { x1: run.start[0], y1: -run.start[1], x2: run.end[0], y2: -run.end[1], class: `run-trail ${LABEL[run.side]}`, "stroke-width": lw }, layer);
    }
    svg("line", { x1: tr.start[0], y1: -tr.start[1], x2: tr.ball[0], y2: -tr.ball[1], class: "ball-trail", "stroke-width": lw * 1.4 }, layer);
    const s = radius() * 0.6;
    const [x, y] = tr.ball;
    if (tr.outcome !== "completed") {
      svg("path", { d: `M ${x - s} ${-y - s} L ${x + s} ${-y + s} M ${x - s} ${-y + s} L ${x + s} ${-y - s}`, class: "trail-cross", "stroke-width": lw * 2 }, layer);
    }
  }

  /**
   * Show a grade map (the body of /api/grade_map) in the ramp's colours, or hide it (null).
   * @param {object|null} map
   * @param {object} ramp from model.js makeRamp()
   * @param {number} version the scene version, recorded on the image
   */
  function renderHeatmap(map, ramp, version) {
    const img = els.heatmap;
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
   * @param {PointerEvent} ev
   * @returns {number[]}
   */
  function toField(ev) {
    const pt = els.svg.createSVGPoint();
    pt.x = ev.clientX;
    pt.y = ev.clientY;
    const q = pt.matrixTransform(els.svg.getScreenCTM().inverse());
    return [q.x, -q.y];
  }

  /**
   * The robot an event target belongs to.
   * @param {EventTarget} target
   * @returns {{g: SVGGElement, side: string, id: number}|null}
   */
  function robotOfTarget(target) {
    const e = target && target.closest ? target.closest(".robot, .robot-hit") : null;
    if (!e) return null;
    const side = SIDE_OF_LABEL[e.dataset.side];
    const id = Number(e.dataset.id);
    const g = robotEls.get(keyOf(side, id));
    return g ? { g, side, id } : null;
  }

  /** The `<g>` of a robot. */
  const robotElement = (side, id) => robotEls.get(keyOf(side, id)) || null;

  return { drawPitch, rebuildRobots, renderRobots, renderBall, renderOverlays, renderTrails, renderHeatmap, toField, robotOfTarget, robotElement };
}
