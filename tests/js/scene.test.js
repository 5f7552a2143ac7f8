/* Scene serialisation, `#scene=` links and the input checks (scene.js), and what the page
 * restores from storage and the address (storage.js).
 */

import { assert, test } from "./harness.js";
import { smallScene } from "./fixtures.js";
import {
  SCENE_LINK,
  SceneError,
  decodeSceneLink,
  encodeSceneLink,
  parseCoordinate,
  overlapOf,
  overlapText,
  parseKickSigma,
  parseSeed,
  sceneFromJson,
  sceneShapeProblem,
  sceneToJson,
} from "/static/js/scene.js";
import { readStored, restored, writeLink, writeStored } from "/static/js/storage.js";

const customScene = () => ({
  ...smallScene(),
  field: { length: 10.5, width: 7, goal_width: 1.2 },
  speeds: { ball: 5.25, robot: 1.5 },
});

test("a scene goes to JSON and back unchanged", () => {
  for (const s of [smallScene(), customScene()]) {
    assert.deepEqual(sceneFromJson(sceneToJson(s)), s);
    assert.deepEqual(sceneFromJson(sceneToJson(s, true)), s, "the downloaded layout too");
  }
});

test("the downloaded file is indented and ends with a newline", () => {
  const text = sceneToJson(smallScene(), true);
  assert.ok(text.endsWith("}\n"), "final newline");
  assert.ok(text.includes('\n  "possessor": 1,'), "two-space indent");
  assert.equal(sceneToJson(smallScene()).includes("\n"), false, "compact for links and storage");
});

test("a scene from the server survives a link round trip", async () => {
  const r = await fetch("/api/random", { method: "POST", headers: { "Content-Type": "application/json" }, body: '{"seed": 4}' });
  const scene = (await r.json()).scenario;
  const link = encodeSceneLink(scene);
  assert.ok(link.startsWith(SCENE_LINK));
  const mm = (v) => Number(v.toFixed(3));
  const rounded = { ...scene };
  for (const side of ["team", "opponents"]) rounded[side] = scene[side].map((p) => ({ ...p, x: mm(p.x), y: mm(p.y) }));
  assert.deepEqual(decodeSceneLink(link), { scene: rounded, error: null });
});

test("a 5 v 5 link carries millimetres and is under 400 characters", async () => {
  const r = await fetch("/api/random", { method: "POST", headers: { "Content-Type": "application/json" }, body: '{"seed": 4, "players": 5}' });
  const scene = (await r.json()).scenario;
  const link = encodeSceneLink(scene);
  assert.ok(link.length < 400, `link of ${link.length} characters`);
  const back = decodeSceneLink(link).scene;
  for (const side of ["team", "opponents"]) {
    scene[side].forEach((p, i) => {
      assert.ok(Math.abs(back[side][i].x - p.x) <= 0.0005 && Math.abs(back[side][i].y - p.y) <= 0.0005, "within half a millimetre");
    });
  }
});

test("an old link of the full JSON still reads", () => {
  const s = customScene();
  assert.deepEqual(decodeSceneLink(`#scene=${encodeURIComponent(JSON.stringify(s))}`).scene, s);
});

