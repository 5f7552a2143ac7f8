/* Watching games: the Games bar. It wires the live view (games-live.js) and the replay's
 * timeline, grade strip, moments and player controls (games-timeline.js, games-strip.js,
 * games-moments.js, games-player.js) into the bar's buttons, one drawing loop and one message
 * line. The field itself is drawn by the page through the hooks given here: `show(frame)` draws a
 * frame as it is (watching), `edit(frame)` makes the frame's "scenario" the page's editable scene
 * (pause) and says whether it could; `changed(game)` hears what is watched (`{mode, name, team}`).
 * The page opens in the mode the server names (GET /api/games `opens`: `serve --log FILE` the
 * replay, `serve --live` the live game).
 *
 * Requests: GET /api/games; EventSource /api/live/stream; GET /api/live/frame;
 * POST /api/replay/open (multipart, field "file"); GET /api/replay/info, /api/replay/frame?t=
 * (&step=-1|1), /api/replay/strip (polled until done), /api/replay/moments?n= (and &format=jsonl).
 */

import { NOT_ANSWERING } from "./api.js";
import { clock, createFpsMeter, frameStatus, noDecisionReason } from "./games.js";
import { createLiveView } from "./games-live.js";
import { MOMENTS, createMoments } from "./games-moments.js";
import { createPlayer } from "./games-player.js";
import { createStrip } from "./games-strip.js";
import { createTimeline } from "./games-timeline.js";
import { colourWords } from "./page-mode.js";

export { MOMENTS };

/**
 * What is watched, and the generation of the user's last action: every action takes a new one,
 * and answers of older actions are dropped.
 * @returns {{mode: null|"live"|"replay", gen: number, next: () => number, is: (my: number) => boolean}}
 */
export function createSession() {
  return {
    mode: null,
    gen: 0,
    next() {
      this.gen += 1;
      return this.gen;
    },
    is(my) {
      return my === this.gen;
    },
  };
}

/**
 * The title of the games view.
 * @param {null|"live"|"replay"} mode
 * @param {object|null} info the replay's /api/replay/info
 * @returns {string}
 */
export function modeTitle(mode, info) {
  return mode === "live" ? "Live game" : mode === "replay" ? `Replay: ${info ? info.name : ""}` : "";
}

/**
 * The games controller.
 * @param {object} els from elements.js (`games`)
 * @param {object} hooks `{api, ramp(), show(frame), edit(frame) -> boolean, watching(on), changed(game)}`
 * @returns {object} `{start(), interrupt(), left(), view(), redraw()}`
 */
export function createGames(els, hooks) {
  const g = { els, hooks, session: createSession(), meter: createFpsMeter(), info: null, offer: null, lastShown: null, loop: 0 };
  g.bar = barOf(g);
  g.live = createLiveView(els, g.bar);
  const seek = (t) => g.player.seek(t);
  g.player = createPlayer(els, g.bar, { moved: (t) => moved(g, t) });
  g.timeline = createTimeline(els.timeline, { seek, duration: g.bar.duration });
  g.strip = createStrip(els, g.bar, { seek, redraw: () => redraw(g), moments: (my) => g.moments.load(my), whole: (keep) => timelineAgain(g, keep) });
  g.moments = createMoments(els, g.bar, { seek, stripWhole: () => g.strip.done() >= 1 });
  wire(g);
  return {
    start: () => start(g),
    interrupt: () => interrupt(g),
    left: () => left(g),
    view: () => view(g),
    redraw: () => g.session.mode === "replay" && redraw(g),
  };
}

/** What the parts of the bar share: the requests, the session, the message line, the drawing. */
function barOf(g) {
  const { els, hooks } = g;
  const say = (text, kind = "") => {
    els.message.textContent = text;
    els.message.className = `games-message ${kind}`;
    els.message.dataset.kind = kind;
  };
  return {
    api: hooks.api,
    session: g.session,
    ramp: hooks.ramp,
    duration: () => (g.info ? g.info.duration : null),
    say,
    failed: (what, e) => say(`${what}: ${e && e.network ? NOT_ANSWERING : String(e && e.message ? e.message : e)}`, "error"),
    watching: (on) => setWatching(g, on),
    draw: (frame, now) => draw(g, frame, now),
    freeze: (frame, what) => freeze(g, frame, what),
    loop: () => ensureLoop(g),
    fps: (now) => g.meter.fps(now),
    status: (frame, fps) => [colourWords(teamOf(g)), frameStatus(frame, fps)].filter(Boolean).join(" · "),
  };
}

/** Our colour in what is watched (GET /api/games `team`), or null. */
function teamOf(g) {
  const team = g.offer && g.offer.team;
  return team && g.session.mode ? team[g.session.mode] || null : null;
}

