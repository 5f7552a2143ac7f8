/* Watching games: the pure parts (no DOM). A frame of the live stream or of a replay
 * (GET /api/live/stream, /api/live/frame, /api/replay/frame) becomes what the field draws; the
 * clock of a replay, the timeline's segments, the frames-per-second meter and the words of the
 * status line.
 */

import { fmt } from "./format.js";

/** Replay speeds offered (times the recorded pace). */
export const SPEEDS = [0.25, 0.5, 1, 2, 4];

/**
 * The scene the field draws for a frame: the world's robots (in our frame: we attack +x),
 * its field and possessor, in the scenario's shape (`{field, team, opponents, possessor}`).
 * @param {object} frame a frame JSON (`{t, frame, world, decision, stats}`)
 * @param {object|null} [fallbackField] the field when the frame has none (before any geometry)
 * @returns {object} the scene; robots without a finite position are left out
 * @throws {Error} when the frame has no world, or no field and no fallback (naming the part)
 */
export function frameScene(frame, fallbackField = null) {
  if (!frame || typeof frame !== "object") throw new Error("the frame is not a JSON object");
  const w = frame.world;
  if (!w || typeof w !== "object") throw new Error("the frame has no \"world\"");
  const f = w.field || fallbackField;
  if (!f || !(f.length > 0) || !(f.width > 0)) throw new Error("the frame's world has no \"field\" (length, width)");
  const robots = (list) =>
    (Array.isArray(list) ? list : [])
      .filter((p) => p && Number.isFinite(p.x) && Number.isFinite(p.y) && Number.isInteger(p.id))
      .map((p) => ({ id: p.id, x: p.x, y: p.y }));
  return {
    field: fieldOfFrame(f),
    team: robots(w.team),
    opponents: robots(w.opponents),
    possessor: Number.isInteger(w.possessor) ? w.possessor : null,
  };
}

/**
 * A frame's field as the page draws it: its size, and its defense areas' when it has them
 * (as a scene file's custom field: `defense_width`, `defense_depth` only when both are positive).
 * @param {object} f the frame's `world.field`
 * @returns {{length: number, width: number, goal_width: number, defense_width?: number, defense_depth?: number}}
 */
function fieldOfFrame(f) {
  const out = { length: f.length, width: f.width, goal_width: Number.isFinite(f.goal_width) ? f.goal_width : 0 };
  if (f.defense_width > 0 && f.defense_depth > 0) Object.assign(out, { defense_width: f.defense_width, defense_depth: f.defense_depth });
  return out;
}

/**
 * The plan of a frame (the decision's `plan`, as `fuzzypass plan --json`), or null.
 * @param {object} frame
 * @returns {object|null}
 */
export function framePlan(frame) {
  const d = frame && frame.decision;
  const p = d && d.plan;
  return p && p.best && Array.isArray(p.options) ? p : null;
}

/**
 * The plan the page draws for a frame: its plan with the decision's held `choice` (the pass to
 * make, `fuzzypass.hysteresis`) as `best`, the planner's own best kept as `plannedBest`; the plan
 * itself when the choice is the plan's best or the frame has none (or null without a plan).
 * @param {object} frame
 * @returns {object|null}
 */
export function heldPlan(frame) {
  const plan = framePlan(frame);
  const c = plan && frame.decision.choice;
  const kind = (o) => (o && o.action) || "pass";
  const same = (o) => o && o.receiver === c.receiver && kind(o) === (c.kind || "pass");
  if (!c || typeof c !== "object" || same(plan.best) || !Array.isArray(c.pass_point)) return plan;
  const option = plan.options.find(same);
  if (!option) return plan;
  return { ...plan, best: { ...option, pass_point: c.pass_point }, plannedBest: plan.best };
}

/**
 * An action in words: "pass to me 3", "chip to me 3" or "shot at goal" (a shot has no receiver).
 * @param {string|undefined} kind
 * @param {number|null} receiver
 * @returns {string}
 */
export function actionWords(kind, receiver) {
  if (kind === "shot" || receiver === null || receiver === undefined) return "shot at goal";
  return `${kind === "chip" ? "chip" : "pass"} to me ${receiver}`;
}

/**
 * The held choice in words: "best pass to me 3", or when it is kept though another graded
 * higher "held pass to me 2 (15.9), though me 10 grades 16.3"; a replayed frame adds whether the
 * choice has history ("held since 0:12.0": the frames since then planned in order, or "fresh
 * after a seek"). "" without a plan.
 * @param {object} frame
 * @returns {string}
 */
