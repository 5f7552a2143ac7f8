/* A simulated pass, shot or chip (the body of /api/simulate) as the page plays it back. Pure.
 *
 * Under the paper's physics the ball runs at its constant velocity and the robots at the
 * scene's speed. Under realistic physics (the answer carries `physics`, `kick_speed` and
 * `delays`) the ball slides, rolls and stops along its direction (BallModel.distance) and each
 * robot waits its side's reaction delay, then accelerates up to its side's top speed (RobotModel:
 * `physics.robot` for ours, `physics.opponent` for the opponents when the answer gives it).
 * A shot's ball runs as a pass's does; a chip's answer carries its flight (`path`: `[t, x, y, z]`
 * samples, the bounces among them), which the ball follows, with its height.
 */

import { fmt, fmtPoint } from "./format.js";
import { ballDistance, robotDistance, robotOf } from "./physics.js";
import { keyOf } from "./state.js";

/**
 * Whether a simulated pass is played with the realistic motion.
 * @param {object} res the body of /api/simulate
 * @returns {boolean}
 */
export function isRealistic(res) {
  return !!(res.physics && res.physics.model === "realistic" && Number.isFinite(res.kick_speed));
}

/**
 * The straight runs of the robots that move, ready for animationAt().
 * @param {object} res
 * @returns {object[]}
 */
export function runsOf(res) {
  return res.runs.map((r) => {
    const dx = r.target[0] - r.start[0];
    const dy = r.target[1] - r.start[1];
    const d = Math.hypot(dx, dy);
    return { key: keyOf(r.side, r.id), side: r.side, start: r.start, dir: d > 0 ? [dx / d, dy / d] : [0, 0], d };
  });
}

/**
 * Where the ball and the running robots are `t` seconds after the kick.
 * @param {object} res
 * @param {object[]} runs from runsOf()
 * @param {number} t seconds
 * @param {number} speed the robots' speed (m/s) under the paper's physics
 * @returns {{ball: number[], positions: Map<string, number[]>}}
 */
export function animationAt(res, runs, t, speed) {
  const positions = new Map();
  const realistic = isRealistic(res);
  for (const r of runs) {
    const go = realistic ? robotDistance(robotOf(res.physics, r.side), t, res.delays[r.side] || 0) : speed * t;
    const s = Math.min(r.d, go);
    positions.set(r.key, [r.start[0] + r.dir[0] * s, r.start[1] + r.dir[1] * s]);
  }
  if (Array.isArray(res.path) && res.path.length) {
    const [x, y, z] = flightAt(res.path, t);
    return { ball: [x, y], height: z, positions };
  }
  if (!realistic) return { ball: [res.start[0] + res.velocity[0] * t, res.start[1] + res.velocity[1] * t], positions };
  const v0 = res.kick_speed;
  const s = v0 > 0 ? ballDistance(res.physics.ball, v0, t) / v0 : 0;
  return { ball: [res.start[0] + res.velocity[0] * s, res.start[1] + res.velocity[1] * s], positions };
}

/**
 * Where a chip is `t` seconds after the kick: its samples interpolated (before the first: the
 * first; after the last: the last).
 * @param {number[][]} path `[t, x, y, z]` samples, `t` ascending
 * @param {number} t seconds
 * @returns {number[]} `[x, y, z]`
 */
export function flightAt(path, t) {
  let lo = 0;
  let hi = path.length - 1;
  if (!(t > path[0][0])) return path[0].slice(1);
  if (t >= path[hi][0]) return path[hi].slice(1);
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (path[mid][0] <= t) lo = mid;
    else hi = mid;
  }
  const a = path[lo];
  const b = path[hi];
  const f = b[0] > a[0] ? (t - a[0]) / (b[0] - a[0]) : 0;
  return [1, 2, 3].map((k) => a[k] + (b[k] - a[k]) * f);
}

