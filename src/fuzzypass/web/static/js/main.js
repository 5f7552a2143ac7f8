/* fuzzypass simulation page: the wiring. Plain ES modules, no build step, no network
 * beyond this server.
 *
 * The pass model (GET /api/model) is loaded once, before anything else; the table columns,
 * labels, colour ramp, presets and defaults come from it. The scene is the scenario JSON of
 * pass-model.md; every change goes through a state transition (state.js) and then
 * afterChange(), which redraws, re-plans (at most one /api/plan in flight, always the latest
 * scene) and saves. window.fuzzypassPage exposes the scene and timing figures (used by the tests).
 */

import { NOT_ANSWERING, api, serverTimingMs } from "./api.js";
import * as controls from "./controls.js";
import { el } from "./dom.js";
import { timingText } from "./format.js";
import { lookUpElements } from "./elements.js";
import { createField } from "./field.js";
import { framePlan, frameScene, noDecisionReason, sameField, sameRobots } from "./games.js";
import { createGames } from "./games-view.js";
import { attachFieldInput } from "./field-input.js";
import { renderKey } from "./key.js";
import { gradeRamp, loadModel } from "./model.js";
import { parameterOfError, parameterValue, physicsModel, requestParts, withParameter, withPath } from "./physics.js";
import { createPhysicsPanel } from "./physics-panel.js";
import { renderBestPass, renderPlanHead, renderPlanRows } from "./plan-table.js";
import { renderRuleViewer } from "./rule-viewer.js";
import { clone, encodeSceneLink, overlapOf, overlapText, parseKickSigma, parseSeed, parseSpeeds, sceneFromJson, sceneToJson } from "./scene.js";
import { coalesced } from "./schedule.js";
import { animationAt, outcomeText, runsOf, trailsOf } from "./simulation.js";
import * as S from "./state.js";
import { createStats, timed } from "./stats.js";
import { readStored, restored, writeLink, writeStored } from "./storage.js";
import { isBuiltIn, renderSystemPanel } from "./system-panel.js";

const els = lookUpElements(document);

// ------------------------------------------------------------------ page state

const stats = createStats();
let model = null; // GET /api/model
let physicsInfo = null; // GET /api/physics: the default physics objects and the panel's parameters
let physicsPanel = null; // physics-panel.js
let lastSimulation = null; // the body of the last /api/simulate (for the tests)
let state = null; // state.js
let ramp = null; // the grade's colour ramp for the current system
let field = null; // field.js view
let positions = null; // the Position Setting (controls.js)
let games = null; // games-view.js: the live and replay views
let watching = false; // a game's frame is on the field (not the editable scene)
let watchedScene = null; // the scene of the game's frame drawn last
let gameTableAt = 0; // when the plan panels last showed a game's frame (ms)

const schedulePlan = coalesced(runPlan, { onError: reportError });
// the Rule Viewer is a big table: it waits for the end of a drag, and follows at most every 150 ms
const schedulePass = coalesced(runPass, { minInterval: 150, onError: reportError });
const scheduleGradeMap = coalesced(runGradeMap, { minInterval: 120, onError: reportError });

function setStatus(msg, kind = "") {
  els.status.textContent = msg;
  els.status.className = `status ${kind}`;
}

function reportError(e) {
  const msg = String(e && e.message ? e.message : e);
  stats.errors.push(msg);
  showPhysicsError(e);
  if (e && e.network) serverDown();
  else setStatus(msg, "error");
}

/** The server does not answer: said in the status line; every result is marked out of date. */
function serverDown() {
  setStatus(NOT_ANSWERING, "error");
  els.status.dataset.network = "1";
  if (state && state.scene) {
    state.offline = true;
    renderStale();
  }
}

/** A call was answered: a "not answering" status goes. */
function serverUp() {
  if (!state || !state.offline) return;
  state.offline = false;
  if (els.status.dataset.network) {
    delete els.status.dataset.network;
    setStatus("");
  }
  renderStale();
}

function storage() {
  try {
    return window.localStorage;
  } catch {
    return null; // disabled storage: the address still has the scene
  }
}

const isPlanCurrent = () => !!state && S.planCurrent(state);

// ------------------------------------------------------------------ scene changes

/** Redraw, re-plan and save after a state transition of the scene. */
function afterChange(change, source) {
  if (watching) games.interrupt(); // an edit while a game is shown: the game stops, the edit stands
  if (source === "drag" && !change.structureChanged) {
    afterDragMove();
    return;
  }
  if (change.structureChanged) rebuildStructure();
  if (source !== "speeds") syncSpeeds();
  if (source !== "physics") syncPhysics();
  renderKeyPanel();
  renderScene();
  syncControls(source);
  if (els.live.checked || source === "calculate") schedulePlan();
  else renderPlan(); // the old plan stays, marked out of date, its DEST badge on the Destination
  if (els.overlayHeatmap.checked) scheduleGradeMap();
  if (!state.explain) renderRules(); // a new scene: the old one's pass leaves the Rule Viewer
  renderStale();
  saveSoon(source === "drag" ? 400 : 50);
}

