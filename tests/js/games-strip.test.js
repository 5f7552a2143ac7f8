/* The replay's grade strip: what an answer means and what is drawn (games-strip.js). */

import { assert, test } from "./harness.js";
import { STRIP_POLL_MS, STRIP_RETRY_MS, stripFailure, stripProgress, stripRects } from "/static/js/games-strip.js";
import { NOT_ANSWERING } from "/static/js/api.js";

const RAMP = { range: [0, 20], css: (g) => `grade-${g}` };

test("a strip being computed is asked again, and the moments wait", () => {
  assert.deepEqual(stripProgress({ done: 0.376, samples: [] }), {
    status: "grade strip: 37% computed…",
    momentsStatus: "moments: waiting for the grade strip…",
    again: STRIP_POLL_MS,
    moments: false,
    whole: false,
  });
  assert.equal(stripProgress({ samples: [] }).status, "grade strip: 0% computed…");
});

test("a whole strip says its samples and lets the moments load", () => {
  assert.deepEqual(stripProgress({ done: 1, samples: [{}, {}, {}] }), {
    status: "grade strip: 3 samples — click it to go there",
    momentsStatus: null,
    again: null,
    moments: true,
    whole: true,
  });
});

test("a strip that stopped says why; the moments load, nothing is asked again", () => {
  const p = stripProgress({ done: 0.5, samples: [], error: "the log ends early" });
  assert.equal(p.status, "grade strip stopped: the log ends early");
  assert.equal(p.again, null);
  assert.ok(p.moments && !p.whole);
});

test("a failed request is asked again later, in the server's words or as not answering", () => {
  assert.equal(stripFailure({ message: "500 Internal Server Error" }), "grade strip: 500 Internal Server Error — asking again…");
  assert.equal(stripFailure({ network: true, message: "x" }), `grade strip: ${NOT_ANSWERING} — asking again…`);
  assert.equal(STRIP_RETRY_MS, 4 * STRIP_POLL_MS);
});

test("the strip's bars: the grade's height and colour, at least two pixels high", () => {
  const body = { done: 1, samples: [{ t: 0, grade: 10 }, { t: 5, grade: 0 }, { t: 7.5, grade: null }] };
  assert.deepEqual(stripRects(body, RAMP, 10, 100, 40), [
    { x: 0, y: 0, w: 100, h: 40, fill: "#f3f5f7" },
    { x: 0, y: 20, w: 50, h: 20, fill: "grade-10" },
    { x: 50, y: 38, w: 25, h: 2, fill: "grade-0" },
  ]);
});

test("the part of the log not computed yet is greyed from the last sample", () => {
  const body = { done: 0.5, samples: [{ t: 0, grade: 20 }, { t: 2.5, grade: 20 }] };
  const rects = stripRects(body, RAMP, 10, 100, 40);
  assert.deepEqual(rects[rects.length - 1], { x: 25, y: 0, w: 100, h: 40, fill: "rgba(150, 160, 170, 0.35)" });
  assert.deepEqual(stripRects(null, RAMP, 10, 100, 40), [{ x: 0, y: 0, w: 100, h: 40, fill: "#f3f5f7" }]);
});
