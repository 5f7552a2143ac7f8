/* The page's mode in words and its pure parts (page-mode.js, watching.js, games-moments.js,
 * random-positioning.js). */

import { assert, test } from "./harness.js";
import { rowStep } from "/static/js/games-moments.js";
import { colourWords, modeLine, noSceneText, pageMode } from "/static/js/page-mode.js";
import { presetOfField } from "/static/js/random-positioning.js";
import { originText } from "/static/js/watching.js";

test("the mode: a game's frame on the field is its game's mode, else the scene's origin decides", () => {
  assert.equal(pageMode({ watching: false, games: null, origin: null }), "sandbox");
  assert.equal(pageMode({ watching: true, games: "replay", origin: null }), "replay");
  assert.equal(pageMode({ watching: true, games: "live", origin: { text: "x" } }), "live");
  assert.equal(pageMode({ watching: false, games: "replay", origin: { text: "replay a.log at 0:01.0" } }), "scene");
  assert.equal(pageMode({ watching: false, games: "replay", origin: null }), "sandbox"); // a drawn scene with the replay open
});

test("the header's line names the mode, the log and the scene's origin", () => {
  assert.equal(modeLine("sandbox"), "Mode: sandbox");
  assert.equal(modeLine("replay", { name: "game.log" }), "Mode: replay of game.log, no scene to edit");
  assert.equal(modeLine("live"), "Mode: live game, no scene to edit");
  assert.equal(modeLine("scene", { origin: { text: "the live game (frame 12)" } }), "Mode: scene from the live game (frame 12)");
});

test("our colour in words, and what a panel without a scene says", () => {
  assert.equal(colourWords("yellow"), "me = yellow");
  assert.equal(colourWords("blue"), "me = blue");
  assert.equal(colourWords(null), "");
  assert.equal(colourWords("green"), "");
  assert.ok(noSceneText("replay").includes("the replay's frame"));
  assert.ok(noSceneText("live").includes("Pause"));
});

test("a paused scene's origin: the log and the time, or the live frame", () => {
  assert.equal(originText({ mode: "replay", name: "game.log" }, { t: 5.5, frame: 3 }), "replay game.log at 0:05.5");
  assert.equal(originText({ mode: "live", name: null }, { t: 0, frame: 1234 }), "the live game (frame 1234)");
});

test("the moments list's keys: a row up or down, the first, the last", () => {
  assert.deepEqual(["ArrowDown", "ArrowUp", "Home", "End", "Enter"].map(rowStep), [1, -1, "first", "last", null]);
});

test("a game's field is shown as the preset of its size, else as itself", () => {
  const model = { presets: { paper: { length: 15, width: 10, goal_width: 3 }, "ssl-a": { length: 12, width: 9, goal_width: 1.8 } } };
  assert.equal(presetOfField(model, { length: 12, width: 9, goal_width: 1.8, defense_width: 3.6 }), "ssl-a");
  const odd = { length: 11, width: 9, goal_width: 1.8 };
  assert.equal(presetOfField(model, odd), odd);
  assert.equal(presetOfField(model, "paper"), "paper");
});
