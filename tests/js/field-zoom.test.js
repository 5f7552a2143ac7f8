/* The field's zoom: the window a box shows (field-zoom.js, pure parts). */

import { assert, test } from "./harness.js";
import { LABEL_PX, ZOOM_MAX, startZoom, viewWindow } from "/static/js/field-zoom.js";

const FULL = { x: -6.7, y: -5.2, w: 13.4, h: 10.4 }; // a 12 x 9 m field and its margin

test("the whole field at zoom 1, in the box's shape, centred", () => {
  const v = viewWindow(FULL, { w: 670, h: 520 }, 1, null);
  assert.close(v.scale, 50);
  assert.close(v.w, 13.4);
  assert.close(v.h, 10.4);
  assert.close(v.x, -6.7);
  // a taller box (a phone's): the whole length, more surround above and below
  const tall = viewWindow(FULL, { w: 390, h: 520 }, 1, [5, 5]);
  assert.close(tall.w, 13.4);
  assert.ok(tall.h > 10.4);
  assert.close(tall.y + tall.h / 2, 0, 1e-9, "a window taller than the drawing stays centred");
});

test("a zoomed window stays inside the drawing, as near its wanted centre as it can", () => {
  const v = viewWindow(FULL, { w: 670, h: 520 }, 2, [6, 0]);
  assert.close(v.w, 6.7);
  assert.close(v.x + v.w, 6.7, 1e-9, "pushed back to the drawing's right edge");
  assert.close(v.centre[1], 0);
  const far = viewWindow(FULL, { w: 670, h: 520 }, 99, null);
  assert.equal(far.zoom, ZOOM_MAX);
  assert.equal(viewWindow(FULL, { w: 670, h: 520 }, 0.2, null).zoom, 1);
});

test("a narrow box starts zoomed so that a label reaches 11 px; a wide one does not", () => {
  const box = { w: 390, h: 506 };
  const z = startZoom(FULL, box, 0.224);
  const fit = 390 / 13.4;
  assert.ok(z * fit * 0.224 >= LABEL_PX, `${z}`);
  assert.ok(z < 2);
  assert.equal(startZoom(FULL, { w: 800, h: 620 }, 0.224), 1);
  assert.equal(startZoom(FULL, box, 0), 1);
  assert.equal(startZoom(FULL, { w: 100, h: 80 }, 0.224), 3, "at most 3");
});
