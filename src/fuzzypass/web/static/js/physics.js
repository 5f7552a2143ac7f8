/* The pass physics on the page: the scene file's "physics" object (GET /api/physics gives the
 * defaults and the panel's parameters), and the closed forms the animation plays: the
 * two-phase ball of BallModel.distance and the robots of RobotModel.distance, ours with
 * `robot` and the opponents with `opponent` (fuzzypass.physics). Pure: no DOM.
 */

/**
 * The value at a dotted path of an object ("robot.v_max"), or undefined.
 * @param {object|null|undefined} obj
 * @param {string} path
 * @returns {*}
 */
export function getPath(obj, path) {
  let o = obj;
  for (const k of path.split(".")) {
    if (o === null || typeof o !== "object") return undefined;
    o = o[k];
  }
  return o;
}

/**
 * A parameter's value in a physics object, as the server reads it: an opponent limit the object
 * does not give ("opponent.v_max") is ours ("robot.v_max"); undefined when neither is given.
 * @param {object|null|undefined} physics the scene file's "physics" object
 * @param {string} path e.g. "opponent.a_max"
 * @returns {*}
 */
export function parameterOf(physics, path) {
  const v = getPath(physics, path);
  if (v !== undefined || !path.startsWith("opponent.")) return v;
  return getPath(physics, `robot.${path.slice("opponent.".length)}`);
}

/**
 * The limits a side's robots move with under a realistic physics object: ours ("team": `robot`)
 * or the opponents' ("opponents": `opponent`, a key it lacks taking `robot`'s).
 * @param {object} physics the answer's "physics" object
 * @param {string} side "team" or "opponents"
 * @returns {{a_max: number, v_max: number}}
 */
export function robotOf(physics, side) {
  const ours = (physics && physics.robot) || {};
  if (side !== "opponents" || !physics || !physics.opponent) return ours;
  return { ...ours, ...physics.opponent };
}

/**
 * A copy of `obj` with the value at a dotted path set (objects on the way made as needed).
 * @param {object} obj
 * @param {string} path
 * @param {*} value
 * @returns {object}
 */
export function withPath(obj, path, value) {
  const out = JSON.parse(JSON.stringify(obj || {}));
  const keys = path.split(".");
  let o = out;
  for (const k of keys.slice(0, -1)) {
    if (o[k] === null || typeof o[k] !== "object" || Array.isArray(o[k])) o[k] = {};
    o = o[k];
  }
  o[keys[keys.length - 1]] = value;
  return out;
}

/**
 * The number a parameter box holds, or null when it holds none (the server then says what is wrong).
 * @param {string} text
 * @returns {number|null}
 */
export function parameterValue(text) {
  const t = String(text).trim();
  if (t === "") return null;
  const v = Number(t);
  return Number.isFinite(v) ? v : null;
}

/**
 * The model a scene's physics names: "paper" when it names none.
 * @param {object} scene
 * @returns {string}
 */
export function physicsModel(scene) {
  const p = scene && scene.physics;
  return p && typeof p === "object" && typeof p.model === "string" ? p.model : "paper";
}

/**
 * The scene's physics object with one parameter changed (the realistic defaults when it has none).
 * @param {object} scene
 * @param {object} defaults the realistic physics object of GET /api/physics
 * @param {string} path e.g. "robot.v_max"
 * @param {number|null} value
 * @returns {object}
 */
export function withParameter(scene, defaults, path, value) {
  const base = physicsModel(scene) === "realistic" ? scene.physics : defaults;
  return withPath(base, path, value);
}

/**
 * The request parts of a scene: the scene without its physics, and the physics sent beside it
 * (a bad parameter is then answered as `physics.<field>: ...`).
 * @param {object} scene
 * @returns {{scenario: object, physics: object|string}}
 */
export function requestParts(scene) {
  const { physics, ...scenario } = JSON.parse(JSON.stringify(scene));
  return { scenario, physics: physics === undefined || physics === null ? "paper" : physics };
}

