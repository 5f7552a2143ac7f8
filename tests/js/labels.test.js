/* Grade labels placed apart (field-passes.js placeLabels, issue 29 problem 6). */

import { assert, test } from "./harness.js";
import { labelSize, placeLabels } from "/static/js/field-passes.js";

const BOUNDS = { x0: -5, y0: -4, x1: 5, y1: 4 };
const item = (id, x, y, text = "12.49") => ({ id, x, y, r: 0.25, ...labelSize(text, 0.28) });
const meet = (a, b) => a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];

test("a lone label takes the first spot: up and to the right of its marker", () => {
  const at = placeLabels([item("a", 0, 0)], BOUNDS).get("a");
  assert.ok(at.box[0] > 0 && at.box[3] < 0, `${at.box}`);
  assert.close(at.y, at.box[1] + labelSize("12.49", 0.28).ascent);
});

test("labels of markers in a row never overlap, the first in priority keeps its spot", () => {
  const items = [0, 1, 2, 3, 4].map((k) => item(`r${k}`, 0.5 * k, 0.2 * (k % 2)));
  const alone = placeLabels([items[2]], BOUNDS).get("r2");
  const out = placeLabels([items[2], ...items.filter((_, k) => k !== 2)], BOUNDS);
  assert.deepEqual(out.get("r2").box, alone.box);
  const boxes = [...out.values()].filter(Boolean).map((p) => p.box);
  for (let i = 0; i < boxes.length; i++) for (let j = i + 1; j < boxes.length; j++) assert.ok(!meet(boxes[i], boxes[j]), `${i} ${j}`);
});

test("with no room left the lowest labels fold (null), and every box stays inside the bounds", () => {
  const tight = { x0: -0.6, y0: -0.5, x1: 0.6, y1: 0.5 };
  const items = [0, 1, 2, 3, 4, 5].map((k) => item(`r${k}`, 0.1 * k - 0.25, 0));
  const out = placeLabels(items, tight);
  assert.ok(out.get("r0") !== null, "the first is placed");
  assert.ok([...out.values()].some((p) => p === null), "some fold");
  for (const p of out.values()) {
    if (!p) continue;
    assert.ok(p.box[0] >= tight.x0 - 1e-9 && p.box[2] <= tight.x1 + 1e-9 && p.box[1] >= tight.y0 - 1e-9 && p.box[3] <= tight.y1 + 1e-9, `${p.box}`);
  }
});

test("a spot clear of robots is preferred to one on a robot", () => {
  const robot = { x: 0.6, y: -0.5, r: 0.3 }; // on the first spot
  const at = placeLabels([item("a", 0, 0)], BOUNDS, [robot]).get("a");
  const d = Math.hypot(robot.x - Math.min(at.box[2], Math.max(at.box[0], robot.x)), robot.y - Math.min(at.box[3], Math.max(at.box[1], robot.y)));
  assert.ok(d >= robot.r, `${at.box}`);
});