function wire(g) {
  const { els } = g;
  els.live.addEventListener("click", () => (g.session.mode === "live" ? close(g) : watchLive(g)));
  els.served.addEventListener("click", () => openReplay(g));
  els.upload.addEventListener("change", (ev) => {
    const f = ev.target.files[0];
    if (f) upload(g, f);
    ev.target.value = "";
  });
  els.close.addEventListener("click", () => close(g));
  els.pause.addEventListener("click", () => (g.live.running() ? g.live.pause() : watchLive(g)));
  if (typeof ResizeObserver !== "undefined") {
    new ResizeObserver(() => {
      if (g.session.mode === "replay") redraw(g);
    }).observe(els.timeline);
  }
}

function setWatching(g, on) {
  g.hooks.watching(on);
  g.els.view.dataset.watching = on ? "1" : "0";
}

function showView(g) {
  const { els } = g;
  const mode = g.session.mode;
  els.view.hidden = mode === null;
  els.liveBox.hidden = mode !== "live";
  els.replay.hidden = mode !== "replay";
  els.live.setAttribute("aria-pressed", mode === "live" ? "true" : "false");
  els.modeTitle.textContent = modeTitle(mode, g.info);
  g.hooks.changed({ mode, name: mode === "replay" && g.info ? g.info.name : null, team: teamOf(g) });
}

/** The timeline and the strip, with the cursor at the time shown. */
function redraw(g) {
  if (!g.info) return;
  const t = g.player.state.cur;
  g.timeline.draw(g.info, g.strip.samples(), t);
  g.strip.draw(g.info, t);
}

/** The time shown changed: the timeline says it and both canvases move their cursor. */
function moved(g, t) {
  g.timeline.label(g.info, t);
  redraw(g);
}

/** The strip is whole: who had the ball may come from it, so the timeline is asked again. */
async function timelineAgain(g, keep) {
  try {
    const again = await g.bar.api("/api/replay/info");
    if (keep()) {
      g.info = { ...again, duration: g.info.duration };
      g.timeline.draw(g.info, g.strip.samples(), g.player.state.cur);
    }
  } catch {
    // the timeline drawn stays
  }
}

// ---------------------------------------------------------------- start: what the server offers

async function start(g) {
  const { els } = g;
  let offer;
  try {
    offer = await g.bar.api("/api/games");
  } catch (e) {
    // an older server without the games routes: only the upload is offered, and it will say
    if (e.status === 404) return;
    g.bar.failed("Games", e);
    return;
  }
  g.offer = offer;
  els.live.hidden = !(offer && offer.live);
  const served = offer && offer.log ? offer.log : null;
  els.served.hidden = !served;
  if (served) {
    els.served.textContent = `watch ${served.name}`;
    els.served.title = `the log the server was started with (${clock(served.duration)}, ${served.frames} frames)`;
  }
  // the page opens in the game the server was started with
  if (offer && offer.opens === "replay" && served) await openReplay(g);
  else if (offer && offer.opens === "live" && offer.live) watchLive(g);
}

// ---------------------------------------------------------------- leaving a mode

/** Stop watching altogether: the editable scene comes back as it was. */
function close(g) {
  g.session.next();
  g.live.stop();
  g.player.stop();
  g.strip.stop();
  g.session.mode = null;
  showView(g);
  setWatching(g, false);
  g.bar.say("");
}

/**
 * The user changed the editable scene while a game was shown: the game stops (live: paused
 * without loading its frame; replay: playback stops), the edit stands.
 */
function interrupt(g) {
  const mode = g.session.mode;
  if (mode === "live" && g.live.running()) {
    g.session.next();
    g.live.stop();
    g.bar.say("Live paused: you changed the scene. Resume goes back to the game.");
  } else if (mode === "replay" && g.player.playing()) {
    g.session.next();
    g.player.stop();
    g.bar.say(`Replay stopped at ${clock(g.player.state.cur)}: you changed the scene.`);
  }
  setWatching(g, false);
}

/**
 * A scene of the user's own replaced the game's (its frame, or a scene paused from it) on the
 * field: the status line of the game's frame goes, and the message says where the game waits.
 */
function left(g) {
  const mode = g.session.mode;
  if (mode === null) return;
  g.els.stats.textContent = "";
  if (mode === "live") g.bar.say("Live paused: you changed the scene. Resume goes back to the game.");
  else g.bar.say(`Replay stopped at ${clock(g.player.state.cur)}: you changed the scene.`);
}

// ---------------------------------------------------------------- the drawing loop

function ensureLoop(g) {
  if (!g.loop) g.loop = requestAnimationFrame((now) => tick(g, now));
}

function tick(g, now) {
  g.loop = 0;
  const mode = g.session.mode;
  if (mode === "live" && g.live.running()) {
    g.live.tick(now);
    ensureLoop(g);
  } else if (mode === "replay" && g.player.playing()) {
    if (g.player.tick(now)) ensureLoop(g);
  }
}

