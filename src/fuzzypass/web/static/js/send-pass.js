/* Sending a pass: "send to DEST" and "send to best DEST" (POST /api/simulate), the kick options
 * (seed, kick error, animation speed), the pass played on the field, its outcome line, and Undo pass.
 */

import { api } from "./api.js";
import { readSeed, setBusy } from "./controls.js";
import { requestParts } from "./physics.js";
import { parseKickSigma } from "./scene.js";
import { animationAt, outcomeText, runsOf, trailsOf } from "./simulation.js";
import * as S from "./state.js";

/** The outcome line stays this long (ms) on the last frame of a pass before the scene follows. */
const LAST_FRAME_MS = 150;

/**
 * The pass to send: the best pass, or the one to the Destination (its pass point when the plan has it).
 * @param {"best"|"dest"} which
 * @param {object|null} plan the current plan (null: none)
 * @param {object} state
 * @returns {{receiver: number, passPoint: number[]|undefined}|{problem: string}}
 */
export function passToSend(which, plan, state) {
  if (which === "best") {
    if (!plan) return { problem: "Calculate first: there is no best pass." };
    return { receiver: plan.best.receiver, passPoint: plan.best.pass_point };
  }
  const receiver = state.destination;
  if (receiver === null) return { problem: "Choose a Destination first." };
  const o = plan ? S.optionOf(state, receiver) : null;
  return { receiver, passPoint: o ? o.pass_point : undefined };
}

/**
 * The send buttons, the kick options and Undo pass.
 * @param {object} page the page (main.js): `els.send`, `els.outcome`, `state`, `model`, `lastSimulation` (set here)
 * @param {object} parts the page's parts: `calculate`, `editor`, `view`, `status`, `physics`
 * @returns {{syncUndo: () => void}}
 */
export function createSendPass(page, parts) {
  const els = page.els.send;
  const sender = { page, parts };
  els.kickSigma.value = String(page.model.kick_sigma_deg);
  els.dest.addEventListener("click", () => send(sender, "dest"));
  els.best.addEventListener("click", () => send(sender, "best"));
  els.undo.addEventListener("click", () => undoPass(sender));
  return { syncUndo: () => syncUndo(page) };
}

/** The controls disabled while a pass runs. */
function busyControls(els) {
  return [els.send.dest, els.send.best, els.random.button, els.position.set, els.calculate.button, els.possessor.possessor];
}

/** The Undo pass button: enabled when there is a pass to undo. */
function syncUndo(page) {
  page.els.send.undo.disabled = page.state.animating || !S.canUndoPass(page.state);
}

function undoPass({ page, parts }) {
  const { state, els } = page;
  if (state.animating) return;
  const change = S.undoPass(state, performance.now());
  if (!change) return;
  els.outcome.textContent = "pass undone: the scene is as it was before the kick.";
  delete els.outcome.dataset.outcome;
  parts.editor.afterChange(change, "undo");
  syncUndo(page);
}

/** The kick's seed and error from their boxes (said beside them when wrong), or null (nothing is sent). */
function kickOptions(page) {
  const { els, model } = page;
  const out = els.outcome;
  const seed = readSeed(els.send.simSeed, els.send.simSeedError);
  if (seed === null) {
    out.textContent = "";
    delete out.dataset.outcome;
    return null;
  }
  const sigma = parseKickSigma(els.send.kickSigma.value, model.kick_sigma_deg);
  els.send.kickSigmaError.textContent = sigma.problem;
  els.send.kickSigma.setAttribute("aria-invalid", sigma.problem ? "true" : "false");
  if (sigma.problem) {
    out.textContent = `${sigma.problem}; nothing was sent.`;
    return null;
  }
  return { seed, sigma };
}

async function send(sender, which) {
  const { page, parts } = sender;
  const { state, els } = page;
  if (state.animating || !state.scene) return;
  const out = els.outcome;
  const pass = passToSend(which, await parts.calculate.ensurePlan(), state);
  if (pass.problem) {
    out.textContent = pass.problem;
    return;
  }
  const kick = kickOptions(page);
  if (!kick) return;
  const body = { ...requestParts(state.scene), receiver: pass.receiver, kick_sigma_deg: kick.sigma.value };
  if (pass.passPoint) body.pass_point = pass.passPoint;
  if (kick.seed !== undefined) body.seed = kick.seed;
  let res;
  try {
    res = await api("/api/simulate", body);
  } catch (e) {
    out.textContent = `send: ${e.message}`;
    parts.physics.showError(e);
    if (e.network) parts.status.down();
    return;
  }
  page.lastSimulation = res;
  out.textContent = `sending to me ${pass.receiver}…`;
  out.dataset.outcome = "running";
  await animate(sender, res);
  out.textContent = outcomeText(res, kick.sigma);
  out.dataset.outcome = res.outcome;
  out.dataset.seed = String(res.seed);
  passDone(sender, res);
}

/** The pass has been played: the trails stay, and a completed pass moves the scene on (undoable). */
function passDone({ page, parts }, res) {
  const { state } = page;
  const positions = state.anim.positions;
  state.trails = trailsOf(res, positions);
  state.anim = null;
  state.animating = false;
  setBusy(busyControls(page.els), document.body, false);
  const change = S.applySimulation(state, res, performance.now(), positions);
  if (change) parts.editor.afterChange(change, "sim");
  else parts.view.scene();
  syncUndo(page);
}

/** Play the pass on the field at the animation speed; resolves a moment after its last frame. */
function animate({ page, parts }, res) {
  const { state, els } = page;
  const speed = Number(els.send.animSpeed.value) || 1;
  const vp = S.robotSpeed(state);
  const runs = runsOf(res);
  state.animating = true;
  setBusy(busyControls(els), document.body, true);
  syncUndo(page);
  const step = (t) => {
    state.anim = animationAt(res, runs, t, vp);
    state.trails = { start: res.start, ball: state.anim.ball, outcome: "completed", runs: [] };
    parts.view.scene();
  };
  return new Promise((resolve) => {
    const t0 = performance.now();
    const frame = (now) => {
      const t = Math.min(res.time, ((now - t0) / 1000) * speed);
      step(t);
      if (t < res.time) requestAnimationFrame(frame);
      else setTimeout(resolve, LAST_FRAME_MS);
    };
    step(0);
    requestAnimationFrame(frame);
  });
}