/**
 * The body of POST /api/simulate for what is sent (a pass as it always was: no "action").
 * @param {{action?: string, receiver: number|null, passPoint?: number[], kickSpeed?: number}} what from passToSend()
 * @param {object} parts the scene's request parts (`scenario`, `physics`)
 * @param {{seed: number|undefined, sigma: {value: number}}} kick
 * @returns {object}
 */
export function simulateBody(what, parts, kick) {
  const body = { ...parts, kick_sigma_deg: kick.sigma.value };
  if (what.action && what.action !== "pass") body.action = what.action;
  if (what.receiver !== null && what.receiver !== undefined) body.receiver = what.receiver;
  if (what.passPoint) body.pass_point = what.passPoint;
  if (what.action === "chip" && Number.isFinite(what.kickSpeed)) body.kick_speed = what.kickSpeed;
  if (kick.seed !== undefined) body.seed = kick.seed;
  return body;
}

/**
 * What the outcome line says while the ball runs.
 * @param {{action?: string, receiver: number|null}} what
 * @returns {string}
 */
export function sendingText(what) {
  if (what.action === "shot") return "shooting at goal…";
  if (what.action === "chip") return `chipping to me ${what.receiver}…`;
  return `sending to me ${what.receiver}…`;
}

/**
 * The trails left on the field after the pass (a goal is no loss of the ball: drawn as a completed pass, no cross).
 * @param {object} res
 * @param {Map<string, number[]>} positions the robots' last animated positions
 */
export function trailsOf(res, positions) {
  return {
    start: res.start,
    ball: res.point,
    outcome: res.outcome === "goal" ? "completed" : res.outcome,
    runs: res.runs.map((r) => ({ side: r.side, start: r.start, end: positions.get(keyOf(r.side, r.id)) || r.start })),
  };
}

/**
 * The sentence of a shot's outcome.
 * @param {object} res
 * @param {string} where the ball's point in words
 * @returns {string}
 */
function shotText(res, where) {
  const after = `after ${fmt(res.time)} s`;
  if (res.outcome === "goal") return `goal: the shot crossed the goal line at ${where} ${after}`;
  if (res.outcome === "intercepted") return `saved by rival ${res.interceptor} at ${where} ${after}`;
  if (res.outcome === "blocked") return `shot blocked: the ball hit me ${res.blocker}, standing in its way, at ${where} ${after}`;
  if (res.outcome === "stopped") return `shot stopped: the ball came to rest at ${where} ${after}, short of the goal`;
  return `wide: the shot left the field at ${where} ${after}`;
}

/**
 * The sentence of the outcome.
 * @param {object} res
 * @param {{value: number, defaulted: boolean}|null} [sigma] the kick error σ that was sent (said when given)
 * @returns {string}
 */
export function outcomeText(res, sigma = null) {
  const where = fmtPoint(res.point);
  let text;
  if (res.action === "shot") text = shotText(res, where);
  else if (res.outcome === "completed") text = `completed: me ${res.receiver} received the ball at ${where} after ${fmt(res.time)} s`;
  else if (res.outcome === "intercepted") text = `intercepted by rival ${res.interceptor} at ${where} after ${fmt(res.time)} s`;
  else if (res.outcome === "stopped") text = `stopped: the ball came to rest at ${where} after ${fmt(res.time)} s, before anyone reached it`;
  else if (res.outcome === "blocked") text = `blocked: the ball hit me ${res.blocker}, standing in its way, at ${where} after ${fmt(res.time)} s`;
  else if (res.outcome === "illegal") text = `illegal: me ${res.receiver} received the ball in a defense area at ${where} after ${fmt(res.time)} s`;
  else text = `out: the ball left the field at ${where} after ${fmt(res.time)} s`;
  if (res.action === "chip") text = `chip ${text}`;
  const used = sigma ? ` (σ ${fmt(sigma.value)}°${sigma.defaulted ? ", the default" : ""})` : "";
  return `${text} — kick error ${fmt(res.kick_error_deg)}°${used}, seed ${res.seed}`;
}
