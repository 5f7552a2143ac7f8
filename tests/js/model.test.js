/* The colour ramp and the model helpers (model.js). */

import { assert, test } from "./harness.js";
import { servedModel } from "./fixtures.js";
import { gradeRamp, gradeRange, inputLabel, makeRamp, modelOf, presetLabel } from "/static/js/model.js";

const grey = [
  [0, 0, 0],
  [255, 255, 255],
];

test("the ramp's ends are the first and the last stop", async () => {
  const m = await servedModel();
  const r = makeRamp(m.grade.ramp, m.grade.range);
  assert.deepEqual(r.rgb(m.grade.range[0]), m.grade.ramp[0]);
  assert.deepEqual(r.rgb(m.grade.range[1]), m.grade.ramp[m.grade.ramp.length - 1]);
});

test("the stops are spread evenly over the range", () => {
  const stops = [
    [0, 0, 0],
    [100, 0, 0],
    [100, 200, 0],
  ];
  const r = makeRamp(stops, [10, 30]);
  assert.deepEqual(r.rgb(20), [100, 0, 0], "the middle stop at the middle of the range");
  assert.deepEqual(r.rgb(15), [50, 0, 0], "halfway between the first two");
  assert.deepEqual(r.rgb(25), [100, 100, 0], "halfway between the last two");
});

test("the ramp is monotone: a grey ramp brightens with the grade", () => {
  const r = makeRamp(grey, [0, 20]);
  let prev = -1;
  for (let g = 0; g <= 20; g += 0.25) {
    const [red, green, blue] = r.rgb(g);
    assert.ok(red === green && green === blue, `grey at ${g}`);
    assert.ok(red >= prev, `not darker at ${g} (${red} after ${prev})`);
    prev = red;
  }
  assert.equal(prev, 255);
});

test("the served ramp gets lighter along the grade (viridis: the channel sum grows)", async () => {
  const m = await servedModel();
  const r = makeRamp(m.grade.ramp, m.grade.range);
  const [lo, hi] = m.grade.range;
  let prev = -1;
  for (let k = 0; k <= 80; k++) {
    const g = lo + ((hi - lo) * k) / 80;
    const s = r.rgb(g).reduce((a, b) => a + b, 0);
    assert.ok(s >= prev, `channel sum ${s} at grade ${g} after ${prev}`);
    prev = s;
  }
});

test("grades outside the range clamp to the end colours", () => {
  const r = makeRamp(grey, [0, 20]);
  assert.deepEqual(r.rgb(-5), [0, 0, 0]);
  assert.deepEqual(r.rgb(25), [255, 255, 255]);
  assert.deepEqual(r.rgb(-Infinity), [0, 0, 0]);
  assert.deepEqual(r.rgb(Infinity), [255, 255, 255]);
});

test("a missing grade (null, NaN) takes the low end", () => {
  const r = makeRamp(grey, [5, 10]);
  assert.deepEqual(r.rgb(null), [0, 0, 0]);
  assert.deepEqual(r.rgb(undefined), [0, 0, 0]);
  assert.deepEqual(r.rgb(NaN), [0, 0, 0]);
});

test("the ramp uses the model's range, not 0..20", () => {
  const r = makeRamp(grey, [0, 1]);
  assert.deepEqual(r.rgb(1), [255, 255, 255], "1 is the top of 0..1");
  assert.deepEqual(r.rgb(0.5), [128, 128, 128]);
  const wide = makeRamp(grey, [0, 100]);
  assert.deepEqual(wide.rgb(20), [51, 51, 51], "20 is a fifth of 0..100");
});

test("the grade range is the system's output range when it has one", async () => {
  const m = await servedModel();
  assert.deepEqual(gradeRange(m, null), m.grade.range, "no system: the model's");
  const sys = { outputs: [{ name: "pass_grade", range: [0, 10] }] };
  assert.deepEqual(gradeRange(m, sys), [0, 10]);
  const r = gradeRamp(m, sys);
  assert.deepEqual(r.rgb(10), m.grade.ramp[m.grade.ramp.length - 1], "10 is the top for that system");
  assert.deepEqual(gradeRange(m, { outputs: [{ range: [3, 3] }] }), m.grade.range, "an empty range is ignored");
  assert.deepEqual(gradeRange(m, { outputs: [] }), m.grade.range, "no output: the model's");
});

test("css(), gradient() and ticks() follow the stops and the range", () => {
  const r = makeRamp(grey, [0, 20]);
  assert.equal(r.css(0), "rgb(0,0,0)");
  assert.equal(r.css(20, 0.5), "rgba(255,255,255,0.5)");
  assert.equal(r.gradient(), "linear-gradient(90deg, rgb(0, 0, 0), rgb(255, 255, 255))");
  assert.deepEqual(r.ticks(5), [0, 5, 10, 15, 20]);
  assert.deepEqual(makeRamp(grey, [1, 3]).ticks(3), [1, 2, 3]);
});

test("a ramp needs two stops and a real range", () => {
  assert.throws(() => makeRamp([[0, 0, 0]], [0, 1]), "two stops");
  assert.throws(() => makeRamp(grey, [1, 1]), "range");
  assert.throws(() => makeRamp(grey, [0, NaN]), "range");
});

test("modelOf() names what a broken model lacks", async () => {
  const m = await servedModel();
  const { grade, ...noGrade } = JSON.parse(JSON.stringify(m));
  assert.ok(grade);
  assert.throws(() => modelOf(noGrade), "grade");
  assert.throws(() => modelOf({ ...JSON.parse(JSON.stringify(m)), inputs: [{ label: "x" }] }), "inputs");
  assert.throws(() => modelOf(null), "not an object");
  assert.ok(Object.isFrozen(m.inputs[0]), "the model is frozen");
});

test("labels come from the model, falling back to the variable's name", async () => {
  const m = await servedModel();
  for (const v of m.inputs) assert.equal(inputLabel(m, v.name), v.label);
  assert.equal(inputLabel(m, "in7"), "in7");
});

test("a preset's option text is its name (or label) and size", () => {
  assert.equal(presetLabel("ssl-b", { length: 9, width: 6 }), "ssl-b 9 × 6");
  assert.equal(presetLabel("x", { length: 15, width: 10, label: "the paper's" }), "the paper's 15 × 10");
});
