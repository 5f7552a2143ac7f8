/* fuzzypass simulation page: the wiring. Plain ES modules, no build step, no network
 * beyond this server.
 *
 * The pass model (GET /api/model) is loaded once, before anything else; the table columns,
 * labels, colour ramp, presets and defaults come from it. The scene is the scenario JSON of
 * pass-model.md; every change goes through a state transition (state.js) and then the scene's
 * changes (scene-changes.js), which redraw, re-plan and save.
 *
 * Here the page's parts are created and connected, nothing else. `page` holds what they share
 * (the elements, the model, the state, the grade's colour ramp, whether a game is watched);
 * `parts` holds every part by name, each panel in the module named after it (random-positioning.js,
 * possessor-panel.js, physics-panel.js, position-setting.js, rule-viewer.js, system-panel.js, ...).
 * window.fuzzypassPage exposes the scene and timing figures (used by the tests).
 */

import { api } from "./api.js";
import { createCalculate } from "./calculate.js";
import { lookUpElements } from "./elements.js";
import { createField } from "./field.js";
import { attachFieldInput } from "./field-input.js";
import { createGames } from "./games-view.js";
import { createKeyPanel } from "./key.js";
import { loadModel, refusalText } from "./model.js";
import { createPageMode } from "./page-mode.js";
import { createOverlaysPanel } from "./overlays-panel.js";
import { createPhysicsPanel } from "./physics-panel.js";
import { wireRows } from "./plan-table.js";
import { createPositionPanel } from "./position-setting.js";
import { createPossessorPanel } from "./possessor-panel.js";
import { createRandomPositioning } from "./random-positioning.js";
import { createRuleViewerPanel } from "./rule-viewer.js";
import { clone, encodeSceneLink } from "./scene.js";
import { createSceneChanges } from "./scene-changes.js";
import { createScenePanel } from "./scene-panel.js";
import { createSceneView } from "./scene-view.js";
import { createSendPass } from "./send-pass.js";
import { createSlidersPanel } from "./sliders-panel.js";
import { createSpeedsPanel } from "./speeds-panel.js";
import { createStaleMarks } from "./stale-marks.js";
import * as S from "./state.js";
import { createStats } from "./stats.js";
import { createStatusLine } from "./status-line.js";
import { createSystemPanel } from "./system-panel.js";
import { createWatching } from "./watching.js";

/** What the parts share. */
const page = {
  els: lookUpElements(document),
  stats: createStats(),
  model: null, // GET /api/model
  physicsInfo: null, // GET /api/physics: the default physics objects and the panel's parameters
  state: null, // state.js
  ramp: null, // the grade's colour ramp for the current system
  watching: false, // a game's frame is on the field (not the editable scene)
  game: { mode: null, name: null, team: null }, // what the Games bar watches (games-view.js)
  lastSimulation: null, // the body of the last /api/simulate (for the tests)
};
/** The page's parts by name; each finds the others here when it needs them. */
const parts = {};
parts.status = createStatusLine(page, parts);

/** The model, the physics and the session's system; false when the page cannot start. */
async function load() {
  let system = null;
  try {
    const sys = api("/api/system").catch((e) => {
      parts.status.report(e);
      return null;
    });
    const phys = api("/api/physics");
    page.model = await loadModel(api);
    page.physicsInfo = await phys;
    system = await sys;
  } catch (e) {
    parts.status.report(e);
    parts.status.set(`The page cannot start: ${e.message}`, "error");
    return false;
  }
  page.state = S.createState(page.model);
  page.state.system = system;
  return true;
}

/** Every part of the page, in the page's order (each panel draws its own controls). */
function createParts() {
  parts.mode = createPageMode(page, parts);
  parts.field = createField(page.els.field, { robotRadius: page.model.robot_radius, refusalText: (code) => refusalText(page.model, code) });
  parts.stale = createStaleMarks(page, parts);
  parts.view = createSceneView(page, parts);
  parts.watching = createWatching(page, parts);
  parts.editor = createSceneChanges(page, parts);
  parts.overlays = createOverlaysPanel(page, parts);
  parts.sliders = createSlidersPanel(page, parts);
  parts.random = createRandomPositioning(page, parts);
  parts.possessor = createPossessorPanel(page, parts);
  parts.calculate = createCalculate(page, parts);
  parts.physics = createPhysicsPanel(page, parts);
  parts.send = createSendPass(page, parts);
  parts.speeds = createSpeedsPanel(page, parts);
  parts.positions = createPositionPanel(page, parts);
  parts.rules = createRuleViewerPanel(page, parts);
  parts.system = createSystemPanel(page, parts);
  parts.scene = createScenePanel(page, parts);
  parts.key = createKeyPanel(page);
}

/** The connections that are not one part asking another: the field's input, the table's rows, the games. */
function connect() {
  attachFieldInput(page.els.field.svg, parts.field, parts.editor.fieldActions());
  wireRows(page.els.passTable, (receiver) => parts.editor.setDestination(receiver));
}

function watchGames() {
  const { show, edit, set } = parts.watching;
  const changed = (game) => {
    page.game = game;
    parts.mode.refresh();
  };
  parts.games = createGames(page.els.games, { api, ramp: () => page.ramp, show, edit, watching: set, changed });
  return parts.games.start();
}

async function start() {
  if (!(await load())) return;
  createParts();
  parts.system.updateRamp();
  parts.system.render();
  connect();
  await parts.scene.restore();
  await watchGames();
  document.body.dataset.ready = "1";
}

window.fuzzypassPage = {
  scene: () => (page.state && page.state.scene ? clone(page.state.scene) : null),
  link: () => (page.state && page.state.scene ? encodeSceneLink(page.state.scene) : null),
  plan: () => (page.state && page.state.plan ? clone(page.state.plan) : null),
  planCurrent: () => !!page.state && S.planCurrent(page.state),
  simulation: () => (page.lastSimulation ? clone(page.lastSimulation) : null),
  destination: () => (page.state ? page.state.destination : null),
  version: () => (page.state ? page.state.version : 0),
  stats: page.stats,
  games: () => (parts.games ? parts.games.view() : null),
  mode: () => (parts.mode ? parts.mode.mode() : null),
  idle: async () => {
    if (!parts.calculate) return;
    await parts.calculate.idlePlan();
    await parts.rules.idle();
    await parts.calculate.idleGradeMap();
  },
};

start();
