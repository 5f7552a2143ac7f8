/* The Scene panel: the scenario JSON file of the command line, downloaded and uploaded (checked
 * by POST /api/scenario/validate). The scene is kept in this browser and in the address (a reload
 * keeps it): saved after every change, restored when the page starts.
 */

import { api } from "./api.js";
import { el } from "./dom.js";
import { parameterOfError } from "./physics.js";
import { sceneFromJson, sceneToJson } from "./scene.js";
import { readStored, restored, writeLink, writeStored } from "./storage.js";

/** This browser's storage (null when disabled: the address still has the scene). */
function storage() {
  try {
    return window.localStorage;
  } catch {
    return null;
  }
}

/** The scene when the server takes it (else the server's error is thrown). */
async function validScene(scene) {
  await api("/api/scenario/validate", { scenario: scene });
  return scene;
}

/**
 * The panel and the scene's keeping.
 * @param {object} page the page (main.js): `els.scene` (`{download, upload, error}`), `state`
 * @param {object} parts the page's parts: `editor` (installs a scene), `overlays`, `random`, `status`
 * @returns {{saveSoon: (ms: number) => void, save: () => void, restore: () => Promise<void>}}
 */
export function createScenePanel(page, parts) {
  const els = page.els.scene;
  const keep = { timer: null };
  function save() {
    const { state } = page;
    if (!state || !state.scene) return;
    writeStored(storage(), { scene: state.scene, destination: state.destination, overlays: parts.overlays.saved() });
    writeLink(location, history, state.scene);
  }
  els.download.addEventListener("click", () => download(page.state.scene));
  els.upload.addEventListener("change", async (ev) => {
    const f = ev.target.files[0];
    if (f) await upload(els, parts, f);
    ev.target.value = "";
  });
  window.addEventListener("pagehide", save);
  return {
    save,
    saveSoon(ms) {
      clearTimeout(keep.timer);
      keep.timer = setTimeout(save, ms);
    },
    restore: () => restore(parts),
  };
}

function download(scene) {
  const blob = new Blob([sceneToJson(scene, true)], { type: "application/json" });
  const a = el("a", { href: URL.createObjectURL(blob), download: "scene.json" });
  document.body.appendChild(a);
  a.click();
  setTimeout(() => {
    URL.revokeObjectURL(a.href);
    a.remove();
  }, 1000);
}

async function upload(els, parts, file) {
  els.error.textContent = "";
  let scene;
  try {
    scene = sceneFromJson(await file.text());
    await validScene(scene);
  } catch (e) {
    els.error.textContent = `${file.name}: ${e.message}; the scene is unchanged.`;
    return;
  }
  parts.editor.setScene(scene, "upload");
}

/**
 * The saved scene, when the server still takes it; with only its physics refused, its layout
 * under the paper's physics.
 * @param {object} scene
 * @param {string[]} notices what to say (added to)
 * @returns {Promise<object|null>}
 */
async function validSaved(scene, notices) {
  try {
    return await validScene(scene);
  } catch (e) {
    let layout = null;
    if (parameterOfError(e.data && e.data.field) !== null) {
      // only its physics was wrong (a parameter left invalid): the layout stays, the paper's physics
      const { physics: _, ...rest } = scene;
      try {
        layout = await validScene(rest);
        notices.push(`The saved physics parameters were not valid (${e.message}); the paper's physics is used.`);
      } catch {
        layout = null;
      }
    }
    if (!layout) notices.push(`The saved scene was not valid (${e.message}); a new one was drawn.`);
    return layout;
  }
}

/** The page starts: the scene of the address or of this browser, else a new one drawn. */
async function restore(parts) {
  const saved = restored(readStored(storage()), location.hash);
  parts.overlays.restore(saved.overlays);
  const notices = [];
  if (saved.linkError) notices.push(`${saved.linkError[0].toUpperCase()}${saved.linkError.slice(1)}; ${saved.scene ? "the saved scene was used" : "a new one was drawn"}.`);
  const scene = saved.scene ? await validSaved(saved.scene, notices) : null;
  if (scene) parts.editor.setScene(scene, "restore", saved.destination);
  else await parts.random.draw();
  if (notices.length) parts.status.set(notices.join(" "), "error");
}
