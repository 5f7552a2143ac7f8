/* The page's state and its transitions: scene edits, the Destination, plan bookkeeping.
 * Pure: no DOM, no clock (callers pass `now`). Every scene edit returns a change record
 * `{version, structureChanged}` for the caller to redraw and re-plan.
 */

import { clone } from "./scene.js";

/** The two sides: scene key and the label the page shows. */
export const SIDES = Object.freeze([
  ["team", "me"],
  ["opponents", "rival"],
]);
/** Page label of a side. */
export const LABEL = Object.freeze({ team: "me", opponents: "rival" });
/** Side of a page label. */
export const SIDE_OF_LABEL = Object.freeze({ me: "team", rival: "opponents" });

/**
 * A fresh state for a model (see model.js).
 * @param {object} model
 * @returns {object}
 */
export function createState(model) {
  return {
    model,
    scene: null,
    origin: null, // {text}: the game the scene was paused out of ("replay game.log at 0:05.5"), null for a sandbox scene
    nextOrigin: null, // the origin the next installed scene takes (set just before a game's frame is installed)
    version: 0, // bumped by every scene change
    changedAt: 0,
    changeSource: "init",
    destination: null,
    destinationAuto: true, // the Destination follows the next plan's best pass
    selected: null, // {side, id}
    plan: null,
    planVersion: -1, // the scene version the plan is for (-1: recalculate)
    renderedVersion: -1, // the newest scene version a plan was accepted for
    planError: null,
    explain: null,
    explainVersion: -1, // the scene version the Rule Viewer's pass is for
    gradeMap: null,
    gradeKey: null,
    system: null,
    systemVersion: 0,
    animating: false,
    anim: null, // {positions: Map key -> [x, y], ball: [x, y]}
    trails: null,
    offline: false, // the server did not answer the last call
    beforePass: null, // {scene, destination} before the last pass that moved robots (one undo level)
    dragging: null,
    dragStartedAt: 0, // performance.now() of the drag's start
    passAfterDrag: false,
    pendingMoves: [], // drag moves not yet answered by a rendered plan: {v, t}
    structure: "",
  };
}

/**
 * The field of the scene: a preset's size or the custom field's, as numbers (the defense
 * areas' sizes 0 when it has none).
 * @param {object} state
 * @returns {{length: number, width: number, goal_width: number, defense_width: number, defense_depth: number}}
 */
export function fieldOf(state) {
  const m = state.model;
  const f = state.scene ? state.scene.field : undefined;
  const p = f === undefined || f === null || typeof f === "string" ? m.presets[f || m.default_preset] || m.presets[m.default_preset] : f;
  return { length: +p.length, width: +p.width, goal_width: +p.goal_width, defense_width: +p.defense_width || 0, defense_depth: +p.defense_depth || 0 };
}

/**
 * The preset name of the scene's field, or null for a custom field.
 * @param {object} state
 * @returns {string|null}
 */
export function presetOf(state) {
  const f = state.scene && state.scene.field !== undefined ? state.scene.field : state.model.default_preset;
  return typeof f === "string" && state.model.presets[f] ? f : null;
}

/**
 * The robots' speed of the scene (the model's default when the scene has none).
 * @param {object} state
 * @returns {number}
 */
export function robotSpeed(state) {
  return (state.scene && state.scene.speeds && state.scene.speeds.robot) || state.model.speeds.robot;
}

/**
 * The players of a side.
 * @param {object} state
 * @param {"team"|"opponents"} side
 * @returns {object[]}
 */
export function players(state, side) {
  return state.scene ? state.scene[side] : [];
}

/**
 * One robot, or undefined.
 * @param {object} state
 * @param {"team"|"opponents"} side
 * @param {number} id
 */
export function robot(state, side, id) {
  return players(state, side).find((p) => p.id === id);
}

/** The robot with the ball. */
export function possessorRobot(state) {
  return state.scene ? robot(state, "team", state.scene.possessor) : undefined;
}

/**
 * The key of a robot in element ids and maps: `me-3`, `rival-1`.
 * @param {"team"|"opponents"} side
 * @param {number} id
 * @returns {string}
 */
export function keyOf(side, id) {
  return `${LABEL[side]}-${id}`;
}

/**
 * What, when it changes, needs the field's robots and the selectors rebuilt.
 * @param {object} scene
 * @returns {string}
 */
export function structureKey(scene) {
  return JSON.stringify([scene.field, scene.team.map((p) => p.id), scene.opponents.map((p) => p.id)]);
}

/**
 * Record a scene change (after the scene was edited in place).
 * @param {object} state
 * @param {string} source what changed it: "drag", "slider", "keyboard", "set", "possessor", "sim", "random", ...
 * @param {number} now the page clock (ms)
 * @returns {{version: number, structureChanged: boolean}}
 */