/**
 * The parameter an error names (`physics.robot.v_max`, `scenario.physics.robot.v_max`), or null.
 * @param {string|null|undefined} field the `field` of an error answer
 * @returns {string|null} e.g. "robot.v_max"
 */
export function parameterOfError(field) {
  const m = /^(?:scenario\.)?physics\.(.+)$/.exec(String(field || ""));
  return m ? m[1] : null;
}

/**
 * A physics parameter's label on the page (GET /api/physics `parameters`), or null.
 * @param {{parameters?: {path: string, label: string}[]}|null} info the body of GET /api/physics
 * @param {string} path e.g. "robot.v_max"
 * @returns {string|null} e.g. "robot top speed"
 */
export function parameterLabel(info, path) {
  const list = info && Array.isArray(info.parameters) ? info.parameters : [];
  const p = list.find((q) => q.path === path);
  return p && p.label ? p.label : null;
}

/**
 * The key's sentence on speeds: the paper's ball and robot speeds, or under realistic physics
 * the kick chosen for each pass (up to the fastest kick) and the robots' top speed.
 * @param {{ball: number, robot: number}} speeds the scene's paper speeds (m/s)
 * @param {object|null|undefined} physics the scene's "physics" object
 * @param {(v: number) => string} num how a number is written
 * @returns {string}
 */
export function speedsText(speeds, physics, num) {
  if (physicsModel({ physics }) !== "realistic") {
    return `Speeds: the ball travels at ${num(speeds.ball)} m/s, robots run at ${num(speeds.robot)} m/s (editable above; the ball must be faster).`;
  }
  const m = (path) => {
    const v = getPath(physics, path);
    return Number.isFinite(v) ? `${num(v)} m/s` : "the value under physics parameters";
  };
  return `Speeds: under realistic physics the kick speed is chosen for each pass so that the ball arrives at ${m("v_receive")} (at most ${m("v_kick_max")}; the best pass's kick is in Best Pass), and robots run up to ${m("robot.v_max")}; the paper's ball and robot speeds do not apply.`;
}

/**
 * How far a ball kicked at `v0` has gone after `t` s: BallModel.distance (slides at
 * `acc_slide` down to `k_switch * v0`, rolls at `acc_roll`, then stays).
 * @param {{acc_slide: number, acc_roll: number, k_switch: number}} ball
 * @param {number} v0 m/s
 * @param {number} t s
 * @returns {number} m
 */
export function ballDistance(ball, v0, t) {
  const k = ball.k_switch;
  const a1 = ball.acc_slide;
  const a2 = ball.acc_roll;
  const t1 = ((k - 1) / a1) * v0;
  const v1 = k * v0;
  const d1 = ((k * k - 1) / (2 * a1)) * v0 * v0;
  const tStop = t1 - v1 / a2;
  const reach = d1 - (v1 * v1) / (2 * a2);
  const tt = Math.min(Math.max(t, 0), tStop);
  if (tt >= tStop) return reach;
  if (tt <= t1) return v0 * tt + 0.5 * a1 * tt * tt;
  const tau = tt - t1;
  return d1 + v1 * tau + 0.5 * a2 * tau * tau;
}

/**
 * How far a robot from rest has gone after `t` s: RobotModel.distance (waits `delay`,
 * accelerates at `a_max` up to `v_max`, then cruises).
 * @param {{a_max: number, v_max: number}} robot
 * @param {number} t s
 * @param {number} delay s
 * @returns {number} m
 */
export function robotDistance(robot, t, delay) {
  const tau = Math.max(t - delay, 0);
  const tAcc = robot.v_max / robot.a_max;
  if (tau <= tAcc) return 0.5 * robot.a_max * tau * tau;
  return 0.5 * robot.v_max * tAcc + robot.v_max * (tau - tAcc);
}
