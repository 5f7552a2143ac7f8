/* The page's calls to its own server. */

/** An API call that the server answered with an error status. */
export class ApiError extends Error {
  /**
   * @param {string} message the server's `detail`, or the HTTP status
   * @param {number} status
   * @param {object|null} data the parsed body
   */
  constructor(message, status, data) {
    super(message);
    this.name = "ApiError";
    this.status = status;
    this.data = data;
  }
}

/** What the page says when the server does not answer at all. */
export const NOT_ANSWERING = "the server is not answering (is fuzzypass serve running?)";

/**
 * Call the API: GET without a body, POST JSON with one, POST text with `raw`.
 * @param {string} path e.g. "/api/plan"
 * @param {*} [body] sent as JSON (or as text with `raw`)
 * @param {{raw?: boolean, onResponse?: (r: Response) => void}} [options] `onResponse` sees the
 *   answer (its headers) before its body is read
 * @returns {Promise<*>} the parsed JSON answer
 * @throws {ApiError} on an error status (message: the server's `detail`)
 */
export async function api(path, body, { raw = false, onResponse = null } = {}) {
  let init = { method: "GET" };
  if (raw) init = { method: "POST", headers: { "Content-Type": "text/plain" }, body };
  else if (body !== undefined) {
    init = { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) };
  }
  let r;
  let text;
  try {
    r = await fetch(path, init);
    if (onResponse) onResponse(r);
    text = await r.text();
  } catch {
    // a network failure (fetch's TypeError "Failed to fetch"): no status, no body
    const e = new ApiError(NOT_ANSWERING, 0, null);
    e.network = true;
    throw e;
  }
  let data = null;
  try {
    data = text ? JSON.parse(text) : null;
  } catch {
    data = { detail: text };
  }
  if (!r.ok) throw new ApiError((data && data.detail) || `${r.status} ${r.statusText}`, r.status, data);
  return data;
}

/**
 * The duration of one metric of a `Server-Timing` header, e.g. `plan;dur=1.23` -> 1.23.
 * @param {string|null} header the header's value
 * @param {string} name the metric ("plan", "grade_map")
 * @returns {number|null} milliseconds, null when the header lacks that metric
 */
export function serverTimingMs(header, name) {
  if (!header) return null;
  for (const part of header.split(",")) {
    const [metric, ...params] = part.trim().split(";");
    if (metric.trim() !== name) continue;
    for (const p of params) {
      const m = /^\s*dur\s*=\s*"?([0-9.eE+-]+)"?\s*$/.exec(p);
      if (m && Number.isFinite(Number(m[1]))) return Number(m[1]);
    }
  }
  return null;
}
