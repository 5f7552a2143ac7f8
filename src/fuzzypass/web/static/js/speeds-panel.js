/* The ball and robot speed boxes: the scene's speeds (m/s) under the paper's physics; an edit
 * changes them and the plan follows, a wrong value is said beside its box. Under realistic
 * physics they do not apply (the kick is chosen for each pass, the robots move by the physics
 * parameters): the boxes are hidden and a note says where those speeds are.
 */

import { el } from "./dom.js";
import { getPath, physicsModel } from "./physics.js";
import { tick } from "./format.js";
import { parseSpeeds } from "./scene.js";
import * as S from "./state.js";

/**
 * The note shown instead of the paper's speed boxes under realistic physics.
 * @param {object|null|undefined} physics the scene's "physics" object
 * @returns {string}
 */
export function realisticSpeedsNote(physics) {
  const v = getPath(physics, "robot.v_max");
  const top = Number.isFinite(v) ? ` (robot top speed ${tick(v)} m/s)` : "";
  return `Under realistic physics the paper's ball and robot speeds do not apply: the kick speed is chosen for each pass (Best Pass shows it) and the robots move by the physics parameters${top}.`;
}

/**
 * The speed boxes.
 * @param {object} page the page (main.js): `els.speeds` (`{ball, robot, ballError, robotError}`), `state`, `model`
 * @param {object} parts the page's parts: `editor` (the scene's changes)
 * @returns {{sync: () => void}}
 */
export function createSpeedsPanel(page, parts) {
  const b = page.els.speeds;
  const boxes = [
    [b.ball, b.ballError],
    [b.robot, b.robotError],
  ];
  const row = b.ball.closest(".speeds");
  const note = el("p", { id: "speeds-note", "data-testid": "speeds-note", class: "muted small speeds-note", hidden: "" });
  row.after(note);

  /** An edit: the scene's speeds change (and the plan follows), or the problem is said beside its box. */
  function edit() {
    const r = parseSpeeds(b.ball.value, b.robot.value);
    b.ballError.textContent = r.problems.ball;
    b.robotError.textContent = r.problems.robot;
    b.ball.setAttribute("aria-invalid", r.problems.ball ? "true" : "false");
    b.robot.setAttribute("aria-invalid", r.problems.robot ? "true" : "false");
    if (!r.value) return;
    const { state } = page;
    const sp = state.scene.speeds || {};
    if (sp.ball === r.value.ball && sp.robot === r.value.robot) return;
    state.scene.speeds = { ball: r.value.ball, robot: r.value.robot };
    parts.editor.afterChange(S.noteChange(state, "speeds", performance.now()), "speeds");
  }
  b.ball.addEventListener("change", edit);
  b.robot.addEventListener("change", edit);

  return {
    /** The boxes show the scene's speeds (their errors go); under realistic physics the note instead. */
    sync() {
      const { scene } = page.state;
      const sp = scene.speeds || page.model.speeds;
      b.ball.value = String(sp.ball);
      b.robot.value = String(sp.robot);
      for (const [box, err] of boxes) {
        err.textContent = "";
        box.setAttribute("aria-invalid", "false");
      }
      const realistic = physicsModel(scene) === "realistic";
      row.hidden = realistic;
      note.hidden = !realistic;
      note.textContent = realistic ? realisticSpeedsNote(scene.physics) : "";
    },
  };
}
