/* Watching games: the pure helpers (games.js). */

import { assert, test } from "./harness.js";
import {
  SPEEDS,
  actionWords,
  clock,
  colourOf,
  createFpsMeter,
  choiceText,
  framePlan,
  frameScene,
  frameStatus,
  heldPlan,
  momentText,
  noDecisionReason,
  parseClock,
  physicsText,
  playbackTime,
  possessionOfStrip,
  sameField,
  sameRobots,
  segments,
  stripBars,
  timeOfX,
  valueAt,
  xOfTime,
} from "/static/js/games.js";

const FIELD = { length: 9, width: 6, goal_width: 1 };
const PLAN = { possessor: 1, best: { receiver: 3, grade: 12.5, pass_point: [1, 2] }, options: [] };

function frame(overrides = {}) {
  return {
    t: 2.5,
    frame: 150,
    world: {
      team: [
        { id: 1, x: 0, y: 0, orientation: 0 },
        { id: 3, x: 2, y: 1, orientation: 1 },
      ],
      opponents: [{ id: 7, x: -1, y: -1, orientation: 0 }],
      ball: [0.1, 0],
      possessor: 1,
      field: FIELD,
      command: "FORCE_START",
      stage: "NORMAL_FIRST_HALF",
    },
    decision: { reason: null, plan: PLAN, latency_ms: 2.25 },
    stats: { fps: 59.9, latency_ms: 2.25, skipped: 0, dropped: {} },
    ...overrides,
  };
}

test("a frame's world becomes a scene in the scenario's shape", () => {
  const s = frameScene(frame());
  assert.deepEqual(s, {
    field: FIELD,
    team: [
      { id: 1, x: 0, y: 0 },
      { id: 3, x: 2, y: 1 },
    ],
    opponents: [{ id: 7, x: -1, y: -1 }],
    possessor: 1,
  });
});

test("robots without a finite position are left out, a missing possessor is null", () => {
  const f = frame();
  f.world.team.push({ id: 4, x: null, y: 1 });
  f.world.possessor = null;
  const s = frameScene(f);
  assert.deepEqual(
    s.team.map((p) => p.id),
    [1, 3],
  );
  assert.equal(s.possessor, null);
});

test("a frame without a world or a field is refused, naming the part", () => {
  assert.throws(() => frameScene({}), /"world"/);
  assert.throws(() => frameScene({ world: { team: [] } }), /"field"/);
  assert.throws(() => frameScene(null), /not a JSON object/);
});

test("the plan and the reason of no decision", () => {
  assert.equal(framePlan(frame()), PLAN);
  assert.equal(noDecisionReason(frame()), "");
  const none = frame({ decision: { reason: "the referee says STOP", plan: null } });
  assert.equal(framePlan(none), null);
  assert.equal(noDecisionReason(none), "the referee says STOP");
  assert.equal(noDecisionReason(frame({ decision: null })), "no decision in this frame");
});

test("the held choice is the pass drawn; kept though another graded higher, both grades are said", () => {
  const options = [
    { receiver: 3, grade: 16.3, pass_point: [1, 2], move: 0.5 },
    { receiver: 2, grade: 15.9, pass_point: [2.2, 0.1], move: 0.2 },
  ];
  const plan = { possessor: 1, best: options[0], options };
  const choice = { kind: "pass", receiver: 2, pass_point: [2.26, 0.1], grade: 15.9, kept: true, switched: null, best_receiver: 3, best_grade: 16.3 };
  const kept = frame({ decision: { plan, choice, latency_ms: 2.3 } });
  const drawn = heldPlan(kept);
  assert.equal(drawn.best.receiver, 2);
  assert.deepEqual(drawn.best.pass_point, [2.26, 0.1]);
  assert.equal(drawn.best.move, 0.2);
  assert.equal(drawn.plannedBest, options[0]);
  assert.equal(drawn.options, options); // the table's options as planned
  assert.equal(choiceText(kept), "held pass to me 2 (15.90), though me 3 grades 16.30");
  assert.ok(frameStatus(kept, null).endsWith("held pass to me 2 (15.90), though me 3 grades 16.30"));
  const same = frame({ decision: { plan, choice: { ...choice, receiver: 3, kept: false }, hold: { fresh: true, since: 4 } } });
  assert.equal(heldPlan(same), plan);
  assert.equal(choiceText(same), "best pass to me 3 · choice fresh after a seek");
  const walked = frame({ decision: { plan, choice, hold: { fresh: false, since: 72.5 } } });
  assert.ok(choiceText(walked).endsWith(" · choice held since 1:12.5"), choiceText(walked));
  assert.equal(heldPlan(frame()), PLAN); // no choice (an older server): the plan's best
  assert.equal(choiceText(frame({ decision: { plan: null } })), "");
});

