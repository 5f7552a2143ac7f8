/* The key panel: the field's markers and a short "how to read this" (what the numbers mean).
 * The model's facts (the grade's range, the inputs' labels) come from /api/model.
 */

import { el } from "./dom.js";
import { inputLabel } from "./model.js";
import { speedsText } from "./physics.js";
import { tick } from "./format.js";

/**
 * The field's markers, each with its words.
 * @returns {{marker: string, name: string, text: string}[]}
 */
export function keyMarkers() {
  return [
    { marker: "teammate", name: "me (our robots)", text: "light blue circles, the robot's number inside" },
    { marker: "crowded", name: "crowded robots", text: "drawn smaller, with a smaller number, when they stand closer together than two drawn robots (never smaller than their true size, the thin inner ring), so that no robot hides another; zoom in to read them" },
    { marker: "rival", name: "rival (opponents)", text: "dark red squares" },
    { marker: "possessor", name: "ball holder", text: "solid yellow ring: the possessor, who passes; the ball, a magenta dot, sits in front of it" },
    { marker: "selection", name: "selection", text: "dashed dark ring: the player the arrow keys and sliders move" },
    { marker: "destination", name: "Destination (DEST)", text: "dashed white ring: the teammate 'send to DEST' passes to" },
    { marker: "pass-line", name: "pass lines", text: "from the possessor to each teammate's pass point, coloured by the grade, with a dark and a light casing; the number beside a teammate is its grade, placed where it overlaps no other label; when there is no room, the grade folds into the pass (hover the line, or read the table)" },
    { marker: "best-pass", name: "best pass", text: "the thickest line, drawn on top" },
    { marker: "shot", name: "shot (Shots on)", text: "a line from the ball into the goal mouth, coloured by its grade, a cross at its aim and a thicker stroke on the goal line over the open part of the mouth; its label says \"shot\" and its grade" },
    { marker: "chip", name: "chip (Chips on, realistic physics)", text: "a pass over the opponents: dashed while the ball is in the air, a ring where it first lands, solid where it rolls on; its row in the table has a \"chip\" badge" },
    { marker: "held", name: "held choice (live games and replays)", text: "the pass drawn as the best is the one the game keeps from frame to frame; when another grades a little higher, the Best Pass box and the status line say \"held\", name it and give both grades" },
    { marker: "receiver-run", name: "receiver's run", text: "dashed white arrow: where the receiver runs to meet the ball (dynamic analysis)" },
    { marker: "disk", name: "Apollonius disks", text: "dashed outlines: the points a teammate reaches no later than the ball; circles under the paper's physics (the ball is k times faster), other shapes under realistic physics (a ball that slows down, robots that accelerate)" },
    { marker: "candidate", name: "candidate dots", text: "the pass points tried inside each disk, coloured by their grade" },
    { marker: "refused-candidate", name: "refused candidates", text: "small grey crosses: pass points a rule of the game refuses (in a defense area, a run through one, a teammate on the line); hover one for its rule. They are never rated, so never the best pass" },
    { marker: "defense-area", name: "defense areas", text: "hatched rectangles with their boundary at each goal (SSL fields): only the goalkeeper may be in one, so no pass goes into it" },
    { marker: "rivals", name: "rivals' choices (rivals on)", text: "hollow diamond T (UBC Thunderbots) and triangle TM (TIGERs Mannheim), dashed from the passer: the passes those teams' published ratings (our re-implementations) choose among the same candidates" },
    { marker: "trail", name: "trails", text: "after a pass: the ball's dashed orange path, the runners' dashed paths, and a red cross where the ball was lost" },
  ];
}

/**
 * The "how to read this" paragraphs.
 * @param {object} model the body of /api/model
 * @param {number[]} range the grade's range `[lo, hi]` (of the current system)
 * @param {{ball: number, robot: number}} speeds the scene's speeds (m/s)
 * @returns {{topic: string, text: string}[]}
 */
