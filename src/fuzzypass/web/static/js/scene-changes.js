/* Changes of the editable scene. Every change goes through a state transition (state.js) and
 * then `afterChange`, which redraws, re-plans (at most one /api/plan in flight, always the latest
 * scene) and saves; a drag's moves are drawn once per animation frame.
 */

import { clone, overlapOf, overlapText } from "./scene.js";
import * as S from "./state.js";
import { timed } from "./stats.js";

/**
 * The scene's changes.
 * @param {object} page the page (main.js): `els`, `state`, `model`, `stats`, `watching`
 * @param {object} parts the page's parts (every panel that shows the scene, the plan, the saver)
 * @returns {object} `{afterChange, moveRobot, setScene, rebuild, select, setDestination, controls, fieldActions}`
 */
export function createSceneChanges(page, parts) {
  const drag = { frame: 0 }; // the animation frame that draws the drag's last moves
  const ed = { page, parts, drag };
  ed.controls = timed(page.stats, "syncControls", (source) => {
    if (page.watching) return;
    parts.possessor.sync();
    parts.sliders.sync(source);
    parts.positions.sync(page.state);
  });
  return {
    afterChange: (change, source) => afterChange(ed, change, source),
    moveRobot: (side, id, x, y, source, stamp) => moveRobot(ed, side, id, x, y, source, stamp),
    setScene: (scene, source, destination) => setScene(ed, scene, source, destination),
    rebuild: () => rebuild(ed),
    select: (side, id) => select(ed, side, id),
    setDestination: (id) => setDestination(ed, id),
    controls: ed.controls,
    fieldActions: () => fieldActions(ed),
  };
}

/** Redraw, re-plan and save after a state transition of the scene. */
function afterChange(ed, change, source) {
  const { page, parts } = ed;
  const { els, state } = page;
  if (page.watching) parts.games.interrupt(); // an edit while a game is shown: the game stops, the edit stands
  if (source === "drag" && !change.structureChanged) {
    afterDragMove(ed);
    return;
  }
  if (change.structureChanged) rebuild(ed);
  if (source !== "speeds") parts.speeds.sync();
  if (source !== "physics") parts.physics.syncChooser();
  parts.key.render();
  parts.view.scene();
  ed.controls(source);
  if (els.calculate.live.checked || source === "calculate") parts.calculate.plan();
  else parts.view.plan(); // the old plan stays, marked out of date, its DEST badge on the Destination
  if (els.overlays.heatmap.checked) parts.calculate.gradeMap();
  if (!state.explain) parts.rules.render(); // a new scene: the old one's pass leaves the Rule Viewer
  parts.stale.render();
  parts.scene.saveSoon(source === "drag" ? 400 : 50);
}

/**
 * A drag move: the plan request leaves first, the drawing follows once per frame (several moves
 * within a frame are drawn once), so the page's own work does not delay the newest plan.
 */
function afterDragMove(ed) {
  const { page, parts, drag } = ed;
  const live = page.els.calculate.live;
  if (live.checked) parts.calculate.plan();
  if (page.els.overlays.heatmap.checked) parts.calculate.gradeMap();
  parts.scene.saveSoon(400);
  if (drag.frame) return;
  drag.frame = requestAnimationFrame(() => {
    drag.frame = 0;
    parts.view.scene();
    ed.controls("drag");
    if (!live.checked) parts.view.plan();
    parts.stale.render();
  });
}

function moveRobot(ed, side, id, x, y, source, stamp = null) {
  const { page, parts } = ed;
  const { state, model } = page;
  const next = clone(state.scene);
  const q = next[side].find((p) => p.id === id);
  if (!q) return;
  [q.x, q.y] = S.clampToField(S.fieldOf(state), x, y);
  const o = overlapOf(next, model.robot_radius, [{ side, id }]);
  if (o) {
    // refused: the robot stays where it was (a drag goes on from there once it is clear)
    parts.status.refuse(`${S.LABEL[side]} ${id} not moved: ${overlapText(o, model.robot_radius)}.`);
    return;
  }
  parts.status.accept();
  const change = S.moveRobot(state, side, id, x, y, source, performance.now());
  if (!change) return;
  afterChange(ed, change, source);
  // a drag's latency counts from the event's own time stamp (when the browser got the move)
  if (source === "drag") S.recordDragMove(state, stamp);
}

/** Install a new scene (random, upload, saved, a game's frame). */
function setScene(ed, scene, source, destination = null) {
  const { page, parts } = ed;
  const change = S.installScene(page.state, scene, { source, now: performance.now(), destination });
  parts.random.showScene(source);
  afterChange(ed, change, source);
  parts.send.syncUndo();
}

/** New robots or a new field: the pitch, the robots and every chooser that lists players. */
function rebuild(ed) {
  const { page, parts } = ed;
  const dims = S.fieldOf(page.state);
  parts.field.drawPitch(dims);
  parts.field.rebuildRobots(page.state.scene);
  parts.positions.rebuild(page.state);
  parts.possessor.rebuild();
  parts.sliders.rebuild(dims);
}

function select(ed, side, id) {
  S.selectRobot(ed.page.state, side, id);
  ed.parts.sliders.sync("select");
  ed.parts.view.scene();
}

function setDestination(ed, id) {
  const { page, parts } = ed;
  S.chooseDestination(page.state, id);
  parts.possessor.showDestination();
  parts.view.plan();
  parts.view.scene();
  parts.stale.render();
  parts.rules.schedule();
  parts.scene.saveSoon(50);
}

/** What the field's pointer and keyboard do (field-input.js): drag, select, move, the Destination. */
function fieldActions(ed) {
  const { page, parts } = ed;
  const state = () => page.state;
  return {
    busy: () => state().animating || page.watching,
    position: (side, id) => {
      const p = S.robot(state(), side, id);
      return [p.x, p.y];
    },
    selected: () => state().selected,
    select: (side, id) => select(ed, side, id),
    grab: (side, id) => {
      state().dragging = { side, id };
      state().dragStartedAt = performance.now();
    },
    move: (side, id, x, y, source, stamp) => moveRobot(ed, side, id, x, y, source, stamp),
    release: () => {
      state().dragging = null;
      parts.view.overlays(); // out of date now shows at once (the drag's grace ends)
      parts.view.plan();
      if (state().passAfterDrag) {
        state().passAfterDrag = false;
        parts.rules.schedule();
      }
      parts.scene.saveSoon(0);
    },
    step: (dir) => {
      const [side, id] = S.neighbour(state(), dir);
      select(ed, side, id);
      parts.field.robotElement(side, id).focus();
    },
    activate: (side, id) => {
      if (side === "team" && id !== state().scene.possessor) setDestination(ed, id);
    },
  };
}
