/* Timing figures of the page (read by the tests through window.fuzzypassPage.stats). */

/**
 * A fresh figures object.
 * @returns {object}
 */
export function createStats() {
  return {
    plans: 0,
    renderedVersion: -1,
    lastPlanRenderedAt: 0,
    lastLatency: null,
    dragLatencies: [], // ms from each pointermove to the first rendered plan of that scene or a newer one
    dragPaintLatencies: [], // same, to the next animation frame (about when it is painted)
    errors: [],
    timings: {}, // function name -> [calls, total ms]
    planRoundTrips: [], // ms from sending /api/plan to its table rendered (the last 200)
    planPhases: [], // a drag plan's {wait, fetch, server, render, moves} (ms; calculate.js planTimed)
  };
}

/**
 * Wrap `fn` so that `stats.timings[name]` counts its calls and the time spent in them.
 * @template {Function} F
 * @param {object} stats
 * @param {string} name
 * @param {F} fn
 * @returns {F}
 */
export function timed(stats, name, fn) {
  return (...args) => {
    const t = performance.now();
    try {
      return fn(...args);
    } finally {
      const e = stats.timings[name] || (stats.timings[name] = [0, 0]);
      e[0] += 1;
      e[1] += performance.now() - t;
    }
  };
}