let dragFrame = 0;
/**
 * A drag move: the plan request leaves first, the drawing follows once per frame (several moves
 * within a frame are drawn once), so the page's own work does not delay the newest plan.
 */
function afterDragMove() {
  if (els.live.checked) schedulePlan();
  if (els.overlayHeatmap.checked) scheduleGradeMap();
  saveSoon(400);
  if (dragFrame) return;
  dragFrame = requestAnimationFrame(() => {
    dragFrame = 0;
    renderScene();
    syncControls("drag");
    if (!els.live.checked) renderPlan();
    renderStale();
  });
}

/** The speed boxes show the scene's speeds (their errors go). */
function syncSpeeds() {
  const sp = state.scene.speeds || model.speeds;
  const b = els.speeds;
  b.ball.value = String(sp.ball);
  b.robot.value = String(sp.robot);
  for (const [box, err] of [
    [b.ball, b.ballError],
    [b.robot, b.robotError],
  ]) {
    err.textContent = "";
    box.setAttribute("aria-invalid", "false");
  }
}

/** A speed box was edited: the scene's speeds change (and the plan follows), or the problem is said beside its box. */
function editSpeeds() {
  const b = els.speeds;
  const r = parseSpeeds(b.ball.value, b.robot.value);
  b.ballError.textContent = r.problems.ball;
  b.robotError.textContent = r.problems.robot;
  b.ball.setAttribute("aria-invalid", r.problems.ball ? "true" : "false");
  b.robot.setAttribute("aria-invalid", r.problems.robot ? "true" : "false");
  if (!r.value) return;
  const sp = state.scene.speeds || {};
  if (sp.ball === r.value.ball && sp.robot === r.value.robot) return;
  state.scene.speeds = { ball: r.value.ball, robot: r.value.robot };
  afterChange(S.noteChange(state, "speeds", performance.now()), "speeds");
}

/** The physics chooser and its parameters panel show the scene's physics. */
function syncPhysics() {
  const name = physicsModel(state.scene);
  if ([...els.physics.options].some((o) => o.value === name)) els.physics.value = name;
  physicsPanel.sync(state.scene);
}

/**
 * The server refused a request: when it names a physics parameter, say so beside its box.
 * @param {*} e the error (an ApiError with the answer's `field`)
 */
function showPhysicsError(e) {
  const path = parameterOfError(e && e.data ? e.data.field : null);
  if (path !== null && physicsPanel) physicsPanel.showError(path, String(e.message));
}

/** The realistic physics object of the panel's boxes (the defaults where a box has no value). */
function physicsOfPanel() {
  let p = physicsInfo.models.realistic;
  for (const q of physicsInfo.parameters) {
    const box = physicsPanel.input(q.path);
    if (box && box.value.trim() !== "") p = withPath(p, q.path, parameterValue(box.value));
  }
  return p;
}

/** The physics chooser changed: the scene's physics follows (realistic: the panel's values). */
function choosePhysics() {
  if (els.physics.value === "realistic") state.scene.physics = physicsOfPanel();
  else delete state.scene.physics; // the file's default: the paper's
  physicsPanel.clearErrors();
  physicsPanel.sync(state.scene);
  afterChange(S.noteChange(state, "physics", performance.now()), "physics");
}

/** A parameter box changed: the scene's physics object takes the value (the server checks it). */
function editParameter(path, text) {
  state.scene.physics = withParameter(state.scene, physicsInfo.models.realistic, path, parameterValue(text));
  physicsPanel.clearErrors();
  afterChange(S.noteChange(state, "physics", performance.now()), "physics");
}

/** The defaults button: every parameter back to the realistic defaults. */
function physicsDefaults() {
  state.scene.physics = physicsInfo.models.realistic;
  physicsPanel.clearErrors();
  physicsPanel.sync(state.scene);
  afterChange(S.noteChange(state, "physics", performance.now()), "physics");
}

/** The key and "how to read this" (the grade's range of the current system, the scene's speeds). */
function renderKeyPanel() {
  const sp = (state.scene && state.scene.speeds) || model.speeds;
  renderKey(els.key, model, ramp.range, sp);
}

function moveRobot(side, id, x, y, source, stamp = null) {
  const next = clone(state.scene);
  const q = next[side].find((p) => p.id === id);
  if (!q) return;
  [q.x, q.y] = S.clampToField(S.fieldOf(state), x, y);
  const o = overlapOf(next, model.robot_radius, [{ side, id }]);
  if (o) {
    // refused: the robot stays where it was (a drag goes on from there once it is clear)
    setStatus(`${S.LABEL[side]} ${id} not moved: ${overlapText(o, model.robot_radius)}.`, "error");
    els.status.dataset.refused = "overlap";
    return;
  }
  if (els.status.dataset.refused === "overlap") {
    delete els.status.dataset.refused;
    setStatus("");
  }
  const change = S.moveRobot(state, side, id, x, y, source, performance.now());
  if (!change) return;
  afterChange(change, source);
  // a drag's latency counts from the event's own time stamp (when the browser got the move)
  if (source === "drag") S.recordDragMove(state, stamp);
}

