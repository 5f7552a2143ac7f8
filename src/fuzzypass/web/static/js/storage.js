/* Where the scene is kept between visits: this browser's localStorage and the address
 * (`#scene=` link). The storage, location and history objects are passed in.
 */

import { decodeSceneLink, encodeSceneLink, sceneToJson } from "./scene.js";

/** The localStorage key of the page. */
export const STORE_KEY = "fuzzypass.page.v1";

/**
 * What was stored: `{scene, destination, overlays}`, or null (nothing, unreadable, or no storage).
 * @param {Storage|null} storage
 * @param {string} [key]
 * @returns {object|null}
 */
export function readStored(storage, key = STORE_KEY) {
  try {
    const v = JSON.parse(storage.getItem(key) || "null");
    return v && typeof v === "object" ? v : null;
  } catch {
    return null;
  }
}

/**
 * Store the page's state; a full or disabled storage is no error (the link still has the scene).
 * @param {Storage|null} storage
 * @param {{scene: object, destination: number|null, overlays: object}} data
 * @param {string} [key]
 * @returns {boolean} whether it was stored
 */
export function writeStored(storage, data, key = STORE_KEY) {
  try {
    storage.setItem(key, JSON.stringify(data));
    return true;
  } catch {
    return false;
  }
}

/**
 * Put the scene in the address (replacing the history entry, only when it differs).
 * @param {Location} location
 * @param {History} history
 * @param {object} scene
 */
export function writeLink(location, history, scene) {
  const hash = encodeSceneLink(scene);
  if (location.hash !== hash) history.replaceState(null, "", hash);
}

/**
 * What to restore on load: the link's scene over the stored one; the stored Destination
 * only with its own scene; a broken link reported (and the stored scene used).
 * @param {object|null} stored from readStored()
 * @param {string} hash `location.hash`
 * @returns {{scene: object|null, destination: number|null, overlays: object|null, linkError: string|null}}
 */
export function restored(stored, hash) {
  const link = decodeSceneLink(hash);
  const storedScene = stored && stored.scene ? stored.scene : null;
  // the link rounds to millimetres: when it is the stored scene's link, the stored scene (exact) is meant
  const scene = storedScene !== null && link.scene && encodeSceneLink(storedScene) === hash ? storedScene : link.scene || storedScene;
  const sameScene = storedScene !== null && scene !== null && sceneToJson(storedScene) === sceneToJson(scene);
  const destination = sameScene && stored.destination !== undefined ? stored.destination : null;
  return { scene, destination, overlays: (stored && stored.overlays) || null, linkError: link.error };
}
