/* The live view: the game the server receives (EventSource /api/live/stream), its newest frame
 * drawn once per animation frame, Pause (GET /api/live/frame: that frame becomes the editable
 * scene) and Resume. Its state is one object (`createLive`) changed by the pure transitions below.
 */

/** Live frames that stop for this long (ms) are said in the status. */
export const LIVE_SILENT_MS = 1500;
/** EventSource.readyState of an open stream, and of one the browser gave up. */
const OPEN = 1;
const CLOSED = 2;

/**
 * A live view that is not running.
 * @returns {{source: EventSource|null, newest: object|null, newestAt: number, fresh: boolean, running: boolean}}
 *   `newest`: the newest frame received (at `newestAt`, ms); `fresh`: it came since the last draw
 */
export function createLive() {
  return { source: null, newest: null, newestAt: 0, fresh: false, running: false };
}

/**
 * A message of the stream: its frame becomes the newest.
 * @param {object} live
 * @param {string} data the message's text
 * @param {number} now ms
 * @returns {"first"|"frame"|"bad"} the first frame since the start, a later one, or not JSON (skipped)
 */
export function receive(live, data, now) {
  let frame;
  try {
    frame = JSON.parse(data);
  } catch {
    return "bad";
  }
  const first = !live.newest;
  live.newest = frame;
  live.newestAt = now;
  live.fresh = true;
  return first ? "first" : "frame";
}

/**
 * The frame to draw now: the newest, once (null when none came since the last draw).
 * @param {object} live
 * @returns {object|null}
 */
export function takeFresh(live) {
  if (!(live.fresh && live.newest)) return null;
  live.fresh = false;
  return live.newest;
}

/**
 * Whether the stream has been silent for over LIVE_SILENT_MS (after at least one frame).
 * @param {object} live
 * @param {number} now ms
 * @returns {boolean}
 */
export function isSilent(live, now) {
  return !!live.newestAt && now - live.newestAt > LIVE_SILENT_MS;
}

/**
 * The live view of the Games bar.
 * @param {object} els from elements.js (`games`): `pause`, `message`, `stats`
 * @param {object} bar the Games bar (games-view.js): `api`, `session`, `say`, `failed`, `draw`,
 *   `freeze`, `fps(now)`, `status(frame, fps)` (the status line, our colour first)
 * @returns {object} `{state, start(), stop(), pause(), tick(now), running()}`
 */
export function createLiveView(els, bar) {
  const state = createLive();
  const view = { state, els, bar };
  return {
    state,
    start: () => start(view),
    stop: () => stop(view),
    pause: () => pause(view),
    tick: (now) => tick(view, now),
    running: () => state.running,
  };
}

/** Stop receiving (the button offers to resume). */
function stop({ state, els }) {
  state.running = false;
  els.pause.textContent = "Resume";
  if (state.source) state.source.close();
  state.source = null;
}

/** Connect to the stream; frames are drawn by tick(). */
function start(view) {
  const { state, els, bar } = view;
  state.running = true;
  els.pause.textContent = "Pause";
  state.newest = null;
  state.newestAt = 0;
  bar.say("Live: connecting to the stream…");
  const es = new EventSource("/api/live/stream");
  state.source = es;
  es.onopen = () => {
    if (state.source === es) bar.say("Live: connected, waiting for frames…");
  };
  es.onmessage = (ev) => {
    if (state.source !== es) return;
    const got = receive(state, ev.data, performance.now());
    if (got === "bad") bar.say("Live: a frame that is not JSON was skipped", "error");
    else if (got === "first" || els.message.dataset.kind === "warn") bar.say("Live: watching the game.");
  };
  es.onerror = () => {
    if (state.source !== es) return;
    if (es.readyState === CLOSED) {
      stop(view);
      bar.say("Live: the server refused the stream (no live game, or too many viewers). Resume tries again.", "error");
    } else bar.say("Live: the connection was lost — reconnecting…", "error");
  };
}

/** Pause: the newest frame is loaded and becomes the scene. */
async function pause(view) {
  const { bar } = view;
  const my = bar.session.next();
  stop(view);
  bar.say("Live paused: loading the newest frame…");
  let frame;
  try {
    frame = await bar.api("/api/live/frame");
  } catch (e) {
    if (bar.session.is(my)) bar.failed("Live paused, but the frame could not be loaded", e);
    return;
  }
  if (bar.session.is(my)) bar.freeze(frame, "Live paused");
}

/** A frame of the drawing loop: the newest frame drawn, a silent stream said, the status line. */
function tick({ state, els, bar }, now) {
  const frame = takeFresh(state);
  if (frame) bar.draw(frame, now);
  // said once (a status announced at every frame would drown a screen reader)
  if (isSilent(state, now) && state.source && state.source.readyState === OPEN && els.message.dataset.kind !== "warn") {
    bar.say(`Live: no frame for over ${LIVE_SILENT_MS / 1000} s — is the game running?`, "warn");
  }
  els.stats.textContent = state.newest ? bar.status(state.newest, bar.fps(now)) : "";
}
