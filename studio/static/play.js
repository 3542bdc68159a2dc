// Hindsight Studio: play mode. On a realizable mission the user sets the sensors step by step and the
// controller answers (the runtime's executor, on the server). Needs app.js (HS.app) and map.js.
"use strict";

var HS = window.HS || (window.HS = {});

(function () {
  var $ = function (id) { return document.getElementById(id); };
  function clear(node) { while (node.firstChild) node.removeChild(node.firstChild); return node; }
  function post(url, body) {
    return fetch(url, { method: "POST", credentials: "same-origin", headers: { "Content-Type": "application/json" },
      body: JSON.stringify(body) }).then(function (response) {
      return response.json().then(function (data) {
        if (!response.ok) throw new Error(data.error || ("HTTP " + response.status));
        return data;
      });
    });
  }

  var play = { state: null, view: null, step: 0 };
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
    var values = {};
    Array.prototype.forEach.call(document.querySelectorAll(".sensor-box"), function (box) { values[box.dataset.sensor] = box.checked; });
    return values;
  }

  function show(answer) {
    var node = play.answer;
    clear(node);
    if (!answer.moved) {
      node.className = "answer refused";
      HS.el("div", {}, node, "No move: " + answer.reason);
      if (answer.allowed) HS.el("div", {}, node, "allowed next: " + answer.allowed.map(function (a) { return a.length ? a.join("+") : "(none true)"; }).join(" | "));
      return;
    }
    node.className = "answer";
    play.state = answer.state;
    HS.el("div", { class: "answer-region" }, node, "The robot goes to " + answer.region + " (state " + answer.state + ")");
    HS.el("div", { class: "answer-outputs" }, node, "true: " + (answer.outputs.length ? answer.outputs.join(", ") : "-"));
    HS.el("div", { class: "answer-goal" }, node, "pursuing goal " + answer.goal + ": " + (answer.goal_text || ""));
    if (play.view) play.view.highlight(answer.region ? [answer.region] : [], "robot-here");
    var row = HS.el("tr", {}, play.log);
    [play.step++, answer.sensors.join(", ") || "-", answer.state, answer.region || "?", answer.outputs.join(", ") || "-", answer.goal].forEach(function (v) {
      HS.el("td", {}, row, v);
    });
  }

  function begin() {
    var synth = HS.app.synth;
    play.step = 0;
    clear(play.log);
    var region = $("play-start").value;
    post("/api/play", { job: synth.job, sensors: sensors(), region: region || null }).then(show).catch(function (error) {
      show({ moved: false, reason: error.message });
    });
  }

  function stepOnce() {
    var synth = HS.app.synth;
    if (play.state === null) { begin(); return; }
    post("/api/play", { job: synth.job, state: play.state, sensors: sensors() }).then(show).catch(function (error) {
      show({ moved: false, reason: error.message });
    });
  }
})();
