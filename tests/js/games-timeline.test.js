/* The replay's timeline: its rectangles and words (games-timeline.js). */

import { assert, test } from "./harness.js";
import { colourOf } from "/static/js/games.js";
import { OURS, THEIRS, cursorRect, timelineLabel, timelineRects } from "/static/js/games-timeline.js";

const INFO = {
  duration: 10,
  stages: [{ t: 0, stage: "NORMAL_FIRST_HALF" }],
  commands: [
    { t: 0, command: "HALT" },
    { t: 5, command: "FORCE_START" },
  ],
  possession: [],
};

test("the timeline's bands: stages on top, possession in the middle, commands with a tick at the bottom", () => {
  const rects = timelineRects({ ...INFO, possession: [{ t0: 2, t1: 4, ours: true }, { t0: 6, t1: 7, ours: false }] }, [], 100, 31);
  assert.deepEqual(rects, [
    { x: 0, y: 0, w: 100, h: 10, fill: colourOf("NORMAL_FIRST_HALF") },
    { x: 0, y: 10, w: 100, h: 10, fill: "#e6eaee" },
    { x: 20, y: 10, w: 20, h: 10, fill: OURS },
    { x: 60, y: 10, w: 10, h: 10, fill: THEIRS },
    { x: 0, y: 20, w: 50, h: 11, fill: colourOf("HALT"), alpha: 0.55 },
    { x: 0, y: 20, w: 1, h: 11, fill: "#1d232b" },
    { x: 50, y: 20, w: 50, h: 11, fill: colourOf("FORCE_START"), alpha: 0.55 },
    { x: 50, y: 20, w: 1, h: 11, fill: "#1d232b" },
  ]);
});

test("without the log's possession the strip's samples say where we had the ball", () => {
  const samples = [
    { t: 1, possessor: 3 },
    { t: 2, possessor: null },
  ];
  const middle = timelineRects(INFO, samples, 100, 30).filter((r) => r.y === 10 && r.fill === OURS);
  assert.deepEqual(middle, [{ x: 10, y: 10, w: 10, h: 10, fill: OURS }]);
});

test("a span shorter than a pixel is drawn a pixel wide", () => {
  const rects = timelineRects({ ...INFO, commands: [{ t: 9.999, command: "STOP" }] }, [], 100, 30);
  const stop = rects.find((r) => r.alpha === 0.55);
  assert.close(stop.w, 1);
});

test("the cursor is two pixels wide at the time", () => {
  assert.deepEqual(cursorRect(2.5, 100, 30, 10), { x: 24, y: 0, w: 2, h: 30, fill: "#111" });
  assert.equal(cursorRect(99, 100, 30, 10).x, 99);
});

test("the timeline's label names the stage and the referee's command at the time", () => {
  assert.equal(
    timelineLabel(INFO, 6),
    "Timeline of the game: at 0:06.0 the stage is NORMAL_FIRST_HALF and the referee says FORCE_START. Click to go to a time.",
  );
  assert.equal(
    timelineLabel({ duration: 3, stages: [], commands: [] }, 1),
    "Timeline of the game: at 0:01.0 the stage is unknown and the referee says nothing. Click to go to a time.",
  );
});
