/* The page's elements, looked up once by id: the one place that queries the document.
 * Every other module gets the elements it draws into from this object.
 */

/**
 * Look up the page's elements.
 * @param {Document} doc
 * @returns {object} grouped as the modules take them (`field`, `choosers`, `best`, `ruleViewer`, ...)
 */
export function lookUpElements(doc) {
  const byId = (id) => {
    const e = doc.getElementById(id);
    if (!e) throw new Error(`the page has no #${id}`);
    return e;
  };
  const legend = byId("grade-legend");
  return {
    status: byId("status"),
    field: {
      svg: byId("field"),
      pitch: byId("layer-pitch"),
      lines: byId("layer-lines"),
      heatmap: byId("layer-heatmap"),
      disks: byId("layer-disks"),
      passes: byId("layer-passes"),
      trails: byId("layer-trails"),
      hits: byId("layer-hits"),
      robots: byId("layer-robots"),
      ball: byId("layer-ball"),
      clipRect: byId("field-clip-rect"),
    },
    overlayLines: byId("overlay-lines"),
    overlayDisks: byId("overlay-disks"),
    overlayHeatmap: byId("overlay-heatmap"),
    legend: { root: legend, title: legend.querySelector(".legend-title"), bar: legend.querySelector(".legend-bar"), ticks: legend.querySelector(".legend-ticks") },
    choosers: {
      possessor: byId("possessor"),
      destination: byId("destination"),
      sliderPlayer: byId("slider-player"),
      sliderX: byId("slider-x"),
      sliderY: byId("slider-y"),
      sliderXValue: byId("slider-x-value"),
      sliderYValue: byId("slider-y-value"),
    },
    outcome: byId("outcome"),
    preset: byId("preset"),
    players: byId("players"),
    randomSeed: byId("random-seed"),
    randomSeedError: byId("random-seed-error"),
    presetError: byId("preset-error"),
    simSeedError: byId("sim-seed-error"),
    randomPositioning: byId("random-positioning"),
    randomSeedUsed: byId("random-seed-used"),
    calculate: byId("calculate"),
    live: byId("live"),
    dynamic: byId("dynamic"),
    physics: byId("physics"),
    physicsParams: { panel: byId("physics-params"), list: byId("physics-params-list"), error: byId("physics-error"), defaults: byId("physics-defaults") },
    timing: byId("timing"),
    sendDest: byId("send-dest"),
    sendBest: byId("send-best"),
    undoPass: byId("undo-pass"),
    simSeed: byId("sim-seed"),
    kickSigma: byId("kick-sigma"),
    kickSigmaError: byId("kick-sigma-error"),
    animSpeed: byId("anim-speed"),
    best: { box: byId("best-pass"), player: byId("best-player"), point: byId("best-point"), move: byId("best-move"), grade: byId("best-grade"), kick: byId("best-kick"), kickLabel: byId("best-kick-label") },
    passTable: byId("pass-table"),
    stale: { best: byId("best-stale"), table: byId("table-stale"), rules: byId("rv-stale"), heatmap: byId("heatmap-stale") },
    position: { tables: { team: byId("ps-me").tBodies[0], opponents: byId("ps-rival").tBodies[0] }, status: byId("set-status") },
    set: byId("set"),
    ruleViewer: {
      root: byId("rule-viewer"),
      subject: byId("rv-subject"),
      inputs: byId("rv-inputs"),
      output: byId("rv-output"),
      grade: byId("rv-grade"),
      rules: byId("rv-rules"),
    },
    onlyFiring: byId("rv-only-firing"),
    system: {
      source: byId("system-source"),
      methods: byId("system-methods"),
      choice: byId("system-choice"),
      plots: byId("mf-plots"),
      rules: byId("rules-list"),
      warnings: byId("system-warnings"),
      warningsBox: byId("system-warnings-box"),
    },
    speeds: { ball: byId("speed-ball"), robot: byId("speed-robot"), ballError: byId("speed-ball-error"), robotError: byId("speed-robot-error") },
    key: { markers: byId("key-markers"), notes: byId("key-notes") },
    fisError: byId("fis-error"),
    fisUpload: byId("fis-upload"),
    sceneDownload: byId("scene-download"),
    sceneUpload: byId("scene-upload"),
    sceneError: byId("scene-error"),
};
}