test("the status line names fps, latency, command, stage and the best pass or why there is none", () => {
  const s = frameStatus(frame(), 47.26);
  assert.equal(s, "47.3 frames/s drawn · latency 2.3 ms · server 59.9 frames/s · referee FORCE_START · stage NORMAL_FIRST_HALF · best pass to me 3");
  const none = frame({ decision: { reason: "the referee says STOP", plan: null } });
  none.world.command = null;
  const t = frameStatus(none, null);
  assert.ok(!t.includes("frames/s drawn"), t);
  assert.ok(t.includes("referee —") && t.endsWith("no decision: the referee says STOP"), t);
});

test("a measured physics is in the status line, in words", () => {
  const physics = { source: "measured", kicks: 12, params: { "ball.acc_roll": -0.3, "opponent.v_max": 2.4, "opponent.a_max": 2.0 } };
  assert.equal(physicsText(physics), "physics measured, 12 kicks: rolling 0.30 m/s², opponents 2.4 m/s, 2.0 m/s²");
  assert.equal(physicsText({ source: "default", kicks: 1, params: {} }), "physics default, 1 kick");
  assert.equal(physicsText(null), "");
  const s = frameStatus(frame({ decision: { ...frame().decision, physics } }), null);
  assert.ok(s.includes(" · physics measured, 12 kicks: rolling 0.30 m/s²"), s);
  assert.ok(!frameStatus(frame(), null).includes("physics"));
});

test("a replayed frame's measured physics says when nothing is measured and how far the server got", () => {
  const none = { source: "default", kicks: 0, params: { "ball.acc_roll": -0.35 } };
  assert.equal(physicsText(none), "physics default, 0 kicks: rolling 0.35 m/s² (nothing measured yet)");
  const learning = { source: "measured", kicks: 3, params: {}, learning: { read: 83.5, duration: 600 } };
  assert.ok(physicsText(learning).startsWith("physics measured, 3 kicks (learned from the log up to 1:23.5 of 10:00.0 so far"), physicsText(learning));
  const broken = { ...learning, learning: { read: 0, duration: 600, error: "the process ended early" } };
  assert.ok(physicsText(broken).endsWith("(the server could not learn it: the process ended early)"), physicsText(broken));
});

test("same robots and same field", () => {
  const a = frameScene(frame());
  const b = frameScene(frame());
  b.team[1].x = 5; // moved: still the same robots
  assert.ok(sameRobots(a, b));
  b.team.pop();
  assert.ok(!sameRobots(a, b));
  assert.ok(!sameRobots(null, a));
  assert.ok(sameField(FIELD, { ...FIELD }));
  assert.ok(!sameField(FIELD, { ...FIELD, width: 7 }));
});

test("clock writes minutes, seconds and tenths", () => {
  assert.equal(clock(0), "0:00.0");
  assert.equal(clock(83.25), "1:23.3");
  assert.equal(clock(59.96), "1:00.0");
  assert.equal(clock(600), "10:00.0");
  assert.equal(clock(NaN), "—");
});

test("parseClock reads seconds and minutes:seconds and says what is wrong", () => {
  assert.equal(parseClock("83.5", 600), 83.5);
  assert.equal(parseClock(" 1:23.5 ", 600), 83.5);
  assert.equal(parseClock("2:05", 600), 125);
  assert.equal(parseClock(".5", 600), 0.5);
  assert.throws(() => parseClock("", 600), /type a time/);
  assert.throws(() => parseClock("abc", 600), /"abc" is not a time/);
  assert.throws(() => parseClock("-3", 600), /not a time/);
  assert.throws(() => parseClock("1:75", 600), /below 60/);
  assert.throws(() => parseClock("11:00", 600), /past the end of the log \(10:00\.0\)/);
});

test("segments of a step function end at the next point or the end", () => {
  const pts = [
    { t: 5, stage: "B" },
    { t: 0, stage: "A" },
    { t: 30, stage: "late" },
  ];
  assert.deepEqual(segments(pts, "stage", 20), [
    { t0: 0, t1: 5, value: "A" },
    { t0: 5, t1: 20, value: "B" },
  ]);
  assert.deepEqual(segments(null, "stage", 20), []);
  assert.equal(valueAt([{ t: 0, c: "HALT" }, { t: 3, c: "STOP" }], "c", 2.9), "HALT");
  assert.equal(valueAt([{ t: 0, c: "HALT" }, { t: 3, c: "STOP" }], "c", 3), "STOP");
  assert.equal(valueAt([{ t: 1, c: "HALT" }], "c", 0.5), null);
});

