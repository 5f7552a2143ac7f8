/* The field's drawing: its pure parts (robot scales, the ball's place, grade labels, the viewBox). */

import { assert, test } from "./harness.js";
import { gradeLabelAt } from "/static/js/field-passes.js";
import { MARGIN, viewBoxOf } from "/static/js/field-pitch.js";
import { ballAt, drawScales } from "/static/js/field-robots.js";

test("robots far apart keep their size; crowded ones shrink, never below their true size", () => {
  assert.deepEqual(drawScales([[0, 0], [5, 0]], 0.2, 0.09), [1, 1]);
  const s = drawScales([[0, 0], [0.3, 0], [5, 5]], 0.2, 0.09);
  assert.close(s[0], 0.75);
  assert.close(s[1], 0.75);
  assert.equal(s[2], 1);
  const tight = drawScales([[0, 0], [0.1, 0]], 0.2, 0.09);
  assert.close(tight[0], 0.45);
  assert.deepEqual(drawScales([[1, 1]], 0.2, 0.09), [1]);
});

test("the ball sits in front of the possessor, toward its pass point or the goal we attack", () => {
  const p = { x: 1, y: 2 };
  const [x0, y0] = ballAt(p, null, 0.2);
  assert.close(x0, 1.19);
  assert.equal(y0, 2);
  const [x, y] = ballAt(p, [1, 5], 0.2);
  assert.close(x, 1);
  assert.close(y, 2.19);
  const [x1, y1] = ballAt(p, [1, 2], 0.2);
  assert.close(x1, 1.19, 1e-9, "a pass point on the possessor: toward the goal");
  assert.equal(y1, 2);
});

test("a grade label stays inside the drawing", () => {
  const dims = { length: 9, width: 6 };
  const inside = gradeLabelAt(dims, { x: 0, y: 0 }, 0.2, "12.50");
  assert.close(inside.x, 0.22);
  assert.close(inside.y, -0.22);
  assert.close(inside.fontSize, 0.22);
  const right = gradeLabelAt(dims, { x: 4.5, y: -3 }, 0.2, "12.50");
  assert.ok(right.x + 5 * 0.22 * 0.62 <= 4.5 + MARGIN, `${right.x}`);
  assert.ok(right.y <= 3 + MARGIN, `${right.y}`);
});

test("the viewBox is the field with its margin", () => {
  assert.equal(viewBoxOf({ length: 9, width: 6 }), `${-4.5 - MARGIN} ${-3 - MARGIN} ${9 + 2 * MARGIN} ${6 + 2 * MARGIN}`);
});
