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
 * @param {{raw?: boolean}} [options]
 * @returns {Promise<*>} the parsed JSON answer
 * @throws {ApiError} on an error status (message: the server's `detail`)
 */
export async function api(path, body, { raw = false } = {}) {
  let init = { method: "GET" };
  if (raw) init = { method: "POST", headers: { "Content-Type": "text/plain" }, body };
  else if (body !== undefined) {
    init = { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) };
  }
  let r;
  let text;
  try {
    r = await fetch(path, init);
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
