/* The ball and robot speed boxes: the scene's speeds (m/s); an edit changes them and the plan
 * follows, a wrong value is said beside its box.
 */

import { parseSpeeds } from "./scene.js";
import * as S from "./state.js";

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
    /** The boxes show the scene's speeds (their errors go). */
    sync() {
      const sp = page.state.scene.speeds || page.model.speeds;
      b.ball.value = String(sp.ball);
      b.robot.value = String(sp.robot);
      for (const [box, err] of boxes) {
        err.textContent = "";
        box.setAttribute("aria-invalid", "false");
      }
    },
  };
}
