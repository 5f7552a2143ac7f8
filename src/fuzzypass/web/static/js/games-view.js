/* Watching games: the Games bar, the live view and the replay view (timeline, grade strip,
 * playback, moments). The field itself is drawn by main.js through the hooks given here:
 * `show(frame)` draws a frame as it is (watching), `edit(frame)` makes the frame's "scenario" the
 * page's editable scene (pause) and says whether it could.
 *
 * Requests: GET /api/games; EventSource /api/live/stream; GET /api/live/frame;
 * POST /api/replay/open (multipart, field "file"); GET /api/replay/info, /api/replay/frame?t=
 * (&step=-1|1), /api/replay/strip (polled until done), /api/replay/moments?n= (and &format=jsonl).
 */

import { NOT_ANSWERING } from "./api.js";
import { el } from "./dom.js";
import * as G from "./games.js";

/** How many moments the list asks for. */
export const MOMENTS = 10;
/** The grade strip is asked again this often (ms) until it is done. */
const STRIP_POLL_MS = 500;
/** Live frames that stop for this long (ms) are said in the status. */
const LIVE_SILENT_MS = 1500;

/**
 * The games controller.
 * @param {object} els from elements.js (`games`)
 * @param {object} hooks `{api, ramp(), show(frame), edit(frame) -> boolean, watching(on)}`
 * @returns {object} `{start(), interrupt(), view()}`
 */