export function choiceText(frame) {
  const plan = framePlan(frame);
  if (!plan) return "";
  const d = frame.decision;
  const c = d.choice && typeof d.choice === "object" ? d.choice : null;
  let text = c ? `best ${actionWords(c.kind, c.receiver)}` : `best ${actionWords(plan.best.action, plan.best.receiver)}`;
  if (c && c.kept) {
    const other = c.best_receiver === null || c.best_receiver === undefined ? "the shot" : `me ${c.best_receiver}`;
    text = `held ${actionWords(c.kind, c.receiver)} (${fmt(c.grade)}), though ${other} grades ${fmt(c.best_grade)}`;
  }
  const h = d.hold;
  if (h && typeof h === "object") text += h.fresh ? " · choice fresh after a seek" : ` · choice held since ${clock(Number(h.since))}`;
  return text;
}

/**
 * Why a frame has no decision ("" when it has one).
 * @param {object} frame
 * @returns {string}
 */
export function noDecisionReason(frame) {
  if (framePlan(frame)) return "";
  const d = frame && frame.decision;
  if (d && typeof d.reason === "string" && d.reason) return d.reason;
  return d ? "no plan in this frame" : "no decision in this frame";
}

/**
 * Whether two scenes have the same robots (ids per side, in order): the field's robot
 * elements are rebuilt only when they differ.
 * @param {object|null} a
 * @param {object|null} b
 * @returns {boolean}
 */
export function sameRobots(a, b) {
  if (!a || !b) return false;
  for (const side of ["team", "opponents"]) {
    if (a[side].length !== b[side].length) return false;
    for (let i = 0; i < a[side].length; i++) if (a[side][i].id !== b[side][i].id) return false;
  }
  return true;
}

/**
 * Whether two field objects have the same size.
 * @param {object|null} a `{length, width, goal_width, defense_width, defense_depth}`
 * @param {object|null} b
 * @returns {boolean}
 */
export function sameField(a, b) {
  const same = (k) => (a[k] || 0) === (b[k] || 0);
  return !!a && !!b && ["length", "width", "goal_width", "defense_width", "defense_depth"].every(same);
}

/**
 * A time as the page writes it: `m:ss.s` (seconds from the start of the log).
 * @param {number} s seconds
 * @returns {string} e.g. 83.25 -> "1:23.3"
 */
export function clock(s) {
  if (!Number.isFinite(s)) return "—";
  const tenths = Math.round(Math.max(0, s) * 10);
  const m = Math.floor(tenths / 600);
  const rest = (tenths - m * 600) / 10;
  return `${m}:${rest < 10 ? "0" : ""}${rest.toFixed(1)}`;
}

/**
 * Read a time typed by the user: seconds (`83.5`) or minutes and seconds (`1:23.5`).
 * @param {string} text
 * @param {number} duration the log's length (s): the time must lie in [0, duration]
 * @returns {number} seconds
 * @throws {Error} saying what is wrong
 */
export function parseClock(text, duration) {
  const s = String(text).trim();
  if (!s) throw new Error("type a time: seconds (83.5) or minutes:seconds (1:23.5)");
  const m = /^(?:(\d+):)?(\d+(?:\.\d*)?|\.\d+)$/.exec(s);
  if (!m) throw new Error(`"${s}" is not a time: seconds (83.5) or minutes:seconds (1:23.5)`);
  if (m[1] !== undefined && Number(m[2]) >= 60) throw new Error(`"${s}": the seconds after ":" must be below 60`);
  const t = (m[1] === undefined ? 0 : Number(m[1]) * 60) + Number(m[2]);
  if (t > duration + 1e-9) throw new Error(`${clock(t)} is past the end of the log (${clock(duration)})`);
  return t;
}

/**
 * Segments of a step function given at change points: `[{t, [key]}]` -> `[{t0, t1, value}]`,
 * each segment lasting until the next point (the last until `end`). Points are sorted by time;
 * points at or past `end` are left out.
 * @param {object[]} points
 * @param {string} key the value's name in each point ("stage", "command")
 * @param {number} end
 * @returns {{t0: number, t1: number, value: *}[]}
 */
export function segments(points, key, end) {
  const ps = (Array.isArray(points) ? points : []).filter((p) => p && Number.isFinite(p.t) && p.t < end).sort((a, b) => a.t - b.t);
  return ps.map((p, i) => ({ t0: Math.max(0, p.t), t1: i + 1 < ps.length ? ps[i + 1].t : end, value: p[key] }));
}

