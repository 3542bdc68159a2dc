// @ts-check
// Hindsight Studio: play mode. On a realizable mission the user sets the sensors step by step and the
// controller answers (the runtime's executor, on the server). Needs app.js (HS.app) and map.js.
"use strict";

/** @type {HSNamespace} */
var HS = window.HS || (window.HS = /** @type {HSNamespace} */ ({}));  // filled by the scripts in turn

(function () {
  var $ = HS.byId, clear = HS.clear;
  /**
   * @param {string} url
   * @param {unknown} body
   */
  function post(url, body) { return HS.call("POST", url, body); }

  /** @type {PlayState} */
  var play = { state: null, view: null, step: 0, live: false, answer: null, log: null };
  HS.play = play;

  HS.setupPlay = function () {
    var box = clear($("play")), synth = HS.app.synth;
    play.state = null; play.step = 0;
    if (!synth) { $("play-intro").classList.remove("hidden"); return; }
    $("play-intro").classList.add("hidden");
    if (synth.result.kind === "unrealizable") {
      if (HS.setupCounterPlay) HS.setupCounterPlay(box, synth);
      else HS.el("p", { class: "muted" }, box, "The mission is unrealizable: see its core and play-out under Synthesize.");
      return;
    }
    /** @type {Automaton} */
    var automaton = synth.result.automaton;
    var grid = HS.el("div", { class: "play-grid" }, box);
    var controls = HS.el("div", { class: "play-controls" }, grid);
    HS.el("h4", {}, controls, "start");
    var start = HS.el("select", { id: "play-start", "aria-label": "start region" }, controls);
    HS.el("option", { value: "" }, start, "(any initial state)");
    ((automaton.regions && automaton.regions.names) || []).forEach(function (name) { HS.el("option", { value: name }, start, name); });
    HS.el("h4", {}, controls, "sensors");
    automaton.inputs.forEach(function (name) {
      var label = HS.el("label", { class: "sensor-toggle" }, controls);
      var box = HS.el("input", { type: "checkbox", "data-sensor": name, class: "sensor-box" }, label);
      box.addEventListener("change", function () { if (play.state !== null && play.live) stepOnce(); });
      label.appendChild(document.createTextNode(" " + name));
    });
    var buttons = HS.el("div", {}, controls);
    HS.el("button", { type: "button", id: "play-begin" }, buttons, "Start").addEventListener("click", begin);
    HS.el("button", { type: "button", id: "play-step", class: "primary" }, buttons, "Step").addEventListener("click", stepOnce);
    var liveLabel = HS.el("label", { class: "sensor-toggle" }, controls);
    var live = HS.el("input", { type: "checkbox", id: "play-live" }, liveLabel);
    liveLabel.appendChild(document.createTextNode(" step as soon as a sensor changes"));
    live.addEventListener("change", function () { play.live = live.checked; });
    play.answer = HS.el("div", { class: "answer", id: "play-answer", role: "status" }, controls, "Press Start.");
    var mapBox = HS.el("div", { class: "play-map" }, grid);
    var map = HS.currentMap();
    play.view = map ? new HS.MapView(mapBox, map, {}) : null;
    HS.el("h4", {}, box, "steps");
    var table = HS.el("table", { class: "play-log" }, box);
    var head = HS.el("tr", {}, HS.el("thead", {}, table));
    ["step", "sensors", "state", "region", "true outputs", "goal"].forEach(function (h) { HS.el("th", {}, head, h); });
    play.log = HS.el("tbody", {}, table);
  };

  function sensors() {
    /** @type {Record<string, boolean>} */
    var values = {};
    document.querySelectorAll(".sensor-box").forEach(function (box) {
      if (box instanceof HTMLInputElement) values[box.dataset.sensor || ""] = box.checked;
    });
    return values;
  }

  /** @param {PlayAnswer} answer */
  function show(answer) {
    var node = play.answer;
    if (!node) return;
    clear(node);
    if (!answer.moved) {
      node.className = "answer refused";
      HS.el("div", {}, node, "No move: " + answer.reason);
      if (answer.because && answer.because.length) {  // the sentences these sensors break, in the user's words
        HS.el("div", { class: "play-because-head" }, node, "These sensors break:");
        var list = HS.el("ul", { class: "play-because" }, node);
        answer.because.forEach(function (rule) {
          HS.el("li", {}, list, (rule.line ? "line " + rule.line + ": " : "") + rule.text);
          if (rule.line) HS.editor.markLines("mention", [rule.line]);
        });
      }
      if (answer.allowed) HS.el("div", {}, node, "allowed next: " + answer.allowed.map(function (a) { return a.length ? a.join("+") : "(none true)"; }).join(" | "));
      return;
    }
    node.className = "answer";
    play.state = answer.state === undefined ? null : answer.state;
    var outputs = answer.outputs || [];
    HS.el("div", { class: "answer-region" }, node, "The robot goes to " + answer.region + " (state " + answer.state + ")");
    HS.el("div", { class: "answer-outputs" }, node, "true: " + (outputs.length ? outputs.join(", ") : "-"));
    HS.el("div", { class: "answer-goal" }, node, "pursuing goal " + answer.goal + ": " + (answer.goal_text || ""));
    if (play.view) play.view.highlight(answer.region ? [answer.region] : [], "robot-here");
    var row = HS.el("tr", {}, play.log);
    [play.step++, (answer.sensors || []).join(", ") || "-", answer.state, answer.region || "?", outputs.join(", ") || "-", answer.goal].forEach(function (v) {
      HS.el("td", {}, row, v);
    });
  }

  // While a new synthesis runs there is no controller (app.synth is null) though these controls stay.
  var NO_CONTROLLER = "no controller now: a synthesis is running, or the mission changed; synthesize it again";

  function begin() {
    var synth = HS.app.synth;
    if (!synth) { show({ moved: false, reason: NO_CONTROLLER }); return; }
    play.step = 0;
    if (play.log) clear(play.log);
    var region = $("play-start").value;
    post("/api/play", { job: synth.job, sensors: sensors(), region: region || null }).then(show).catch(function (error) {
      show({ moved: false, reason: error.message });
    });
  }

  function stepOnce() {
    var synth = HS.app.synth;
    if (play.state === null) { begin(); return; }
    if (!synth) { show({ moved: false, reason: NO_CONTROLLER }); return; }
    post("/api/play", { job: synth.job, state: play.state, sensors: sensors() }).then(show).catch(function (error) {
      show({ moved: false, reason: error.message });
    });
  }
})();

