/* Number formatting (format.js). */

import { assert, test } from "./harness.js";
import { fmt, fmtPoint, tick, timingText } from "/static/js/format.js";
import { serverTimingMs } from "/static/js/api.js";

test("a missing value is ∞", () => {
  assert.equal(fmt(null), "∞");
  assert.equal(fmt(undefined), "∞");
  assert.equal(fmt(Infinity), "∞");
  assert.equal(fmt(NaN), "∞");
});

test("two decimals by default, or as asked", () => {
  assert.equal(fmt(3.14159), "3.14");
  assert.equal(fmt(2), "2.00");
  assert.equal(fmt(2.25, 1), "2.3");
  assert.equal(fmt(7.5, 0), "8");
});

test("negative numbers take the unicode minus", () => {
  assert.equal(fmt(-1.5), "−1.50");
  assert.equal(fmt(-12.345, 1), "−12.3");
});

test("zero never shows a minus sign (−0, tiny negatives)", () => {
  assert.equal(fmt(-0), "0.00");
  assert.equal(fmt(-0.001), "0.00");
  assert.equal(fmt(-0.04, 1), "0.0");
  assert.equal(fmt(-0.4, 0), "0");
  assert.equal(fmt(-0.006), "−0.01", "a value that rounds away from zero keeps its sign");
});

test("a point is (x, y)", () => {
  assert.equal(fmtPoint([1, -2]), "(1.00, −2.00)");
  assert.equal(fmtPoint([-0.04, 2.26], 1), "(0.0, 2.3)");
  assert.equal(fmtPoint([null, 0]), "(∞, 0.00)");
});

test("ticks are short plain numbers", () => {
  assert.equal(tick(20), "20");
  assert.equal(tick(2.5), "2.5");
  assert.equal(tick(1 / 3), "0.33");
});

test("the timing line names the server's time and the round trip", () => {
  assert.equal(timingText(1.234, 29.4), "plan 1.2 ms on the server, 29 ms round trip");
  assert.equal(timingText(12.6, 40), "plan 13 ms on the server, 40 ms round trip");
  assert.equal(timingText(null, 29.4), "plan: 29 ms round trip");
});

test("a Server-Timing header gives the named metric's duration", () => {
  assert.equal(serverTimingMs("plan;dur=1.234", "plan"), 1.234);
  assert.equal(serverTimingMs("db;dur=3, plan;desc=\"x\";dur=0.5", "plan"), 0.5);
  assert.equal(serverTimingMs("grade_map;dur=7", "plan"), null);
  assert.equal(serverTimingMs(null, "plan"), null);
  assert.equal(serverTimingMs("plan", "plan"), null);
});