export function noteChange(state, source, now) {
  state.version += 1;
  state.changedAt = now;
  state.changeSource = source;
  if (source !== "sim") state.trails = null;
  const key = structureKey(state.scene);
  const structureChanged = key !== state.structure;
  state.structure = key;
  fixDestination(state);
  return { version: state.version, structureChanged };
}

/**
 * Keep the Destination a teammate other than the possessor (the first one when it is not).
 * @param {object} state
 */
export function fixDestination(state) {
  const ids = players(state, "team")
    .map((p) => p.id)
    .filter((id) => id !== state.scene.possessor);
  if (!ids.includes(state.destination)) {
    state.destination = ids.length ? ids[0] : null;
    state.destinationAuto = true;
  }
}

/**
 * A point kept on the field and rounded to the millimetre.
 * @param {{length: number, width: number}} dims
 * @param {number} x
 * @param {number} y
 * @returns {number[]}
 */
export function clampToField(dims, x, y) {
  const clamp = (v, h) => Math.round(Math.max(-h, Math.min(h, v)) * 1000) / 1000;
  return [clamp(x, dims.length / 2), clamp(y, dims.width / 2)];
}

/**
 * Move a robot (kept on the field, rounded to the millimetre).
 * @param {object} state
 * @param {"team"|"opponents"} side
 * @param {number} id
 * @param {number} x
 * @param {number} y
 * @param {string} source
 * @param {number} now
 * @returns {{version: number, structureChanged: boolean}|null} null when there is no such robot
 */
export function moveRobot(state, side, id, x, y, source, now) {
  const p = robot(state, side, id);
  if (!p) return null;
  [p.x, p.y] = clampToField(fieldOf(state), x, y);
  return noteChange(state, source, now);
}

/**
 * Remember a drag move, to time it until a plan of that scene (or a newer one) is rendered.
 * @param {object} state
 * @param {number|null} stamp the event's time stamp (when the browser got the move), if known
 */
export function recordDragMove(state, stamp) {
  const t = stamp !== null && stamp > 0 ? Math.min(stamp, state.changedAt) : state.changedAt;
  state.pendingMoves.push({ v: state.version, t });
}

/**
 * The times of the drag moves that a plan of scene `version` answers (and forget them).
 * @param {object} state
 * @param {number} version
 * @returns {number[]}
 */
export function answeredMoves(state, version) {
  const out = [];
  while (state.pendingMoves.length && state.pendingMoves[0].v <= version) out.push(state.pendingMoves.shift().t);
  return out;
}

/**
 * Give the ball to another teammate.
 * @param {object} state
 * @param {number} id
 * @param {number} now
 * @returns {{version: number, structureChanged: boolean}}
 */
export function setPossessor(state, id, now) {
  state.scene.possessor = id;
  return noteChange(state, "possessor", now);
}

/**
 * The user picks the Destination: it no longer follows the best pass.
 * @param {object} state
 * @param {number} id
 */
export function chooseDestination(state, id) {
  state.destination = id;
  state.destinationAuto = false;
}

/**
 * Select a robot (for the sliders and the keyboard).
 * @param {object} state
 * @param {"team"|"opponents"} side
 * @param {number} id
 */
export function selectRobot(state, side, id) {
  state.selected = { side, id };
}

/**
 * The robot after (step 1) or before (step -1) the selected one: me 1.., then rival 1...
 * @param {object} state
 * @param {number} step
 * @returns {Array} `[side, id]`
 */
export function neighbour(state, step) {
  const all = SIDES.flatMap(([side]) => players(state, side).map((q) => [side, q.id]));
  const sel = state.selected;
  const i = sel ? all.findIndex(([side, id]) => side === sel.side && id === sel.id) : -1;
  return all[(((i + step) % all.length) + all.length) % all.length];
}

/**
 * Install a new scene (random, uploaded, restored, a game's frame). The scene is copied; missing
 * speeds take the model's. The plan and the Rule Viewer's pass are dropped, and so is the origin
 * of the scene before (the caller names a game's, `origin`).
 * @param {object} state
 * @param {object} scene
 * @param {{source: string, now: number, destination?: number|null, origin?: {text: string}|null}} options
 *   `destination`: the one to keep (a restored page's); none makes it follow the first plan's best
 *   pass; `origin`: the game it was paused out of (else `state.nextOrigin`, taken once)
 * @returns {{version: number, structureChanged: boolean}}
 */
