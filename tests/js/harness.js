/* A tiny test runner for the page's modules, run in chromium by tests/test_page_units.py.
 *
 * A test file registers cases with test("name", fn) (the name a plain string literal: the
 * Python side finds the cases by reading the file) and imports the page's modules from
 * /static/js/. run() runs every registered case, in order, and reports each by name.
 */

const cases = [];

/**
 * Register a test case.
 * @param {string} name unique in its file
 * @param {() => (void|Promise<void>)} fn throws (or rejects) to fail
 */
export function test(name, fn) {
  if (cases.some((c) => c.name === name)) throw new Error(`two test cases are called ${JSON.stringify(name)}`);
  cases.push({ name, fn });
}

/**
 * Run every registered case.
 * @returns {Promise<{name: string, ok: boolean, error: string|null}[]>}
 */
export async function run() {
  const results = [];
  for (const c of cases) {
    try {
      await c.fn();
      results.push({ name: c.name, ok: true, error: null });
    } catch (e) {
      results.push({ name: c.name, ok: false, error: e && e.stack ? String(e.stack) : String(e) });
    }
  }
  return results;
}

/** A failed assertion. */
export class AssertionError extends Error {
  constructor(message) {
    super(message);
    this.name = "AssertionError";
  }
}

function show(v) {
  if (typeof v === "string") return JSON.stringify(v);
  if (Object.is(v, -0)) return "-0";
  if (typeof v === "number" || v === undefined || typeof v === "function") return String(v);
  try {
    return JSON.stringify(v);
  } catch {
    return String(v);
  }
}

function same(a, b) {
  if (Object.is(a, b)) return true;
  if (typeof a !== "object" || typeof b !== "object" || a === null || b === null) return false;
  if (Array.isArray(a) !== Array.isArray(b)) return false;
  if (a instanceof Map || b instanceof Map) {
    if (!(a instanceof Map && b instanceof Map) || a.size !== b.size) return false;
    for (const [k, v] of a) if (!b.has(k) || !same(v, b.get(k))) return false;
    return true;
  }
  const ka = Object.keys(a);
  const kb = Object.keys(b);
  if (ka.length !== kb.length) return false;
  return ka.every((k) => Object.prototype.hasOwnProperty.call(b, k) && same(a[k], b[k]));
}

const where = (msg) => (msg ? `${msg}: ` : "");

/** Assertions; each throws an AssertionError that tells what was expected and what came. */
export const assert = {
  /** `value` is truthy. */
  ok(value, msg = "") {
    if (!value) throw new AssertionError(`${where(msg)}expected a true value, got ${show(value)}`);
  },
  /** `actual` is `expected` (Object.is: -0 and 0 differ, NaN is NaN). */
  equal(actual, expected, msg = "") {
    if (!Object.is(actual, expected)) throw new AssertionError(`${where(msg)}expected ${show(expected)}, got ${show(actual)}`);
  },
  /** `actual` is not `other`. */
  notEqual(actual, other, msg = "") {
    if (Object.is(actual, other)) throw new AssertionError(`${where(msg)}expected anything but ${show(other)}`);
  },
  /** Same structure and values (plain objects, arrays, Maps). */
  deepEqual(actual, expected, msg = "") {
    if (!same(actual, expected)) throw new AssertionError(`${where(msg)}expected ${show(expected)}, got ${show(actual)}`);
  },
  /** |actual - expected| <= tol. */
  close(actual, expected, tol = 1e-9, msg = "") {
    if (!(Math.abs(actual - expected) <= tol)) throw new AssertionError(`${where(msg)}expected ${show(expected)} ± ${tol}, got ${show(actual)}`);
  },
  /** `fn()` throws an error whose message matches `pattern` (a RegExp or a substring). */
  throws(fn, pattern = null, msg = "") {
    let error = null;
    try {
      fn();
    } catch (e) {
      error = e;
    }
    if (error === null) throw new AssertionError(`${where(msg)}expected an error, none was thrown`);
    const m = String(error && error.message);
    const fits = pattern === null || (pattern instanceof RegExp ? pattern.test(m) : m.includes(pattern));
    if (!fits) throw new AssertionError(`${where(msg)}expected an error matching ${String(pattern)}, got ${show(m)}`);
    return error;
  },
};
