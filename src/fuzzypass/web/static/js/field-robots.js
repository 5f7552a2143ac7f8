/* The robots and the ball on the field: a group per robot (halo, selection ring, body of its
 * team's shape, true size, number), an invisible hit circle per robot in a layer under them all,
 * and the ball. Field metres, y up (drawn as -y).
 */

import { svg } from "./dom.js";
import { fmt } from "./format.js";
import { SIDES, SIDE_OF_LABEL, keyOf } from "./state.js";

/** Smallest touch target of a robot on screen (px across). */
export const HIT_PX = 36;

/**
 * How much each robot is drawn smaller than the drawing radius so that no drawn body covers
 * another's centre: a robot closer than two drawing radii to its nearest neighbour is drawn
 * with half that distance as radius, never below its true size (true bodies never overlap:
 * SET and Random Positioning refuse that). Only crowded robots shrink.
 * @param {number[][]} at positions (m), `[x, y]` per robot
 * @param {number} R the drawing radius (m)
 * @param {number} robotRadius the true radius (m)
 * @returns {number[]} scale per robot, in (0, 1]
 */
export function drawScales(at, R, robotRadius) {
  const least = Math.min(1, robotRadius / R);
  return at.map(([x, y], i) => {
    let d = Infinity;
    for (let j = 0; j < at.length; j++) if (j !== i) d = Math.min(d, Math.hypot(at[j][0] - x, at[j][1] - y));
    return Math.max(least, Math.min(1, d / 2 / R));
  });
}

/**
 * Where the ball is drawn when no pass is played: at the front of the possessor, toward
 * `toward` (its pass point) or the goal we attack.
 * @param {{x: number, y: number}} possessor
 * @param {number[]|null} toward
 * @param {number} r the drawing radius (m)
 * @returns {number[]} `[x, y]`
 */
export function ballAt(possessor, toward, r) {
  let dir = [1, 0];
  if (toward) {
    const dx = toward[0] - possessor.x;
    const dy = toward[1] - possessor.y;
    const n = Math.hypot(dx, dy);
    if (n > 1e-9) dir = [dx / n, dy / n];
  }
  return [possessor.x + dir[0] * r * 0.95, possessor.y + dir[1] * r * 0.95];
}

/** One robot's group and hit circle. */
function robotGroup(f, side, label, p, r) {
  const { els } = f;
  const g = svg(
    "g",
    { class: `robot ${label}`, id: `robot-${label}-${p.id}`, "data-testid": `robot-${label}-${p.id}`, "data-side": label, "data-id": p.id, tabindex: "-1", role: "button" },
    els.robots,
  );
  // an invisible hit circle, at least HIT_PX across on screen (touch, see fitHitTargets), in
  // a layer under every robot: it never covers a neighbour's body, so no robot hides
  const hit = svg("circle", { r: r * 1.45, class: "robot-hit", "data-side": label, "data-id": p.id }, els.hits);
  svg("circle", { r: r * 1.45, class: "halo" }, g);
  // the selection ring: dashed and dark, unlike the possessor's solid yellow halo
  svg("circle", { r: r * 1.75, class: "sel-ring", "data-ring": "selection" }, g);
  // the teams differ in shape as well as colour: teammates circles, rivals squares
  if (side === "team") svg("circle", { r, class: "body", "data-shape": "circle" }, g);
  else svg("rect", { x: -r, y: -r, width: 2 * r, height: 2 * r, rx: r * 0.12, class: "body", "data-shape": "square" }, g);
  svg("circle", { r: f.robotRadius, class: "true-size" }, g);
  const t = svg("text", { class: "num", "font-size": r * 1.25, y: r * 0.43, "text-anchor": "middle" }, g);
  t.textContent = String(p.id);
  const title = svg("title", {}, g);
  title.textContent = `${label} ${p.id}`;
  return { g, hit };
}

/**
 * The robots and the ball.
 * @param {object} f the field (field.js): `els`, `robotRadius`, `radius()`
 * @returns {object} `{invalidate, rebuild, render, ball, ofTarget, element}`
 */
export function createRobots(f) {
  // key -> <g>, key -> hit circle, key -> what its <g> shows now (render skips an unchanged robot)
  const robots = { f, g: new Map(), hits: new Map(), drawn: new Map(), hitsDirty: true };
  // reading the screen transform forces a layout: done once per new size, not on every frame of a drag
  const invalidate = () => {
    robots.hitsDirty = true;
    robots.drawn.clear();
  };
  if (typeof ResizeObserver !== "undefined") new ResizeObserver(invalidate).observe(f.els.svg);
  else if (typeof window !== "undefined") window.addEventListener("resize", invalidate);
  return {
    invalidate,
    rebuild: (scene) => rebuild(robots, scene),
    render: (scene, view) => render(robots, scene, view),
    ball: (view) => renderBall(f, view),
    ofTarget: (target) => ofTarget(robots, target),
    /** The `<g>` of a robot. */
    element: (side, id) => robots.g.get(keyOf(side, id)) || null,
  };
}