/** Install a new scene (random, upload, saved). */
function setScene(scene, source, destination = null) {
  const change = S.installScene(state, scene, { source, now: performance.now(), destination });
  const preset = controls.showSceneField(els.preset, model, state.scene.field);
  els.presetError.textContent = "";
  controls.renderPlayersChoice(els.players, model, preset || model.default_preset, false);
  controls.chooseIfPresent(els.players, String(Math.max(state.scene.team.length, state.scene.opponents.length)));
  if (source === "upload") els.randomSeedUsed.textContent = "uploaded scene";
  else if (source === "restore") els.randomSeedUsed.textContent = "saved scene";
  else if (source === "game") els.randomSeedUsed.textContent = "a game's frame";
  afterChange(change, source);
  syncUndo();
}

function rebuildStructure() {
  const dims = S.fieldOf(state);
  field.drawPitch(dims);
  field.rebuildRobots(state.scene);
  positions.rebuild(state);
  controls.rebuildSelectors(els.choosers, state, dims);
}

function select(side, id) {
  S.selectRobot(state, side, id);
  controls.syncSliders(els.choosers, state, "select");
  renderScene();
}

function setDestination(id) {
  S.chooseDestination(state, id);
  els.choosers.destination.value = String(id);
  renderPlan();
  renderScene();
  renderStale();
  schedulePass();
  saveSoon(50);
}

/** A new grade ramp (the system's output range may differ): the legend and the table head follow. */
function updateRamp() {
  ramp = gradeRamp(model, state.system);
  renderPlanHead(els.passTable.tHead, model, ramp);
  if (state.scene) renderKeyPanel();
  controls.renderLegend(els.legend, ramp, model.grade.label || "grade");
  if (games) games.redraw();
}

// ------------------------------------------------------------------ games (live and replay)

/**
 * A game's frame goes on the field (or the editable scene comes back): while watching, the
 * scene's own drawing and plan panels stand aside.
 */
function setWatching(on) {
  if (watching === on) return;
  watching = on;
  watchedScene = null;
  gameTableAt = 0;
  document.body.classList.toggle("watching", on);
  if (on) {
    field.renderHeatmap(null, ramp, 0);
    field.renderTrails(null);
    for (const note of Object.values(els.stale)) note.textContent = "";
    els.field.heatmap.classList.remove("stale");
    return;
  }
  if (!state.scene) return;
  rebuildStructure();
  renderScene();
  renderPlan();
  syncControls("game");
  drawHeatmap();
  renderStale();
}

/** Draw a game's frame: its robots, ball, possessor, every option with its grade and the best pass. */
function showFrame(frame) {
  const scene = frameScene(frame, watchedScene ? watchedScene.field : S.fieldOf(state));
  const plan = framePlan(frame);
  if (!watchedScene || !sameField(watchedScene.field, scene.field)) {
    field.drawPitch(scene.field);
    watchedScene = null;
  }
  if (!watchedScene || !sameRobots(watchedScene, scene)) field.rebuildRobots(scene);
  watchedScene = scene;
  const robotOf = (id) => scene.team.find((p) => p.id === id);
  const possessor = scene.possessor === null ? undefined : robotOf(scene.possessor);
  field.renderRobots(scene, { anim: null, destination: null, selected: null });
  const ball = frame.world.ball;
  const hasBall = Array.isArray(ball) && Number.isFinite(ball[0]) && Number.isFinite(ball[1]);
  field.renderBall({ anim: hasBall ? { ball } : null, possessor, toward: plan ? plan.best.pass_point : null });
  field.renderOverlays({
    plan,
    stale: false,
    possessor,
    destination: null,
    robotOf,
    linesOn: els.overlayLines.checked,
    disksOn: els.overlayDisks.checked,
    ramp,
  });
  // the plan panels follow at most five times a second (a table at 60 Hz is only flicker)
  const now = performance.now();
  if (now - gameTableAt < 200) return;
  gameTableAt = now;
  const error = plan ? null : `no decision: ${noDecisionReason(frame)}`;
  renderBestPass(els.best, { plan, current: true, error, version: frame.frame, from: plan ? robotOf(plan.best.receiver) : null });
  renderPlanRows(els.passTable, { plan, current: true, destination: null, model, ramp });
}

/** A game's frame becomes the editable scene (false when it has none: no "scenario"). */
function editFrame(frame) {
  if (!frame.scenario || typeof frame.scenario !== "object") return false;
  setWatching(false);
  setScene(clone(frame.scenario), "game");
  return true;
}

