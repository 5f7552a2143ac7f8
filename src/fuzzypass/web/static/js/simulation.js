/* A simulated pass (the body of /api/simulate) as the page plays it back. Pure. */

import { fmt, fmtPoint } from "./format.js";
import { keyOf } from "./state.js";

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
    return { key: keyOf(r.side, r.id), start: r.start, dir: d > 0 ? [dx / d, dy / d] : [0, 0], d };
  });
}

/**
 * Where the ball and the running robots are `t` seconds after the kick.
 * @param {object} res
 * @param {object[]} runs from runsOf()
 * @param {number} t seconds
 * @param {number} speed the robots' speed (m/s)
 * @returns {{ball: number[], positions: Map<string, number[]>}}
 */
export function animationAt(res, runs, t, speed) {
  const positions = new Map();
  for (const r of runs) {
    const s = Math.min(r.d, speed * t);
    positions.set(r.key, [r.start[0] + r.dir[0] * s, r.start[1] + r.dir[1] * s]);
  }
  return { ball: [res.start[0] + res.velocity[0] * t, res.start[1] + res.velocity[1] * t], positions };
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
  else text = `out: the ball left the field at ${where} after ${fmt(res.time)} s`;
  const used = sigma ? ` (σ ${fmt(sigma.value)}°${sigma.defaulted ? ", the default" : ""})` : "";
  return `${text} — kick error ${fmt(res.kick_error_deg)}°${used}, seed ${res.seed}`;
}
