/* Sending the ball: "send to DEST" (a flat pass) and "send to best DEST" (the plan's best action:
 * a pass, a shot or a chip; POST /api/simulate), the kick options (seed, kick error, animation
 * speed), the kick played on the field (a chip in the air: its shadow on the ground and the ball
 * growing with its height, dashed while above the robots), its outcome line, and Undo pass.
 * The kick options are checked as they lose the focus (and again as a wrong one is mended); a
 * scene the server refuses is not sent, and the line says what to fix. After a pass the focus
 * goes back to the button that sent it (it is disabled while the ball runs).
 */

import { actionKind } from "./actions.js";
import { NOT_ANSWERING, api } from "./api.js";
import { checkOnBlur, readSeed, setBusy } from "./controls.js";
import { svg } from "./dom.js";
import { parameterLabel, requestParts } from "./physics.js";
import { parseKickSigma } from "./scene.js";
import { animationAt, outcomeText, runsOf, sendingText, simulateBody, trailsOf } from "./simulation.js";
import { fixText, sceneRefused } from "./stale-marks.js";
import * as S from "./state.js";

/** The outcome line stays this long (ms) on the last frame of a pass before the scene follows. */
const LAST_FRAME_MS = 150;

/** How much bigger the chipped ball is drawn per metre of height (at 0.5 m: 2.5 times). */
const GROWTH_PER_M = 3;

/** The outcome line when a send found the server not answering (`data-outcome` "offline"). */
export const NOT_SENT_OFFLINE = `nothing was sent — ${NOT_ANSWERING}.`;

/**
 * What to send: the plan's best action (a pass, or a shot or chip that grades above every pass),
 * or the pass to the Destination (its pass point when the plan has it). Without a plan because
 * the server does not answer (`state.offline`), "best" says so (`offline: true`), not "Calculate first".
 * @param {"best"|"dest"} which
 * @param {object|null} plan the current plan (null: none)
 * @param {object} state
 * @returns {{receiver: number, passPoint: number[]|undefined}|{action: string, receiver: number|null, passPoint: number[], kickSpeed?: number}|{problem: string, offline?: boolean}}
 * @example
 * passToSend("best", null, { offline: true }); // { problem: NOT_SENT_OFFLINE, offline: true }
 * passToSend("best", null, { offline: false }); // { problem: "Calculate first: there is no best pass." }
 */
export function passToSend(which, plan, state) {
  if (which === "best") {
    if (!plan && state.offline) return { problem: NOT_SENT_OFFLINE, offline: true };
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
  checkOnBlur(els.kickSigma, () => kickChecked(page, checkSigma(page) !== null));
  checkOnBlur(els.simSeed, () => kickChecked(page, readSeed(els.simSeed, els.simSeedError) !== null));
  return { syncUndo: () => syncUndo(page) };
}

/** The kick error σ box checked: its value, or null (the problem said beside it). */
function checkSigma(page) {
  const { els, model } = page;
  const sigma = parseKickSigma(els.send.kickSigma.value, model.kick_sigma_deg);
  els.send.kickSigmaError.textContent = sigma.problem;
  els.send.kickSigma.setAttribute("aria-invalid", sigma.problem ? "true" : "false");
  return sigma.problem ? null : sigma;
}

/** A kick option checked on its own: once both are right, the line's "nothing was sent" for them goes. */
function kickChecked(page, ok) {
  const out = page.els.outcome;
  const send = page.els.send;
  const bothOk = ok && send.kickSigma.getAttribute("aria-invalid") !== "true" && send.simSeed.getAttribute("aria-invalid") !== "true";
  if (bothOk && out.dataset.outcome === "refused-kick") say(out, "", undefined);
}

/**
 * Say a line on the outcome line.
 * @param {HTMLElement} out
 * @param {string} text
 * @param {string|undefined} outcome its `data-outcome` (none: removed)
 * @param {number} [version] the scene it speaks of (it goes once the scene changes: stale-marks.js)
 */
function say(out, text, outcome, version) {
  out.textContent = text;
  if (outcome === undefined) delete out.dataset.outcome;
  else out.dataset.outcome = outcome;
  if (version === undefined) delete out.dataset.version;
  else out.dataset.version = String(version);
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
  say(els.outcome, "pass undone: the scene is as it was before the kick.", undefined);
  parts.editor.afterChange(change, "undo");
  els.outcome.dataset.version = String(state.version);
  syncUndo(page);
}

/** The kick's seed and error from their boxes (said beside them when wrong), or null (nothing is sent). */
function kickOptions(page) {
  const { els } = page;
  const seed = readSeed(els.send.simSeed, els.send.simSeedError);
  const sigma = checkSigma(page);
  if (seed !== null && sigma !== null) return { seed, sigma };
  // a wrong seed is said beside its box only; a wrong σ on the line too (it is what the kick's error reads)
  if (sigma === null) say(els.outcome, `${els.send.kickSigmaError.textContent}; nothing was sent.`, "refused-kick");
  else say(els.outcome, "", undefined);
  els.send.kickSigma.closest("details").open = true;
  return null;
}

/** What stops a send, in words ("" when nothing does): a scene the server refuses. */
function refusedScene(page) {
  if (!sceneRefused(page.state)) return "";
  return `nothing was sent — ${fixText(page.state.planError, (path) => parameterLabel(page.physicsInfo, path))}.`;
}

async function send(sender, which) {
  const { page, parts } = sender;
  const { state, els } = page;
  if (state.animating || !state.scene) return;
  const out = els.outcome;
  const back = document.activeElement; // the button pressed (by keyboard: it has the focus)
  const kick = kickOptions(page);
  if (!kick) return;
  const plan = await parts.calculate.ensurePlan();
  const refused = refusedScene(page);
  const pass = refused ? { problem: refused } : passToSend(which, plan, state);
  if (pass.problem) {
    const outcome = refused ? "refused" : pass.offline ? "offline" : undefined;
    say(out, pass.problem, outcome, refused ? state.version : undefined);
    return;
  }
  const body = simulateBody(pass, requestParts(state.scene), kick);
  let res;
  try {
    res = await api("/api/simulate", body);
  } catch (e) {
    // no answer: said as such (the buttons stay usable; nothing waits for an answer)
    if (e.network) say(out, NOT_SENT_OFFLINE, "offline");
    else say(out, `send: ${e.message}`, undefined);
    parts.physics.showError(e);
    if (e.network) parts.status.down();
    return;
  }
  page.lastSimulation = res;
  say(out, sendingText(pass), "running");
  await animate(sender, res);
  say(out, outcomeText(res, kick.sigma), res.outcome);
  out.dataset.seed = String(res.seed);
  passDone(sender, res, back);
}

/**
 * The pass has been played: the trails stay, and a completed pass moves the scene on (undoable).
 * The outcome line speaks of the scene it leaves; the focus goes back to the button that sent it.
 */
function passDone({ page, parts }, res, back) {
  const { state } = page;
  const positions = state.anim.positions;
  state.trails = trailsOf(res, positions);
  state.anim = null;
  state.animating = false;
  setBusy(busyControls(page.els), document.body, false);
  const change = S.applySimulation(state, res, performance.now(), positions);
  if (change) parts.editor.afterChange(change, "sim");
  else parts.view.scene();
  page.els.outcome.dataset.version = String(state.version);
  syncUndo(page);
  const lost = !document.activeElement || document.activeElement === document.body;
  if (lost && back && back !== document.body && back.isConnected && !back.disabled) back.focus();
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
