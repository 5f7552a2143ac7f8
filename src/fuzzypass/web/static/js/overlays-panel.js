/* The Overlays under the field: pass lines, Apollonius disks with candidates, the grade heatmap,
 * the rivals' choices (each kept with the scene), the grade's colour legend and the rivals' key.
 */

import { el } from "./dom.js";
import { tick } from "./format.js";

/**
 * The colour legend of the grade: the ramp's gradient and ticks over its range.
 * @param {object} els `{root, title, bar, ticks}`
 * @param {object} ramp from model.js makeRamp()
 * @param {string} label the grade's name
 */
export function renderLegend(els, ramp, label) {
  const [lo, hi] = ramp.range;
  els.root.setAttribute("aria-label", `Colour legend of the pass ${label}, ${tick(lo)} to ${tick(hi)}`);
  els.title.textContent = label;
  els.bar.style.background = ramp.gradient();
  els.ticks.replaceChildren(...ramp.ticks(5).map((t) => el("span", {}, tick(t))));
}

/**
 * The overlays' boxes.
 * @param {object} page the page (main.js): `els.overlays` (`{lines, disks, heatmap, rivals, rivalsLegend, legend}`),
 *   `model`, `ramp`, `state`
 * @param {object} parts the page's parts: `view`, `calculate`, `stale`, `scene` (saves)
 * @returns {{legend: () => void, saved: () => object, restore: (saved: object|null) => void}}
 */
export function createOverlaysPanel(page, parts) {
  const els = page.els.overlays;
  for (const box of [els.lines, els.disks]) {
    box.addEventListener("change", () => {
      parts.view.overlays();
      parts.scene.saveSoon(50);
    });
  }
  const rivalsKey = () => {
    els.rivalsLegend.hidden = !els.rivals.checked;
  };
  els.rivals.addEventListener("change", () => {
    rivalsKey();
    // a plan asked for without the rivals: asked for again (the one shown stays meanwhile)
    const { state } = page;
    if (els.rivals.checked && state && state.plan && !state.plan.peers) parts.calculate.plan();
    parts.view.overlays();
    parts.view.plan();
    parts.scene.saveSoon(50);
  });
  els.heatmap.addEventListener("change", () => {
    if (els.heatmap.checked) parts.calculate.gradeMap();
    parts.view.heatmap();
    parts.stale.render();
    parts.scene.saveSoon(50);
  });
  return {
    legend: () => renderLegend(els.legend, page.ramp, page.model.grade.label || "grade"),
    /** What is kept with the scene. */
    saved: () => ({ lines: els.lines.checked, disks: els.disks.checked, heatmap: els.heatmap.checked, rivals: els.rivals.checked }),
    /** The boxes as they were kept (nothing: as the page has them). */
    restore(saved) {
      if (!saved) return;
      els.lines.checked = !!saved.lines;
      els.disks.checked = !!saved.disks;
      els.heatmap.checked = !!saved.heatmap;
      els.rivals.checked = !!saved.rivals;
      rivalsKey();
    },
  };
}
