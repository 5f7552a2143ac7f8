/* The replay's grade strip: the best pass grade along the log (GET /api/replay/strip), asked
 * again until the server has computed all of it, drawn as bars under the timeline (a click goes
 * there). Its state is one object (`{body, timer}`); what an answer means for the page (the words,
 * whether to ask again, whether the moments can load) is `stripProgress`, without the DOM.
 */

import { NOT_ANSWERING } from "./api.js";
import { stripBars, xOfTime } from "./games.js";
import { canvasSize, cursorRect, paint, timeOfClick } from "./games-timeline.js";

/** The grade strip is asked again this often (ms) until it is done. */
export const STRIP_POLL_MS = 500;
/** After a failed request it is asked again this much later (ms). */
export const STRIP_RETRY_MS = STRIP_POLL_MS * 4;
const BACKGROUND = "#f3f5f7";
/** The part of the log not computed yet, over the bars. */
const NOT_YET = "rgba(150, 160, 170, 0.35)";
/** The mark on top of a bar whose best action is a shot or a chip (a decider with shots or chips). */
export const ACTION_MARKS = { shot: "#263238", chip: "#7e57c2" };
/** The marks' height, a share of the strip's. */
const MARK_SHARE = 0.18;

/**
 * How many samples' best action is a shot and how many a chip.
 * @param {object[]} samples the strip's samples (`action` where the decider names it)
 * @returns {{shot: number, chip: number}}
 */
export function actionCounts(samples) {
  const counts = { shot: 0, chip: 0 };
  for (const s of samples) if (s && s.action in counts) counts[s.action] += 1;
  return counts;
}

/**
 * What an answer of /api/replay/strip means.
 * @param {{done: number, samples: object[], error?: string}} body
 * @returns {{status: string, momentsStatus: string|null, again: number|null, moments: boolean, whole: boolean}}
 *   the strip's status line, the moments' (null: left alone), when to ask again (ms, null: not),
 *   whether the moments can load, whether the strip is whole
 */
export function stripProgress(body) {
  const done = Number(body.done) || 0;
  if (body.error) return { status: `grade strip stopped: ${body.error}`, momentsStatus: null, again: null, moments: true, whole: false };
  if (done < 1) {
    const status = `grade strip: ${Math.floor(done * 100)}% computed…`;
    return { status, momentsStatus: "moments: waiting for the grade strip…", again: STRIP_POLL_MS, moments: false, whole: false };
  }
  const c = actionCounts(body.samples);
  const named = [c.shot ? `a shot best in ${c.shot}` : "", c.chip ? `a chip best in ${c.chip}` : ""].filter(Boolean);
  const samples = `${body.samples.length} samples${named.length ? `, ${named.join(", ")}` : ""}`;
  return { status: `grade strip: ${samples} — click it to go there`, momentsStatus: null, again: null, moments: true, whole: true };
}

/**
 * The status line of a failed request of the strip (it is asked again).
 * @param {*} e the error (`network` when the server did not answer)
 * @returns {string}
 */
export function stripFailure(e) {
  return `grade strip: ${e.network ? NOT_ANSWERING : e.message} — asking again…`;
}

/**
 * The strip's rectangles, back to front (the cursor not included): the background, a bar per
 * sample in its grade's colour and height, a mark on top of the bars whose best action is a shot
 * or a chip (`ACTION_MARKS`), and the part not computed yet greyed.
 * @param {object|null} body the last answer of /api/replay/strip
 * @param {{range: number[], css: (g: number) => string}} ramp the grade's colour ramp
 * @param {number} duration
 * @param {number} w
 * @param {number} h
 * @returns {object[]} `{x, y, w, h, fill}`
 */
export function stripRects(body, ramp, duration, w, h) {
  const rects = [{ x: 0, y: 0, w, h, fill: BACKGROUND }];
  const samples = body && Array.isArray(body.samples) ? body.samples : [];
  const actionAt = new Map(samples.filter((s) => s && ACTION_MARKS[s.action]).map((s) => [s.t, s.action]));
  const marks = [];
  for (const b of stripBars(samples, ramp.range, duration)) {
    const x = xOfTime(b.t0, w, duration);
    const bh = Math.max(2, b.h * h);
    const bw = Math.max(1, xOfTime(b.t1, w, duration) - x);
    rects.push({ x, y: h - bh, w: bw, h: bh, fill: ramp.css(b.grade) });
    const kind = actionAt.get(b.t0);
    if (kind) marks.push({ x, y: 0, w: bw, h: Math.max(2, h * MARK_SHARE), fill: ACTION_MARKS[kind] });
  }
  rects.push(...marks);
  if (body && body.done < 1 && samples.length) {
    rects.push({ x: xOfTime(samples[samples.length - 1].t, w, duration), y: 0, w, h, fill: NOT_YET });
  }
  return rects;
}

/**
 * The grade strip of the replay.
 * @param {{strip: HTMLCanvasElement, stripStatus: HTMLElement, momentsStatus: HTMLElement}} els
 * @param {object} bar the Games bar (games-view.js): `api`, `session`, `duration()`, `ramp()`
 * @param {object} hooks `{seek(t), redraw(), moments(my), whole(my)}`: redraw the timeline and the
 *   strip; load the moments; the strip is whole (the timeline may learn who had the ball)
 * @returns {object} `{state, reset(), start(), stop(), draw(info, t), done(), samples()}`
 */
export function createStrip(els, bar, hooks) {
  const strip = { state: { body: null, timer: null }, els, bar, hooks };
  els.strip.addEventListener("click", (ev) => hooks.seek(timeOfClick(els.strip, ev, bar.duration())));
  return {
    state: strip.state,
    reset() {
      strip.state.body = null;
    },
    start() {
      els.stripStatus.textContent = "grade strip: computing…";
      poll(strip);
    },
    stop: () => stop(strip),
    draw(info, t) {
      const [w, h] = canvasSize(els.strip);
      const rects = stripRects(strip.state.body, bar.ramp(), info.duration, w, h);
      paint(els.strip.getContext("2d"), [...rects, cursorRect(t, w, h, info.duration)]);
    },
    done: () => (strip.state.body ? strip.state.body.done : null),
    samples: () => (strip.state.body ? strip.state.body.samples : []),
  };
}

function stop(strip) {
  clearTimeout(strip.state.timer);
  strip.state.timer = null;
}

/** Ask for the strip; again later while it is not whole (answers of an older replay are dropped). */
async function poll(strip) {
  const { state, els, bar, hooks } = strip;
  const my = bar.session.gen;
  const keep = () => bar.session.mode === "replay" && my === bar.session.gen;
  const again = () => poll(strip);
  try {
    state.body = await bar.api("/api/replay/strip");
  } catch (e) {
    if (!keep()) return;
    els.stripStatus.textContent = stripFailure(e);
    state.timer = setTimeout(again, STRIP_RETRY_MS);
    return;
  }
  if (!keep()) return;
  hooks.redraw();
  const p = stripProgress(state.body);
  els.stripStatus.textContent = p.status;
  if (p.momentsStatus !== null) els.momentsStatus.textContent = p.momentsStatus;
  if (p.again !== null) state.timer = setTimeout(again, p.again);
  if (p.moments) hooks.moments(my);
  if (p.whole) await hooks.whole(keep);
}