export function readingNotes(model, range, speeds) {
  const grade = (model.grade && model.grade.label) || "grade";
  const line = inputLabel(model, "line_danger");
  const recv = inputLabel(model, "receiver_danger");
  return [
    { topic: "grade", text: `The ${grade} of a pass runs from ${tick(range[0])} to ${tick(range[1])}: higher is safer and more useful.` },
    {
      topic: "static-dynamic",
      text: "Static grade: the pass to where the teammate stands. Dynamic grade (dynamic analysis on): the teammate may run to a better point inside its Apollonius disk, one it reaches no later than the ball; the best of those points is its pass point.",
    },
    { topic: "heatmap", text: `The heatmap colours each spot of the field by the ${grade} of a pass to it (legend under the field).` },
    { topic: "danger", text: `${line} and ${recv} above 3 mean an opponent can get there first (to the pass line, or to the pass point).` },
    { topic: "speeds", text: speedsText(speeds, speeds.physics, tick) }, // under realistic physics: the kick chosen per pass
    {
      topic: "physics",
      text: "Physics: the paper's (the speeds above) or realistic: the ball slides, rolls and stops, robots react after a delay and accelerate, and the kick is chosen to arrive controllably (its values under \"physics parameters\"). A sent pass plays the same way: under realistic physics the ball slows, and it may stop before anyone reaches it.",
    },
    { topic: "ties", text: "Equal grades: the pass with the smaller move wins, then the lower id." },
    {
      topic: "measured-physics",
      text: "Measured physics (a game served with --physics measured): the status line under a live or replayed game says \"physics measured, N kicks\", the rolling deceleration and the opponents' top speed and acceleration fitted from the game's own kicks and runs, or \"nothing measured yet\" before its first kick; a replay says how far into the log the server has learned them.",
    },
    {
      topic: "zoom",
      text: "Zoom: the + and − buttons at the field's top right, Ctrl + wheel or a pinch zoom; drag the empty pitch to pan a zoomed field; + , − and 0 (the whole field) on the field. A phone starts zoomed in so that labels are at least 11 px; a pass played while zoomed in is followed.",
    },
  ];
}

/**
 * Fill the key panel.
 * @param {{markers: HTMLElement, notes: HTMLElement}} els a list for the markers and one for the notes
 * @param {object} model
 * @param {number[]} range the grade's range
 * @param {{ball: number, robot: number}} speeds
 */
export function renderKey(els, model, range, speeds) {
  els.markers.replaceChildren(
    ...keyMarkers().map((m) => {
      const li = el("li", { "data-marker": m.marker });
      li.append(el("strong", {}, m.name), ` — ${m.text}`);
      return li;
    }),
  );
  els.notes.replaceChildren(...readingNotes(model, range, speeds).map((n) => el("li", { "data-topic": n.topic }, n.text)));
}

/**
 * The header's link to the key: opens the key and brings it into view (the address keeps the
 * scene's link: the link's own "#key-panel" is not followed).
 * @param {{link?: HTMLAnchorElement, details?: HTMLDetailsElement, panel?: HTMLElement}} els
 */
export function wireKeyLink(els) {
  if (!els.link || !els.details) return;
  els.link.addEventListener("click", (ev) => {
    ev.preventDefault();
    els.details.open = true;
    (els.panel || els.details).scrollIntoView({ block: "start" });
    els.details.querySelector("summary").focus({ preventScroll: true });
  });
}

/**
 * The key panel of the page: the grade's range of the current system, the scene's speeds.
 * @param {object} page the page (main.js): `els.key`, `state`, `model`, `ramp`
 * @returns {{render: () => void}}
 */
export function createKeyPanel(page) {
  wireKeyLink(page.els.key);
  return {
    render() {
      const { state, model } = page;
      const sp = { ...((state.scene && state.scene.speeds) || model.speeds), physics: state.scene ? state.scene.physics : undefined };
      renderKey(page.els.key, model, page.ramp.range, sp);
    },
  };
}