test("time and pixel along the timeline are inverse and clamped", () => {
  assert.equal(xOfTime(5, 200, 20), 50);
  assert.equal(timeOfX(50, 200, 20), 5);
  assert.equal(xOfTime(-1, 200, 20), 0);
  assert.equal(xOfTime(99, 200, 20), 200);
  assert.equal(timeOfX(250, 200, 20), 20);
  assert.equal(timeOfX(10, 0, 20), 0);
  assert.equal(xOfTime(3, 200, 0), 0);
});

test("a replay's time runs at its speed and stops at the end", () => {
  const run = { t0: 10, wall0: 1000, speed: 4 };
  assert.close(playbackTime(run, 1500, 60), 12);
  assert.close(playbackTime({ ...run, speed: 0.25 }, 3000, 60), 10.5);
  assert.equal(playbackTime(run, 1e6, 60), 60);
  assert.equal(playbackTime(run, 990, 60), 10); // a frame stamped before the click: still at t0
  assert.deepEqual(SPEEDS, [0.25, 0.5, 1, 2, 4]);
});

test("the fps meter counts the draws of the last second", () => {
  const m = createFpsMeter(1000);
  for (let i = 0; i <= 60; i++) m.tick(i * (1000 / 30)); // 30 a second for 2 s
  assert.close(m.fps(2000), 30, 1.01);
  assert.equal(m.count(), 61);
  assert.equal(m.fps(5000), 0); // nothing drawn for 3 s
});

test("strip bars reach the next sample and skip samples without a grade", () => {
  const bars = stripBars(
    [
      { t: 0, grade: 0 },
      { t: 0.25, grade: null },
      { t: 0.5, grade: 20 },
      { t: 0.75, grade: 50 },
    ],
    [0, 20],
    1,
  );
  assert.deepEqual(bars, [
    { t0: 0, t1: 0.25, grade: 0, h: 0 },
    { t0: 0.5, t1: 0.75, grade: 20, h: 1 },
    { t0: 0.75, t1: 1, grade: 50, h: 1 },
  ]);
});

test("a moment in words, and stable colours per name", () => {
  assert.equal(momentText({ t: 83.25, possessor: 2, receiver: 5, grade: 17.204 }), "1:23.3 me 2 → me 5, grade 17.20");
  assert.equal(momentText({ t: 1, possessor: null, receiver: null, grade: null }), "0:01.0 — → —, grade ∞");
  assert.equal(colourOf("STOP"), colourOf("STOP"));
  assert.ok(/^#[0-9a-f]{6}$/.test(colourOf("FORCE_START")));
  assert.equal(colourOf(null), "#9aa6b2");
});

test("possession spans from the strip join consecutive samples with a possessor", () => {
  const ss = [
    { t: 0, possessor: null },
    { t: 0.25, possessor: 2 },
    { t: 0.5, possessor: 3 },
    { t: 0.75, possessor: null },
    { t: 1, possessor: 2 },
  ];
  assert.deepEqual(possessionOfStrip(ss, 1.1), [
    { t0: 0.25, t1: 0.75, ours: true },
    { t0: 1, t1: 1.1, ours: true },
  ]);
  assert.deepEqual(possessionOfStrip(null, 5), []);
});

test("a frame without a field takes the fallback field", () => {
  const f = frame();
  f.world.field = null;
  assert.deepEqual(frameScene(f, FIELD).field, FIELD);
  assert.throws(() => frameScene(f), /"field"/);
});

test("a held choice names its action: a shot has no receiver, a chip says so", () => {
  assert.equal(actionWords("shot", null), "shot at goal");
  assert.equal(actionWords("chip", 4), "chip to me 4");
  assert.equal(actionWords(undefined, 2), "pass to me 2");
  const shotPlan = {
    possessor: 1,
    best: { action: "shot", receiver: null, grade: 19.7, pass_point: [6, 0] },
    options: [
      { action: "shot", receiver: null, grade: 19.7, pass_point: [6, 0] },
      { action: "chip", receiver: 2, grade: 17.0, pass_point: [1, 1] },
      { action: "pass", receiver: 2, grade: 16.0, pass_point: [1, 2] },
    ],
  };
  const held = {
    decision: {
      plan: shotPlan,
      choice: { kind: "pass", receiver: 2, grade: 16.0, pass_point: [1, 2], kept: true, best_receiver: null, best_grade: 19.7 },
    },
  };
  assert.equal(choiceText(held), "held pass to me 2 (16.00), though the shot grades 19.70");
  assert.equal(heldPlan(held).best.action, "pass"); // the pass to me 2, not the chip to it
  const shooting = { decision: { plan: shotPlan, choice: { kind: "shot", receiver: null, grade: 19.7, pass_point: [6, 0] } } };
  assert.equal(choiceText(shooting), "best shot at goal");
  assert.equal(heldPlan(shooting), shotPlan);
});
