/* The page's mode: one scene at a time. The page is in exactly one of
 * - "sandbox": a scene of the user's own (drawn, uploaded, restored);
 * - "replay": the field shows a recorded game's frame (playing, or a frame with nothing to edit);
 * - "live": the field shows the live game's frame;
 * - "scene": a frame paused out of a replay or the live game became the scene (a sandbox scene
 *   with its origin named).
 * In "replay" and "live" there is no editable scene: every panel that works on one (Position
 * Setting, Possessor and Destination, Calculate, send, the sliders, the Rule Viewer, the scene's
 * download) says so and is disabled; Best Pass and the table show the frame's plan (watching.js),
 * Random Positioning the frame's field. The mode is `data-mode` on <body> and a line in the header.
 */

/** The modes, in the order a user meets them. */
export const MODES = Object.freeze(["sandbox", "replay", "live", "scene"]);

/** The panels whose controls work on the editable scene (by element id; absent ones are skipped). */
export const SCENE_PANELS = Object.freeze(["pass-panel", "scene-actions", "position-setting", "sliders-panel"]);

/**
 * The mode of the page.
 * @param {{watching: boolean, games: null|"live"|"replay", origin: object|null}} s whether a game's
 *   frame is on the field, what the Games bar watches, where the editable scene came from
 * @returns {"sandbox"|"replay"|"live"|"scene"}
 * @example
 * pageMode({ watching: true, games: "live", origin: null }); // "live"
 * pageMode({ watching: false, games: "replay", origin: { text: "replay game.log at 0:05.5" } }); // "scene"
 */
export function pageMode({ watching, games, origin }) {
  if (watching) return games === "live" ? "live" : "replay";
  return origin ? "scene" : "sandbox";
}

/**
 * Our colour in words, for the header's legend and the games' status line.
 * @param {string|null|undefined} team "yellow", "blue" or none
 * @returns {string} e.g. "me = yellow", "" without a colour
 */
export function colourWords(team) {
  return team === "yellow" || team === "blue" ? `me = ${team}` : "";
}

/**
 * The header's line of a mode (short: the header stays one line where it can; our colour is
 * beside "me" in the legend).
 * @param {string} mode one of MODES
 * @param {{name?: string|null, origin?: {text: string}|null}} what the log's name (replay), where
 *   the scene came from (scene)
 * @returns {string}
 * @example
 * modeLine("replay", { name: "game.log" }); // "Mode: replay of game.log, no scene to edit"
 * modeLine("scene", { origin: { text: "replay game.log at 0:05.5" } }); // "Mode: scene from replay game.log at 0:05.5"
 */
export function modeLine(mode, { name = null, origin = null } = {}) {
  if (mode === "replay") return `Mode: replay of ${name || "a log"}, no scene to edit`;
  if (mode === "live") return "Mode: live game, no scene to edit";
  if (mode === "scene") return `Mode: scene from ${origin ? origin.text : "a game"}`;
  return "Mode: sandbox";
}

/** What a panel without a scene says. */
export function noSceneText(mode) {
  const game = mode === "live" ? "the live game" : "the replay";
  const how = mode === "live" ? "Pause" : "Pause or go to a frame with a decision";
  return `No scene here: the field shows ${game}'s frame. ${how} to make it the scene, or Stop watching.`;
}

/**
 * The page's mode part.
 * @param {object} page the page (main.js): `els.mode` (`{line, me, rival, notes}`), `watching`,
 *   `state` (its `origin`), `game` (`{mode, name, team}` of the Games bar)
 * @param {object} parts the page's parts: `send` (the Undo button's own state), `games` (told when
 *   a scene of the user's own replaces the game's)
 * @returns {{refresh: () => string, mode: () => string}}
 */
export function createPageMode(page, parts) {
  const m = { page, parts, mode: null, off: [] }; // the controls this part disabled
  // a pass that ends re-enables its controls (controls.js): in a mode without a scene they stay off
  new MutationObserver(() => {
    if (m.off.length) disableControls(m);
  }).observe(document.body, { attributes: true, attributeFilter: ["class"] });
  return { refresh: () => refresh(m), mode: () => m.mode || "sandbox" };
}

function refresh(m) {
  const { page } = m;
  const game = page.game || { mode: null, name: null, team: null };
  const origin = page.state ? page.state.nextOrigin || page.state.origin : null;
  const mode = pageMode({ watching: page.watching, games: game.mode, origin });
  const team = mode === "sandbox" ? null : game.team;
  const els = page.els.mode;
  document.body.dataset.mode = mode;
  els.line.textContent = modeLine(mode, { name: game.name, origin });
  els.me.textContent = team ? ` = ${team}` : "";
  els.rival.textContent = team ? ` = ${team === "yellow" ? "blue" : "yellow"}` : "";
  const none = mode === "replay" || mode === "live";
  for (const note of els.notes) {
    note.hidden = !none;
    note.textContent = none ? noSceneText(mode) : "";
  }
  if (none) {
    disableControls(m);
    // the plan timing line speaks of the page's own scene, which this mode has not: no stale figure
    const timing = page.els.calculate && page.els.calculate.timing;
    if (timing) {
      timing.textContent = "";
      timing.dataset.serverMs = "";
    }
  } else enableControls(m);
  if (mode === "sandbox" && m.mode && m.mode !== "sandbox" && m.parts.games) m.parts.games.left();
  m.mode = mode;
  return mode;
}

/** The scene panels' controls: disabled (each one's own state kept to be given back). */
function disableControls(m) {
  for (const id of [...SCENE_PANELS, "scene-download"]) {
    const root = document.getElementById(id);
    if (!root) continue;
    const controls = root.matches("button, input, select") ? [root] : root.querySelectorAll("button, input, select");
    for (const c of controls) {
      if (c.dataset.modeOff) {
        c.disabled = true;
        continue;
      }
      // "busy": disabled by a running pass (controls.js), which gives it back when the pass ends
      c.dataset.modeOff = c.disabled ? (document.body.classList.contains("animating") ? "busy" : "was") : "1";
      c.disabled = true;
      m.off.push(c);
    }
  }
}

function enableControls(m) {
  if (!m.off.length) return;
  const animating = document.body.classList.contains("animating");
  for (const c of m.off) {
    c.disabled = c.dataset.modeOff === "was" || (c.dataset.modeOff === "busy" && animating);
    delete c.dataset.modeOff;
  }
  m.off = [];
  if (m.parts.send) m.parts.send.syncUndo();
}