export function installScene(state, scene, { source, now, destination = null, origin = null }) {
  const s = clone(scene);
  state.beforePass = null;
  state.origin = origin || state.nextOrigin;
  state.nextOrigin = null;
  if (!s.speeds) s.speeds = { ball: state.model.speeds.ball, robot: state.model.speeds.robot };
  state.scene = s;
  state.destination = destination;
  state.destinationAuto = destination === null || destination === undefined;
  state.plan = null;
  state.explain = null;
  state.gradeKey = null;
  const sel = state.selected;
  if (!sel || !robot(state, sel.side, sel.id)) state.selected = { side: "team", id: s.possessor };
  state.structure = "";
  return noteChange(state, source, now);
}

/**
 * Is the plan the one of the current scene?
 * @param {object} state
 * @returns {boolean}
 */
export function planCurrent(state) {
  return state.plan !== null && state.planVersion === state.version;
}

/**
 * Is the Rule Viewer's pass the one of the current scene and Destination?
 * @param {object} state
 * @returns {boolean}
 */
export function explainCurrent(state) {
  return !!state.explain && state.explainVersion === state.version && state.explain.receiver === state.destination;
}

/**
 * Forget which scene the plan is for, so that the next plan request is made and shown
 * (Calculate, another system, the dynamic analysis toggled).
 * @param {object} state
 */
export function invalidatePlan(state) {
  state.planVersion = -1;
}

/**
 * Take a plan computed for scene `version`. A plan older than one already taken is stale
 * and dropped. When the Destination follows the best pass, it becomes the best receiver.
 * @param {object} state
 * @param {object} plan the body of /api/plan
 * @param {number} version the scene version that was sent
 * @returns {boolean} whether the plan was taken
 */
export function acceptPlan(state, plan, version) {
  if (version < state.renderedVersion) return false;
  state.plan = plan;
  state.planVersion = version;
  state.renderedVersion = version;
  state.planError = null;
  if (state.destinationAuto && plan.best) {
    state.destination = plan.best.receiver;
    state.destinationAuto = false;
  }
  return true;
}

/**
 * A plan request for scene `version` failed: no plan, the error shown instead.
 * @param {object} state
 * @param {number} version
 * @param {string} message
 */
export function planFailed(state, version, message) {
  state.planError = message;
  state.pendingMoves = state.pendingMoves.filter((m) => m.v > version);
  state.plan = null;
  state.planVersion = version;
}

/**
 * The plan's option for a receiver, or null.
 * @param {object} state
 * @param {number|null} receiver
 */
export function optionOf(state, receiver) {
  if (!state.plan) return null;
  return state.plan.options.find((o) => o.receiver === receiver) || null;
}

/**
 * What the grade map depends on (the possessor, the opponents, the field, the speeds, the system and
 * the physics with its parameters).
 * @param {object} state
 * @returns {string}
 */
export function gradeMapKey(state) {
  const s = state.scene;
  const a = possessorRobot(state);
  return JSON.stringify([s.field, s.speeds, a && [a.x, a.y], s.opponents, state.systemVersion, s.physics || "paper"]);
}

/**
 * After a simulated pass: a completed pass leaves everyone where the pass left them (the
 * receiver where it got the ball, with it; every other runner where it ran to). The scene
 * before the kick is kept for undoPass().
 * @param {object} state
 * @param {object} res the body of /api/simulate
 * @param {number} now
 * @param {Map<string, number[]>|null} [positions] the runners' last positions (keyOf keys), as animated
 * @returns {{version: number, structureChanged: boolean}|null} null when the scene stays
 */
export function applySimulation(state, res, now, positions = null) {
  if (res.outcome !== "completed") return null;
  const p = robot(state, "team", res.receiver);
  if (!p) return null;
  state.beforePass = { scene: clone(state.scene), destination: state.destination };
  const dims = fieldOf(state);
  for (const r of res.runs || []) {
    const q = robot(state, r.side, r.id);
    const end = positions ? positions.get(keyOf(r.side, r.id)) : null;
    if (q && end) [q.x, q.y] = clampToField(dims, end[0], end[1]);
  }
  [p.x, p.y] = clampToField(dims, res.point[0], res.point[1]);
  state.scene.possessor = res.receiver;
  return noteChange(state, "sim", now);
}

/**
 * Is there a pass to undo?
 * @param {object} state
 * @returns {boolean}
 */
export function canUndoPass(state) {
  return state.beforePass !== null;
}

/**
 * Put the scene back as it was before the last completed pass (one level).
 * @param {object} state
 * @param {number} now
 * @returns {{version: number, structureChanged: boolean}|null} null when there is nothing to undo
 */
export function undoPass(state, now) {
  const b = state.beforePass;
  if (!b) return null;
  state.beforePass = null;
  state.scene = clone(b.scene);
  state.destination = b.destination;
  state.destinationAuto = false;
  return noteChange(state, "undo", now);
}