test("a link is the URI-encoded compact JSON after #scene=", () => {
  const s = customScene();
  const link = encodeSceneLink(s);
  assert.ok(link.startsWith("#scene="));
  assert.equal(/[{}" ]/.test(link), false, "nothing left unescaped");
  assert.deepEqual(decodeSceneLink(link).scene, s);
});

test("an address without a scene is no scene and no error", () => {
  assert.deepEqual(decodeSceneLink(""), { scene: null, error: null });
  assert.deepEqual(decodeSceneLink("#top"), { scene: null, error: null });
});

test("a broken link reports an error instead of passing", () => {
  const good = encodeSceneLink(smallScene());
  const cases = {
    truncated: good.slice(0, good.length - 10),
    "bad escape": "#scene=%7B%22team%22%3A%5B%5D%E0%A4%A",
    "not JSON": "#scene=hello",
    "a number": "#scene=42",
    "a list": `#scene=${encodeURIComponent("[1, 2]")}`,
    "no opponents": `#scene=${encodeURIComponent('{"team": []}')}`,
    empty: "#scene=",
  };
  for (const [what, hash] of Object.entries(cases)) {
    const r = decodeSceneLink(hash);
    assert.equal(r.scene, null, `${what}: no scene`);
    assert.ok(typeof r.error === "string" && r.error.startsWith("the scene link is"), `${what}: an error (${r.error})`);
  }
});

test("sceneFromJson() refuses what is not a scene", () => {
  const e = assert.throws(() => sceneFromJson("{"), /^not JSON \(/);
  assert.ok(e instanceof SceneError);
  assert.throws(() => sceneFromJson("null"), "not a scene");
  assert.throws(() => sceneFromJson('{"team": [], "opponents": 3}'), '"opponents" is not a list');
  assert.equal(sceneShapeProblem(smallScene()), "");
});

test("seeds: empty is random, digits only", () => {
  assert.equal(parseSeed("  "), undefined);
  assert.equal(parseSeed(" 42 "), 42);
  assert.throws(() => parseSeed("4.2"), "seed: must be a whole number");
  assert.throws(() => parseSeed("abc"), "seed: must be a whole number");
  assert.throws(() => parseSeed("-1"), "seed: must be 0 or more");
  assert.equal(parseSeed("9223372036854775807"), "9223372036854775807", "too big for a number: the digits");
  assert.equal(parseSeed("9007199254740991"), 9007199254740991);
  assert.throws(() => parseSeed("9223372036854775808"), "seed: must be at most 9223372036854775807");
  assert.throws(() => parseSeed("12345678901234567890"), "seed: must be at most 9223372036854775807");
});

test("coordinates: unicode minus and decimal comma, flagged when wrong", () => {
  assert.deepEqual(parseCoordinate("−6,5", "x", 7.5), { value: -6.5, problem: "" });
  assert.deepEqual(parseCoordinate(" 7.5 ", "x", 7.5), { value: 7.5, problem: "" });
  assert.deepEqual(parseCoordinate("abc", "x", 7.5), { value: null, problem: "not a number" });
  assert.deepEqual(parseCoordinate("", "y", 5), { value: null, problem: "empty: type a number" });
  assert.deepEqual(parseCoordinate("  ", "y", 5), { value: null, problem: "empty: type a number" });
  assert.deepEqual(parseCoordinate("99", "y", 5), { value: null, problem: "outside the field (|y| ≤ 5)" });
});

test("restore: the link's scene wins over the stored one", () => {
  const stored = { scene: smallScene(), destination: 3, overlays: { lines: true, disks: false, heatmap: true } };
  const other = customScene();
  const r = restored(stored, encodeSceneLink(other));
  assert.deepEqual(r.scene, other);
  assert.equal(r.destination, null, "the stored Destination belongs to another scene");
  assert.deepEqual(r.overlays, stored.overlays);
  assert.equal(r.linkError, null);
});

test("restore: the stored Destination comes back with its own scene", () => {
  const stored = { scene: smallScene(), destination: 3, overlays: null };
  assert.equal(restored(stored, encodeSceneLink(smallScene())).destination, 3, "same scene in the link");
  assert.equal(restored(stored, "").destination, 3, "no link");
  assert.deepEqual(restored(null, ""), { scene: null, destination: null, overlays: null, linkError: null });
});

test("restore: a broken link is reported and the stored scene used", () => {
  const stored = { scene: smallScene(), destination: 2 };
  const r = restored(stored, "#scene=%7Bbroken");
  assert.deepEqual(r.scene, smallScene());
  assert.equal(r.destination, 2);
  assert.ok(r.linkError && r.linkError.includes("broken"), String(r.linkError));
});

test("storage: unreadable or missing storage is no error", () => {
  const throwing = {
    getItem() {
      throw new Error("denied");
    },
    setItem() {
      throw new Error("full");
    },
  };
  assert.equal(readStored(throwing), null);
  assert.equal(readStored(null), null);
  assert.equal(readStored({ getItem: () => "{not json" }), null);
  assert.equal(writeStored(throwing, { scene: smallScene() }), false);
  const kept = new Map();
  const mem = { getItem: (k) => (kept.has(k) ? kept.get(k) : null), setItem: (k, v) => kept.set(k, v) };
  assert.equal(writeStored(mem, { scene: smallScene(), destination: 2, overlays: {} }), true);
  assert.deepEqual(readStored(mem), { scene: smallScene(), destination: 2, overlays: {} });
});

test("the link is written only when it changes", () => {
  const calls = [];
  const history = { replaceState: (_s, _t, url) => calls.push(url) };
  const location = { hash: "" };
  writeLink(location, history, smallScene());
  assert.deepEqual(calls, [encodeSceneLink(smallScene())]);
  location.hash = calls[0];
  writeLink(location, history, smallScene());
  assert.equal(calls.length, 1, "same scene: no new history entry");
});

test("overlapOf finds robots closer than two radii", async () => {
  const r = 0.09;
  assert.equal(overlapOf(smallScene(), r), null, "the small scene is overlap-free");
  const s = smallScene();
  s.opponents[0].x = s.team[0].x + 0.1;
  s.opponents[0].y = s.team[0].y;
  const o = overlapOf(s, r);
  assert.deepEqual([o.a, o.b], [{ side: "team", id: 1 }, { side: "opponents", id: 1 }]);
  assert.ok(Math.abs(o.distance - 0.1) < 1e-9);
  assert.ok(overlapText(o, r).includes("me 1 and rival 1 would overlap"));
  s.opponents[0].x = s.team[0].x + 2 * r;
  assert.equal(overlapOf(s, r), null, "exactly two radii apart is fine");
});

test("overlapOf can look only at the pairs of some robots", async () => {
  const s = smallScene();
  s.opponents[0].x = s.team[0].x;
  s.opponents[0].y = s.team[0].y;
  assert.equal(overlapOf(s, 0.09, [{ side: "team", id: 2 }]), null, "me 2 overlaps nobody");
  assert.ok(overlapOf(s, 0.09, [{ side: "opponents", id: 1 }]), "rival 1 does");
});

test("an empty kick error box means the model's default", () => {
  assert.deepEqual(parseKickSigma("", 2), { value: 2, defaulted: true, problem: "" });
  assert.deepEqual(parseKickSigma("  ", 2.5), { value: 2.5, defaulted: true, problem: "" });
  assert.deepEqual(parseKickSigma("0", 2), { value: 0, defaulted: false, problem: "" });
  assert.deepEqual(parseKickSigma("1,5", 2), { value: 1.5, defaulted: false, problem: "" });
  assert.ok(parseKickSigma("abc", 2).problem.includes("not a number"));
  assert.ok(parseKickSigma("-1", 2).problem.includes("0 to 45"));
  assert.ok(parseKickSigma("46", 2).problem.includes("0 to 45"));
});