// ------------------------------------------------------------------ rendering (timed)

const renderScene = timed(stats, "renderScene", () => {
  if (watching) return;
  field.renderRobots(state.scene, { anim: state.anim, destination: state.destination, selected: state.selected });
  const opt = isPlanCurrent() ? S.optionOf(state, state.destination) : null;
  field.renderBall({ anim: state.anim, possessor: S.possessorRobot(state), toward: opt ? opt.pass_point : null });
  renderOverlays();
});

/** While a live drag is answered within this many ms, its results are not marked out of date in between. */
const DRAG_GRACE_MS = 250;
let graceTimer = null;

/**
 * Whether the plan on screen is shown as out of date (faded lines, faded table, the words
 * "out of date"). During a live drag the plan is a frame or two behind and follows within a
 * round trip: marking and unmarking it at every move would only flicker. It is marked when no
 * plan has come for DRAG_GRACE_MS (a slow or absent server), and at once in every other case.
 */
function planShownStale() {
  if (isPlanCurrent()) return false;
  if (!state.dragging || !els.live.checked || state.offline) return true;
  const waited = performance.now() - Math.max(stats.lastPlanRenderedAt, state.dragStartedAt);
  if (waited >= DRAG_GRACE_MS) return true;
  clearTimeout(graceTimer);
  graceTimer = setTimeout(() => {
    renderOverlays();
    renderPlan();
  }, DRAG_GRACE_MS - waited + 1);
  return false;
}

const renderOverlays = timed(stats, "renderOverlays", () => {
  if (watching) return;
  field.renderTrails(state.trails);
  field.renderOverlays({
    plan: state.anim ? null : state.plan,
    stale: planShownStale(),
    possessor: S.possessorRobot(state),
    destination: state.destination,
    robotOf: (id) => S.robot(state, "team", id),
    linesOn: els.overlayLines.checked,
    disksOn: els.overlayDisks.checked,
    ramp,
  });
});

const renderPlan = timed(stats, "renderPlan", () => {
  if (watching) return;
  const plan = state.plan;
  const current = !planShownStale();
  const from = plan && plan.best ? S.robot(state, "team", plan.best.receiver) : null;
  renderBestPass(els.best, { plan, current, error: state.planError, version: state.planVersion, from });
  renderPlanRows(els.passTable, { plan, current, destination: state.destination, model, ramp });
  renderStale();
});

const renderRules = timed(stats, "renderRuleViewer", () => {
  const e = state.explain;
  renderRuleViewer(els.ruleViewer, {
    explain: e,
    system: state.system,
    model,
    planPoint: !!e && !!S.optionOf(state, e.receiver) && isPlanCurrent(),
    onlyFiring: els.onlyFiring.checked,
  });
  renderStale();
});

const syncControls = timed(stats, "syncControls", (source) => {
  if (watching) return;
  controls.syncChoosers(els.choosers, state, source);
  positions.sync(state);
});

const drawHeatmap = timed(stats, "drawHeatmap", () => {
  if (watching) return;
  field.renderHeatmap(els.overlayHeatmap.checked ? state.gradeMap : null, ramp, state.version);
});

function renderSystem() {
  if (state.system) renderSystemPanel(els.system, state.system, model);
}

/** The words "out of date" on every result of an older scene (plan, Rule Viewer, heatmap). */
function renderStale() {
  if (!state || !state.scene || watching) return;
  const note = state.offline
    ? "out of date — the server is not answering"
    : els.live.checked
      ? "out of date — recalculating…"
      : "out of date — press Calculate";
  const failed = state.planError !== null && state.planVersion === state.version;
  const planStale = planShownStale() && !failed;
  els.stale.best.textContent = planStale ? note : "";
  els.stale.table.textContent = planStale && state.plan ? note : "";
  const rulesStale = !S.explainCurrent(state);
  els.ruleViewer.root.classList.toggle("stale", rulesStale);
  els.stale.rules.textContent = rulesStale ? (state.dragging ? "out of date — follows when the drag ends" : note) : "";
  const mapStale = els.overlayHeatmap.checked && state.gradeKey !== S.gradeMapKey(state);
  els.field.heatmap.classList.toggle("stale", mapStale);
  els.stale.heatmap.textContent = mapStale ? "heatmap out of date — recalculating…" : "";
}

// ------------------------------------------------------------------ server calls

async function runGradeMap() {
  if (!els.overlayHeatmap.checked || !state.scene) return;
  const key = S.gradeMapKey(state);
  if (key === state.gradeKey) return;
  const f = S.fieldOf(state);
  const nx = 120;
  const ny = Math.max(2, Math.round((nx * f.width) / f.length));
  const m = await api("/api/grade_map", { ...requestParts(state.scene), nx, ny });
  state.gradeMap = m;
  state.gradeKey = key;
  drawHeatmap();
  renderStale();
}

