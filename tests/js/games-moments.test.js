/* The replay's moments list: its rows, status and export link (games-moments.js). */

import { assert, test } from "./harness.js";
import { MOMENTS, momentsQuery, momentsView } from "/static/js/games-moments.js";

const LIST = [
  { t: 83.25, possessor: 2, receiver: 5, grade: 17.204 },
  { t: 12, possessor: 1, receiver: 3, grade: 19.5 },
  { t: 40.04, possessor: null, receiver: 4, grade: 11 },
];

test("the moments keep the server's order (best first), each with its time and index", () => {
  const v = momentsView(LIST, true);
  assert.deepEqual(v.rows, [
    { t: 83.25, index: 0, text: "1:23.3 me 2 → me 5, grade 17.20" },
    { t: 12, index: 1, text: "0:12.0 me 1 → me 3, grade 19.50" },
    { t: 40.04, index: 2, text: "0:40.0 — → me 4, grade 11.00" },
  ]);
  assert.equal(v.status, "");
  assert.equal(v.exportHidden, false);
});

test("no moments: said only once the strip is whole, and nothing to export", () => {
  assert.deepEqual(momentsView([], true), { rows: [], status: "moments: no passing chance in this log", exportHidden: true });
  assert.deepEqual(momentsView([], false), { rows: [], status: "", exportHidden: true });
});

test("the moments' requests: the list and its JSON lines", () => {
  assert.equal(MOMENTS, 10);
  assert.equal(momentsQuery(), "/api/replay/moments?n=10");
  assert.equal(momentsQuery(MOMENTS, "jsonl"), "/api/replay/moments?n=10&format=jsonl");
});
