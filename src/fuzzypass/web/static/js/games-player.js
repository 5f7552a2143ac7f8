/* The replay's player controls: Play/Pause, the time slider and its clock, a frame back and
 * forward, the speed, "jump to". The playback is one state object (`createPlayback`: the time
 * shown, the run while playing, whether a frame is being fetched) changed by the pure transitions
 * below; `createPlayer` binds them to the controls and loads the frames
 * (GET /api/replay/frame?t= and &step=-1|1).
 */

import { clock, parseClock, playbackTime } from "./games.js";

/**
 * A playback at the start of the log, paused.
 * @returns {{cur: number, run: object|null, fetching: boolean}} `cur`: the time shown (s from the
 *   log's start); `run`: `{t0, wall0, speed}` while playing; `fetching`: a playback frame request in flight
 */
export function createPlayback() {
  return { cur: 0, run: null, fetching: false };
}

/**
 * The frame request of time t (`step` -1 or 1: the frame before or after it).
 * The time goes in full (String: the shortest text that reads back as the same number), so that
 * a step from a frame starts at that frame, not at a neighbour its rounded time would name.
 * @param {number} t
 * @param {number} [step]
 * @returns {string}
 */
export function frameQuery(t, step = 0) {
  return `/api/replay/frame?t=${encodeURIComponent(String(t))}${step ? `&step=${step}` : ""}`;
}

/**
 * Start playing at the speed from the time shown (from the start when it is at the end).
 * @param {object} p the playback
 * @param {number} now ms (performance.now())
 * @param {number} speed times the recorded pace
 * @param {number} duration s
 * @returns {object} the run
 */
export function startPlaying(p, now, speed, duration) {
  if (p.cur >= duration - 1e-6) p.cur = 0;
  p.run = { t0: p.cur, wall0: now, speed };
  return p.run;
}

/**
 * Go to time t (clamped to the log): while playing, the run goes on from there.
 * @returns {boolean} whether it is playing
 */
export function seekTo(p, t, now, duration) {
  p.cur = Math.min(duration, Math.max(0, t));
  if (p.run) p.run = { ...p.run, t0: p.cur, wall0: now };
  return !!p.run;
}

/**
 * A new speed: while playing, the run goes on at it from where it is.
 * @returns {boolean} whether it is playing (else nothing changes)
 */
export function changeSpeed(p, speed, now, duration) {
  if (!p.run) return false;
  p.run = { t0: playbackTime(p.run, now, duration), wall0: now, speed };
  return true;
}

/**
 * Stop playing.
 * @returns {number|null} the time it had reached, null when it was not playing
 */
export function stopPlaying(p, now, duration) {
  if (!p.run) return null;
  const t = playbackTime(p.run, now, duration);
  p.run = null;
  return t;
}

/** A frame came: the time shown is its time (when it has one). */
export function frameShown(p, frame) {
  if (Number.isFinite(frame.t)) p.cur = frame.t;
}

/**
 * The replay's player.
 * @param {object} els from elements.js (`games`): `play`, `back`, `forward`, `speed`, `time`,
 *   `clock`, `jump`, `go`, `jumpError`, `stats`, `view`
 * @param {object} bar the Games bar (games-view.js): `api`, `session`, `duration()`, `say`,
 *   `failed`, `watching(on)`, `draw(frame, now)`, `freeze(frame, what)`, `loop()`, `fps(now)`,
 *   `status(frame, fps)` (the status line, our colour first)
 * @param {{moved: (t: number) => void}} hooks the time shown changed (the timeline and strip follow)
 * @returns {object} `{state, open(), seek(t, my), stop(), playing(), tick(now)}`
 */
export function createPlayer(els, bar, hooks) {
  const player = { state: createPlayback(), els, bar, hooks };
  wire(player);
  return {
    state: player.state,
    open(duration) {
      player.state.cur = 0;
      els.time.max = String(duration);
      els.time.step = "0.01";
    },
    seek: (t, my) => seek(player, t, my),
    stop: () => stopPlayback(player),
    playing: () => !!player.state.run,
    tick: (now) => tick(player, now),
  };
}

function wire(player) {
  const { els, bar } = player;
  els.play.addEventListener("click", () => (player.state.run ? pause(player) : play(player)));
  els.back.addEventListener("click", () => step(player, -1));
  els.forward.addEventListener("click", () => step(player, 1));
  els.speed.addEventListener("change", () => {
    if (changeSpeed(player.state, Number(els.speed.value) || 1, performance.now(), bar.duration())) {
      bar.say(`Replay: playing at ${player.state.run.speed}×.`);
    }
  });
  els.time.addEventListener("change", () => seek(player, Number(els.time.value)));
  els.go.addEventListener("click", () => jump(player));
  els.jump.addEventListener("keydown", (ev) => {
    if (ev.key === "Enter") jump(player);
  });
}