/**
 * The value of a step function at time t (the last point at or before t), or null.
 * @param {object[]} points `[{t, [key]}]`, sorted by time
 * @param {string} key
 * @param {number} t
 * @returns {*}
 */
export function valueAt(points, key, t) {
  let v = null;
  for (const p of points || []) {
    if (p.t > t) break;
    v = p[key];
  }
  return v;
}

/**
 * A pixel along a timeline of `width` px for time t of a log of `duration` s (clamped to the ends).
 * @param {number} t
 * @param {number} width
 * @param {number} duration
 * @returns {number}
 */
export function xOfTime(t, width, duration) {
  if (!(duration > 0)) return 0;
  return (Math.min(duration, Math.max(0, t)) / duration) * width;
}

/**
 * The time at a pixel of the timeline (the inverse of xOfTime, clamped to the log).
 * @param {number} x
 * @param {number} width
 * @param {number} duration
 * @returns {number}
 */
export function timeOfX(x, width, duration) {
  if (!(width > 0) || !(duration > 0)) return 0;
  return Math.min(duration, Math.max(0, (x / width) * duration));
}

/**
 * A stable colour for a name (a stage, a command): one of a fixed palette, by a hash of the name.
 * @param {string|null} name
 * @returns {string} a CSS colour
 */
export function colourOf(name) {
  const palette = ["#5b8def", "#e39a31", "#43a36d", "#b55fd6", "#d9534f", "#3fb3c2", "#8c7a5b", "#c7b23a"];
  if (!name) return "#9aa6b2";
  let h = 0;
  for (const ch of String(name)) h = (h * 31 + ch.codePointAt(0)) >>> 0;
  return palette[h % palette.length];
}

/**
 * Frames drawn per second: the count of draws in the last `windowMs` ms.
 * @param {number} [windowMs=1000]
 * @returns {{tick: (now: number) => void, fps: (now: number) => number, count: () => number}}
 */
export function createFpsMeter(windowMs = 1000) {
  const times = [];
  let total = 0;
  const drop = (now) => {
    while (times.length && times[0] <= now - windowMs) times.shift();
  };
  return {
    tick(now) {
      times.push(now);
      total += 1;
      drop(now);
    },
    fps(now) {
      drop(now);
      if (times.length < 2) return times.length;
      // over the window, or since the first draw when the meter is younger than the window
      const span = Math.max(now - times[0], 1);
      return span >= windowMs * 0.5 ? (times.length * 1000) / windowMs : ((times.length - 1) * 1000) / span;
    },
    count: () => total,
  };
}

/**
 * The time of a replay playing at `speed` since `wall0` (ms, performance.now()) from `t0` (s),
 * stopped at the end.
 * @param {{t0: number, wall0: number, speed: number}} run
 * @param {number} now ms
 * @param {number} duration s
 * @returns {number} s
 */
export function playbackTime({ t0, wall0, speed }, now, duration) {
  // never before t0: an animation frame's timestamp is when the frame began, which can precede
  // the click that started the run (an earlier time would be a step back: a seek, a fresh choice)
  return Math.min(duration, t0 + (Math.max(0, now - wall0) / 1000) * speed);
}

/**
 * The status line of a frame: frames drawn per second, latency, referee command and stage, and
 * why there is no decision when there is none.
 * @param {object} frame
 * @param {number|null} fps frames drawn per second in the browser (null: not counted, e.g. a replay frame)
 * @returns {string}
 */
export function frameStatus(frame, fps) {
  const parts = [];
  if (fps !== null && fps !== undefined) parts.push(`${fps.toFixed(1)} frames/s drawn`);
  const st = (frame && frame.stats) || {};
  const d = (frame && frame.decision) || {};
  const latency = Number.isFinite(d.latency_ms) ? d.latency_ms : st.latency_ms;
  if (Number.isFinite(latency)) parts.push(`latency ${fmt(latency, 1)} ms`);
  if (Number.isFinite(st.fps)) parts.push(`server ${fmt(st.fps, 1)} frames/s`);
  const w = (frame && frame.world) || {};
  parts.push(`referee ${w.command || "—"}`);
  parts.push(`stage ${w.stage || "—"}`);
  const measured = physicsText(d.physics);
  if (measured) parts.push(measured);
  const why = noDecisionReason(frame);
  parts.push(why ? `no decision: ${why}` : choiceText(frame));
  return parts.join(" · ");
}

