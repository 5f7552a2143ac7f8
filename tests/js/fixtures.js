/* Shared test data: the served model and small scenes written out in full. */

import { modelOf } from "/static/js/model.js";

let served = null;

/** The model the real server serves (GET /api/model), checked by the page's modelOf(). */
export async function servedModel() {
  if (!served) {
    const r = await fetch("/api/model");
    if (!r.ok) throw new Error(`GET /api/model: ${r.status}`);
    served = modelOf(await r.json());
  }
  return served;
}

/** A paper-field scene: three of us (1 has the ball), two of them. */
export function smallScene() {
  return {
    field: "paper",
    possessor: 1,
    team: [
      { id: 1, x: -3.0, y: 0.5 },
      { id: 2, x: 1.25, y: -2.0 },
      { id: 3, x: 4.0, y: 3.0 },
    ],
    opponents: [
      { id: 1, x: 0.0, y: 0.0 },
      { id: 2, x: 5.5, y: -1.0 },
    ],
    speeds: { ball: 6.0, robot: 2.0 },
  };
}

/** A plan body with the given best receiver (only what the state transitions read). */
export function planFor(best, receivers = [2, 3]) {
  const options = [best, ...receivers.filter((r) => r !== best)].map((receiver, i) => ({
    receiver,
    grade: 15 - i,
    static_grade: 10 - i,
    pass_point: [receiver, -receiver],
    move: 0.5,
    inputs: { distance: 3 + i, line_danger: 0.5, receiver_danger: 1, goal_distance: 6 },
  }));
  return { best: options[0], options, receivers: [] };
}