async function runPlan() {
  if (!state || !state.scene) return;
  const v = state.version;
  const changedAt = state.changedAt;
  const parts = requestParts(state.scene);
  const t0 = performance.now();
  let p;
  let serverMs = null;
  const onResponse = (r) => {
    serverMs = serverTimingMs(r.headers.get("Server-Timing"), "plan");
  };
  try {
    p = await api("/api/plan", { ...parts, dynamic: els.dynamic.checked }, { onResponse });
  } catch (e) {
    if (e.network) {
      // the plan shown stays, marked out of date: it is not this scene's
      if (state.planVersion === v) S.invalidatePlan(state);
      serverDown();
      renderPlan();
      return;
    }
    S.planFailed(state, v, e.message);
    showPhysicsError(e);
    renderPlan();
    setStatus(`Calculate: ${e.message}`, "error");
    return;
  }
  serverUp();
  const wasAuto = state.destinationAuto;
  if (!S.acceptPlan(state, p, v)) return;
  if (isPlanCurrent()) physicsPanel.clearErrors(); // the scene's physics was accepted
  if (wasAuto && !state.destinationAuto) els.choosers.destination.value = String(state.destination);
  renderPlan();
  renderScene();
  const now = performance.now();
  stats.plans += 1;
  stats.renderedVersion = v;
  stats.lastPlanRenderedAt = now;
  stats.lastLatency = now - changedAt;
  // every drag move this plan covers (its scene is at least as new) is answered now
  const answered = S.answeredMoves(state, v);
  for (const t of answered) stats.dragLatencies.push(now - t);
  if (answered.length) {
    requestAnimationFrame(() => {
      const painted = performance.now();
      for (const t of answered) stats.dragPaintLatencies.push(painted - t);
    });
  }
  stats.planRoundTrips.push(now - t0);
  if (stats.planRoundTrips.length > 200) stats.planRoundTrips.shift();
  stats.planServerMs = serverMs;
  els.timing.textContent = timingText(serverMs, now - t0);
  els.timing.dataset.serverMs = serverMs === null ? "" : String(serverMs);
  if (els.status.classList.contains("error") && els.status.textContent.startsWith("Calculate")) setStatus("");
  schedulePass();
}

async function ensurePlan() {
  if (isPlanCurrent()) return state.plan;
  schedulePlan();
  await schedulePlan.idle();
  if (!isPlanCurrent()) {
    schedulePlan();
    await schedulePlan.idle();
  }
  return isPlanCurrent() ? state.plan : null;
}

async function runPass() {
  if (!state || !state.scene || state.destination === null) return;
  if (state.dragging) {
    state.passAfterDrag = true;
    return;
  }
  const dest = state.destination;
  const v = state.version;
  const opt = isPlanCurrent() ? S.optionOf(state, dest) : null;
  const body = { ...requestParts(state.scene), receiver: dest };
  if (opt) body.pass_point = opt.pass_point;
  state.explain = await api("/api/pass", body);
  state.explainVersion = v;
  renderRules();
}

function systemChanged(sys) {
  state.system = sys;
  state.systemVersion += 1;
  state.gradeKey = null;
  updateRamp();
  renderSystem();
  S.invalidatePlan(state);
  schedulePlan();
  if (els.overlayHeatmap.checked) scheduleGradeMap();
}

async function chooseSystem(name) {
  els.fisError.textContent = "";
  try {
    systemChanged(await api("/api/system/choose", { name }));
  } catch (e) {
    els.fisError.textContent = e.status === 404 ? `The ${name} system is not installed yet; the current system stays.` : e.message;
    renderSystem();
  }
}

async function uploadFis(file) {
  const text = await file.text();
  const err = els.fisError;
  err.textContent = "";
  delete err.dataset.line;
  try {
    // the upload answers a summary; the panel draws the whole system
    await api(`/api/system/upload?name=${encodeURIComponent(file.name)}`, text, { raw: true });
    systemChanged(await api("/api/system"));
  } catch (e) {
    err.textContent = `${e.message} — the current system stays.`;
    if (e.data && e.data.line !== null && e.data.line !== undefined) err.dataset.line = e.data.line;
  }
}

async function randomPositioning() {
  els.presetError.textContent = "";
  if (!els.preset.value) {
    els.presetError.textContent = "choose a preset field: Random Positioning draws on presets only";
    return;
  }
  const seed = readSeed(els.randomSeed, els.randomSeedError);
  if (seed === null) return;
  const body = { preset: els.preset.value, players: Number(els.players.value) };
  if (seed !== undefined) body.seed = seed;
  try {
    const r = await api("/api/random", body);
    // a new layout keeps the physics chosen (the server's random scenes name none)
    if (state.scene && state.scene.physics) r.scenario.physics = clone(state.scene.physics);
    els.randomSeedUsed.textContent = `seed ${typeof seed === "string" ? seed : r.seed}`;
    els.outcome.textContent = "";
    delete els.outcome.dataset.outcome;
    setStatus("");
    setScene(r.scenario, "random");
  } catch (e) {
    reportError(e);
  }
}