// ------------------------------------------------------------------ against the counter-strategy (mopsy)

(function () {
  var clear = HS.clear;
  /** @param {unknown} body */
  function post(body) { return HS.call("POST", "/api/counterplay", body); }

  /** @type {CounterPlay} */
  var mopsy = { job: null, view: null, box: null, step: 0, panel: null, log: null, why: null, position: null };
  HS.mopsy = mopsy;

  HS.setupCounterPlay = function (box, synth) {
    mopsy.job = synth.job;
    mopsy.box = box;
    mopsy.step = 0;
    if (!synth.result.counter) {
      HS.el("p", { class: "muted" }, box, "The environment's counter-strategy is too large to play here; see the play-out under Synthesize.");
      return;
    }
    HS.el("p", {}, box, "The mission is unrealizable. You play the robot; the environment plays its winning counter-strategy. " +
      "Pick the robot's moves: the Studio says which goal the environment keeps out of reach, and why a move is not allowed.");
    var grid = HS.el("div", { class: "play-grid" }, box);
    mopsy.panel = HS.el("div", { class: "play-controls", id: "mopsy" }, grid);
    var mapBox = HS.el("div", { class: "play-map" }, grid);
    var map = HS.currentMap();
    mopsy.view = map ? new HS.MapView(mapBox, map, {}) : null;
    if (mopsy.view) mopsy.view.onRegionClick(function (name) { whyNot(name); });
    HS.el("h4", {}, box, "moves");
    var table = HS.el("table", { class: "play-log" }, box);
    var head = HS.el("tr", {}, HS.el("thead", {}, table));
    ["step", "sensors", "region", "actions", "the environment keeps out of reach"].forEach(function (h) { HS.el("th", {}, head, h); });
    mopsy.log = HS.el("tbody", {}, table);
    go(null);
  };

  /** @param {number | null} state */
  function go(state) {
    post({ job: mopsy.job, state: state }).then(show).catch(function (error) {
      if (!mopsy.panel) return;
      HS.el("p", { class: "answer refused" }, clear(mopsy.panel), error.message);
    });
  }

  /** @param {CounterPosition} position */
  function show(position) {
    if (!mopsy.panel) return;
    var panel = clear(mopsy.panel);
    mopsy.position = position;
    HS.el("div", { class: "answer" }, panel, "The robot is in " + position.region + (position.actions.length ? ", doing " + position.actions.join(", ") : "") +
      "; sensors: " + (position.sensors.join(", ") || "-"));
    HS.el("div", { class: "answer refused", id: "mopsy-blocking" }, panel, "The environment keeps goal " + position.blocking.goal + " out of reach: " +
      position.blocking.text + (position.meeting.text ? " (while meeting its assumption: " + position.meeting.text + ")" : ""));
    var row = HS.el("tr", {}, mopsy.log);
    [mopsy.step++, position.sensors.join(", ") || "-", position.region || "?", position.actions.join(", ") || "-", position.blocking.text].forEach(function (v) { HS.el("td", {}, row, v); });
    if (mopsy.view) mopsy.view.highlight(position.region ? [position.region] : [], "robot-here");
    if (position.deadlock) {
      HS.el("div", { class: "answer refused", id: "mopsy-deadlock" }, panel, "The environment sets " + (position.next_sensors.join(", ") || "no sensor") +
        ": now no move follows every rule. The environment wins.");
      mopsy.why = HS.el("div", { class: "mopsy-why", id: "mopsy-why" }, panel);
      if (position.region) whyNot(position.region);
      return;
    }
    HS.el("div", {}, panel, "The environment sets: " + (position.next_sensors.join(", ") || "no sensor") + ". Your move:");
    var list = HS.el("div", { class: "mopsy-moves" }, panel);
    position.moves.forEach(function (move) {
      var button = HS.el("button", { type: "button", class: "mopsy-move" }, list, move.region + (move.actions.length ? " (" + move.actions.join(", ") + ")" : ""));
      button.addEventListener("click", function () { go(move.state); });
    });
    mopsy.why = HS.el("div", { class: "mopsy-why", id: "mopsy-why" }, panel, "Click a region on the map to ask why the robot may not go there.");
  }

  /** @param {string} region */
  function whyNot(region) {
    if (!mopsy.position) return;
    post({ job: mopsy.job, state: mopsy.position.state, why: region }).then(function (answer) {
      if (!mopsy.why) return;
      var box = clear(mopsy.why);
      if (answer.allowed) { HS.el("div", {}, box, "Moving to " + region + " is allowed: pick it among the moves."); return; }
      HS.el("div", { class: "answer refused" }, box, "The robot may not go to " + region + " now:");
      var list = HS.el("ul", {}, box);
      answer.because.forEach(function (/** @type {Rule} */ rule) {
        HS.el("li", {}, list, (rule.line ? "line " + rule.line + ": " : "") + rule.text + (rule.origin !== "sentence" && rule.note ? " [" + rule.origin + ": " + rule.note + "]" : ""));
        if (rule.line) HS.editor.markLines("mention", [rule.line]);
      });
    }).catch(function (error) { if (mopsy.why) mopsy.why.textContent = error.message; });
  }
})();
