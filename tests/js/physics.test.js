/* The pass physics on the page (physics.js) against the server's closed forms, and the realistic
 * playback of a simulated pass (simulation.js). */

import { assert, test } from "./harness.js";
import {
  ballDistance,
  getPath,
  parameterOf,
  parameterOfError,
  parameterValue,
  physicsModel,
  requestParts,
  robotDistance,
  robotOf,
  withParameter,
} from "/static/js/physics.js";
import { animationAt, isRealistic, outcomeText, runsOf } from "/static/js/simulation.js";
import * as S from "/static/js/state.js";
import { modelOf } from "/static/js/model.js";

const post = async (path, body) => {
  const r = await fetch(path, { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  return { status: r.status, body: await r.json() };
};

const TWO = {
  team: [
    { id: 1, x: -5, y: 0 },
    { id: 2, x: 3, y: 1 },
  ],
  opponents: [{ id: 1, x: 0, y: -3 }],
  possessor: 1,
};

test("the ball's closed form is the server's: a realistic pass ends where the page's ball is", async () => {
  for (const physics of [{ model: "realistic" }, { model: "realistic", ball: { acc_slide: -2, acc_roll: -0.6, k_switch: 0.8 } }]) {
    const { status, body: res } = await post("/api/simulate", { scenario: TWO, receiver: 2, seed: 3, physics });
    assert.equal(status, 200);
    const d = ballDistance(res.physics.ball, res.kick_speed, res.time);
    const u = [res.velocity[0] / res.kick_speed, res.velocity[1] / res.kick_speed];
    assert.close(res.start[0] + u[0] * d, res.point[0], 1e-9, "x");
    assert.close(res.start[1] + u[1] * d, res.point[1], 1e-9, "y");
    // after the stop the ball stays put; the stop time is the server's
    const reach = ballDistance(res.physics.ball, res.kick_speed, res.stop_time);
    assert.close(ballDistance(res.physics.ball, res.kick_speed, res.stop_time + 5), reach, 1e-12);
    assert.ok(ballDistance(res.physics.ball, res.kick_speed, res.stop_time * 0.99) < reach);
  }
});

test("the ball slides then rolls: it covers less ground in each later second", () => {
  const ball = { acc_slide: -3, acc_roll: -0.5, k_switch: 0.5 };
  // BallModel(-3.0, -0.5, 0.5).distance(6.0, [0, 1, 2, 100]) is [0, 4.5, 7.25, 13.5]
  assert.close(ballDistance(ball, 6, 0), 0);
  assert.close(ballDistance(ball, 6, 1), 4.5);
  assert.close(ballDistance(ball, 6, 2), 7.25);
  assert.close(ballDistance(ball, 6, 100), 13.5);
  assert.close(ballDistance(ball, 6, -1), 0);
});

test("a robot waits its delay, accelerates, then cruises", () => {
  // RobotModel(a_max=2, v_max=2).distance([0, 1, 1.5, 2.5], delay=0.5) is [0, 0.25, 1, 3]
  const robot = { a_max: 2, v_max: 2 };
  assert.deepEqual([0, 1, 1.5, 2.5].map((t) => robotDistance(robot, t, 0.5)), [0, 0.25, 1, 3]);
});

test("realistic playback: the ball slows, runners start late and speed up; the paper's is unchanged", () => {
  const physics = { model: "realistic", ball: { acc_slide: -3, acc_roll: -0.5, k_switch: 0.5 }, robot: { a_max: 2, v_max: 2 } };
  const res = {
    start: [0, 0],
    velocity: [3.6, 4.8],
    kick_speed: 6,
    physics,
    delays: { team: 0.5, opponents: 0.2 },
    runs: [{ side: "team", id: 2, start: [1, 1], target: [1, 9] }],
  };
  assert.ok(isRealistic(res));
  const runs = runsOf(res);
  const at = (t) => animationAt(res, runs, t, 99);
  assert.close(Math.hypot(...at(1).ball), 4.5, 1e-12);
  assert.close(Math.hypot(...at(2).ball), 7.25, 1e-12);
  assert.deepEqual(at(0.5).positions.get("me-2"), [1, 1]);
  assert.close(at(1.5).positions.get("me-2")[1], 2, 1e-12);
  assert.close(at(2.5).positions.get("me-2")[1], 4, 1e-12);
  assert.close(at(100).positions.get("me-2")[1], 9, 1e-12, "a runner stops at its target");
  const paper = { start: [0, 0], velocity: [3, 4], runs: res.runs };
  assert.ok(!isRealistic(paper));
  assert.deepEqual(animationAt(paper, runsOf(paper), 2, 1.5).ball, [6, 8]);
  assert.close(animationAt(paper, runsOf(paper), 2, 1.5).positions.get("me-2")[1], 4, 1e-12);
});

test("the opponents run with their own limits; without them, with ours", () => {
  const ours = { a_max: 2, v_max: 2 };
  const physics = { model: "realistic", robot: ours, opponent: { a_max: 1, v_max: 1 } };
  assert.deepEqual(robotOf(physics, "team"), ours);
  assert.deepEqual(robotOf(physics, "opponents"), { a_max: 1, v_max: 1 });
  assert.deepEqual(robotOf({ model: "realistic", robot: ours }, "opponents"), ours);
  assert.deepEqual(robotOf({ model: "realistic", robot: ours, opponent: { v_max: 3 } }, "opponents"), { a_max: 2, v_max: 3 });
  // a box shows what the server reads: an opponent limit the scene lacks is ours
  assert.equal(parameterOf({ robot: { v_max: 2.5 } }, "opponent.v_max"), 2.5);
  assert.equal(parameterOf({ robot: { v_max: 2.5 }, opponent: { v_max: 2.2 } }, "opponent.v_max"), 2.2);
  assert.equal(parameterOf({ robot: { v_max: 2.5 } }, "opponent.a_max"), undefined);
  assert.equal(parameterOf({ robot: { v_max: 2.5 } }, "robot.a_max"), undefined);
  // playback: after 1.5 s (delay 0.5) ours has gone 1 m, the slower opponent 0.5 m
  const res = {
    start: [0, 0],
    velocity: [6, 0],
    kick_speed: 6,
    physics: { ...physics, ball: { acc_slide: -3, acc_roll: -0.5, k_switch: 0.5 } },
    delays: { team: 0.5, opponents: 0.5 },
    runs: [
      { side: "team", id: 2, start: [0, 1], target: [0, 9] },
      { side: "opponents", id: 1, start: [0, -1], target: [0, -9] },
    ],
  };
  const at = animationAt(res, runsOf(res), 1.5, 99).positions;
  assert.close(at.get("me-2")[1], 2, 1e-12);
  assert.close(at.get("rival-1")[1], -1.5, 1e-12);
});

test("the server's answer carries the opponents' limits the page plays them with", async () => {
  const slow = { model: "realistic", opponent: { a_max: 1.5, v_max: 2.2 } };
  const { status, body: res } = await post("/api/simulate", { scenario: TWO, receiver: 2, seed: 3, physics: slow });
  assert.equal(status, 200);
  assert.deepEqual(res.physics.opponent, { a_max: 1.5, v_max: 2.2 });
  assert.deepEqual(robotOf(res.physics, "opponents"), { a_max: 1.5, v_max: 2.2 });
  assert.deepEqual(robotOf(res.physics, "team"), { a_max: 3, v_max: 2 });
});

test("a ball that stops untouched is said, with where and when", () => {
  const text = outcomeText({ outcome: "stopped", point: [1.25, 0], time: 2.5, kick_error_deg: 0, seed: 1 });
  assert.ok(text.startsWith("stopped: the ball came to rest at (1.25, 0.00) after 2.50 s, before anyone reached it"), text);
});

test("the request parts: the scene without its physics, the physics beside it", () => {
  const scene = { ...TWO, physics: { model: "realistic", robot: { v_max: 3 } } };
  const parts = requestParts(scene);
  assert.deepEqual(parts.physics, scene.physics);
  assert.ok(!("physics" in parts.scenario) && parts.scenario.team.length === 2);
  assert.equal(requestParts(TWO).physics, "paper");
  assert.ok("physics" in scene, "the scene itself keeps its physics");
});

test("a parameter edit changes one value of the scene's physics (the defaults when it had none)", () => {
  const defaults = { model: "realistic", ball: { acc_slide: -3 }, robot: { a_max: 3, v_max: 2 }, v_receive: 2.5 };
  const edited = withParameter({ physics: { model: "realistic", robot: { v_max: 2 }, ball_radius: 0.03 } }, defaults, "robot.v_max", 3);
  assert.deepEqual(edited, { model: "realistic", robot: { v_max: 3 }, ball_radius: 0.03 });
  const fresh = withParameter({}, defaults, "v_receive", 1);
  assert.equal(fresh.v_receive, 1);
  assert.equal(getPath(fresh, "robot.a_max"), 3);
  assert.equal(defaults.v_receive, 2.5, "the defaults are not changed");
  assert.equal(physicsModel({}), "paper");
  assert.equal(physicsModel({ physics: fresh }), "realistic");
  assert.equal(parameterValue(" 1.5 "), 1.5);
  assert.equal(parameterValue(""), null);
  assert.equal(parameterValue("abc"), null);
});

test("an error's field names the parameter the page marks", () => {
  assert.equal(parameterOfError("physics.robot.v_max"), "robot.v_max");
  assert.equal(parameterOfError("scenario.physics.ball.k_switch"), "ball.k_switch");
  assert.equal(parameterOfError("scenario.team[0].x"), null);
  assert.equal(parameterOfError(undefined), null);
});

test("the heatmap's key follows the physics parameters", async () => {
  const model = modelOf(await (await fetch("/api/model")).json());
  const state = S.createState(model);
  S.installScene(state, TWO, { source: "random", now: 0 });
  const paper = S.gradeMapKey(state);
  state.scene.physics = { model: "realistic" };
  const realistic = S.gradeMapKey(state);
  state.scene.physics = { model: "realistic", robot: { v_max: 3 } };
  assert.notEqual(realistic, paper);
  assert.notEqual(S.gradeMapKey(state), realistic);
});
