/* The page's elements, looked up once by id: the one place that queries the document.
 * They are grouped by the panel that shows them (one function per panel, in the page's order);
 * each panel's module gets its group.
 */

/**
 * A lookup by id that fails loudly, naming the missing id.
 * @param {Document} doc
 * @returns {(id: string) => HTMLElement}
 */
function finder(doc) {
  return (id) => {
    const e = doc.getElementById(id);
    if (!e) throw new Error(`the page has no #${id}`);
    return e;
  };
}

/** The field: the root `<svg>`, its layers, the clip rectangle and the zoom buttons. */
function fieldElements(byId) {
  const field = { svg: byId("field"), clipRect: byId("field-clip-rect") };
  for (const layer of ["pitch", "lines", "heatmap", "disks", "passes", "rivals", "trails", "hits", "robots", "ball"]) field[layer] = byId(`layer-${layer}`);
  for (const [key, id] of [["zoomIn", "zoom-in"], ["zoomOut", "zoom-out"], ["zoomFit", "zoom-fit"]]) field[key] = byId(id);
  return field;
}

/** The Games bar and the games view (live and replay). */
function gamesElements(byId) {
  const ids = {
    live: "games-live",
    served: "games-served",
    upload: "log-upload",
    message: "games-message",
    view: "games-view",
    modeTitle: "games-mode",
    liveBox: "live-box",
    pause: "live-pause",
    close: "games-close",
    stats: "games-stats",
    replay: "replay",
    timeline: "replay-timeline",
    strip: "replay-strip",
    stripStatus: "strip-status",
    time: "replay-time",
    clock: "replay-clock",
    back: "replay-back",
    play: "replay-play",
    forward: "replay-forward",
    speed: "replay-speed",
    jump: "replay-jump",
    go: "replay-go",
    jumpError: "replay-jump-error",
    moments: "moments-list",
    momentsStatus: "moments-status",
    exportMoments: "moments-export",
  };
  return Object.fromEntries(Object.entries(ids).map(([key, id]) => [key, byId(id)]));
}

/** Under the field: the overlays with the grade legend, the sliders, the pass's outcome line. */
function underFieldElements(byId) {
  const legend = byId("grade-legend");
  return {
    overlays: {
      lines: byId("overlay-lines"),
      disks: byId("overlay-disks"),
      heatmap: byId("overlay-heatmap"),
      rivals: byId("overlay-rivals"),
      rivalsLegend: byId("rivals-legend"),
      legend: { root: legend, title: legend.querySelector(".legend-title"), bar: legend.querySelector(".legend-bar"), ticks: legend.querySelector(".legend-ticks") },
    },
    sliders: {
      player: byId("slider-player"),
      x: byId("slider-x"),
      y: byId("slider-y"),
      xValue: byId("slider-x-value"),
      yValue: byId("slider-y-value"),
    },
    outcome: byId("outcome"),
  };
}

/** The side panels: Random Positioning, the pass panel (possessor, Calculate, physics, send, speeds, kick options). */
function sidePanelElements(byId) {
  return {
    random: {
      preset: byId("preset"),
      players: byId("players"),
      presetError: byId("preset-error"),
      seed: byId("random-seed"),
      seedError: byId("random-seed-error"),
      button: byId("random-positioning"),
      seedUsed: byId("random-seed-used"),
    },
    possessor: { possessor: byId("possessor"), destination: byId("destination") },
    calculate: { button: byId("calculate"), live: byId("live"), dynamic: byId("dynamic"), shots: byId("shots"), chips: byId("chips"), timing: byId("timing") },
    physics: { chooser: byId("physics"), panel: byId("physics-params"), list: byId("physics-params-list"), error: byId("physics-error"), defaults: byId("physics-defaults") },
    send: {
      dest: byId("send-dest"),
      best: byId("send-best"),
      undo: byId("undo-pass"),
      simSeed: byId("sim-seed"),
      simSeedError: byId("sim-seed-error"),
      kickSigma: byId("kick-sigma"),
      kickSigmaError: byId("kick-sigma-error"),
      animSpeed: byId("anim-speed"),
    },
    speeds: { ball: byId("speed-ball"), robot: byId("speed-robot"), ballError: byId("speed-ball-error"), robotError: byId("speed-robot-error") },
  };
}

/** The results: Best Pass, the table of every teammate, their out-of-date notes. */
function resultElements(byId) {
  return {
    best: { box: byId("best-pass"), player: byId("best-player"), point: byId("best-point"), move: byId("best-move"), grade: byId("best-grade"), kick: byId("best-kick"), kickLabel: byId("best-kick-label"), rivals: byId("best-rivals"), rivalsLabel: byId("best-rivals-label") },
    passTable: byId("pass-table"),
    stale: { best: byId("best-stale"), table: byId("table-stale"), rules: byId("rv-stale"), heatmap: byId("heatmap-stale") },
  };
}

/** The panels under the field: Position Setting, Rule Viewer, Fuzzy system, Scene, the key. */
function lowerPanelElements(byId) {
  return {
    position: { tables: { team: byId("ps-me").tBodies[0], opponents: byId("ps-rival").tBodies[0] }, status: byId("set-status"), set: byId("set") },
    ruleViewer: { root: byId("rule-viewer"), subject: byId("rv-subject"), refused: byId("rv-refused"), inputs: byId("rv-inputs"), output: byId("rv-output"), grade: byId("rv-grade"), rules: byId("rv-rules"), onlyFiring: byId("rv-only-firing") },
    system: {
      source: byId("system-source"),
      methods: byId("system-methods"),
      choice: byId("system-choice"),
      plots: byId("mf-plots"),
      rules: byId("rules-list"),
      warnings: byId("system-warnings"),
      warningsBox: byId("system-warnings-box"),
      error: byId("fis-error"),
      upload: byId("fis-upload"),
      fllDownload: byId("fll-download"),
    },
    scene: { download: byId("scene-download"), upload: byId("scene-upload"), error: byId("scene-error") },
    key: { markers: byId("key-markers"), notes: byId("key-notes"), details: byId("key"), panel: byId("key-panel"), link: byId("key-link") },
  };
}

/**
 * Look up the page's elements.
 * @param {Document} doc
 * @returns {object} grouped as the modules take them (`field`, `games`, `overlays`, `random`, ...)
 */
export function lookUpElements(doc) {
  const byId = finder(doc);
  return {
    status: byId("status"),
    // the page's mode (page-mode.js): its line, our colour beside me/rival, the panels' no-scene notes
    mode: { line: byId("mode-line"), me: byId("me-colour"), rival: byId("rival-colour"), notes: [...doc.querySelectorAll(".no-scene-note")] },
    games: gamesElements(byId),
    field: fieldElements(byId),
    ...underFieldElements(byId),
    ...sidePanelElements(byId),
    ...resultElements(byId),
    ...lowerPanelElements(byId),
  };
}