function draw(g, frame, now) {
  try {
    g.hooks.show(frame);
  } catch (e) {
    g.bar.say(`This frame cannot be drawn: ${e.message}`, "error");
    return;
  }
  g.lastShown = frame;
  g.meter.tick(now);
  g.els.view.dataset.frame = String(frame.frame);
}

/**
 * A frame becomes the editable scene (or, when it has none, is drawn as it is).
 * @param {object} g
 * @param {object} frame
 * @param {string} what the words before the result ("Live paused", "Replay at 1:23.4")
 */
function freeze(g, frame, what) {
  const { els, hooks, bar } = g;
  g.lastShown = frame;
  els.view.dataset.frame = String(frame.frame);
  els.stats.textContent = bar.status(frame, null);
  let edited = false; // the frame's scene is installed (and watching ends) by the hook
  try {
    edited = hooks.edit(frame);
  } catch (e) {
    bar.say(`${what}: this frame cannot be edited (${e.message}).`, "error");
  }
  if (edited) {
    setWatching(g, false);
    bar.say(`${what} at frame ${frame.frame}: it is the scene now — drag, Calculate and every panel work on it.`);
    return;
  }
  // nothing to edit: the frame is shown as it is, and the reason said
  setWatching(g, true);
  try {
    hooks.show(frame);
  } catch (e) {
    bar.say(`${what}: this frame cannot be drawn (${e.message}).`, "error");
    return;
  }
  bar.say(`${what} at frame ${frame.frame}: nothing to edit (${noDecisionReason(frame) || "the frame has no scene"}).`);
}

// ---------------------------------------------------------------- live

function watchLive(g) {
  g.session.next();
  g.player.stop();
  g.strip.stop();
  g.session.mode = "live";
  showView(g);
  setWatching(g, true);
  g.live.start();
  ensureLoop(g);
}

// ---------------------------------------------------------------- replay: opening

/** The server's words of a refused upload (its `detail`, else the status line). */
function refusal(xhr) {
  let detail = `${xhr.status} ${xhr.statusText}`;
  try {
    const d = JSON.parse(xhr.responseText);
    if (d && d.detail) detail = typeof d.detail === "string" ? d.detail : JSON.stringify(d.detail);
  } catch {
    // the status line says it
  }
  return detail;
}

function upload(g, file) {
  const { session, bar } = g;
  const my = session.next();
  g.live.stop();
  g.player.stop();
  const mb = (file.size / 1e6).toFixed(file.size < 1e7 ? 2 : 0);
  bar.say(`Uploading ${file.name} (${mb} MB)…`);
  const form = new FormData();
  form.append("file", file, file.name);
  const xhr = new XMLHttpRequest();
  xhr.open("POST", "/api/replay/open");
  xhr.upload.onprogress = (ev) => {
    if (session.is(my) && ev.lengthComputable) bar.say(`Uploading ${file.name}: ${Math.round((100 * ev.loaded) / ev.total)}%…`);
  };
  xhr.onload = () => {
    if (!session.is(my)) return;
    if (xhr.status >= 200 && xhr.status < 300) {
      bar.say(`Reading ${file.name}…`);
      openReplay(g, my);
      return;
    }
    bar.say(`${file.name} was not opened: ${refusal(xhr)}`, "error");
  };
  xhr.onerror = () => {
    if (session.is(my)) bar.say(`${file.name} was not opened: ${NOT_ANSWERING}`, "error");
  };
  xhr.send(form);
}

async function openReplay(g, my = g.session.next()) {
  g.live.stop();
  g.player.stop();
  g.strip.stop();
  g.bar.say("Reading the log's timeline…");
  try {
    g.info = await g.bar.api("/api/replay/info");
  } catch (e) {
    if (g.session.is(my)) g.bar.failed("The log cannot be shown", e);
    return;
  }
  if (!g.session.is(my)) return;
  g.session.mode = "replay";
  g.strip.reset();
  g.player.open(g.info.duration);
  showView(g);
  g.moments.reset();
  redraw(g);
  g.strip.start();
  await g.player.seek(0, my);
}

/** A frame's held choice and whether it has history (`{choice, hold}`, null where it has none). */
function heldOf(frame) {
  const d = frame.decision || {};
  return { choice: d.choice || null, hold: d.hold || null };
}

/** What the tests read (window.fuzzypassPage.games). */
function view(g) {
  const now = performance.now();
  const run = g.player.state.run;
  return {
    mode: g.session.mode,
    live: g.live.running(),
    playing: !!run,
    speed: run ? run.speed : null,
    t: g.player.state.cur,
    drawn: g.meter.count(),
    fps: g.meter.fps(now),
    frame: g.lastShown ? { t: g.lastShown.t, frame: g.lastShown.frame, ...heldOf(g.lastShown) } : null,
    stripDone: g.strip.done(),
    moments: g.moments.state.list.length,
  };
}