export function createGames(els, hooks) {
  const { api } = hooks;
  let mode = null; // null | "live" | "replay"
  let gen = 0; // bumped by every user action: answers of older actions are dropped
  // live
  let source = null; // EventSource
  let newest = null; // the newest frame received
  let newestAt = 0;
  let fresh = false; // a frame came since the last draw
  let liveRunning = false;
  let loop = 0; // requestAnimationFrame id
  const meter = G.createFpsMeter();
  let lastShown = null; // the last frame drawn or edited
  // replay
  let info = null;
  let cur = 0; // the replay's time (s from its start)
  let run = null; // {t0, wall0, speed} while playing
  let fetching = false; // a playback frame request in flight
  let strip = null; // the last /api/replay/strip
  let stripTimer = null;
  let moments = [];
  let served = null; // /api/games "log"

  // ---------------------------------------------------------------- messages

  function say(text, kind = "") {
    els.message.textContent = text;
    els.message.className = `games-message ${kind}`;
    els.message.dataset.kind = kind;
  }

  function failed(what, e) {
    const msg = e && e.network ? NOT_ANSWERING : String(e && e.message ? e.message : e);
    say(`${what}: ${msg}`, "error");
  }

  function setWatching(on) {
    hooks.watching(on);
    els.view.dataset.watching = on ? "1" : "0";
  }

  function showView() {
    els.view.hidden = mode === null;
    els.liveBox.hidden = mode !== "live";
    els.replay.hidden = mode !== "replay";
    els.live.setAttribute("aria-pressed", mode === "live" ? "true" : "false");
    els.modeTitle.textContent = mode === "live" ? "Live game" : mode === "replay" ? `Replay: ${info ? info.name : ""}` : "";
  }

  // ---------------------------------------------------------------- start: what the server offers

  async function start() {
    let g;
    try {
      g = await api("/api/games");
    } catch (e) {
      // an older server without the games routes: only the upload is offered, and it will say
      if (e.status === 404) return;
      failed("Games", e);
      return;
    }
    els.live.hidden = !(g && g.live);
    served = g && g.log ? g.log : null;
    els.served.hidden = !served;
    if (served) {
      els.served.textContent = `watch ${served.name}`;
      els.served.title = `the log the server was started with (${G.clock(served.duration)}, ${served.frames} frames)`;
    }
  }

  // ---------------------------------------------------------------- leaving a mode

  function stopLive() {
    liveRunning = false;
    els.pause.textContent = "Resume";
    if (source) source.close();
    source = null;
  }

  function stopPlayback() {
    run = null;
    els.play.textContent = "Play";
    els.play.setAttribute("aria-pressed", "false");
  }

  function stopStrip() {
    clearTimeout(stripTimer);
    stripTimer = null;
  }

  /** Stop watching altogether: the editable scene comes back as it was. */
  function close() {
    gen += 1;
    stopLive();
    stopPlayback();
    stopStrip();
    mode = null;
    showView();
    setWatching(false);
    say("");
  }

  /**
   * The user changed the editable scene while a game was shown: the game stops (live: paused
   * without loading its frame; replay: playback stops), the edit stands.
   */
  function interrupt() {
    if (mode === "live" && liveRunning) {
      gen += 1;
      stopLive();
      els.pause.textContent = "Resume";
      say("Live paused: you changed the scene. Resume goes back to the game.");
    } else if (mode === "replay" && run) {
      gen += 1;
      stopPlayback();
      say(`Replay stopped at ${G.clock(cur)}: you changed the scene.`);
    }
    setWatching(false);
  }

  // ---------------------------------------------------------------- drawing loop

  function ensureLoop() {
    if (!loop) loop = requestAnimationFrame(tick);
  }

  function tick(now) {
    loop = 0;
    if (mode === "live" && liveRunning) {
      if (fresh && newest) {
        fresh = false;
        draw(newest, now);
      }
      const silent = newestAt && now - newestAt > LIVE_SILENT_MS;
      // said once (a status announced at every frame would drown a screen reader)
      if (silent && source && source.readyState === 1 && els.message.dataset.kind !== "warn") {
        say(`Live: no frame for over ${LIVE_SILENT_MS / 1000} s — is the game running?`, "warn");
      }
      els.stats.textContent = newest ? G.frameStatus(newest, meter.fps(now)) : "";
      ensureLoop();
    } else if (mode === "replay" && run) {
      const t = G.playbackTime(run, now, info.duration);
      if (!fetching) playbackFrame(t);
      if (t >= info.duration) {
        pause(); // the end of the log: the last frame becomes the scene
        return;
      }
      ensureLoop();
    }
  }

  function draw(frame, now) {
    try {
      hooks.show(frame);
    } catch (e) {
      say(`This frame cannot be drawn: ${e.message}`, "error");
      return;
    }
    lastShown = frame;
    meter.tick(now);
    els.view.dataset.frame = String(frame.frame);
  }

  // ---------------------------------------------------------------- live

  function startLive() {
    gen += 1;
    stopPlayback();
    stopStrip();
    mode = "live";
    showView();
    setWatching(true);
    liveRunning = true;
    els.pause.textContent = "Pause";
    newest = null;
    newestAt = 0;
    say("Live: connecting to the stream…");
    const es = new EventSource("/api/live/stream");
    source = es;
    es.onopen = () => {
      if (source === es) say("Live: connected, waiting for frames…");
    };
    es.onmessage = (ev) => {
      if (source !== es) return;
      let frame;
      try {
        frame = JSON.parse(ev.data);
      } catch {
        say("Live: a frame that is not JSON was skipped", "error");
        return;
      }
      if (!newest) say("Live: watching the game.");
      else if (els.message.dataset.kind === "warn") say("Live: watching the game.");
      newest = frame;
      newestAt = performance.now();
      fresh = true;
    };
    es.onerror = () => {
      if (source !== es) return;
      if (es.readyState === 2) {
        stopLive();
        els.pause.textContent = "Resume";
        say("Live: the server refused the stream (no live game, or too many viewers). Resume tries again.", "error");
      } else say("Live: the connection was lost — reconnecting…", "error");
    };
    ensureLoop();
  }

  async function pauseLive() {
    const my = ++gen;
    stopLive();
    els.pause.textContent = "Resume";
    say("Live paused: loading the newest frame…");
    let frame;
    try {
      frame = await api("/api/live/frame");
    } catch (e) {
      if (my !== gen) return;
      failed("Live paused, but the frame could not be loaded", e);
      return;
    }
    if (my !== gen) return;
    freeze(frame, "Live paused");
  }

  /**
   * A frame becomes the editable scene (or, when it has none, is drawn as it is).
   * @param {object} frame
   * @param {string} what the words before the result ("Live paused", "Replay at 1:23.4")
   */
  function freeze(frame, what) {
    lastShown = frame;
    els.view.dataset.frame = String(frame.frame);
    els.stats.textContent = G.frameStatus(frame, null);
    setWatching(false);
    let edited = false;
    try {
      edited = hooks.edit(frame);
    } catch (e) {
      say(`${what}: this frame cannot be edited (${e.message}).`, "error");
    }
    if (edited) {
      say(`${what} at frame ${frame.frame}: it is the scene now — drag, Calculate and every panel work on it.`);
      return;
    }
    // nothing to edit: the frame is shown as it is, and the reason said
    setWatching(true);
    try {
      hooks.show(frame);
    } catch (e) {
      say(`${what}: this frame cannot be drawn (${e.message}).`, "error");
      return;
    }
    say(`${what} at frame ${frame.frame}: nothing to edit (${G.noDecisionReason(frame) || "the frame has no scene"}).`);
  }

  // ---------------------------------------------------------------- replay: opening

  function upload(file) {
    const my = ++gen;
    stopLive();
    stopPlayback();
    const mb = (file.size / 1e6).toFixed(file.size < 1e7 ? 2 : 0);
    say(`Uploading ${file.name} (${mb} MB)…`);
    const form = new FormData();
    form.append("file", file, file.name);
    const xhr = new XMLHttpRequest();
    xhr.open("POST", "/api/replay/open");
    xhr.upload.onprogress = (ev) => {
      if (my === gen && ev.lengthComputable) say(`Uploading ${file.name}: ${Math.round((100 * ev.loaded) / ev.total)}%…`);
    };
    xhr.onload = () => {
      if (my !== gen) return;
      if (xhr.status >= 200 && xhr.status < 300) {
        say(`Reading ${file.name}…`);
        openReplay(my);
        return;
      }
      let detail = `${xhr.status} ${xhr.statusText}`;
      try {
        const d = JSON.parse(xhr.responseText);
        if (d && d.detail) detail = typeof d.detail === "string" ? d.detail : JSON.stringify(d.detail);
      } catch {
        // the status line says it
      }
      say(`${file.name} was not opened: ${detail}`, "error");
    };
    xhr.onerror = () => {
      if (my === gen) say(`${file.name} was not opened: ${NOT_ANSWERING}`, "error");
    };
    xhr.send(form);
  }

  async function openReplay(my = ++gen) {
    stopLive();
    stopPlayback();
    stopStrip();
    say("Reading the log's timeline…");
    try {
      info = await api("/api/replay/info");
    } catch (e) {
      if (my === gen) failed("The log cannot be shown", e);
      return;
    }
    if (my !== gen) return;
    mode = "replay";
    strip = null;
    moments = [];
    cur = 0;
    showView();
    els.time.max = String(info.duration);
    els.time.step = "0.01";
    els.exportMoments.href = `/api/replay/moments?n=${MOMENTS}&format=jsonl`;
    renderMoments();
    drawTimeline();
    drawStrip();
    els.stripStatus.textContent = "grade strip: computing…";
    pollStrip();
    await seek(0, my);
  }

  // ---------------------------------------------------------------- replay: strip and moments

  async function pollStrip() {
    const my = gen;
    const keep = () => mode === "replay" && my === gen;
    try {
      strip = await api("/api/replay/strip");
    } catch (e) {
      if (!keep()) return;
      els.stripStatus.textContent = `grade strip: ${e.network ? NOT_ANSWERING : e.message} — asking again…`;
      stripTimer = setTimeout(pollStrip, STRIP_POLL_MS * 4);
      return;
    }
    if (!keep()) return;
    drawStrip();
    drawTimeline();
    const done = Number(strip.done) || 0;
    if (strip.error) {
      els.stripStatus.textContent = `grade strip stopped: ${strip.error}`;
      loadMoments(my);
      return;
    }
    if (done < 1) {
      els.stripStatus.textContent = `grade strip: ${Math.floor(done * 100)}% computed…`;
      els.momentsStatus.textContent = "moments: waiting for the grade strip…";
      stripTimer = setTimeout(pollStrip, STRIP_POLL_MS);
      return;
    }
    els.stripStatus.textContent = `grade strip: ${strip.samples.length} samples — click it to go there`;
    loadMoments(my);
    // where we had the ball may come from the strip: the timeline is asked again once it is whole
    try {
      const again = await api("/api/replay/info");
      if (keep()) {
        info = { ...again, duration: info.duration };
        drawTimeline();
      }
    } catch {
      // the timeline drawn stays
    }
  }

  async function loadMoments(my) {
    els.momentsStatus.textContent = "moments: loading…";
    let list;
    try {
      list = await api(`/api/replay/moments?n=${MOMENTS}`);
    } catch (e) {
      if (my === gen) els.momentsStatus.textContent = `moments: ${e.network ? NOT_ANSWERING : e.message}`;
      return;
    }
    if (my !== gen) return;
    moments = Array.isArray(list) ? list : [];
    renderMoments();
  }

  function renderMoments() {
    const items = moments.map((m, i) => {
      const b = el("button", { type: "button", class: "moment", "data-t": m.t, "data-index": i }, G.momentText(m));
      const li = el("li");
      li.appendChild(b);
      return li;
    });
    els.moments.replaceChildren(...items);
    els.momentsStatus.textContent = moments.length ? "" : strip && strip.done >= 1 ? "moments: no passing chance in this log" : "";
    els.exportMoments.hidden = !moments.length;
  }

  // ---------------------------------------------------------------- replay: drawing the timeline

  function canvasSize(canvas) {
    const w = Math.max(1, Math.round(canvas.clientWidth * (window.devicePixelRatio || 1)));
    const h = Math.max(1, Math.round(canvas.clientHeight * (window.devicePixelRatio || 1)));
    if (canvas.width !== w) canvas.width = w;
    if (canvas.height !== h) canvas.height = h;
    return [w, h];
  }

  function drawCursor(ctx, w, h) {
    const x = G.xOfTime(cur, w, info.duration);
    ctx.fillStyle = "#111";
    ctx.fillRect(Math.round(x) - 1, 0, 2, h);
  }

  function drawTimeline() {
    if (!info) return;
    const c = els.timeline;
    const [w, h] = canvasSize(c);
    const ctx = c.getContext("2d");
    ctx.clearRect(0, 0, w, h);
    const d = info.duration;
    const band = Math.floor(h / 3);
    // stages (top), possession (middle: ours dark green), commands (bottom ticks and bands)
    for (const s of G.segments(info.stages, "stage", d)) {
      ctx.fillStyle = G.colourOf(s.value);
      ctx.fillRect(G.xOfTime(s.t0, w, d), 0, Math.max(1, G.xOfTime(s.t1, w, d) - G.xOfTime(s.t0, w, d)), band);
    }
    ctx.fillStyle = "#e6eaee";
    ctx.fillRect(0, band, w, band);
    // where we had the ball: the log's own spans, else the strip's samples with a possessor of ours
    const spans = Array.isArray(info.possession) && info.possession.length ? info.possession : G.possessionOfStrip(strip ? strip.samples : [], d);
    for (const p of spans) {
      ctx.fillStyle = p.ours ? "#0b6e4f" : "#c62828";
      ctx.fillRect(G.xOfTime(p.t0, w, d), band, Math.max(1, G.xOfTime(p.t1, w, d) - G.xOfTime(p.t0, w, d)), band);
    }
    for (const s of G.segments(info.commands, "command", d)) {
      const x0 = G.xOfTime(s.t0, w, d);
      ctx.fillStyle = G.colourOf(s.value);
      ctx.globalAlpha = 0.55;
      ctx.fillRect(x0, 2 * band, Math.max(1, G.xOfTime(s.t1, w, d) - x0), h - 2 * band);
      ctx.globalAlpha = 1;
      ctx.fillStyle = "#1d232b";
      ctx.fillRect(Math.round(x0), 2 * band, 1, h - 2 * band);
    }
    drawCursor(ctx, w, h);
  }

  function drawStrip() {
    if (!info) return;
    const c = els.strip;
    const [w, h] = canvasSize(c);
    const ctx = c.getContext("2d");
    ctx.fillStyle = "#f3f5f7";
    ctx.fillRect(0, 0, w, h);
    const ramp = hooks.ramp();
    const d = info.duration;
    const samples = strip && Array.isArray(strip.samples) ? strip.samples : [];
    for (const b of G.stripBars(samples, ramp.range, d)) {
      const x0 = G.xOfTime(b.t0, w, d);
      ctx.fillStyle = ramp.css(b.grade);
      const bh = Math.max(2, b.h * h);
      ctx.fillRect(x0, h - bh, Math.max(1, G.xOfTime(b.t1, w, d) - x0), bh);
    }
    if (strip && strip.done < 1 && samples.length) {
      // the part not computed yet, hatched grey
      const last = samples[samples.length - 1].t;
      ctx.fillStyle = "rgba(150, 160, 170, 0.35)";
      ctx.fillRect(G.xOfTime(last, w, d), 0, w, h);
    }
    drawCursor(ctx, w, h);
  }

  function showTime() {
    els.clock.textContent = `${G.clock(cur)} / ${G.clock(info.duration)}`;
    els.time.value = String(cur);
    els.time.setAttribute("aria-valuetext", G.clock(cur));
    const stage = G.valueAt(info.stages, "stage", cur);
    const command = G.valueAt(info.commands, "command", cur);
    els.timeline.setAttribute("aria-label", `Timeline of the game: at ${G.clock(cur)} the stage is ${stage || "unknown"} and the referee says ${command || "nothing"}. Click to go to a time.`);
    drawTimeline();
    drawStrip();
  }

  // ---------------------------------------------------------------- replay: moving in time

  function frameQuery(t, step = 0) {
    // the time in full (String: the shortest text that reads back as the same number), so that a
    // step from a frame starts at that frame, not at a neighbour its rounded time would name
    return `/api/replay/frame?t=${encodeURIComponent(String(t))}${step ? `&step=${step}` : ""}`;
  }

  /**
   * Go to time t: while playing, playback goes on from there; else the frame there becomes the scene.
   * @param {number} t
   * @param {number} [my] the action's generation
   */
  async function seek(t, my = ++gen) {
    cur = Math.min(info.duration, Math.max(0, t));
    if (run) {
      run = { ...run, t0: cur, wall0: performance.now() };
      showTime();
      return;
    }
    showTime();
    say(`Replay: loading the frame at ${G.clock(cur)}…`);
    await loadFrame(frameQuery(cur), my);
  }

  async function loadFrame(query, my) {
    const t0 = performance.now();
    let frame;
    try {
      frame = await api(query);
    } catch (e) {
      if (my === gen) failed(`Replay at ${G.clock(cur)}`, e);
      return;
    }
    if (my !== gen) return;
    els.view.dataset.seekMs = String(performance.now() - t0);
    if (Number.isFinite(frame.t)) cur = frame.t;
    showTime();
    freeze(frame, `Replay at ${G.clock(cur)}`);
  }

  async function step(dir) {
    if (!info) return;
    const my = ++gen;
    stopPlayback();
    say(`Replay: loading the ${dir < 0 ? "previous" : "next"} frame…`);
    await loadFrame(frameQuery(cur, dir), my);
  }

  function play() {
    if (!info) return;
    gen += 1;
    if (cur >= info.duration - 1e-6) cur = 0;
    run = { t0: cur, wall0: performance.now(), speed: Number(els.speed.value) || 1 };
    els.play.textContent = "Pause";
    els.play.setAttribute("aria-pressed", "true");
    setWatching(true);
    say(`Replay: playing at ${run.speed}×.`);
    ensureLoop();
  }

  function pause() {
    if (!run) return;
    const t = G.playbackTime(run, performance.now(), info.duration);
    stopPlayback();
    seek(t);
  }

  async function playbackFrame(t) {
    const my = gen;
    fetching = true;
    let frame;
    try {
      frame = await api(frameQuery(t));
    } catch (e) {
      fetching = false;
      if (my === gen && run) {
        stopPlayback();
        failed(`Replay stopped at ${G.clock(cur)}`, e);
      }
      return;
    }
    fetching = false;
    if (my !== gen || !run) return;
    if (Number.isFinite(frame.t)) cur = frame.t;
    draw(frame, performance.now());
    els.stats.textContent = G.frameStatus(frame, meter.fps(performance.now()));
    showTime();
  }

  function timeOfClick(canvas, ev) {
    const r = canvas.getBoundingClientRect();
    return G.timeOfX(ev.clientX - r.left, r.width, info.duration);
  }

  function jump() {
    let t;
    try {
      t = G.parseClock(els.jump.value, info.duration);
    } catch (e) {
      els.jumpError.textContent = e.message;
      els.jump.setAttribute("aria-invalid", "true");
      return;
    }
    els.jumpError.textContent = "";
    els.jump.setAttribute("aria-invalid", "false");
    seek(t);
  }

  // ---------------------------------------------------------------- wiring

  els.live.addEventListener("click", () => (mode === "live" ? close() : startLive()));
  els.served.addEventListener("click", () => openReplay());
  els.upload.addEventListener("change", (ev) => {
    const f = ev.target.files[0];
    if (f) upload(f);
    ev.target.value = "";
  });
  els.close.addEventListener("click", close);
  els.pause.addEventListener("click", () => (liveRunning ? pauseLive() : startLive()));
  els.play.addEventListener("click", () => (run ? pause() : play()));
  els.back.addEventListener("click", () => step(-1));
  els.forward.addEventListener("click", () => step(1));
  els.speed.addEventListener("change", () => {
    if (!run) return;
    const now = performance.now();
    run = { t0: G.playbackTime(run, now, info.duration), wall0: now, speed: Number(els.speed.value) || 1 };
    say(`Replay: playing at ${run.speed}×.`);
  });
  els.time.addEventListener("change", () => seek(Number(els.time.value)));
  els.timeline.addEventListener("click", (ev) => seek(timeOfClick(els.timeline, ev)));
  els.strip.addEventListener("click", (ev) => seek(timeOfClick(els.strip, ev)));
  els.go.addEventListener("click", jump);
  els.jump.addEventListener("keydown", (ev) => {
    if (ev.key === "Enter") jump();
  });
  els.moments.addEventListener("click", (ev) => {
    const b = ev.target.closest("button.moment");
    if (b) seek(Number(b.dataset.t));
  });
  if (typeof ResizeObserver !== "undefined") {
    new ResizeObserver(() => {
      if (mode === "replay") {
        drawTimeline();
        drawStrip();
      }
    }).observe(els.timeline);
  }

  /** What the tests read (window.fuzzypassPage.games). */
  function view() {
    const now = performance.now();
    return {
      mode,
      live: liveRunning,
      playing: !!run,
      speed: run ? run.speed : null,
      t: cur,
      drawn: meter.count(),
      fps: meter.fps(now),
      frame: lastShown ? { t: lastShown.t, frame: lastShown.frame } : null,
      stripDone: strip ? strip.done : null,
      moments: moments.length,
    };
  }

  return { start, interrupt, view, redraw: () => mode === "replay" && (drawTimeline(), drawStrip()) };
}