/**
 * Read a seed box; a wrong seed is said beside it (in the error style).
 * @returns {number|string|undefined|null} the seed (undefined: random), null when it is wrong
 */
function readSeed(input, error) {
  try {
    const seed = parseSeed(input.value);
    error.textContent = "";
    input.setAttribute("aria-invalid", "false");
    return seed;
  } catch (e) {
    error.textContent = e.message;
    input.setAttribute("aria-invalid", "true");
    return null;
  }
}

function applyPositionSetting() {
  const updates = positions.read(S.fieldOf(state));
  if (updates === null) return false;
  const next = clone(state.scene);
  for (const [side, id, axis, v] of updates) next[side].find((p) => p.id === id)[axis] = v;
  const moved = updates.map(([side, id]) => ({ side, id }));
  const o = overlapOf(next, model.robot_radius, moved);
  if (o) {
    positions.refuse([o.a, o.b], overlapText(o, model.robot_radius));
    return false;
  }
  positions.done();
  for (const [side, id, axis, v] of updates) S.robot(state, side, id)[axis] = v;
  afterChange(S.noteChange(state, "set", performance.now()), "set");
  return true;
}

// ------------------------------------------------------------------ send (simulate + animate)

const busyControls = () => [els.sendDest, els.sendBest, els.randomPositioning, els.set, els.calculate, els.choosers.possessor];

async function send(which) {
  if (state.animating || !state.scene) return;
  const out = els.outcome;
  let receiver;
  let passPoint;
  const plan = await ensurePlan();
  if (which === "best") {
    if (!plan) {
      out.textContent = "Calculate first: there is no best pass.";
      return;
    }
    receiver = plan.best.receiver;
    passPoint = plan.best.pass_point;
  } else {
    receiver = state.destination;
    if (receiver === null) {
      out.textContent = "Choose a Destination first.";
      return;
    }
    const o = plan ? S.optionOf(state, receiver) : null;
    passPoint = o ? o.pass_point : undefined;
  }
  const seed = readSeed(els.simSeed, els.simSeedError);
  if (seed === null) {
    out.textContent = "";
    delete out.dataset.outcome;
    return;
  }
  const sigma = parseKickSigma(els.kickSigma.value, model.kick_sigma_deg);
  els.kickSigmaError.textContent = sigma.problem;
  els.kickSigma.setAttribute("aria-invalid", sigma.problem ? "true" : "false");
  if (sigma.problem) {
    out.textContent = `${sigma.problem}; nothing was sent.`;
    return;
  }
  const body = { ...requestParts(state.scene), receiver, kick_sigma_deg: sigma.value };
  if (passPoint) body.pass_point = passPoint;
  if (seed !== undefined) body.seed = seed;
  let res;
  try {
    res = await api("/api/simulate", body);
  } catch (e) {
    out.textContent = `send: ${e.message}`;
    showPhysicsError(e);
    if (e.network) serverDown();
    return;
  }
  lastSimulation = res;
  out.textContent = `sending to me ${receiver}…`;
  out.dataset.outcome = "running";
  await animate(res);
  out.textContent = outcomeText(res, sigma);
  out.dataset.outcome = res.outcome;
  out.dataset.seed = String(res.seed);
  const positions = state.anim.positions;
  state.trails = trailsOf(res, positions);
  state.anim = null;
  state.animating = false;
  controls.setBusy(busyControls(), document.body, false);
  const change = S.applySimulation(state, res, performance.now(), positions);
  if (change) afterChange(change, "sim");
  else renderScene();
  syncUndo();
}

/** The Undo pass button: enabled when there is a pass to undo. */
function syncUndo() {
  els.undoPass.disabled = state.animating || !S.canUndoPass(state);
}

function undoPass() {
  if (state.animating) return;
  const change = S.undoPass(state, performance.now());
  if (!change) return;
  els.outcome.textContent = "pass undone: the scene is as it was before the kick.";
  delete els.outcome.dataset.outcome;
  afterChange(change, "undo");
  syncUndo();
}

function animate(res) {
  const speed = Number(els.animSpeed.value) || 1;
  const vp = S.robotSpeed(state);
  const runs = runsOf(res);
  state.animating = true;
  controls.setBusy(busyControls(), document.body, true);
  syncUndo();
  const step = (t) => {
    state.anim = animationAt(res, runs, t, vp);
    state.trails = { start: res.start, ball: state.anim.ball, outcome: "completed", runs: [] };
    renderScene();
  };
  return new Promise((resolve) => {
    const t0 = performance.now();
    const frame = (now) => {
      const t = Math.min(res.time, ((now - t0) / 1000) * speed);
      step(t);
      if (t < res.time) requestAnimationFrame(frame);
      else setTimeout(resolve, 150);
    };
    step(0);
    requestAnimationFrame(frame);
  });
}

