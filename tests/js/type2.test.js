/* Interval type-2 systems on the page: the footprint of uncertainty of each set (plots.js), the
 * system panel's words for the kind of system, the Rule Viewer's intervals (rule-viewer.js).
 */

import { assert, test } from "./harness.js";
import { fouPolygon, isType2Term, mfPlot } from "/static/js/plots.js";
import { intervalText, outputLine } from "/static/js/rule-viewer.js";
import { systemKind } from "/static/js/system-panel.js";

/** A variable of /api/system with one type-2 set (a triangle, lower at 0.8 with its feet moved in) and one type-1 set. */
function variable() {
  const x = [0, 1, 2, 3, 4];
  return {
    name: "v",
    range: [0, 4],
    x,
    terms: [
      { name: "mid", curve: [0, 0.5, 1, 0.5, 0], lower: [0, 0.2, 0.8, 0.2, 0] },
      { name: "plain", curve: [0, 0, 0, 0.5, 1] },
    ],
  };
}

/** `[x, y]` pairs of an SVG points attribute. */
const pairs = (text) => text.trim().split(/\s+/).map((p) => p.split(",").map(Number));

test("the polygon of a footprint runs along the upper curve and back along the lower one", () => {
  const up = [[0, 10], [1, 5], [2, 10]];
  const low = [[0, 10], [1, 8], [2, 10]];
  assert.deepEqual(fouPolygon(up, low), [[0, 10], [1, 5], [2, 10], [2, 10], [1, 8], [0, 10]]);
  assert.deepEqual(low, [[0, 10], [1, 8], [2, 10]], "the lower curve is not reversed in place");
});

test("a set is type-2 when it has a lower curve as long as its curve", () => {
  const [t2, t1] = variable().terms;
  assert.equal(isType2Term(t2), true);
  assert.equal(isType2Term(t1), false);
  assert.equal(isType2Term({ curve: [], lower: [] }), false, "a Sugeno output's set has no curve");
  assert.equal(isType2Term({ curve: [0, 1], lower: [0] }), false);
});

test("mfPlot fills each type-2 set's footprint, the lower curve under the upper, and leaves type-1 sets alone", () => {
  const s = mfPlot(variable(), { w: 200, h: 100 });
  const fou = s.querySelectorAll("polygon.fou");
  assert.equal(fou.length, 1);
  assert.equal(fou[0].dataset.term, "mid");
  const upper = pairs(s.querySelector("polyline[data-curve='upper']").getAttribute("points"));
  const lower = pairs(s.querySelector("polyline.mf-lower").getAttribute("points"));
  assert.equal(upper.length, 5);
  for (let i = 0; i < 5; i++) {
    assert.equal(lower[i][0], upper[i][0], "the same x");
    assert.ok(lower[i][1] >= upper[i][1], `point ${i}: lower at or below the upper (SVG y grows downward)`);
  }
  assert.ok(lower[2][1] > upper[2][1], "at the peak the lower curve (0.8) is strictly below the upper (1)");
  assert.deepEqual(pairs(fou[0].getAttribute("points")), [...upper, ...[...lower].reverse()]);
  const plain = s.querySelectorAll("polyline[data-term='plain']");
  assert.equal(plain.length, 1, "a type-1 set: one curve, no lower one");
  assert.equal(plain[0].getAttribute("class"), "mf");
  assert.equal(plain[0].dataset.curve, undefined);
});

test("a type-1 variable draws exactly as before: one polyline per set, no footprint", () => {
  const v = variable();
  for (const t of v.terms) delete t.lower;
  const s = mfPlot(v, { w: 200, h: 100 });
  assert.equal(s.querySelectorAll("polygon").length, 0);
  assert.equal(s.querySelectorAll("polyline.mf").length, 2);
  assert.equal(s.querySelectorAll(".mf-lower, .interval-line").length, 0);
});

test("a type-2 output's plot fills both aggregated curves and marks [y_l, y_r]", () => {
  const v = variable();
  const xs = v.x;
  const s = mfPlot(v, { w: 200, h: 100, labels: false, value: 2, fillCurve: [xs, [0, 0.5, 0.5, 0.5, 0]], fillLower: [xs, [0, 0.2, 0.2, 0.2, 0]], interval: [1.5, 2.5], marker: "centroid-line" });
  assert.equal(s.querySelectorAll("polygon.aggregated-upper").length, 1);
  assert.equal(s.querySelectorAll("polygon.aggregated-lower").length, 1);
  const lines = [...s.querySelectorAll("line.interval-line")].map((l) => Number(l.getAttribute("x1")));
  const centroid = Number(s.querySelector("line.centroid-line").getAttribute("x1"));
  assert.equal(lines.length, 2);
  assert.ok(lines[0] < centroid && centroid < lines[1], "the crisp output lies inside its interval");
});

test("intervals are written [lower, upper], one number when the ends agree", () => {
  assert.equal(intervalText(0.25, 0.5), "[0.25, 0.50]");
  assert.equal(intervalText(0.5, 0.5), "0.50");
  assert.equal(intervalText(null, 0), "0.00");
});

test("the Rule Viewer's output line gives a type-2 grade with its interval and type reduction", () => {
  const out = { name: "pass_grade" };
  const t2 = { type2: true, type_reduction: "karnikmendel", outputs: [10], intervals: [[9, 11]], nothing_fired: [false] };
  assert.deepEqual(outputLine(t2, 0, out, 10), ["pass_grade = 10.00", " the middle of [y_l, y_r] = [9.00, 11.00] (karnikmendel type reduction)"]);
  const t1 = { outputs: [10], nothing_fired: [false] };
  assert.deepEqual(outputLine(t1, 0, out, 10), ["pass_grade = 10.00", ""]);
  assert.deepEqual(outputLine(t1, 0, out, 12), ["pass_grade = 10.00 (pass grade 12.00)", ""]);
  assert.deepEqual(outputLine({ ...t2, nothing_fired: [true] }, 0, out, 10), ["no rule fires: the grade is the middle of the range", ""]);
});

test("the system panel names a type-2 system's kind and type reduction", () => {
  assert.equal(systemKind({ type: "mamdani" }), "mamdani");
  assert.equal(systemKind({ type: "mamdani", type2: true, type_reduction: "ekm" }), "interval type-2 mamdani, ekm type reduction");
});
