/* The scene: the scenario JSON of pass-model.md. Serialisation, `#scene=` links and the
 * checks the page makes before asking the server (which validates for real). Pure: no DOM.
 */

/** The address fragment that carries a scene. */
export const SCENE_LINK = "#scene=";

/** A scene that could not be read (from a file or a link). */
export class SceneError extends Error {
  constructor(message) {
    super(message);
    this.name = "SceneError";
  }
}

/**
 * A deep copy of plain JSON data.
 * @template T
 * @param {T} o
 * @returns {T}
 */
export function clone(o) {
  return JSON.parse(JSON.stringify(o));
}

/**
 * What is wrong with the shape of a would-be scene, or "" when it looks like one
 * (an object with `team` and `opponents` lists). The server checks the rest.
 * @param {*} value
 * @returns {string}
 */
export function sceneShapeProblem(value) {
  if (value === null || typeof value !== "object" || Array.isArray(value)) return "not a scene (a JSON object)";
  for (const side of ["team", "opponents"]) {
    if (!Array.isArray(value[side])) return `not a scene: "${side}" is not a list`;
  }
  return "";
}

/**
 * The scene as JSON text; `pretty` is the downloaded file's layout (indented, final newline).
 * @param {object} scene
 * @param {boolean} [pretty=false]
 * @returns {string}
 */
export function sceneToJson(scene, pretty = false) {
  return pretty ? `${JSON.stringify(scene, null, 2)}\n` : JSON.stringify(scene);
}

/**
 * Read a scene from JSON text.
 * @param {string} text
 * @returns {object} the scene
 * @throws {SceneError} "not JSON (...)" or a shape problem
 */
export function sceneFromJson(text) {
  let value;
  try {
    value = JSON.parse(text);
  } catch (e) {
    throw new SceneError(`not JSON (${e.message})`);
  }
  const problem = sceneShapeProblem(value);
  if (problem) throw new SceneError(problem);
  return value;
}

/** Decimals of the coordinates in a link: millimetres. */
export const LINK_DECIMALS = 3;

const roundTo = (v, d) => (typeof v === "number" && Number.isFinite(v) ? Number(v.toFixed(d)) : v);
const isPlainPlayer = (p) => p && typeof p === "object" && !Array.isArray(p) && Object.keys(p).sort().join() === "id,x,y";

/**
 * The scene of a link: coordinates rounded to millimetres and each plain player
 * (`{id, x, y}` only) written as `[id, x, y]`, which linkToScene reads back.
 * @param {object} scene
 * @returns {object}
 */
export function sceneForLink(scene) {
  const out = { ...scene };
  for (const side of ["team", "opponents"]) {
    if (!Array.isArray(scene[side])) continue;
    const plain = scene[side].every(isPlainPlayer);
    out[side] = scene[side].map((p) =>
      plain ? [p.id, roundTo(p.x, LINK_DECIMALS), roundTo(p.y, LINK_DECIMALS)] : { ...p, x: roundTo(p.x, LINK_DECIMALS), y: roundTo(p.y, LINK_DECIMALS) },
    );
  }
  return out;
}

/**
 * Undo sceneForLink's `[id, x, y]` players (other values are left as they are).
 * @param {*} value parsed link JSON
 * @returns {*}
 */
export function linkToScene(value) {
  if (!value || typeof value !== "object" || Array.isArray(value)) return value;
  const out = { ...value };
  for (const side of ["team", "opponents"]) {
    if (Array.isArray(value[side])) {
      out[side] = value[side].map((p) => (Array.isArray(p) && p.length === 3 ? { id: p[0], x: p[1], y: p[2] } : p));
    }
  }
  return out;
}

/**
 * The address fragment of a scene: `#scene=` and the URI-encoded compact JSON of
 * sceneForLink (millimetres; `:` and `,` left unescaped, as a fragment allows).
 * @param {object} scene
 * @returns {string}
 */
export function encodeSceneLink(scene) {
  const text = encodeURIComponent(JSON.stringify(sceneForLink(scene))).replace(/%3A/g, ":").replace(/%2C/g, ",");
  return `${SCENE_LINK}${text}`;
}

/**
 * Read the scene of an address fragment.
 * @param {string} hash `location.hash`
 * @returns {{scene: object|null, error: string|null}} no scene and no error when the
 *   fragment carries no scene; an error (and no scene) when it carries a broken one
 */
export function decodeSceneLink(hash) {
  if (typeof hash !== "string" || !hash.startsWith(SCENE_LINK)) return { scene: null, error: null };
  let text;
  try {
    text = decodeURIComponent(hash.slice(SCENE_LINK.length));
  } catch {
    return { scene: null, error: "the scene link is not properly encoded" };
  }
  try {
    let value;
    try {
      value = linkToScene(JSON.parse(text));
    } catch {
      value = undefined; // sceneFromJson says what is wrong
    }
    return { scene: value === undefined ? sceneFromJson(text) : sceneFromJson(JSON.stringify(value)), error: null };
  } catch (e) {
    return { scene: null, error: `the scene link is broken: ${e.message}` };
  }
}

/** The largest seed the server takes (2**63 - 1), as text. */
export const MAX_SEED = "9223372036854775807";

/**
 * Parse a seed box: empty means "random" (undefined).
 * @param {string} text
 * @returns {number|string|undefined} the seed: a number, or its digits as text when it is too
 *   big for a JavaScript number to hold exactly (the server reads both)
 * @throws {Error} "seed: must be a whole number", "seed: must be 0 or more" or
 *   "seed: must be at most 9223372036854775807"
 */
