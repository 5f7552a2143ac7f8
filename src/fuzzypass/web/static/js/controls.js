/* Form helpers the panels share: a seed box read with its error beside it, a box checked as it
 * loses the focus, a choice made when the chooser offers it, the controls disabled while a pass runs.
 */

import { parseSeed } from "./scene.js";

/**
 * Read a seed box; a wrong seed is said beside it (in the error style).
 * @param {HTMLInputElement} input
 * @param {HTMLElement} error
 * @returns {number|string|undefined|null} the seed (undefined: random), null when it is wrong
 */
export function readSeed(input, error) {
  try {
    const seed = parseSeed(input.value);
    error.textContent = "";
    input.setAttribute("aria-invalid", "false");
    return seed;
  } catch (e) {
    error.textContent = e.message;
    input.setAttribute("aria-invalid", "true");
    return null;
  }
}

/**
 * Check a box as it loses the focus (Tab), and again at each keystroke while it is flagged, so
 * that a mended value clears its message at once (a box being typed in is not flagged early).
 * @param {HTMLInputElement} input
 * @param {() => void} check says the problem beside the box (or clears it) and sets `aria-invalid`
 */
export function checkOnBlur(input, check) {
  input.addEventListener("blur", check);
  input.addEventListener("input", () => {
    if (input.getAttribute("aria-invalid") === "true") check();
  });
}

/**
 * Choose a value of a select when it has such an option.
 * @param {HTMLSelectElement} select
 * @param {string} value
 * @returns {boolean} whether it did
 */
export function chooseIfPresent(select, value) {
  if (![...select.options].some((o) => o.value === value)) return false;
  select.value = value;
  return true;
}

/**
 * Disable the controls that would disturb a running animation (or enable them again).
 * @param {HTMLElement[]} controls
 * @param {HTMLElement} body gets the class "animating"
 * @param {boolean} busy
 */
export function setBusy(controls, body, busy) {
  for (const c of controls) c.disabled = busy;
  body.classList.toggle("animating", busy);
}
