/* Element factories (creating, never looking up). */

const SVGNS = "http://www.w3.org/2000/svg";

/**
 * A new SVG element with attributes, appended to `parent` when given.
 * @param {string} tag
 * @param {Object<string, *>} [attrs]
 * @param {Element|null} [parent]
 * @returns {SVGElement}
 */
export function svg(tag, attrs = {}, parent = null) {
  const e = document.createElementNS(SVGNS, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

/**
 * A new HTML element with attributes (`class` sets the class name) and text.
 * @param {string} tag
 * @param {Object<string, *>} [attrs]
 * @param {string|null} [text]
 * @returns {HTMLElement}
 */
export function el(tag, attrs = {}, text = null) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v;
    else e.setAttribute(k, v);
  }
  if (text !== null) e.textContent = text;
  return e;
}