// ------------------------------------------------------------------ pointer + keyboard

function setupFieldInput() {
  attachFieldInput(els.field.svg, field, {
    busy: () => state.animating || watching,
    position: (side, id) => {
      const p = S.robot(state, side, id);
      return [p.x, p.y];
    },
    selected: () => state.selected,
    select,
    grab: (side, id) => {
      state.dragging = { side, id };
      state.dragStartedAt = performance.now();
    },
    move: moveRobot,
    release: () => {
      state.dragging = null;
      renderOverlays(); // out of date now shows at once (the drag's grace ends)
      renderPlan();
      if (state.passAfterDrag) {
        state.passAfterDrag = false;
        schedulePass();
      }
      saveSoon(0);
    },
    step: (dir) => {
      const [side, id] = S.neighbour(state, dir);
      select(side, id);
      field.robotElement(side, id).focus();
    },
    activate: (side, id) => {
      if (side === "team" && id !== state.scene.possessor) setDestination(id);
    },
  });
}

// ------------------------------------------------------------------ persistence

let saveTimer = null;
function saveSoon(ms) {
  clearTimeout(saveTimer);
  saveTimer = setTimeout(save, ms);
}

function save() {
  if (!state || !state.scene) return;
  const overlays = { lines: els.overlayLines.checked, disks: els.overlayDisks.checked, heatmap: els.overlayHeatmap.checked };
  writeStored(storage(), { scene: state.scene, destination: state.destination, overlays });
  writeLink(location, history, state.scene);
}

async function validScene(scene) {
  await api("/api/scenario/validate", { scenario: scene });
  return scene;
}

function downloadScene() {
  const blob = new Blob([sceneToJson(state.scene, true)], { type: "application/json" });
  const a = el("a", { href: URL.createObjectURL(blob), download: "scene.json" });
  document.body.appendChild(a);
  a.click();
  setTimeout(() => {
    URL.revokeObjectURL(a.href);
    a.remove();
  }, 1000);
}

async function uploadScene(file) {
  const err = els.sceneError;
  err.textContent = "";
  let scene;
  try {
    scene = sceneFromJson(await file.text());
  } catch (e) {
    err.textContent = `${file.name}: ${e.message}; the scene is unchanged.`;
    return;
  }
  try {
    await validScene(scene);
  } catch (e) {
    err.textContent = `${file.name}: ${e.message}; the scene is unchanged.`;
    return;
  }
  setScene(scene, "upload");
}

// ------------------------------------------------------------------ wiring

function wire() {
  els.preset.addEventListener("change", () => {
    els.presetError.textContent = "";
    controls.renderPlayersChoice(els.players, model, els.preset.value || model.default_preset, false);
  });
  els.randomPositioning.addEventListener("click", randomPositioning);
  els.choosers.possessor.addEventListener("change", (ev) => {
    afterChange(S.setPossessor(state, Number(ev.target.value), performance.now()), "possessor");
  });
  els.choosers.destination.addEventListener("change", (ev) => setDestination(Number(ev.target.value)));
  els.calculate.addEventListener("click", () => {
    S.invalidatePlan(state);
    schedulePlan();
  });
  els.live.addEventListener("change", () => {
    if (els.live.checked) schedulePlan();
    renderStale();
  });
  els.dynamic.addEventListener("change", () => {
    S.invalidatePlan(state);
    schedulePlan();
  });
  els.physics.addEventListener("change", choosePhysics);
  els.physicsParams.defaults.addEventListener("click", physicsDefaults);
  els.speeds.ball.addEventListener("change", editSpeeds);
  els.speeds.robot.addEventListener("change", editSpeeds);
  els.sendDest.addEventListener("click", () => send("dest"));
  els.sendBest.addEventListener("click", () => send("best"));
  els.undoPass.addEventListener("click", undoPass);
  els.set.addEventListener("click", applyPositionSetting);
  els.choosers.sliderPlayer.addEventListener("change", (ev) => {
    const [label, id] = ev.target.value.split("-");
    select(S.SIDE_OF_LABEL[label], Number(id));
  });
  for (const [axis, slider] of [
    ["x", els.choosers.sliderX],
    ["y", els.choosers.sliderY],
  ]) {
    slider.addEventListener("input", (ev) => {
      const sel = state.selected;
      if (!sel || state.animating) return;
      const p = S.robot(state, sel.side, sel.id);
      const v = Number(ev.target.value);
      moveRobot(sel.side, sel.id, axis === "x" ? v : p.x, axis === "y" ? v : p.y, "slider");
    });
  }
  for (const box of [els.overlayLines, els.overlayDisks]) {
    box.addEventListener("change", () => {
      renderOverlays();
      saveSoon(50);
    });
  }
  els.overlayHeatmap.addEventListener("change", () => {
    if (els.overlayHeatmap.checked) scheduleGradeMap();
    drawHeatmap();
    renderStale();
    saveSoon(50);
  });
  els.onlyFiring.addEventListener("change", renderRules);
  els.passTable.tBodies[0].addEventListener("click", (ev) => {
    const tr = ev.target.closest("tr");
    if (tr && tr.dataset.receiver) setDestination(Number(tr.dataset.receiver));
  });
  // keyboard: a focused row (tabindex 0) becomes the Destination with Enter or Space
  els.passTable.tBodies[0].addEventListener("keydown", (ev) => {
    if (ev.key !== "Enter" && ev.key !== " ") return;
    const tr = ev.target.closest("tr");
    if (!tr || !tr.dataset.receiver) return;
    ev.preventDefault();
    const receiver = Number(tr.dataset.receiver);
    setDestination(receiver);
    const again = els.passTable.tBodies[0].querySelector(`tr[data-receiver="${receiver}"]`);
    if (again) again.focus();
  });
  els.system.choice.addEventListener("change", (ev) => {
    const v = ev.target.value;
    if (isBuiltIn(els.system.choice, v)) chooseSystem(v);
  });
  els.fisUpload.addEventListener("change", async (ev) => {
    const f = ev.target.files[0];
    if (f) await uploadFis(f);
    ev.target.value = "";
  });
  els.sceneDownload.addEventListener("click", downloadScene);
  els.sceneUpload.addEventListener("change", async (ev) => {
    const f = ev.target.files[0];
    if (f) await uploadScene(f);
    ev.target.value = "";
  });
  window.addEventListener("pagehide", save);
  setupFieldInput();
}

