/* The replay's player controls: the playback's state transitions (games-player.js). */

import { assert, test } from "./harness.js";
import { changeSpeed, createPlayback, frameQuery, frameShown, seekTo, startPlaying, stopPlaying } from "/static/js/games-player.js";

test("a new playback is paused at the start", () => {
  assert.deepEqual(createPlayback(), { cur: 0, run: null, fetching: false });
});

test("play starts from the time shown, or from the start when it is at the end", () => {
  const p = createPlayback();
  p.cur = 12.5;
  assert.deepEqual(startPlaying(p, 1000, 2, 60), { t0: 12.5, wall0: 1000, speed: 2 });
  const q = createPlayback();
  q.cur = 60 - 1e-7;
  startPlaying(q, 500, 1, 60);
  assert.equal(q.cur, 0);
  assert.deepEqual(q.run, { t0: 0, wall0: 500, speed: 1 });
});

test("a seek clamps to the log and, while playing, the run goes on from there", () => {
  const p = createPlayback();
  assert.equal(seekTo(p, -3, 0, 60), false);
  assert.equal(p.cur, 0);
  assert.equal(seekTo(p, 75, 0, 60), false);
  assert.equal(p.cur, 60);
  p.cur = 1;
  startPlaying(p, 1000, 4, 60);
  assert.equal(seekTo(p, 30, 2500, 60), true);
  assert.deepEqual(p.run, { t0: 30, wall0: 2500, speed: 4 });
  assert.equal(p.cur, 30);
});

test("a new speed while playing goes on from where the run is; paused it changes nothing", () => {
  const p = createPlayback();
  assert.equal(changeSpeed(p, 2, 1000, 60), false);
  assert.equal(p.run, null);
  p.cur = 10;
  startPlaying(p, 1000, 1, 60);
  assert.equal(changeSpeed(p, 0.5, 3000, 60), true); // 2 s at 1x: at 12 s
  assert.deepEqual(p.run, { t0: 12, wall0: 3000, speed: 0.5 });
});

test("stopping says where the run was, clamped at the end of the log", () => {
  const p = createPlayback();
  assert.equal(stopPlaying(p, 0, 60), null);
  p.cur = 58;
  startPlaying(p, 0, 2, 60);
  assert.close(stopPlaying(p, 500, 60), 59);
  assert.equal(p.run, null);
  startPlaying(p, 0, 4, 60);
  assert.equal(stopPlaying(p, 60000, 60), 60);
});

test("a frame shown sets the time when it has one", () => {
  const p = createPlayback();
  frameShown(p, { t: 7.25, frame: 3 });
  assert.equal(p.cur, 7.25);
  frameShown(p, { frame: 4 });
  assert.equal(p.cur, 7.25);
});

test("frame requests carry the time in full and the step only when there is one", () => {
  assert.equal(frameQuery(1.2345678), "/api/replay/frame?t=1.2345678");
  assert.equal(frameQuery(0.1 + 0.2, -1), "/api/replay/frame?t=0.30000000000000004&step=-1");
  assert.equal(frameQuery(3, 1), "/api/replay/frame?t=3&step=1");
  assert.equal(frameQuery(1e-7), "/api/replay/frame?t=1e-7");
});
