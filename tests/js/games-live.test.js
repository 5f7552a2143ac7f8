/* The live view: the newest frame, drawn once, and a silent stream (games-live.js). */

import { assert, test } from "./harness.js";
import { LIVE_SILENT_MS, createLive, isSilent, receive, takeFresh } from "/static/js/games-live.js";

test("the first frame, later frames and a message that is not JSON", () => {
  const live = createLive();
  assert.equal(receive(live, '{"frame": 1}', 100), "first");
  assert.deepEqual(live.newest, { frame: 1 });
  assert.equal(live.newestAt, 100);
  assert.equal(receive(live, '{"frame": 2}', 120), "frame");
  assert.equal(receive(live, "not json", 140), "bad");
  assert.deepEqual(live.newest, { frame: 2 });
  assert.equal(live.newestAt, 120);
});

test("the newest frame is drawn once, and only the newest", () => {
  const live = createLive();
  assert.equal(takeFresh(live), null);
  receive(live, '{"frame": 1}', 0);
  receive(live, '{"frame": 2}', 10);
  assert.deepEqual(takeFresh(live), { frame: 2 });
  assert.equal(takeFresh(live), null);
  receive(live, '{"frame": 3}', 20);
  assert.deepEqual(takeFresh(live), { frame: 3 });
});

test("a stream is silent only after a frame and past the limit", () => {
  const live = createLive();
  assert.equal(isSilent(live, 1e6), false);
  receive(live, "{}", 1000);
  assert.equal(isSilent(live, 1000 + LIVE_SILENT_MS), false);
  assert.equal(isSilent(live, 1001 + LIVE_SILENT_MS), true);
});
