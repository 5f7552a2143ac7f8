/* The Games bar: the session's generations and the view's title (games-view.js). */

import { assert, test } from "./harness.js";
import { createSession, modeTitle } from "/static/js/games-view.js";

test("every action takes a new generation; only the newest is current", () => {
  const s = createSession();
  assert.equal(s.mode, null);
  const a = s.next();
  const b = s.next();
  assert.equal(b, a + 1);
  assert.ok(s.is(b));
  assert.ok(!s.is(a));
});

test("the games view's title names the mode and the replay's log", () => {
  assert.equal(modeTitle("live", null), "Live game");
  assert.equal(modeTitle("replay", { name: "game.log.gz" }), "Replay: game.log.gz");
  assert.equal(modeTitle("replay", null), "Replay: ");
  assert.equal(modeTitle(null, { name: "x" }), "");
});
