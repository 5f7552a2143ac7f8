/* A plan's actions (pure, no DOM): passes, a shot on goal and chips (POST /api/plan with
 * "shots"/"chips"; docs/pass-model.md). The page's other parts read `plan.options` and
 * `plan.best` as passes to teammates; `splitActions` keeps them so and puts every action in
 * `plan.actions` (best first) with the best one in `plan.bestAction`.
 */

/**
 * An option's kind: "pass", "shot" or "chip" (a plan asked for neither has no "action": a pass).
 * @param {object} o an option of the plan
 * @returns {string}
 */
export function actionKind(o) {
  return (o && o.action) || "pass";
}

/**
 * A key naming an option among a plan's actions: its kind and receiver ("pass 2", "chip 2", "shot").
 * @param {object} o
 * @returns {string}
 */
export function actionKey(o) {
  const kind = actionKind(o);
  return kind === "shot" ? "shot" : `${kind} ${o.receiver}`;
}

/**
 * Whether two options are the same action (kind and receiver).
 * @param {object|null} a
 * @param {object|null} b
 * @returns {boolean}
 */
export function sameAction(a, b) {
  return !!a && !!b && actionKey(a) === actionKey(b);
}

/**
 * The plan with its actions apart: `actions` every option (best first, as the server sent them),
 * `bestAction` the server's `best`; `options` only the passes and `best` the best pass (the
 * first pass: options are sorted by grade). A plan without actions is returned as it is, with
 * `actions` its options and `bestAction` its best.
 * @param {object} plan the answer of POST /api/plan
 * @returns {object} the same object
 */
export function splitActions(plan) {
  if (!plan || !Array.isArray(plan.options)) return plan;
  const actions = plan.options;
  plan.actions = actions;
  plan.bestAction = plan.best || null;
  if (actions.some((o) => actionKind(o) !== "pass")) {
    plan.options = actions.filter((o) => actionKind(o) === "pass");
    plan.best = plan.options[0] || null;
  }
  return plan;
}

/**
 * Where a chip lands first: `landing` metres from the passer `a` toward the pass point `c`
 * (the pass point itself when it lands beyond it).
 * @param {{x: number, y: number}} a the passer
 * @param {number[]} c the pass point `[x, y]`
 * @param {number} landing
 * @returns {number[]} `[x, y]`
 */
export function landingPoint(a, c, landing) {
  const dx = c[0] - a.x;
  const dy = c[1] - a.y;
  const d = Math.hypot(dx, dy);
  if (!(d > 0) || !(landing < d)) return [c[0], c[1]];
  const t = Math.max(0, landing) / d;
  return [a.x + dx * t, a.y + dy * t];
}

/**
 * The open interval of the goal mouth a shot aims into, on the goal line: the aim's bearing from
 * the ball +- half the open angle, met with the goal line (the aim's x).
 * @param {{x: number, y: number}} a the ball (the possessor)
 * @param {number[]} aim the shot's pass point `[x, y]`, on the goal line
 * @param {number} openAngle degrees
 * @returns {number[]|null} `[y1, y2]`, low first, or null without an angle
 */
export function openInterval(a, aim, openAngle) {
  const dx = aim[0] - a.x;
  if (!(openAngle > 0) || !(Math.abs(dx) > 1e-9)) return null;
  const bearing = Math.atan2(aim[1] - a.y, dx);
  const half = (openAngle * Math.PI) / 360;
  const ys = [bearing - half, bearing + half].map((t) => a.y + dx * Math.tan(t));
  return ys[0] <= ys[1] ? ys : [ys[1], ys[0]];
}
