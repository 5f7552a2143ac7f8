/* Number formatting of the page: two decimals, a real minus sign, ∞ for a missing value. */

/**
 * Format a number the way every panel shows it.
 * `null`, `undefined` and non-finite values (the API's "no such value", e.g. an
 * unreachable pass) print as ∞; a value that rounds to zero never shows a minus sign.
 * @param {number|null|undefined} v
 * @param {number} [digits=2] decimals
 * @returns {string}
 */
export function fmt(v, digits = 2) {
  if (v === null || v === undefined || !Number.isFinite(v)) return "∞";
  const s = v.toFixed(digits);
  if (s.startsWith("-") && Number(s) === 0) return s.slice(1); // -0, -0.001: no "−0.00"
  return s.replace("-", "−");
}

/**
 * A pass's grade as the page writes it: "refused" when it has none because the rules of the
 * game refuse every candidate (an option's `refused` counts say which), else as fmt().
 * @param {number|null|undefined} grade
 * @param {object|null|undefined} refused the option's `refused` counts (rule key -> count)
 * @returns {string}
 */
export function gradeText(grade, refused) {
  if ((grade === null || grade === undefined) && refused && Object.keys(refused).length) return "refused";
  return fmt(grade);
}

/**
 * Format a point as `(x, y)`.
 * @param {number[]} p `[x, y]`
 * @param {number} [digits=2]
 * @returns {string}
 */
export function fmtPoint(p, digits = 2) {
  return `(${fmt(p[0], digits)}, ${fmt(p[1], digits)})`;
}

/**
 * A short plain number for axis ticks and ranges (at most two decimals, no trailing zeros).
 * @param {number} v
 * @returns {string}
 */
export function tick(v) {
  return String(Math.round(v * 100) / 100);
}

/**
 * The plan's timing line: the server's compute time (Server-Timing) and the browser's round trip.
 * @param {number|null} serverMs the server's time, null when it did not say
 * @param {number} roundTripMs
 * @returns {string} e.g. "plan 1.2 ms on the server, 29 ms round trip"
 */
export function timingText(serverMs, roundTripMs) {
  const rt = `${Math.round(roundTripMs)} ms round trip`;
  if (serverMs === null || serverMs === undefined) return `plan: ${rt}`;
  const srv = serverMs < 10 ? serverMs.toFixed(1) : String(Math.round(serverMs));
  return `plan ${srv} ms on the server, ${rt}`;
}