export function parseSeed(text) {
  const t = text.trim();
  if (!t) return undefined;
  if (/^[-−]\s*\d+$/.test(t)) throw new Error(`seed: must be 0 or more (${t} is negative)`);
  if (!/^\+?\d+$/.test(t)) throw new Error(`seed: must be a whole number (${t} is not)`);
  const digits = t.replace(/^\+/, "").replace(/^0+(?=\d)/, "");
  if (digits.length > MAX_SEED.length || (digits.length === MAX_SEED.length && digits > MAX_SEED)) {
    throw new Error(`seed: must be at most ${MAX_SEED}`);
  }
  const n = Number(digits);
  return Number.isSafeInteger(n) ? n : digits;
}

/**
 * Parse a coordinate typed in the Position Setting (a unicode minus and a decimal comma are fine).
 * @param {string} text
 * @param {string} axis "x" or "y"
 * @param {number} half the field's half length (x) or half width (y)
 * @returns {{value: number, problem: ""} | {value: null, problem: string}}
 */
export function parseCoordinate(text, axis, half) {
  const t = text.trim().replace("−", "-").replace(",", ".");
  const v = Number(t);
  if (t === "") return { value: null, problem: "empty: type a number" };
  if (!Number.isFinite(v)) return { value: null, problem: "not a number" };
  if (Math.abs(v) > half) return { value: null, problem: `outside the field (|${axis}| ≤ ${half})` };
  return { value: v, problem: "" };
}

/**
 * The first pair of robots closer than two robot radii (the rule of Random Positioning:
 * every pair at least `2 * radius` apart), or null when there is none.
 * @param {object} scene `{team, opponents}` lists of `{id, x, y}`
 * @param {number} radius the robot radius (m), /api/model `robot_radius`
 * @param {Array<{side: string, id: number}>|null} [only] look only at pairs with one of these robots
 * @returns {{a: {side: string, id: number}, b: {side: string, id: number}, distance: number}|null}
 */
export function overlapOf(scene, radius, only = null) {
  const picked = (r) => !only || only.some((o) => o.side === r.side && o.id === r.id);
  const all = [];
  for (const side of ["team", "opponents"]) for (const p of scene[side] || []) all.push({ side, id: p.id, x: +p.x, y: +p.y });
  const min = 2 * radius;
  for (let i = 0; i < all.length; i++) {
    for (let j = i + 1; j < all.length; j++) {
      if (!picked(all[i]) && !picked(all[j])) continue;
      const d = Math.hypot(all[i].x - all[j].x, all[i].y - all[j].y);
      if (d < min - 1e-9) return { a: { side: all[i].side, id: all[i].id }, b: { side: all[j].side, id: all[j].id }, distance: d };
    }
  }
  return null;
}

/**
 * The sentence for an overlap found by overlapOf().
 * @param {{a: {side: string, id: number}, b: {side: string, id: number}, distance: number}} o
 * @param {number} radius
 * @returns {string}
 */
export function overlapText(o, radius) {
  const name = (r) => `${r.side === "team" ? "me" : "rival"} ${r.id}`;
  return `${name(o.a)} and ${name(o.b)} would overlap (${o.distance.toFixed(2)} m apart; robots must be at least ${(2 * radius).toFixed(2)} m apart)`;
}

/**
 * Parse the kick error σ box (degrees): empty means the model's default.
 * @param {string} text
 * @param {number} fallback the model's `kick_sigma_deg`
 * @returns {{value: number, defaulted: boolean, problem: ""} | {value: null, defaulted: false, problem: string}}
 */
export function parseKickSigma(text, fallback) {
  const t = String(text).trim().replace(",", ".");
  if (t === "") return { value: fallback, defaulted: true, problem: "" };
  const v = Number(t);
  if (!Number.isFinite(v)) return { value: null, defaulted: false, problem: "kick error σ: not a number" };
  if (v < 0 || v > 45) return { value: null, defaulted: false, problem: "kick error σ: must be from 0 to 45°" };
  return { value: v, defaulted: false, problem: "" };
}

/**
 * Parse the two speed boxes (m/s). Each must be a positive number, at most 1000, and the ball
 * faster than the robots (the server's rule); a problem is said for the box it belongs to.
 * @param {string} ballText
 * @param {string} robotText
 * @returns {{value: {ball: number, robot: number}|null, problems: {ball: string, robot: string}}}
 */
export function parseSpeeds(ballText, robotText) {
  const one = (text, what) => {
    const t = String(text).trim().replace(",", ".");
    if (t === "") return [null, `${what}: empty: type a number`];
    const v = Number(t);
    if (!Number.isFinite(v)) return [null, `${what}: not a number`];
    if (v <= 0) return [null, `${what}: must be more than 0`];
    if (v > 1000) return [null, `${what}: must be at most 1000 m/s`];
    return [v, ""];
  };
  const [ball, pb] = one(ballText, "ball speed");
  const [robot, pr] = one(robotText, "robot speed");
  const problems = { ball: pb, robot: pr };
  if (ball !== null && robot !== null && ball <= robot) {
    problems.ball = `ball speed: must be faster than the robots (${robot} m/s)`;
  }
  const ok = !problems.ball && !problems.robot;
  return { value: ok ? { ball, robot } : null, problems };
}
