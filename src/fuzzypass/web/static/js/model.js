/* The pass model served by GET /api/model, and what the page derives from it:
 * input columns and labels, the colour ramp of the grade, presets and defaults.
 * Nothing here touches the DOM.
 */

/**
 * Check the model JSON of /api/model and return it frozen.
 * @param {object} json the body of GET /api/model
 * @returns {object} the model
 * @throws {Error} when a part the page needs is missing
 */
export function modelOf(json) {
  const missing = [];
  if (!json || typeof json !== "object") throw new Error("the pass model (/api/model) is not an object");
  if (!Array.isArray(json.inputs) || !json.inputs.every((i) => i && typeof i.name === "string")) missing.push("inputs");
  const g = json.grade;
  if (!g || !Array.isArray(g.ramp) || g.ramp.length < 2 || !validRange(g.range)) missing.push("grade");
  if (!json.presets || typeof json.presets !== "object" || !Object.keys(json.presets).length) missing.push("presets");
  if (!json.speeds || !(json.speeds.ball > 0) || !(json.speeds.robot > 0)) missing.push("speeds");
  if (missing.length) throw new Error(`the pass model (/api/model) lacks ${missing.join(", ")}`);
  return deepFreeze(json);
}

/**
 * Fetch and check the model.
 * @param {(path: string) => Promise<object>} get the API call (api.js)
 * @returns {Promise<object>}
 */
export async function loadModel(get) {
  return modelOf(await get("/api/model"));
}

/**
 * The label of an input variable: the model's `label` for that name, else the name itself.
 * @param {object} model
 * @param {string} name a variable name (of the model or of a fuzzy system)
 * @returns {string}
 */
export function inputLabel(model, name) {
  const v = model.inputs.find((i) => i.name === name);
  return v && v.label ? v.label : name;
}

/**
 * The words of why a candidate or a pass is refused (GET /api/model's `refusals`): by its code
 * (a plan's `receivers[].refused` entries) or by its rule's key (POST /api/pass's `refused`,
 * an option's `refused` counts). The code or key itself when the model does not know it.
 * @param {object} model
 * @param {number|string} codeOrKey
 * @returns {string} e.g. "in a defense area"
 */
export function refusalText(model, codeOrKey) {
  const list = Array.isArray(model.refusals) ? model.refusals : [];
  const r = typeof codeOrKey === "number" ? list[codeOrKey] : list.find((x) => x && x.key === codeOrKey);
  return r && typeof r.text === "string" ? r.text : String(codeOrKey);
}

/**
 * The grade range: the current system's grade output range when it has one, else the model's.
 * @param {object} model
 * @param {object|null} system the body of /api/system (or null)
 * @returns {number[]} `[lo, hi]`
 */
export function gradeRange(model, system) {
  const outs = system && Array.isArray(system.outputs) ? system.outputs : [];
  const out = outs[model.grade.output || 0];
  if (out && validRange(out.range)) return [out.range[0], out.range[1]];
  return [model.grade.range[0], model.grade.range[1]];
}

/**
 * A colour ramp: `stops` (RGB triples) spread evenly over `range`, linear in between.
 * Grades outside the range take the end colour; a missing grade (null, NaN) takes the low end.
 * @param {number[][]} stops at least two `[r, g, b]` (0..255)
 * @param {number[]} range `[lo, hi]`, lo < hi
 * @returns {{range: number[], stops: number[][], rgb: (g: number|null) => number[],
 *            css: (g: number|null, alpha?: number) => string, gradient: () => string,
 *            ticks: (n?: number) => number[]}}
 */
export function makeRamp(stops, range) {
  if (!Array.isArray(stops) || stops.length < 2) throw new Error("a colour ramp needs two stops or more");
  if (!validRange(range)) throw new Error(`not a grade range: ${JSON.stringify(range)}`);
  const [lo, hi] = range;
  const last = stops.length - 1;
  const rgb = (grade) => {
    const g = grade === null || grade === undefined ? NaN : Number(grade);
    const u = Number.isNaN(g) ? 0 : Math.max(0, Math.min(1, (g - lo) / (hi - lo)));
    const t = u * last;
    const i = Math.min(last - 1, Math.floor(t));
    const f = t - i;
    const a = stops[i];
    const b = stops[i + 1];
    return [0, 1, 2].map((k) => Math.round(a[k] + (b[k] - a[k]) * f));
  };
  const css = (grade, alpha = 1) => {
    const [r, g, b] = rgb(grade);
    return alpha === 1 ? `rgb(${r},${g},${b})` : `rgba(${r},${g},${b},${alpha})`;
  };
  const gradient = () => `linear-gradient(90deg, ${stops.map((s) => `rgb(${s[0]}, ${s[1]}, ${s[2]})`).join(", ")})`;
  const ticks = (n = 5) => Array.from({ length: n }, (_, k) => lo + ((hi - lo) * k) / (n - 1));
  return { range: [lo, hi], stops, rgb, css, gradient, ticks };
}

/**
 * The ramp of the model for the current system.
 * @param {object} model
 * @param {object|null} system
 */
export function gradeRamp(model, system) {
  return makeRamp(model.grade.ramp, gradeRange(model, system));
}

/**
 * The option text of a preset: its label (or name) and its size.
 * @param {string} name
 * @param {object} preset `{length, width, label?}`
 * @returns {string}
 */
export function presetLabel(name, preset) {
  return `${preset.label || name} ${preset.length} × ${preset.width}`;
}

function validRange(r) {
  return Array.isArray(r) && r.length === 2 && Number.isFinite(r[0]) && Number.isFinite(r[1]) && r[1] > r[0];
}

function deepFreeze(o) {
  if (o && typeof o === "object" && !Object.isFrozen(o)) {
    Object.freeze(o);
    for (const v of Object.values(o)) deepFreeze(v);
  }
  return o;
}
