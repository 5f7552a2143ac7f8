/* The key and "how to read this" (key.js) and the speed boxes' parsing (scene.js). */

import { assert, test } from "./harness.js";
import { servedModel } from "./fixtures.js";
import { keyMarkers, readingNotes } from "/static/js/key.js";
import { parseSpeeds } from "/static/js/scene.js";

test("the key names every marker of the field", () => {
  const names = keyMarkers().map((m) => m.marker);
  for (const m of ["teammate", "rival", "possessor", "selection", "pass-line", "best-pass", "receiver-run", "disk", "candidate", "trail"]) {
    assert.ok(names.includes(m), m);
  }
});

test("the notes take the grade range and input labels from the model", async () => {
  const model = await servedModel();
  const notes = readingNotes(model, [0, 20], { ball: 6, robot: 2 });
  const text = notes.map((n) => n.text).join(" ");
  assert.ok(text.includes("from 0 to 20"), text);
  assert.ok(text.includes("line danger and receiver danger above 3"), text);
  assert.ok(text.includes("6 m/s") && text.includes("2 m/s"), text);
});

test("speeds: positive, at most 1000, the ball faster", () => {
  assert.deepEqual(parseSpeeds("6", "2"), { value: { ball: 6, robot: 2 }, problems: { ball: "", robot: "" } });
  assert.deepEqual(parseSpeeds("6,5", " 2 ").value, { ball: 6.5, robot: 2 });
  assert.ok(parseSpeeds("2", "2").problems.ball.includes("must be faster than the robots"));
  assert.equal(parseSpeeds("2", "2").value, null);
  assert.ok(parseSpeeds("6", "0").problems.robot.includes("must be more than 0"));
  assert.ok(parseSpeeds("6", "-1").problems.robot.includes("must be more than 0"));
  assert.ok(parseSpeeds("2000", "1").problems.ball.includes("at most 1000"));
  assert.ok(parseSpeeds("", "1").problems.ball.includes("empty"));
  assert.ok(parseSpeeds("x", "1").problems.ball.includes("not a number"));
});
