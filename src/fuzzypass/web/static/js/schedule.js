/* Coalesced tasks: at most one call in flight, the latest request always served. */

/**
 * Wrap `task` so that at most one call runs at a time; calls asked for while one runs
 * collapse into a single call after it. `minInterval` (ms) spaces the starts.
 * @param {() => Promise<void>} task
 * @param {{minInterval?: number, onError?: (e: Error) => void}} [options]
 * @returns {(() => void) & {idle: () => Promise<void>}} `schedule()`; `schedule.idle()`
 *   resolves when nothing is running or waiting
 */
export function coalesced(task, { minInterval = 0, onError = () => {} } = {}) {
  let inFlight = false;
  let pending = false;
  let last = -Infinity;
  let timer = null;
  const waiters = [];
  async function go() {
    inFlight = true;
    pending = false;
    last = performance.now();
    try {
      await task();
    } catch (e) {
      onError(e);
    } finally {
      inFlight = false;
    }
    if (pending) schedule();
    else while (waiters.length) waiters.shift()();
  }
  function schedule() {
    if (inFlight) {
      pending = true;
      return;
    }
    const wait = minInterval - (performance.now() - last);
    if (wait > 0) {
      if (!timer) {
        timer = setTimeout(() => {
          timer = null;
          schedule();
        }, wait);
      }
      return;
    }
    go();
  }
  schedule.idle = () => (inFlight || pending || timer ? new Promise((res) => waiters.push(res)) : Promise.resolve());
  return schedule;
}
