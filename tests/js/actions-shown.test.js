/* A moment's and a strip sample's best action named on the page (games-moments.js, games-strip.js). */

import { assert, test } from "./harness.js";
import { ACTION_WORDS, momentRowText, momentsView } from "/static/js/games-moments.js";
import { ACTION_MARKS, actionCounts, stripProgress, stripRects } from "/static/js/games-strip.js";

const RAMP = { range: [0, 20], css: (g) => `grade-${g}` };

test("a moment whose best action is a shot or a chip ends with its word and carries it", () => {
  const list = [
    { t: 12, possessor: 1, receiver: null, grade: 19.5, action: "shot" },
    { t: 40, possessor: 2, receiver: 3, grade: 17, action: "chip" },
    { t: 50, possessor: 2, receiver: 3, grade: 16, action: "pass" },
    { t: 60, possessor: 2, receiver: 4, grade: 15 },
  ];
  const rows = momentsView(list, true).rows;
  assert.deepEqual(rows.map((r) => r.action || null), ["shot", "chip", null, null]);
  assert.deepEqual(Object.keys(rows[3]), ["t", "index", "text"]); // a pass's row is what it was
  assert.equal(rows[0].text, "0:12.0 me 1 → —, grade 19.50 (shot)");
  assert.equal(rows[1].text, "0:40.0 me 2 → me 3, grade 17.00 (chip)");
  assert.equal(rows[2].text, "0:50.0 me 2 → me 3, grade 16.00");
  assert.equal(rows[3].text, momentRowText(list[3]));
  assert.deepEqual(Object.keys(ACTION_WORDS).sort(), ["chip", "shot"]);
});

test("the strip counts the samples whose best action is a shot or a chip and says so when whole", () => {
  const samples = [
    { t: 0, grade: 10, action: "pass" },
    { t: 0.25, grade: 19, action: "shot" },
    { t: 0.5, grade: 18, action: "shot" },
    { t: 0.75, grade: 17, action: "chip" },
    { t: 1, grade: null },
  ];
  assert.deepEqual(actionCounts(samples), { shot: 2, chip: 1 });
  assert.equal(stripProgress({ done: 1, samples }).status, "grade strip: 5 samples, a shot best in 2, a chip best in 1 — click it to go there");
  assert.equal(stripProgress({ done: 1, samples: [{ t: 0, grade: 3 }] }).status, "grade strip: 1 samples — click it to go there");
});

test("a shot's or a chip's bar has a mark on top in its colour; a pass's and a plain strip's have none", () => {
  const samples = [
    { t: 0, grade: 10, action: "pass" },
    { t: 1, grade: 20, action: "shot" },
    { t: 2, grade: 10, action: "chip" },
  ];
  const rects = stripRects({ done: 1, samples }, RAMP, 3, 300, 40);
  const marks = rects.filter((r) => Object.values(ACTION_MARKS).includes(r.fill));
  assert.deepEqual(marks.map((r) => [r.x, r.w, r.fill]), [[100, 100, ACTION_MARKS.shot], [200, 25, ACTION_MARKS.chip]]); // the last bar: 0.25 s
  assert.ok(marks.every((r) => r.h > 0 && r.h < 40));
  const plain = stripRects({ done: 1, samples: samples.map(({ t, grade }) => ({ t, grade })) }, RAMP, 3, 300, 40);
  assert.equal(plain.length, 4); // the background and three bars
});
