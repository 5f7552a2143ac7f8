/* A simulated pass (the body of /api/simulate) as the page plays it back. Pure.
 *
 * Under the paper's physics the ball runs at its constant velocity and the robots at the
 * scene's speed. Under realistic physics (the answer carries `physics`, `kick_speed` and
 * `delays`) the ball slides, rolls and stops along its direction (BallModel.distance) and each
 * robot waits its side's reaction delay, then accelerates up to its side's top speed (RobotModel:
 * `physics.robot` for ours, `physics.opponent` for the opponents when the answer gives it).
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
  if (!realistic) return { ball: [res.start[0] + res.velocity[0] * t, res.start[1] + res.velocity[1] * t], positions };
  const v0 = res.kick_speed;
  const s = v0 > 0 ? ballDistance(res.physics.ball, v0, t) / v0 : 0;
  return { ball: [res.start[0] + res.velocity[0] * s, res.start[1] + res.velocity[1] * s], positions };
}

/**
 * The trails left on the field after the pass.
 * @param {object} res
 * @param {Map<string, number[]>} positions the robots' last animated positions
 */
export function trailsOf(res, positions) {
  return {
    start: res.start,
    ball: res.point,
    outcome: res.outcome,
    runs: res.runs.map((r) => ({ side: r.side, start: r.start, end: positions.get(keyOf(r.side, r.id)) || r.start })),
  };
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
  if (res.outcome === "completed") text = `completed: me ${res.receiver} received the ball at ${where} after ${fmt(res.time)} s`;
  else if (res.outcome === "intercepted") text = `intercepted by rival ${res.interceptor} at ${where} after ${fmt(res.time)} s`;
  else if (res.outcome === "stopped") text = `stopped: the ball came to rest at ${where} after ${fmt(res.time)} s, before anyone reached it`;
  else if (res.outcome === "blocked") text = `blocked: the ball hit me ${res.blocker}, standing in its way, at ${where} after ${fmt(res.time)} s`;
  else if (res.outcome === "illegal") text = `illegal: me ${res.receiver} received the ball in a defense area at ${where} after ${fmt(res.time)} s`;
  else text = `out: the ball left the field at ${where} after ${fmt(res.time)} s`;
  const used = sigma ? ` (σ ${fmt(sigma.value)}°${sigma.defaulted ? ", the default" : ""})` : "";
  return `${text} — kick error ${fmt(res.kick_error_deg)}°${used}, seed ${res.seed}`;
}