/**
 * A decision line's measured physics in words (`--physics measured`), or "" without one; live and
 * replay alike. Before anything is measured it says so; a replayed frame the server's pass over
 * the log has not reached yet (`learning`: `{read, duration}` s, maybe `error`) says how far it got.
 * @param {{source: string, kicks: number, params: Object<string, number>, learning?: {read: number, duration: number, error?: string}}|undefined|null} p
 * @returns {string} e.g. "physics measured, 12 kicks: rolling 0.30 m/s², opponents 2.4 m/s, 2.0 m/s²"
 */
export function physicsText(p) {
  const text = physicsWords(p);
  if (!text) return "";
  const none = p.source !== "measured" && p.kicks === 0 ? " (nothing measured yet)" : "";
  const l = p.learning;
  if (!l || typeof l !== "object") return text + none;
  const where = l.error
    ? `the server could not learn it: ${l.error}`
    : `learned from the log up to ${clock(Number(l.read) || 0)} of ${clock(Number(l.duration) || 0)} so far; ask again for this frame's own`;
  return `${text}${none} (${where})`;
}

function physicsWords(p) {
  if (!p || typeof p !== "object" || !p.params) return "";
  const v = p.params;
  const roll = Number.isFinite(v["ball.acc_roll"]) ? `rolling ${fmt(Math.abs(v["ball.acc_roll"]))} m/s²` : null;
  const speed = Number.isFinite(v["opponent.v_max"]) ? `${fmt(v["opponent.v_max"], 1)} m/s` : null;
  const acc = Number.isFinite(v["opponent.a_max"]) ? `${fmt(v["opponent.a_max"], 1)} m/s²` : null;
  const opp = [speed, acc].filter(Boolean).join(", ");
  const what = [roll, opp ? `opponents ${opp}` : null].filter(Boolean).join(", ");
  const kicks = Number.isInteger(p.kicks) ? `, ${p.kicks} kick${p.kicks === 1 ? "" : "s"}` : "";
  return `physics ${p.source || "?"}${kicks}${what ? `: ${what}` : ""}`;
}

/**
 * A moment of the moments list in words.
 * @param {{t: number, possessor: number|null, receiver: number|null, grade: number|null}} m
 * @returns {string} e.g. "1:23.4 me 3 → me 5, grade 17.20"
 */
export function momentText(m) {
  const who = (id) => (Number.isInteger(id) ? `me ${id}` : "—");
  return `${clock(m.t)} ${who(m.possessor)} → ${who(m.receiver)}, grade ${fmt(m.grade)}`;
}

/**
 * Bars of the grade strip: one per sample, reaching to the next sample's time, its height the
 * grade's place in the range (0..1); samples without a grade have no bar.
 * @param {{t: number, grade: number|null}[]} samples sorted by time
 * @param {number[]} range `[lo, hi]` of the grade
 * @param {number} duration
 * @returns {{t0: number, t1: number, grade: number, h: number}[]}
 */
export function stripBars(samples, range, duration) {
  const [lo, hi] = range;
  const out = [];
  const ss = Array.isArray(samples) ? samples : [];
  for (let i = 0; i < ss.length; i++) {
    const s = ss[i];
    if (!s || !Number.isFinite(s.t) || !Number.isFinite(s.grade)) continue;
    const next = i + 1 < ss.length && Number.isFinite(ss[i + 1].t) ? ss[i + 1].t : Math.min(duration, s.t + 0.25);
    const h = hi > lo ? Math.min(1, Math.max(0, (s.grade - lo) / (hi - lo))) : 1;
    out.push({ t0: s.t, t1: Math.max(next, s.t), grade: s.grade, h });
  }
  return out;
}

/**
 * Where we had the ball, from the grade strip's samples: spans of consecutive samples with a
 * possessor (a sample lasts until the next one; the last one a quarter second).
 * @param {{t: number, possessor: number|null}[]} samples sorted by time
 * @param {number} duration
 * @returns {{t0: number, t1: number, ours: boolean}[]}
 */
export function possessionOfStrip(samples, duration) {
  const out = [];
  const ss = Array.isArray(samples) ? samples.filter((s) => s && Number.isFinite(s.t)) : [];
  for (let i = 0; i < ss.length; i++) {
    if (!Number.isInteger(ss[i].possessor)) continue;
    const t1 = i + 1 < ss.length ? ss[i + 1].t : Math.min(duration, ss[i].t + 0.25);
    const last = out[out.length - 1];
    if (last && Math.abs(last.t1 - ss[i].t) < 1e-9) last.t1 = t1;
    else out.push({ t0: ss[i].t, t1, ours: true });
  }
  return out;
}
