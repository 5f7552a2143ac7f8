/* Sending the ball: "send to DEST" (a flat pass) and "send to best DEST" (the plan's best action:
 * a pass, a shot or a chip; POST /api/simulate), the kick options (seed, kick error, animation
 * speed), the kick played on the field (a chip in the air: its shadow on the ground and the ball
 * growing with its height, dashed while above the robots), its outcome line, and Undo pass.
 */

import { actionKind } from "./actions.js";
import { api } from "./api.js";
import { readSeed, setBusy } from "./controls.js";
import { svg } from "./dom.js";
import { requestParts } from "./physics.js";
import { parseKickSigma } from "./scene.js";
import { animationAt, outcomeText, runsOf, sendingText, simulateBody, trailsOf } from "./simulation.js";
import * as S from "./state.js";

/** The outcome line stays this long (ms) on the last frame of a pass before the scene follows. */
const LAST_FRAME_MS = 150;

/** How much bigger the chipped ball is drawn per metre of height (at 0.5 m: 2.5 times). */
const GROWTH_PER_M = 3;

/**
 * What to send: the plan's best action (a pass, or a shot or chip that grades above every pass),
 * or the pass to the Destination (its pass point when the plan has it).
 * @param {"best"|"dest"} which
 * @param {object|null} plan the current plan (null: none)
 * @param {object} state
 * @returns {{receiver: number, passPoint: number[]|undefined}|{action: string, receiver: number|null, passPoint: number[], kickSpeed?: number}|{problem: string}}
 */
export function passToSend(which, plan, state) {
  if (which === "best") {
    if (!plan) return { problem: "Calculate first: there is no best pass." };
    const top = plan.bestAction || plan.best;
    const kind = actionKind(top);
    if (kind === "shot") return { action: "shot", receiver: null, passPoint: top.pass_point };
    if (kind === "chip") return { action: "chip", receiver: top.receiver, passPoint: top.pass_point, kickSpeed: top.kick_speed };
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
  const body = simulateBody(pass, requestParts(state.scene), kick);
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
  out.textContent = sendingText(pass);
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
    drawFlight(els.field.ball, state.anim.height, res.low_height);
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

/**
 * A chip in the air, drawn over the ball the field drew at its ground point: the ball grows with
 * its height and is dashed while above the robots (`low`: the height they reach), and a dark
 * shadow marks its ground point. Nothing for a ball on the ground.
 * @param {SVGGElement} layer the field's ball layer
 * @param {number|undefined} height the ball's height, m
 * @param {number|undefined} low the robots' height, m
 */
function drawFlight(layer, height, low) {
  const ball = layer.querySelector("#ball");
  if (!ball || !(height > 0)) return;
  const r = Number(ball.getAttribute("r"));
  ball.setAttribute("r", String(r * (1 + GROWTH_PER_M * height)));
  ball.setAttribute("fill-opacity", "0.75");
  ball.dataset.height = String(height);
  if (height > (low || 0)) {
    ball.setAttribute("stroke-dasharray", String(r * 0.6));
    ball.classList.add("ball-high");
  }
  const at = { cx: ball.getAttribute("cx"), cy: ball.getAttribute("cy"), r: r * 0.6 };
  svg("circle", { ...at, fill: "#000", "fill-opacity": "0.45", class: "ball-shadow", "data-testid": "ball-shadow" }, layer);
}