/** The clock, the slider and the timeline show the time. */
function showTime(player) {
  const { els, state } = player;
  els.clock.textContent = `${clock(state.cur)} / ${clock(player.bar.duration())}`;
  els.time.value = String(state.cur);
  els.time.setAttribute("aria-valuetext", clock(state.cur));
  player.hooks.moved(state.cur);
}

function stopPlayback(player) {
  player.state.run = null;
  player.els.play.textContent = "Play";
  player.els.play.setAttribute("aria-pressed", "false");
}

/**
 * Go to time t: while playing, playback goes on from there; else the frame there becomes the scene.
 * @param {object} player
 * @param {number} t
 * @param {number} [my] the action's generation (a new one by default)
 */
async function seek(player, t, my = player.bar.session.next()) {
  const { state, bar } = player;
  const playing = seekTo(state, t, performance.now(), bar.duration());
  showTime(player);
  if (playing) return;
  bar.say(`Replay: loading the frame at ${clock(state.cur)}…`);
  await loadFrame(player, frameQuery(state.cur), my);
}

async function loadFrame(player, query, my) {
  const { state, bar } = player;
  const t0 = performance.now();
  let frame;
  try {
    frame = await bar.api(query);
  } catch (e) {
    if (bar.session.is(my)) bar.failed(`Replay at ${clock(state.cur)}`, e);
    return;
  }
  if (!bar.session.is(my)) return;
  player.els.view.dataset.seekMs = String(performance.now() - t0);
  frameShown(state, frame);
  showTime(player);
  bar.freeze(frame, `Replay at ${clock(state.cur)}`);
}

async function step(player, dir) {
  const { state, bar } = player;
  if (bar.duration() === null) return;
  const my = bar.session.next();
  stopPlayback(player);
  bar.say(`Replay: loading the ${dir < 0 ? "previous" : "next"} frame…`);
  await loadFrame(player, frameQuery(state.cur, dir), my);
}

function play(player) {
  const { state, bar } = player;
  if (bar.duration() === null) return;
  bar.session.next();
  const run = startPlaying(state, performance.now(), Number(player.els.speed.value) || 1, bar.duration());
  player.els.play.textContent = "Pause";
  player.els.play.setAttribute("aria-pressed", "true");
  bar.watching(true);
  bar.say(`Replay: playing at ${run.speed}×.`);
  bar.loop();
}

/** Stop playing: the frame where it stopped becomes the scene. */
function pause(player) {
  if (!player.state.run) return;
  const t = stopPlaying(player.state, performance.now(), player.bar.duration());
  stopPlayback(player);
  seek(player, t);
}

/**
 * A frame of the drawing loop while playing: the frame at the running time is asked for (one
 * request at a time); at the end of the log playback stops.
 * @returns {boolean} whether the loop goes on
 */
function tick(player, now) {
  const t = playbackTime(player.state.run, now, player.bar.duration());
  if (!player.state.fetching) playbackFrame(player, t);
  if (t >= player.bar.duration()) {
    pause(player); // the end of the log: the last frame becomes the scene
    return false;
  }
  return true;
}

async function playbackFrame(player, t) {
  const { state, bar } = player;
  const my = bar.session.gen;
  state.fetching = true;
  let frame;
  try {
    frame = await bar.api(frameQuery(t));
  } catch (e) {
    state.fetching = false;
    if (bar.session.is(my) && state.run) {
      stopPlayback(player);
      bar.failed(`Replay stopped at ${clock(state.cur)}`, e);
    }
    return;
  }
  state.fetching = false;
  if (!bar.session.is(my) || !state.run) return;
  frameShown(state, frame);
  bar.draw(frame, performance.now());
  player.els.stats.textContent = bar.status(frame, bar.fps(performance.now()));
  showTime(player);
}

function jump(player) {
  const { els } = player;
  let t;
  try {
    t = parseClock(els.jump.value, player.bar.duration());
  } catch (e) {
    els.jumpError.textContent = e.message;
    els.jump.setAttribute("aria-invalid", "true");
    return;
  }
  els.jumpError.textContent = "";
  els.jump.setAttribute("aria-invalid", "false");
  seek(player, t);
}