// ------------------------------------------------------------------ start

async function start() {
  let system = null;
  try {
    const sys = api("/api/system").catch((e) => {
      reportError(e);
      return null;
    });
    const phys = api("/api/physics");
    model = await loadModel(api);
    physicsInfo = await phys;
    system = await sys;
  } catch (e) {
    reportError(e);
    setStatus(`The page cannot start: ${e.message}`, "error");
    return;
  }
  state = S.createState(model);
  state.system = system;
  field = createField(els.field, { robotRadius: model.robot_radius });
  positions = controls.createPositionSetting(els.position, applyPositionSetting);
  physicsPanel = createPhysicsPanel(els.physicsParams, physicsInfo, editParameter);
  controls.renderPresetChoice(els.preset, model);
  controls.renderPlayersChoice(els.players, model, els.preset.value);
  els.kickSigma.value = String(model.kick_sigma_deg);
  updateRamp();
  renderSystem();
  wire();

  const saved = restored(readStored(storage()), location.hash);
  if (saved.overlays) {
    els.overlayLines.checked = !!saved.overlays.lines;
    els.overlayDisks.checked = !!saved.overlays.disks;
    els.overlayHeatmap.checked = !!saved.overlays.heatmap;
  }
  const notices = [];
  if (saved.linkError) notices.push(`${saved.linkError[0].toUpperCase()}${saved.linkError.slice(1)}; ${saved.scene ? "the saved scene was used" : "a new one was drawn"}.`);
  let scene = null;
  if (saved.scene) {
    try {
      scene = await validScene(saved.scene);
    } catch (e) {
      scene = null;
      if (parameterOfError(e.data && e.data.field) !== null) {
        // only its physics was wrong (a parameter left invalid): the layout stays, the paper's physics
        const { physics: _, ...layout } = saved.scene;
        try {
          scene = await validScene(layout);
          notices.push(`The saved physics parameters were not valid (${e.message}); the paper's physics is used.`);
        } catch {
          scene = null;
        }
      }
      if (!scene) notices.push(`The saved scene was not valid (${e.message}); a new one was drawn.`);
    }
  }
  if (scene) setScene(scene, "restore", saved.destination);
  else await randomPositioning();
  if (notices.length) setStatus(notices.join(" "), "error");
  games = createGames(els.games, { api, ramp: () => ramp, show: showFrame, edit: editFrame, watching: setWatching });
  await games.start();
  document.body.dataset.ready = "1";
}

window.fuzzypassPage = {
  scene: () => (state && state.scene ? clone(state.scene) : null),
  link: () => (state && state.scene ? encodeSceneLink(state.scene) : null),
  plan: () => (state && state.plan ? clone(state.plan) : null),
  planCurrent: isPlanCurrent,
  simulation: () => (lastSimulation ? clone(lastSimulation) : null),
  destination: () => (state ? state.destination : null),
  version: () => (state ? state.version : 0),
  stats,
  games: () => (games ? games.view() : null),
  idle: async () => {
    await schedulePlan.idle();
    await schedulePass.idle();
    await scheduleGradeMap.idle();
  },
};

start();
