/* fuzzypass simulation page: plain JavaScript, no build step, no network beyond this server.
 *
 * The scene is the scenario JSON of pass-model.md; every change goes through sceneChanged(),
 * which redraws, re-plans (at most one /api/plan in flight, always the latest scene) and saves.
 * window.fuzzypassPage exposes the scene and timing figures (used by the tests).
 */
"use strict";

(() => {
  const PRESETS = {
    paper: { length: 15, width: 10, goal_width: 1.8, players: 5, max: 11 },
    "ssl-a": { length: 12, width: 9, goal_width: 1.8, players: 11, max: 11 },
    "ssl-b": { length: 9, width: 6, goal_width: 1.0, players: 6, max: 6 },
  };
  const INPUTS = ["distance", "line_danger", "receiver_danger", "goal_distance"];
  const INPUT_LABEL = {
    distance: "distance",
    line_danger: "line danger",
    receiver_danger: "receiver danger",
    goal_distance: "goal distance",
  };
  const SIDES = [
    ["team", "me"],
    ["opponents", "rival"],
  ];
  const LABEL = { team: "me", opponents: "rival" };
  const SIDE_OF_LABEL = { me: "team", rival: "opponents" };
  const SVGNS = "http://www.w3.org/2000/svg";
  const STORE = "fuzzypass.page.v1";
  const MARGIN = 0.7; // metres around the field in the drawing
  // viridis at 0, .25, .5, .75, 1 (grades 0..20)
  const RAMP = [
    [68, 1, 84],
    [59, 82, 139],
    [33, 145, 140],
    [94, 201, 98],
    [253, 231, 37],
  ];

  const $ = (sel) => document.querySelector(sel);
  const clone = (o) => JSON.parse(JSON.stringify(o));

  const state = {
    scene: null,
    version: 0,
    changedAt: 0,
    changeSource: "init",
    destination: null,
    destinationAuto: true,
    selected: null, // {side, id}
    plan: null,
    planVersion: -1,
    planError: null,
    explain: null,
    gradeMap: null,
    gradeKey: null,
    system: null,
    systemVersion: 0,
    animating: false,
    anim: null, // {positions: Map key -> [x, y], ball: [x, y]}
    trails: null,
    dragging: null,
    pendingMoves: [], // pointermoves not yet answered by a rendered plan: {v, t}
    structure: "",
  };

  const stats = {
    plans: 0,
    renderedVersion: -1,
    lastPlanRenderedAt: 0,
    lastLatency: null,
    dragLatencies: [], // ms from each pointermove to the first rendered plan of that scene or a newer one
    dragPaintLatencies: [], // same, to the next animation frame (about when it is painted)
    errors: [],
    timings: {}, // function name -> [calls, total ms]
    planRoundTrips: [], // ms from sending /api/plan to its table rendered (the last 200)
  };

  /** Wrap a render function so stats.timings tells where the page spends its time. */
  function timed(name, fn) {
    return (...args) => {
      const t = performance.now();
      try {
        return fn(...args);
      } finally {
        const e = stats.timings[name] || (stats.timings[name] = [0, 0]);
        e[0] += 1;
        e[1] += performance.now() - t;
      }
    };
  }

  // ------------------------------------------------------------------ helpers

  function field() {
    const f = state.scene ? state.scene.field : "paper";
    if (typeof f === "string" || f === undefined || f === null) return PRESETS[f || "paper"] || PRESETS.paper;
    return { length: +f.length, width: +f.width, goal_width: +f.goal_width };
  }

  function robotSpeed() {
    return (state.scene && state.scene.speeds && state.scene.speeds.robot) || 2.0;
  }

  function fmt(v, d = 2) {
    if (v === null || v === undefined) return "∞";
    if (!Number.isFinite(v)) return "∞";
    const s = v.toFixed(d);
    return s === (-0).toFixed(d) ? (0).toFixed(d) : s.replace("-", "−");
  }

  function fmtPoint(p, d = 2) {
    return `(${fmt(p[0], d)}, ${fmt(p[1], d)})`;
  }

  function colour(grade, alpha = 1) {
    const g = Math.max(0, Math.min(20, Number(grade) || 0)) / 20;
    const t = g * (RAMP.length - 1);
    const i = Math.min(RAMP.length - 2, Math.floor(t));
    const f = t - i;
    const c = RAMP[i].map((v, k) => Math.round(v + (RAMP[i + 1][k] - v) * f));
    return alpha === 1 ? `rgb(${c[0]},${c[1]},${c[2]})` : `rgba(${c[0]},${c[1]},${c[2]},${alpha})`;
  }

  function rgb(grade) {
    const m = colour(grade).match(/\d+/g);
    return m.map(Number);
  }

  function svg(tag, attrs = {}, parent = null) {
    const el = document.createElementNS(SVGNS, tag);
    for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
    if (parent) parent.appendChild(el);
    return el;
  }

  function el(tag, attrs = {}, text = null) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs)) {
      if (k === "class") e.className = v;
      else e.setAttribute(k, v);
    }
    if (text !== null) e.textContent = text;
    return e;
  }

  function setStatus(msg, kind = "") {
    const s = $("#status");
    s.textContent = msg;
    s.className = `status ${kind}`;
  }

  async function api(path, body, { raw = false } = {}) {
    let init = { method: "GET" };
    if (raw) init = { method: "POST", headers: { "Content-Type": "text/plain" }, body };
    else if (body !== undefined)
      init = { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) };
    const r = await fetch(path, init);
    const text = await r.text();
    let data = null;
    try {
      data = text ? JSON.parse(text) : null;
    } catch {
      data = { detail: text };
    }
    if (!r.ok) {
      const err = new Error((data && data.detail) || `${r.status} ${r.statusText}`);
      err.status = r.status;
      err.data = data;
      throw err;
    }
    return data;
  }

  /** Run `task` with at most one call in flight; a call asked for meanwhile runs once, after it. */
  function coalesced(task, minInterval = 0) {
    let inFlight = false;
    let pending = false;
    let last = -Infinity;
    let timer = null;
    const waiters = [];
    async function go() {
      inFlight = true;
      pending = false;
      last = performance.now();
      try {
        await task();
      } catch (e) {
        reportError(e);
      } finally {
        inFlight = false;
      }
      if (pending) schedule();
      else while (waiters.length) waiters.shift()();
    }
    function schedule() {
      if (inFlight) {
        pending = true;
        return;
      }
      const wait = minInterval - (performance.now() - last);
      if (wait > 0) {
        if (!timer)
          timer = setTimeout(() => {
            timer = null;
            schedule();
          }, wait);
        return;
      }
      go();
    }
    schedule.idle = () => (inFlight || pending || timer ? new Promise((res) => waiters.push(res)) : Promise.resolve());
    return schedule;
  }

  function reportError(e) {
    stats.errors.push(String(e && e.message ? e.message : e));
    setStatus(String(e && e.message ? e.message : e), "error");
  }

  function players(side) {
    return state.scene ? state.scene[side] : [];
  }

  function robot(side, id) {
    return players(side).find((p) => p.id === id);
  }

  function possessorRobot() {
    return robot("team", state.scene.possessor);
  }

  function keyOf(side, id) {
    return `${LABEL[side]}-${id}`;
  }

  function optionOf(receiver) {
    if (!state.plan) return null;
    return state.plan.options.find((o) => o.receiver === receiver) || null;
  }

  function planCurrent() {
    return state.plan !== null && state.planVersion === state.version;
  }

  // ------------------------------------------------------------------ scene changes

  function structureKey() {
    const s = state.scene;
    return JSON.stringify([s.field, s.team.map((p) => p.id), s.opponents.map((p) => p.id)]);
  }

  function sceneChanged(source) {
    state.version += 1;
    state.changedAt = performance.now();
    state.changeSource = source;
    if (source !== "sim") state.trails = null;
    const key = structureKey();
    if (key !== state.structure) {
      state.structure = key;
      rebuildStructure();
    }
    fixDestination();
    renderScene();
    syncControls(source);
    if ($("#live").checked || source === "calculate") schedulePlan();
    else markStale();
    if ($("#overlay-heatmap").checked) scheduleGradeMap();
    saveSoon(source === "drag" ? 400 : 50);
  }

  function fixDestination() {
    const ids = players("team")
      .map((p) => p.id)
      .filter((id) => id !== state.scene.possessor);
    if (!ids.includes(state.destination)) {
      state.destination = ids.length ? ids[0] : null;
      state.destinationAuto = true;
    }
  }

  function moveRobot(side, id, x, y, source, stamp = null) {
    const f = field();
    const p = robot(side, id);
    if (!p) return;
    p.x = Math.round(Math.max(-f.length / 2, Math.min(f.length / 2, x)) * 1000) / 1000;
    p.y = Math.round(Math.max(-f.width / 2, Math.min(f.width / 2, y)) * 1000) / 1000;
    sceneChanged(source);
    // a drag's latency counts from the event's own time stamp (when the browser got the move)
    if (source === "drag") state.pendingMoves.push({ v: state.version, t: stamp !== null && stamp > 0 ? Math.min(stamp, state.changedAt) : state.changedAt });
  }

  /** Install a new scene (random, upload, saved). */
  function setScene(scene, source) {
    state.scene = scene;
    if (!scene.speeds) scene.speeds = { ball: 6.0, robot: 2.0 };
    if (source !== "restore") {
      state.destination = null;
      state.destinationAuto = true;
    }
    state.plan = null;
    state.explain = null;
    state.gradeKey = null;
    const sel = state.selected;
    if (!sel || !robot(sel.side, sel.id)) state.selected = { side: "team", id: scene.possessor };
    const f = scene.field === undefined ? "paper" : scene.field;
    if (typeof f === "string" && PRESETS[f]) {
      $("#preset").value = f;
      rebuildPlayersChoice(false);
      const n = String(Math.max(scene.team.length, scene.opponents.length));
      if ([...$("#players").options].some((o) => o.value === n)) $("#players").value = n;
    }
    state.structure = "";
    sceneChanged(source);
  }

  // ------------------------------------------------------------------ field drawing

  function drawPitch() {
    const f = field();
    const L = f.length;
    const W = f.width;
    const root = $("#field");
    root.setAttribute("viewBox", `${-L / 2 - MARGIN} ${-W / 2 - MARGIN} ${L + 2 * MARGIN} ${W + 2 * MARGIN}`);
    const g = $("#layer-pitch");
    g.replaceChildren();
    svg("rect", { x: -L / 2 - MARGIN, y: -W / 2 - MARGIN, width: L + 2 * MARGIN, height: W + 2 * MARGIN, class: "surround" }, g);
    svg("rect", { x: -L / 2, y: -W / 2, width: L, height: W, class: "pitch" }, g);
    const lines = $("#layer-lines");
    lines.replaceChildren();
    const lw = Math.max(0.03, L / 400);
    const line = { class: "pitch-line", "stroke-width": lw };
    svg("rect", { x: -L / 2, y: -W / 2, width: L, height: W, ...line }, lines);
    svg("line", { x1: 0, y1: -W / 2, x2: 0, y2: W / 2, ...line }, lines);
    svg("circle", { cx: 0, cy: 0, r: Math.min(W, L) / 10, ...line }, lines);
    svg("circle", { cx: 0, cy: 0, r: lw * 1.5, class: "pitch-spot" }, lines);
    const gw = f.goal_width;
    const depth = Math.min(0.45, MARGIN * 0.6);
    // the goal we attack (right) and ours (left)
    svg("rect", { x: L / 2, y: -gw / 2, width: depth, height: gw, class: "goal attack", "stroke-width": lw }, lines);
    svg("rect", { x: -L / 2 - depth, y: -gw / 2, width: depth, height: gw, class: "goal own", "stroke-width": lw }, lines);
    const fs = Math.max(0.22, L / 55);
    const t = svg("text", { x: L / 2 - 0.1, y: -W / 2 - MARGIN * 0.3, class: "pitch-label", "font-size": fs, "text-anchor": "end" }, lines);
    t.textContent = "goal we attack →";
    const t2 = svg("text", { x: -L / 2 + 0.1, y: -W / 2 - MARGIN * 0.3, class: "pitch-label", "font-size": fs }, lines);
    t2.textContent = `${L} × ${W} m`;
    for (const x of [-L / 2, 0, L / 2]) {
      const tx = svg("text", { x, y: W / 2 + MARGIN * 0.65, class: "pitch-tick", "font-size": fs * 0.8, "text-anchor": "middle" }, lines);
      tx.textContent = `x ${x > 0 ? "+" : ""}${x}`;
    }
    const clip = $("#field-clip-rect");
    for (const [k, v] of Object.entries({ x: -L / 2, y: -W / 2, width: L, height: W })) clip.setAttribute(k, v);
    const hm = $("#layer-heatmap");
    hm.setAttribute("x", -L / 2);
    hm.setAttribute("y", -W / 2);
    hm.setAttribute("width", L);
    hm.setAttribute("height", W);
  }

  function robotRadius() {
    return Math.max(0.09, field().length * 0.017);
  }

  function rebuildStructure() {
    drawPitch();
    const layer = $("#layer-robots");
    layer.replaceChildren();
    const r = robotRadius();
    for (const [side, label] of SIDES) {
      for (const p of players(side)) {
        const g = svg(
          "g",
          {
            class: `robot ${label}`,
            id: `robot-${label}-${p.id}`,
            "data-testid": `robot-${label}-${p.id}`,
            "data-side": label,
            "data-id": p.id,
            tabindex: "-1",
            role: "button",
          },
          layer,
        );
        svg("circle", { r: r * 1.45, class: "halo" }, g);
        svg("circle", { r, class: "body" }, g);
        svg("circle", { r: 0.09, class: "true-size" }, g);
        const t = svg("text", { class: "num", "font-size": r * 1.25, y: r * 0.43, "text-anchor": "middle" }, g);
        t.textContent = String(p.id);
        const title = svg("title", {}, g);
        title.textContent = `${label} ${p.id}`;
      }
    }
    rebuildPositionSetting();
    rebuildSelectors();
  }

  function positionOf(side, p) {
    if (state.anim) {
      const a = state.anim.positions.get(keyOf(side, p.id));
      if (a) return a;
    }
    return [p.x, p.y];
  }

  function renderScene() {
    const poss = state.scene.possessor;
    for (const [side, label] of SIDES) {
      for (const p of players(side)) {
        const g = document.getElementById(`robot-${label}-${p.id}`);
        if (!g) continue;
        const [x, y] = positionOf(side, p);
        g.setAttribute("transform", `translate(${x} ${-y})`);
        g.setAttribute("aria-label", `${label} ${p.id} at x ${fmt(p.x)}, y ${fmt(p.y)}${side === "team" && p.id === poss ? ", possessor" : ""}`);
        g.classList.toggle("possessor", side === "team" && p.id === poss);
        g.classList.toggle("dest", side === "team" && p.id === state.destination);
        const sel = !!state.selected && state.selected.side === side && state.selected.id === p.id;
        g.classList.toggle("selected", sel);
        g.setAttribute("tabindex", sel ? "0" : "-1"); // one tab stop on the field: the selected player
        g.dataset.x = p.x;
        g.dataset.y = p.y;
      }
    }
    renderBall();
    renderOverlays();
  }

  function renderBall() {
    const layer = $("#layer-ball");
    layer.replaceChildren();
    let bx;
    let by;
    if (state.anim) [bx, by] = state.anim.ball;
    else {
      const a = possessorRobot();
      if (!a) return;
      // the ball sits at the front of the possessor, toward its pass (or the goal)
      const r = robotRadius();
      let dir = [1, 0];
      const opt = planCurrent() ? optionOf(state.destination) : null;
      if (opt) {
        const dx = opt.pass_point[0] - a.x;
        const dy = opt.pass_point[1] - a.y;
        const n = Math.hypot(dx, dy);
        if (n > 1e-9) dir = [dx / n, dy / n];
      }
      bx = a.x + dir[0] * r * 0.95;
      by = a.y + dir[1] * r * 0.95;
    }
    svg("circle", { cx: bx, cy: -by, r: Math.max(0.06, robotRadius() * 0.42), id: "ball", "data-testid": "ball", class: "ball" }, layer);
  }

  function renderOverlays() {
    const linesOn = $("#overlay-lines").checked;
    const disksOn = $("#overlay-disks").checked;
    const passes = $("#layer-passes");
    const disks = $("#layer-disks");
    passes.replaceChildren();
    disks.replaceChildren();
    passes.setAttribute("visibility", linesOn ? "visible" : "hidden");
    disks.setAttribute("visibility", disksOn ? "visible" : "hidden");
    renderTrails();
    const plan = state.plan;
    if (!plan || state.anim) return;
    const a = possessorRobot();
    const stale = !planCurrent();
    const r = robotRadius();
    if (disksOn) {
      for (const rec of plan.receivers || []) {
        const d = rec.disk;
        svg("circle", { cx: d.x, cy: -d.y, r: d.r, class: "disk", "data-receiver": rec.receiver }, disks);
        for (const c of rec.candidates) {
          svg("circle", { cx: c[0], cy: -c[1], r: r * 0.22, fill: colour(c[2] === null ? 0 : c[2]), class: "candidate" }, disks);
        }
      }
    }
    if (linesOn && a) {
      const lw = Math.max(0.04, field().length / 250);
      const ordered = [...plan.options].reverse(); // best drawn last (on top)
      for (const o of ordered) {
        const best = plan.best && o.receiver === plan.best.receiver;
        const b = robot("team", o.receiver);
        const c = o.pass_point;
        const cls = `pass-line${best ? " best" : ""}${o.receiver === state.destination ? " dest" : ""}${stale ? " stale" : ""}`;
        svg("line", { x1: a.x, y1: -a.y, x2: c[0], y2: -c[1], class: "pass-casing", "stroke-width": lw * (best ? 2.6 : 1.9) }, passes);
        svg(
          "line",
          { x1: a.x, y1: -a.y, x2: c[0], y2: -c[1], class: cls, stroke: colour(o.grade), "stroke-width": lw * (best ? 1.8 : 1.1), "data-receiver": o.receiver },
          passes,
        );
        if (b && o.move > 1e-6) {
          svg("line", { x1: b.x, y1: -b.y, x2: c[0], y2: -c[1], class: "move-line", "stroke-width": lw * 0.7, "marker-end": "url(#arrow-head)" }, passes);
        }
        svg("circle", { cx: c[0], cy: -c[1], r: r * 0.35, class: "pass-point", fill: colour(o.grade) }, passes);
        if (b) {
          const t = svg("text", { x: b.x + r * 1.1, y: -b.y - r * 1.1, class: "grade-label", "font-size": r * 1.1 }, passes);
          t.textContent = fmt(o.grade, 1);
        }
      }
    }
  }

  function renderTrails() {
    const layer = $("#layer-trails");
    layer.replaceChildren();
    const tr = state.trails;
    if (!tr) return;
    const lw = Math.max(0.03, field().length / 400);
    for (const run of tr.runs) {
      svg("line", { x1: run.start[0], y1: -run.start[1], x2: run.end[0], y2: -run.end[1], class: `run-trail ${LABEL[run.side]}`, "stroke-width": lw }, layer);
    }
    svg("line", { x1: tr.start[0], y1: -tr.start[1], x2: tr.ball[0], y2: -tr.ball[1], class: "ball-trail", "stroke-width": lw * 1.4 }, layer);
    const s = robotRadius() * 0.6;
    const [x, y] = tr.ball;
    if (tr.outcome !== "completed") {
      svg("path", { d: `M ${x - s} ${-y - s} L ${x + s} ${-y + s} M ${x - s} ${-y + s} L ${x + s} ${-y - s}`, class: "trail-cross", "stroke-width": lw * 2 }, layer);
    }
  }

  // ------------------------------------------------------------------ heatmap

  const scheduleGradeMap = coalesced(runGradeMap, 120);

  async function runGradeMap() {
    if (!$("#overlay-heatmap").checked || !state.scene) return;
    const s = state.scene;
    const a = possessorRobot();
    const key = JSON.stringify([s.field, s.speeds, a && [a.x, a.y], s.opponents, state.systemVersion]);
    if (key === state.gradeKey) return;
    const f = field();
    const nx = 120;
    const ny = Math.max(2, Math.round((nx * f.width) / f.length));
    const m = await api("/api/grade_map", { scenario: clone(s), nx, ny });
    state.gradeMap = m;
    state.gradeKey = key;
    drawHeatmap();
  }

  function drawHeatmap() {
    const m = state.gradeMap;
    const img = $("#layer-heatmap");
    if (!m || !$("#overlay-heatmap").checked) {
      img.setAttribute("visibility", "hidden");
      return;
    }
    const nx = m.x.length;
    const ny = m.y.length;
    const canvas = document.createElement("canvas");
    canvas.width = nx;
    canvas.height = ny;
    const ctx = canvas.getContext("2d");
    const data = ctx.createImageData(nx, ny);
    for (let j = 0; j < ny; j++) {
      const row = m.grades[j];
      const py = ny - 1 - j; // y grows upward on the field
      for (let i = 0; i < nx; i++) {
        const c = rgb(row[i]);
        const k = (py * nx + i) * 4;
        data.data[k] = c[0];
        data.data[k + 1] = c[1];
        data.data[k + 2] = c[2];
        data.data[k + 3] = 255;
      }
    }
    ctx.putImageData(data, 0, 0);
    img.setAttribute("href", canvas.toDataURL("image/png"));
    img.setAttribute("visibility", "visible");
    img.dataset.version = String(state.version);
  }

  // ------------------------------------------------------------------ planning

  const schedulePlan = coalesced(runPlan);

  async function runPlan() {
    if (!state.scene) return;
    const v = state.version;
    const changedAt = state.changedAt;
    const scene = clone(state.scene);
    const t0 = performance.now();
    let p;
    try {
      p = await api("/api/plan", { scenario: scene, dynamic: $("#dynamic").checked });
    } catch (e) {
      state.planError = e.message;
      state.pendingMoves = state.pendingMoves.filter((m) => m.v > v);
      state.plan = null;
      state.planVersion = v;
      renderPlan();
      setStatus(`Calculate: ${e.message}`, "error");
      return;
    }
    if (v < stats.renderedVersion) return;
    state.plan = p;
    state.planVersion = v;
    state.planError = null;
    if (state.destinationAuto && p.best) {
      state.destination = p.best.receiver;
      state.destinationAuto = false;
      $("#destination").value = String(state.destination);
    }
    renderPlan();
    renderScene();
    const now = performance.now();
    stats.plans += 1;
    stats.renderedVersion = v;
    stats.lastPlanRenderedAt = now;
    stats.lastLatency = now - changedAt;
    // every pointermove this plan covers (its scene is at least as new) is answered now
    const answered = [];
    while (state.pendingMoves.length && state.pendingMoves[0].v <= v) answered.push(state.pendingMoves.shift().t);
    for (const t of answered) stats.dragLatencies.push(now - t);
    if (answered.length) requestAnimationFrame(() => {
      const painted = performance.now();
      for (const t of answered) stats.dragPaintLatencies.push(painted - t);
    });
    stats.planRoundTrips.push(now - t0);
    if (stats.planRoundTrips.length > 200) stats.planRoundTrips.shift();
    $("#timing").textContent = `plan ${Math.round(now - t0)} ms`;
    if ($("#status").classList.contains("error") && $("#status").textContent.startsWith("Calculate")) setStatus("");
    schedulePass();
  }

  function markStale() {
    $("#best-pass").classList.add("stale");
    $("#pass-table").classList.add("stale");
    renderOverlays();
  }

  function renderPlan() {
    const p = state.plan;
    const bp = $("#best-pass");
    const table = $("#pass-table");
    bp.classList.toggle("stale", !planCurrent());
    table.classList.toggle("stale", !planCurrent());
    const body = table.querySelector("tbody");
    body.replaceChildren();
    if (!p) {
      for (const id of ["#best-player", "#best-point", "#best-move", "#best-grade"]) $(id).textContent = "—";
      delete bp.dataset.receiver;
      if (state.planError) $("#best-player").textContent = state.planError;
      return;
    }
    const b = p.best;
    const from = robot("team", b.receiver);
    $("#best-player").textContent = `me ${b.receiver}`;
    $("#best-point").textContent = fmtPoint(b.pass_point);
    $("#best-move").textContent =
      b.move > 1e-6 && from ? `${fmtPoint(b.pass_point)} — ${fmt(b.move)} m from ${fmtPoint([from.x, from.y])}` : `stays at ${fmtPoint(b.pass_point)}`;
    $("#best-grade").textContent = `${fmt(b.grade)} (static ${fmt(b.static_grade)})`;
    bp.dataset.receiver = b.receiver;
    bp.dataset.grade = b.grade;
    bp.dataset.x = b.pass_point[0];
    bp.dataset.y = b.pass_point[1];
    bp.dataset.version = state.planVersion;
    for (const o of p.options) {
      const isBest = o.receiver === b.receiver;
      const isDest = o.receiver === state.destination;
      const tr = el("tr", { "data-receiver": o.receiver, class: `${isBest ? "best" : ""} ${isDest ? "dest" : ""}`.trim(), tabindex: "-1" });
      if (isDest) tr.setAttribute("aria-current", "true");
      const who = el("th", { scope: "row" }, `me ${o.receiver}`);
      if (isDest) who.appendChild(el("span", { class: "badge dest-badge", title: "Destination" }, "DEST"));
      if (isBest) who.appendChild(el("span", { class: "badge best-badge", title: "best pass" }, "best"));
      tr.appendChild(who);
      const g = el("td", { class: "num grade" });
      g.appendChild(el("span", { class: "swatch", style: `background:${colour(o.grade)}` }));
      g.appendChild(document.createTextNode(fmt(o.grade)));
      tr.appendChild(g);
      tr.appendChild(el("td", { class: "num" }, fmt(o.static_grade)));
      tr.appendChild(el("td", { class: "num point" }, fmtPoint(o.pass_point, 1)));
      tr.appendChild(el("td", { class: "num" }, fmt(o.move)));
      for (const k of INPUTS) tr.appendChild(el("td", { class: "num", "data-input": k }, fmt(o.inputs[k])));
      body.appendChild(tr);
    }
  }

  async function ensurePlan() {
    if (planCurrent()) return state.plan;
    schedulePlan();
    await schedulePlan.idle();
    if (!planCurrent()) {
      schedulePlan();
      await schedulePlan.idle();
    }
    return planCurrent() ? state.plan : null;
  }

  // ------------------------------------------------------------------ rule viewer

  // the Rule Viewer is a big table: it waits for the end of a drag, and follows at most every 150 ms
  const schedulePass = coalesced(runPass, 150);

  async function runPass() {
    if (!state.scene || state.destination === null) return;
    if (state.dragging) {
      state.passAfterDrag = true;
      return;
    }
    const dest = state.destination;
    const opt = planCurrent() ? optionOf(dest) : null;
    const body = { scenario: clone(state.scene), receiver: dest };
    if (opt) body.pass_point = opt.pass_point;
    const e = await api("/api/pass", body);
    state.explain = e;
    renderRuleViewer();
  }

  function plotFrame(w, h, pad) {
    const s = svg("svg", { viewBox: `0 0 ${w} ${h}`, class: "plot", width: w, height: h });
    svg("rect", { x: pad.l, y: pad.t, width: w - pad.l - pad.r, height: h - pad.t - pad.b, class: "plot-bg" }, s);
    return s;
  }

  /** Draw membership curves; returns the svg and the x mapping. */
  function mfPlot(variable, { w = 260, h = 110, value = null, degrees = null, labels = true, fillCurve = null, marker = null } = {}) {
    const pad = { l: 6, r: 6, t: labels ? 16 : 6, b: 18 };
    const s = plotFrame(w, h, pad);
    const [lo, hi] = variable.range;
    const X = (x) => pad.l + ((x - lo) / (hi - lo || 1)) * (w - pad.l - pad.r);
    const Y = (y) => h - pad.b - y * (h - pad.t - pad.b);
    const many = variable.terms.length > 6;
    variable.terms.forEach((t, k) => {
      if (!t.curve.length) return;
      const pts = variable.x.map((x, i) => `${X(x).toFixed(2)},${Y(t.curve[i] ?? 0).toFixed(2)}`).join(" ");
      const hot = degrees && degrees[k] > 0;
      svg("polyline", { points: pts, class: `mf${hot ? " hot" : ""}${many ? " thin" : ""}`, "data-term": t.name }, s);
      if (labels && (!many || k % 5 === 0)) {
        let im = 0;
        t.curve.forEach((c, i) => {
          if ((c ?? 0) > (t.curve[im] ?? 0)) im = i;
        });
        const lx = Math.max(pad.l + 12, Math.min(w - pad.r - 12, X(variable.x[im])));
        const txt = svg("text", { x: lx, y: pad.t - 4, class: "mf-label", "text-anchor": "middle" }, s);
        txt.textContent = degrees ? `${t.name} ${degrees[k] === null ? "" : fmt(degrees[k])}` : t.name;
      }
    });
    if (fillCurve) {
      const [xs, ys] = fillCurve;
      const pts = xs.map((x, i) => `${X(x).toFixed(2)},${Y(ys[i] ?? 0).toFixed(2)}`);
      svg("polygon", { points: `${X(xs[0])},${Y(0)} ${pts.join(" ")} ${X(xs[xs.length - 1])},${Y(0)}`, class: "aggregated" }, s);
    }
    const ticks = [lo, (lo + hi) / 2, hi];
    for (const tx of ticks) {
      const tt = svg("text", { x: X(tx), y: h - 5, class: "tick", "text-anchor": tx === lo ? "start" : tx === hi ? "end" : "middle" }, s);
      tt.textContent = String(Math.round(tx * 100) / 100);
    }
    if (value !== null && Number.isFinite(value)) {
      const vx = X(Math.max(lo, Math.min(hi, value)));
      svg("line", { x1: vx, x2: vx, y1: pad.t - 2, y2: h - pad.b, class: marker || "value-line" }, s);
    }
    return s;
  }

  function termName(variable, idx) {
    if (!idx) return null;
    const t = variable.terms[Math.abs(idx) - 1];
    const name = t ? t.name : `#${Math.abs(idx)}`;
    return idx < 0 ? `not ${name}` : name;
  }

  function renderRuleViewer() {
    const e = state.explain;
    const sys = state.system;
    if (!e || !sys) return;
    const x = e.explain;
    const opt = optionOf(e.receiver);
    $("#rv-subject").textContent = `— pass to me ${e.receiver} at ${fmtPoint(e.pass_point)}${opt && planCurrent() ? " (the plan's pass point)" : ""}`;
    const box = $("#rv-inputs");
    box.replaceChildren();
    sys.inputs.forEach((v, i) => {
      const fig = el("figure", { class: "rv-input", "data-input": v.name });
      const name = INPUTS[i] || v.name;
      const raw = e.inputs[name];
      const val = x.inputs[i];
      const cap = el("figcaption", {});
      cap.appendChild(el("strong", {}, INPUT_LABEL[v.name] || v.name));
      cap.appendChild(document.createTextNode(` = ${fmt(val)}`));
      if (raw === null || (raw !== undefined && Math.abs(raw - val) > 1e-9)) cap.appendChild(el("span", { class: "muted" }, ` (clipped from ${fmt(raw)})`));
      fig.appendChild(cap);
      fig.appendChild(mfPlot(v, { w: 200, h: 80, value: val, degrees: x.degrees[i], labels: false }));
      const degs = el("div", { class: "degrees" });
      v.terms.forEach((t, k) => {
        const d = x.degrees[i][k] ?? 0;
        degs.appendChild(el("span", { class: d > 0 ? "deg hot" : "deg" }, `${t.name} ${fmt(d)}`));
      });
      fig.appendChild(degs);
      box.appendChild(fig);
    });
    // rules: one row per rule, a cell per input (its set and degree) and the firing strength
    const table = $("#rv-rules");
    const head = table.querySelector("thead");
    head.replaceChildren();
    const hr = el("tr");
    hr.appendChild(el("th", { scope: "col" }, "#"));
    for (const v of sys.inputs) hr.appendChild(el("th", { scope: "col" }, INPUT_LABEL[v.name] || v.name));
    hr.appendChild(el("th", { scope: "col" }, "strength"));
    hr.appendChild(el("th", { scope: "col" }, "THEN"));
    head.appendChild(hr);
    const body = table.querySelector("tbody");
    body.replaceChildren();
    const only = $("#rv-only-firing").checked;
    const out = sys.outputs[0];
    for (const r of x.rules) {
      if (only && !(r.firing > 0)) continue;
      const tr = el("tr", { class: r.firing > 0 ? "fires" : "", title: r.text, "data-rule": r.index });
      tr.appendChild(el("td", { class: "num" }, String(r.index)));
      sys.inputs.forEach((v, i) => {
        const n = termName(v, r.antecedent[i]);
        const d = r.degrees[i];
        const td = el("td", { class: "ante" });
        if (n === null) td.textContent = "·";
        else {
          td.textContent = `${n} ${fmt(d ?? 0)}`;
          td.style.background = `linear-gradient(90deg, rgba(33,145,140,0.35) ${Math.round((d ?? 0) * 100)}%, transparent 0)`;
        }
        tr.appendChild(td);
      });
      const fire = el("td", { class: "firing" });
      const bar = el("span", { class: "bar" });
      bar.style.width = `${Math.round(r.firing * 100)}%`;
      fire.appendChild(bar);
      fire.appendChild(el("span", { class: "bar-num" }, fmt(r.firing)));
      tr.appendChild(fire);
      tr.appendChild(el("td", {}, termName(out, r.consequent[0]) || "·"));
      body.appendChild(tr);
    }
    const ob = $("#rv-output");
    ob.replaceChildren();
    const y = x.outputs[0];
    ob.appendChild(el("div", { class: "rv-out-cap" }, `${out.name}: aggregated output, centroid in red`));
    ob.appendChild(
      mfPlot(out, { w: 240, h: 80, value: y, labels: false, fillCurve: [x.samples[0], x.aggregated[0]], marker: "centroid-line" }),
    );
    $("#rv-grade").textContent = x.nothing_fired[0]
      ? "no rule fires: the grade is the middle of the range"
      : `${out.name} = ${fmt(y)}${Math.abs((y ?? 0) - e.grade) > 1e-6 ? ` (pass grade ${fmt(e.grade)})` : ""}`;
    $("#rule-viewer").dataset.grade = String(y);
  }

  // ------------------------------------------------------------------ fuzzy system panel

  function renderSystem() {
    const s = state.system;
    if (!s) return;
    $("#system-source").textContent = `${s.source} — ${s.name} (${s.type})`;
    $("#system-source").dataset.source = s.source;
    const m = s.methods;
    $("#system-methods").textContent = `AND ${m.and}, OR ${m.or}, implication ${m.implication}, aggregation ${m.aggregation}, defuzzification ${m.defuzzification}`;
    const choice = $("#system-choice");
    for (const o of [...choice.options]) if (o.dataset.uploaded) o.remove();
    if (Array.isArray(s.available)) {
      for (const o of [...choice.options]) if (!o.dataset.uploaded) o.disabled = !s.available.includes(o.value);
    }
    if (s.source === "paper" || s.source === "tuned") choice.value = s.source;
    else {
      const o = el("option", { value: s.source, "data-uploaded": "1" }, s.source);
      choice.appendChild(o);
      choice.value = s.source;
    }
    const plots = $("#mf-plots");
    plots.replaceChildren();
    for (const v of [...s.inputs, ...s.outputs]) {
      const fig = el("figure", { class: "mf-fig", "data-variable": v.name });
      fig.appendChild(el("figcaption", {}, `${v.name} [${v.range.join(", ")}]`));
      fig.appendChild(mfPlot(v, { w: v === s.outputs[0] ? 520 : 250, h: 110 }));
      plots.appendChild(fig);
    }
    const list = $("#rules-list");
    list.replaceChildren();
    for (const r of s.rules) list.appendChild(el("li", {}, r));
  }

  async function systemChanged(sys) {
    state.system = sys;
    state.systemVersion += 1;
    state.gradeKey = null;
    renderSystem();
    state.planVersion = -1;
    schedulePlan();
    if ($("#overlay-heatmap").checked) scheduleGradeMap();
  }

  async function chooseSystem(name) {
    $("#fis-error").textContent = "";
    try {
      systemChanged(await api("/api/system/choose", { name }));
    } catch (e) {
      $("#fis-error").textContent = e.status === 404 ? `The ${name} system is not installed yet; the current system stays.` : e.message;
      renderSystem();
    }
  }

  async function uploadFis(file) {
    const text = await file.text();
    const err = $("#fis-error");
    err.textContent = "";
    delete err.dataset.line;
    try {
      systemChanged(await api(`/api/system/upload?name=${encodeURIComponent(file.name)}`, text, { raw: true }));
    } catch (e) {
      err.textContent = `${e.message} — the current system stays.`;
      if (e.data && e.data.line !== null && e.data.line !== undefined) err.dataset.line = e.data.line;
    }
  }

  // ------------------------------------------------------------------ controls

  function rebuildSelectors() {
    const poss = $("#possessor");
    poss.replaceChildren();
    for (const p of players("team")) poss.appendChild(el("option", { value: p.id }, `me ${p.id}`));
    const sp = $("#slider-player");
    sp.replaceChildren();
    for (const [side, label] of SIDES) {
      const grp = el("optgroup", { label });
      for (const p of players(side)) grp.appendChild(el("option", { value: keyOf(side, p.id) }, `${label} ${p.id}`));
      sp.appendChild(grp);
    }
    const f = field();
    const sx = $("#slider-x");
    const sy = $("#slider-y");
    sx.min = -f.length / 2;
    sx.max = f.length / 2;
    sy.min = -f.width / 2;
    sy.max = f.width / 2;
  }

  function syncControls(source) {
    const s = state.scene;
    $("#possessor").value = String(s.possessor);
    const dest = $("#destination");
    const want = players("team")
      .filter((p) => p.id !== s.possessor)
      .map((p) => String(p.id));
    const have = [...dest.options].map((o) => o.value);
    if (want.join() !== have.join()) {
      dest.replaceChildren();
      for (const id of want) dest.appendChild(el("option", { value: id }, `me ${id}`));
    }
    if (state.destination !== null) dest.value = String(state.destination);
    syncSliders(source);
    syncPositionSetting();
  }

  function syncSliders(source) {
    const sel = state.selected;
    if (!sel) return;
    const p = robot(sel.side, sel.id);
    if (!p) return;
    $("#slider-player").value = keyOf(sel.side, sel.id);
    if (source !== "slider") {
      $("#slider-x").value = p.x;
      $("#slider-y").value = p.y;
    }
    $("#slider-x-value").textContent = fmt(p.x);
    $("#slider-y-value").textContent = fmt(p.y);
  }

  function select(side, id) {
    state.selected = { side, id };
    syncSliders("select");
    renderScene();
  }

  function rebuildPositionSetting() {
    for (const [side, label] of SIDES) {
      const body = document.querySelector(`#ps-${label} tbody`);
      body.replaceChildren();
      for (const p of players(side)) {
        const tr = el("tr");
        tr.appendChild(el("th", { scope: "row", class: `ps-id ${label}` }, String(p.id)));
        for (const axis of ["x", "y"]) {
          const td = el("td");
          const id = `${label}-${p.id}-${axis}`;
          const input = el("input", {
            type: "text",
            id,
            "data-testid": id,
            inputmode: "decimal",
            size: "6",
            "aria-label": `${label} ${p.id} ${axis}`,
            "aria-describedby": `${id}-error`,
            "data-side": side,
            "data-id": p.id,
            "data-axis": axis,
          });
          input.addEventListener("input", () => {
            input.dataset.dirty = "1";
            input.classList.add("dirty");
          });
          input.addEventListener("keydown", (ev) => {
            if (ev.key === "Enter") {
              ev.preventDefault();
              applyPositionSetting();
            }
          });
          td.appendChild(input);
          td.appendChild(el("span", { id: `${id}-error`, class: "field-error", "data-testid": `${id}-error` }));
          tr.appendChild(td);
        }
        body.appendChild(tr);
      }
    }
  }

  function syncPositionSetting() {
    for (const [side, label] of SIDES) {
      for (const p of players(side)) {
        for (const axis of ["x", "y"]) {
          const input = document.getElementById(`${label}-${p.id}-${axis}`);
          if (input && !input.dataset.dirty) input.value = String(Math.round(p[axis] * 1000) / 1000);
        }
      }
    }
  }

  function applyPositionSetting() {
    const f = field();
    const lim = { x: f.length / 2, y: f.width / 2 };
    const updates = [];
    let bad = 0;
    for (const input of document.querySelectorAll(".ps-table input")) {
      const err = document.getElementById(`${input.id}-error`);
      const text = input.value.trim().replace("−", "-").replace(",", ".");
      const v = Number(text);
      const axis = input.dataset.axis;
      let problem = "";
      if (text === "" || !Number.isFinite(v)) problem = "not a number";
      else if (Math.abs(v) > lim[axis]) problem = `outside the field (|${axis}| ≤ ${lim[axis]})`;
      err.textContent = problem;
      input.classList.toggle("invalid", !!problem);
      input.setAttribute("aria-invalid", problem ? "true" : "false");
      if (problem) bad += 1;
      else if (input.dataset.dirty) updates.push([input.dataset.side, Number(input.dataset.id), axis, v]);
    }
    if (bad) {
      $("#set-status").textContent = `${bad} value${bad > 1 ? "s" : ""} flagged; the scene is unchanged.`;
      return false;
    }
    for (const [side, id, axis, v] of updates) robot(side, id)[axis] = v;
    for (const input of document.querySelectorAll(".ps-table input")) {
      delete input.dataset.dirty;
      input.classList.remove("dirty");
    }
    $("#set-status").textContent = "positions set.";
    sceneChanged("set");
    return true;
  }

  function rebuildPlayersChoice(keep = true) {
    const preset = $("#preset").value;
    const p = PRESETS[preset];
    const sel = $("#players");
    const prev = keep ? sel.value : "";
    sel.replaceChildren();
    for (let n = 2; n <= p.max; n++) {
      sel.appendChild(el("option", { value: n }, n === p.players ? `${n} (default)` : String(n)));
    }
    sel.value = prev && Number(prev) <= p.max ? prev : String(p.players);
  }

  function parseSeed(text) {
    const t = text.trim();
    if (!t) return undefined;
    if (!/^\d+$/.test(t)) throw new Error(`seed: ${t} is not a whole number`);
    return Number(t);
  }

  async function randomPositioning() {
    let seed;
    try {
      seed = parseSeed($("#random-seed").value);
    } catch (e) {
      setStatus(e.message, "error");
      return;
    }
    const body = { preset: $("#preset").value, players: Number($("#players").value) };
    if (seed !== undefined) body.seed = seed;
    try {
      const r = await api("/api/random", body);
      $("#random-seed-used").textContent = `seed ${r.seed}`;
      $("#outcome").textContent = "";
      delete $("#outcome").dataset.outcome;
      setStatus("");
      setScene(r.scenario, "random");
    } catch (e) {
      reportError(e);
    }
  }

  // ------------------------------------------------------------------ send (simulate + animate)

  async function send(which) {
    if (state.animating || !state.scene) return;
    const out = $("#outcome");
    let receiver;
    let passPoint;
    const plan = await ensurePlan();
    if (which === "best") {
      if (!plan) {
        out.textContent = "Calculate first: there is no best pass.";
        return;
      }
      receiver = plan.best.receiver;
      passPoint = plan.best.pass_point;
    } else {
      receiver = state.destination;
      if (receiver === null) {
        out.textContent = "Choose a Destination first.";
        return;
      }
      const o = plan ? optionOf(receiver) : null;
      passPoint = o ? o.pass_point : undefined;
    }
    let seed;
    try {
      seed = parseSeed($("#sim-seed").value);
    } catch (e) {
      out.textContent = e.message;
      return;
    }
    const sigma = Number($("#kick-sigma").value);
    const body = { scenario: clone(state.scene), receiver, kick_sigma_deg: Number.isFinite(sigma) ? sigma : 2 };
    if (passPoint) body.pass_point = passPoint;
    if (seed !== undefined) body.seed = seed;
    let res;
    try {
      res = await api("/api/simulate", body);
    } catch (e) {
      out.textContent = `send: ${e.message}`;
      return;
    }
    out.textContent = `sending to me ${receiver}…`;
    out.dataset.outcome = "running";
    await animate(res);
    const where = fmtPoint(res.point);
    let text;
    if (res.outcome === "completed") text = `completed: me ${res.receiver} received the ball at ${where} after ${fmt(res.time)} s`;
    else if (res.outcome === "intercepted") text = `intercepted by rival ${res.interceptor} at ${where} after ${fmt(res.time)} s`;
    else text = `out: the ball left the field at ${where} after ${fmt(res.time)} s`;
    text += ` — kick error ${fmt(res.kick_error_deg)}°, seed ${res.seed}`;
    out.textContent = text;
    out.dataset.outcome = res.outcome;
    out.dataset.seed = String(res.seed);
    state.trails = {
      start: res.start,
      ball: res.point,
      outcome: res.outcome,
      runs: res.runs.map((r) => ({ side: r.side, start: r.start, end: state.anim.positions.get(keyOf(r.side, r.id)) || r.start })),
    };
    state.anim = null;
    state.animating = false;
    setBusy(false);
    if (res.outcome === "completed") {
      const p = robot("team", res.receiver);
      const f = field();
      p.x = Math.round(Math.max(-f.length / 2, Math.min(f.length / 2, res.point[0])) * 1000) / 1000;
      p.y = Math.round(Math.max(-f.width / 2, Math.min(f.width / 2, res.point[1])) * 1000) / 1000;
      state.scene.possessor = res.receiver;
      sceneChanged("sim");
    } else {
      renderScene();
    }
  }

  function setBusy(b) {
    for (const id of ["#send-dest", "#send-best", "#random-positioning", "#set", "#calculate", "#possessor"]) $(id).disabled = b;
    document.body.classList.toggle("animating", b);
  }

  function animate(res) {
    const speed = Number($("#anim-speed").value) || 1;
    const vp = robotSpeed();
    const runs = res.runs.map((r) => {
      const dx = r.target[0] - r.start[0];
      const dy = r.target[1] - r.start[1];
      const d = Math.hypot(dx, dy);
      return { key: keyOf(r.side, r.id), start: r.start, dir: d > 0 ? [dx / d, dy / d] : [0, 0], d };
    });
    state.animating = true;
    setBusy(true);
    state.anim = { positions: new Map(), ball: res.start };
    const step = (t) => {
      state.anim.ball = [res.start[0] + res.velocity[0] * t, res.start[1] + res.velocity[1] * t];
      for (const r of runs) {
        const s = Math.min(r.d, vp * t);
        state.anim.positions.set(r.key, [r.start[0] + r.dir[0] * s, r.start[1] + r.dir[1] * s]);
      }
      state.trails = { start: res.start, ball: state.anim.ball, outcome: "completed", runs: [] };
      renderScene();
    };
    return new Promise((resolve) => {
      const t0 = performance.now();
      const frame = (now) => {
        const t = Math.min(res.time, ((now - t0) / 1000) * speed);
        step(t);
        if (t < res.time) requestAnimationFrame(frame);
        else setTimeout(resolve, 150);
      };
      step(0);
      requestAnimationFrame(frame);
    });
  }

  // ------------------------------------------------------------------ pointer + keyboard

  function svgPoint(ev) {
    const root = $("#field");
    const pt = root.createSVGPoint();
    pt.x = ev.clientX;
    pt.y = ev.clientY;
    const q = pt.matrixTransform(root.getScreenCTM().inverse());
    return [q.x, -q.y];
  }

  function robotOfTarget(target) {
    const g = target && target.closest ? target.closest(".robot") : null;
    if (!g) return null;
    return { g, side: SIDE_OF_LABEL[g.dataset.side], id: Number(g.dataset.id) };
  }

  function setupPointer() {
    const root = $("#field");
    root.addEventListener("pointerdown", (ev) => {
      if (state.animating || ev.button !== 0) return;
      const hit = robotOfTarget(ev.target);
      if (!hit) return;
      ev.preventDefault();
      const p = robot(hit.side, hit.id);
      const [x, y] = svgPoint(ev);
      state.dragging = { side: hit.side, id: hit.id, dx: p.x - x, dy: p.y - y, pointerId: ev.pointerId };
      root.setPointerCapture(ev.pointerId);
      hit.g.focus({ preventScroll: true });
      select(hit.side, hit.id);
      root.classList.add("dragging");
    });
    // pointerrawupdate (Chromium, secure contexts such as localhost) arrives as soon as the
    // input does, not aligned to the next frame as pointermove is: the plan request leaves earlier
    const moveEvent = "onpointerrawupdate" in window ? "pointerrawupdate" : "pointermove";
    root.addEventListener(moveEvent, (ev) => {
      const d = state.dragging;
      if (!d || ev.pointerId !== d.pointerId) return;
      const [x, y] = svgPoint(ev);
      moveRobot(d.side, d.id, x + d.dx, y + d.dy, "drag", ev.timeStamp);
    });
    const end = (ev) => {
      const d = state.dragging;
      if (!d || ev.pointerId !== d.pointerId) return;
      state.dragging = null;
      root.classList.remove("dragging");
      if (state.passAfterDrag) {
        state.passAfterDrag = false;
        schedulePass();
      }
      if (root.hasPointerCapture(ev.pointerId)) root.releasePointerCapture(ev.pointerId);
      saveSoon(0);
    };
    root.addEventListener("pointerup", end);
    root.addEventListener("pointercancel", end);
    root.addEventListener("focusin", (ev) => {
      const hit = robotOfTarget(ev.target);
      if (hit && !(state.selected && state.selected.side === hit.side && state.selected.id === hit.id)) select(hit.side, hit.id);
    });
    root.addEventListener("keydown", (ev) => {
      const arrows = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };
      const sel = state.selected;
      if (ev.key in arrows && sel && !state.animating) {
        ev.preventDefault();
        const step = ev.shiftKey ? 0.5 : ev.altKey ? 0.02 : 0.1;
        const p = robot(sel.side, sel.id);
        moveRobot(sel.side, sel.id, p.x + arrows[ev.key][0] * step, p.y + arrows[ev.key][1] * step, "keyboard");
      } else if ((ev.key === "n" || ev.key === "p") && sel) {
        // next / previous player (me 1.., then rival 1..)
        ev.preventDefault();
        const all = SIDES.flatMap(([side]) => players(side).map((q) => [side, q.id]));
        const i = all.findIndex(([side, id]) => side === sel.side && id === sel.id);
        const [side, id] = all[(i + (ev.key === "n" ? 1 : all.length - 1)) % all.length];
        select(side, id);
        document.getElementById(`robot-${LABEL[side]}-${id}`).focus();
      } else if ((ev.key === "Enter" || ev.key === " ") && robotOfTarget(ev.target)) {
        ev.preventDefault();
        const hit = robotOfTarget(ev.target);
        if (hit.side === "team" && hit.id !== state.scene.possessor) setDestination(hit.id);
      }
    });
  }

  function setDestination(id) {
    state.destination = id;
    state.destinationAuto = false;
    $("#destination").value = String(id);
    renderPlan();
    renderScene();
    schedulePass();
    saveSoon(50);
  }

  // ------------------------------------------------------------------ persistence

  let saveTimer = null;
  function saveSoon(ms) {
    clearTimeout(saveTimer);
    saveTimer = setTimeout(save, ms);
  }

  function save() {
    if (!state.scene) return;
    const overlays = {
      lines: $("#overlay-lines").checked,
      disks: $("#overlay-disks").checked,
      heatmap: $("#overlay-heatmap").checked,
    };
    try {
      localStorage.setItem(STORE, JSON.stringify({ scene: state.scene, destination: state.destination, overlays }));
    } catch {
      /* storage full or disabled: the hash still has the scene */
    }
    const hash = `#scene=${encodeURIComponent(JSON.stringify(state.scene))}`;
    if (location.hash !== hash) history.replaceState(null, "", hash);
  }

  function restore() {
    let saved = null;
    try {
      saved = JSON.parse(localStorage.getItem(STORE) || "null");
    } catch {
      saved = null;
    }
    let scene = saved && saved.scene;
    if (location.hash.startsWith("#scene=")) {
      try {
        scene = JSON.parse(decodeURIComponent(location.hash.slice(7)));
      } catch {
        /* a broken hash: fall back to the stored scene */
      }
    }
    if (saved && saved.overlays) {
      $("#overlay-lines").checked = !!saved.overlays.lines;
      $("#overlay-disks").checked = !!saved.overlays.disks;
      $("#overlay-heatmap").checked = !!saved.overlays.heatmap;
    }
    return { scene, destination: saved && saved.scene && scene && JSON.stringify(saved.scene) === JSON.stringify(scene) ? saved.destination : null };
  }

  async function validScene(scene) {
    await api("/api/scenario/validate", { scenario: scene });
    return scene;
  }

  function downloadScene() {
    const blob = new Blob([`${JSON.stringify(state.scene, null, 2)}\n`], { type: "application/json" });
    const a = el("a", { href: URL.createObjectURL(blob), download: "scene.json" });
    document.body.appendChild(a);
    a.click();
    setTimeout(() => {
      URL.revokeObjectURL(a.href);
      a.remove();
    }, 1000);
  }

  async function uploadScene(file) {
    const err = $("#scene-error");
    err.textContent = "";
    let scene;
    try {
      scene = JSON.parse(await file.text());
    } catch (e) {
      err.textContent = `${file.name}: not JSON (${e.message}); the scene is unchanged.`;
      return;
    }
    try {
      await validScene(scene);
    } catch (e) {
      err.textContent = `${file.name}: ${e.message}; the scene is unchanged.`;
      return;
    }
    setScene(scene, "upload");
  }

  // ------------------------------------------------------------------ wiring

  function wire() {
    $("#preset").addEventListener("change", () => rebuildPlayersChoice(false));
    $("#random-positioning").addEventListener("click", randomPositioning);
    $("#possessor").addEventListener("change", (ev) => {
      state.scene.possessor = Number(ev.target.value);
      sceneChanged("possessor");
    });
    $("#destination").addEventListener("change", (ev) => setDestination(Number(ev.target.value)));
    $("#calculate").addEventListener("click", () => {
      state.planVersion = -1;
      schedulePlan();
    });
    $("#live").addEventListener("change", () => {
      if ($("#live").checked) schedulePlan();
    });
    $("#dynamic").addEventListener("change", () => {
      state.planVersion = -1;
      schedulePlan();
    });
    $("#send-dest").addEventListener("click", () => send("dest"));
    $("#send-best").addEventListener("click", () => send("best"));
    $("#set").addEventListener("click", applyPositionSetting);
    $("#slider-player").addEventListener("change", (ev) => {
      const [label, id] = ev.target.value.split("-");
      select(SIDE_OF_LABEL[label], Number(id));
    });
    for (const axis of ["x", "y"]) {
      $(`#slider-${axis}`).addEventListener("input", (ev) => {
        const sel = state.selected;
        if (!sel || state.animating) return;
        const p = robot(sel.side, sel.id);
        const v = Number(ev.target.value);
        moveRobot(sel.side, sel.id, axis === "x" ? v : p.x, axis === "y" ? v : p.y, "slider");
      });
    }
    for (const id of ["#overlay-lines", "#overlay-disks"]) {
      $(id).addEventListener("change", () => {
        renderOverlays();
        saveSoon(50);
      });
    }
    $("#overlay-heatmap").addEventListener("change", () => {
      if ($("#overlay-heatmap").checked) scheduleGradeMap();
      drawHeatmap();
      saveSoon(50);
    });
    $("#rv-only-firing").addEventListener("change", renderRuleViewer);
    $("#pass-table tbody").addEventListener("click", (ev) => {
      const tr = ev.target.closest("tr");
      if (tr && tr.dataset.receiver) setDestination(Number(tr.dataset.receiver));
    });
    $("#system-choice").addEventListener("change", (ev) => {
      const v = ev.target.value;
      if (v === "paper" || v === "tuned") chooseSystem(v);
    });
    $("#fis-upload").addEventListener("change", async (ev) => {
      const f = ev.target.files[0];
      if (f) await uploadFis(f);
      ev.target.value = "";
    });
    $("#scene-download").addEventListener("click", downloadScene);
    $("#scene-upload").addEventListener("change", async (ev) => {
      const f = ev.target.files[0];
      if (f) await uploadScene(f);
      ev.target.value = "";
    });
    window.addEventListener("pagehide", save);
    setupPointer();
  }

  async function start() {
    wire();
    rebuildPlayersChoice();
    try {
      state.system = await api("/api/system");
      renderSystem();
    } catch (e) {
      reportError(e);
    }
    const saved = restore();
    let scene = null;
    if (saved.scene) {
      try {
        scene = await validScene(saved.scene);
      } catch (e) {
        setStatus(`The saved scene was not valid (${e.message}); a new one was drawn.`, "error");
        scene = null;
      }
    }
    if (scene) {
      state.destination = saved.destination;
      state.destinationAuto = saved.destination === null || saved.destination === undefined;
      setScene(scene, "restore");
    } else {
      await randomPositioning();
    }
    document.body.dataset.ready = "1";
  }

  /* eslint-disable no-func-assign */
  renderScene = timed("renderScene", renderScene);
  renderOverlays = timed("renderOverlays", renderOverlays);
  renderPlan = timed("renderPlan", renderPlan);
  renderRuleViewer = timed("renderRuleViewer", renderRuleViewer);
  syncControls = timed("syncControls", syncControls);
  drawHeatmap = timed("drawHeatmap", drawHeatmap);

  window.fuzzypassPage = {
    scene: () => clone(state.scene),
    plan: () => (state.plan ? clone(state.plan) : null),
    planCurrent,
    destination: () => state.destination,
    version: () => state.version,
    stats,
    idle: async () => {
      await schedulePlan.idle();
      await schedulePass.idle();
      await scheduleGradeMap.idle();
    },
  };

  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