function rebuild(robots, scene) {
  const { els } = robots.f;
  els.robots.replaceChildren();
  els.hits.replaceChildren();
  robots.g.clear();
  robots.hits.clear();
  robots.drawn.clear();
  robots.hitsDirty = true;
  const r = robots.f.radius();
  for (const [side, label] of SIDES) {
    for (const p of scene[side]) {
      const { g, hit } = robotGroup(robots.f, side, label, p, r);
      robots.hits.set(keyOf(side, p.id), hit);
      robots.g.set(keyOf(side, p.id), g);
    }
  }
}

/**
 * Size the robots' invisible hit circles: the halo's size, or HIT_PX across on screen
 * when the field is drawn small (phones).
 */
function fitHitTargets(robots) {
  robots.hitsDirty = false;
  const { svg: root } = robots.f.els;
  const ctm = root.getScreenCTM ? root.getScreenCTM() : null;
  const scale = ctm && ctm.a > 0 ? ctm.a : 0;
  const hitR = Math.max(robots.f.radius() * 1.45, scale ? HIT_PX / 2 / scale : 0);
  for (const hit of robots.hits.values()) hit.setAttribute("r", hitR);
}

/**
 * Place each robot and mark its roles; a robot whose drawing is unchanged is not touched (a drag
 * rewrites the dragged robot and the neighbours whose size changed, not all of them).
 * @param {object} robots
 * @param {object} scene
 * @param {{anim: object|null, destination: number|null, selected: object|null}} view
 */
function render(robots, scene, { anim, destination, selected }) {
  if (robots.hitsDirty) fitHitTargets(robots);
  const at = [];
  for (const [side] of SIDES) {
    for (const p of scene[side]) {
      const a = anim ? anim.positions.get(keyOf(side, p.id)) : null;
      at.push(a || [p.x, p.y]);
    }
  }
  const scales = drawScales(at, robots.f.radius(), robots.f.robotRadius);
  let k = 0;
  for (const [side, label] of SIDES) {
    for (const p of scene[side]) {
      const [x, y] = at[k];
      const scale = scales[k++];
      const key = keyOf(side, p.id);
      const g = robots.g.get(key);
      if (!g) continue;
      const isPoss = side === "team" && p.id === scene.possessor;
      const sel = !!selected && selected.side === side && selected.id === p.id;
      const dest = side === "team" && p.id === destination;
      const drawn = [x, y, scale, p.x, p.y, isPoss, sel, dest].join(" ");
      if (robots.drawn.get(key) === drawn) continue;
      robots.drawn.set(key, drawn);
      g.setAttribute("transform", `translate(${x} ${-y}) scale(${scale})`);
      g.dataset.scale = String(scale);
      robots.hits.get(key).setAttribute("transform", `translate(${x} ${-y})`);
      g.setAttribute("aria-label", `${label} ${p.id} at x ${fmt(p.x)}, y ${fmt(p.y)}${isPoss ? ", possessor" : ""}`);
      g.classList.toggle("possessor", isPoss);
      g.classList.toggle("dest", dest);
      g.classList.toggle("selected", sel);
      g.setAttribute("tabindex", sel ? "0" : "-1"); // one tab stop on the field: the selected player
      g.dataset.x = p.x;
      g.dataset.y = p.y;
    }
  }
}

/**
 * Draw the ball: where the animation has it, else at the front of the possessor (none without one).
 * @param {object} f
 * @param {{anim: object|null, possessor: object|undefined, toward: number[]|null}} view
 */
function renderBall(f, { anim, possessor, toward }) {
  let at;
  if (anim) at = anim.ball;
  else if (possessor) at = ballAt(possessor, toward, f.radius());
  else {
    f.els.ball.replaceChildren();
    return;
  }
  const attrs = { cx: at[0], cy: -at[1], r: Math.max(0.06, f.radius() * 0.42) };
  const layer = f.els.ball;
  const ball = layer.firstElementChild;
  // a still ball moves in place (no new node a drag frame); a played one (send-pass.js draws a
  // chip's height and shadow on it) is drawn afresh
  if (!anim && ball && layer.childElementCount === 1 && !ball.dataset.height) {
    for (const [k, v] of Object.entries(attrs)) ball.setAttribute(k, v);
    return;
  }
  layer.replaceChildren();
  svg("circle", { ...attrs, id: "ball", "data-testid": "ball", class: "ball" }, layer);
}

/**
 * The robot an event target belongs to.
 * @param {object} robots
 * @param {EventTarget} target
 * @returns {{g: SVGGElement, side: string, id: number}|null}
 */
function ofTarget(robots, target) {
  const e = target && target.closest ? target.closest(".robot, .robot-hit") : null;
  if (!e) return null;
  const side = SIDE_OF_LABEL[e.dataset.side];
  const id = Number(e.dataset.id);
  const g = robots.g.get(keyOf(side, id));
  return g ? { g, side, id } : null;
}
