// Hindsight Studio: the replay of a run (robot on the map, trajectory coloured by time, a time slider
// with play/pause, the events, the automaton state, and a sensors/actions/memories timeline in the
// manner of the thesis's Fig. 5.2). Shared by the Studio and `hindsight run --html`; needs map.js.
"use strict";

var HS = window.HS || (window.HS = {});

HS.describeEvent = function (event) {
  var d = event.detail || {};
  switch (event.kind) {
    case "state": return "state " + d.state + " in " + d.region + ", goal " + d.goal +
      (d.outputs && d.outputs.length ? " (" + d.outputs.join(", ") + ")" : "");
    case "sensor": return d.sensor + " = " + d.value + " (" + d.cause + ")";
    case "discovery": return "discovered " + d.region + " (" + d.sensor + ")";
    case "resynthesis": return "re-synthesized for " + d.region + ": " + d.states + " states";
    case "resynthesis-requested": return "re-synthesis requested for " + d.region;
    case "resynthesis-failed": return "re-synthesis failed for " + d.region;
    case "violation": return "environment assumption broken: " + d.reason;
    case "no-initial-state": return "no initial state: " + d.reason;
    case "stuck": return "stuck between " + d.from + " and " + d.to;
    case "end": return "end: " + d.reason;
    default: return event.kind;
  }
};

HS.Replay = function (container, data) {
  this.data = data;
  this.duration = data.duration || 0;
  this.t = 0;
  this.playing = false;
  this.speed = 4;
  var self = this;
  var events = data.trace.events;
  this.reveals = {};
  events.forEach(function (e) {
    if (e.kind === "resynthesis" && !(e.detail.region in self.reveals)) self.reveals[e.detail.region] = e.t;
  });

  container.classList.add("replay");
  var top = HS.el("div", { class: "replay-top" }, container);
  var left = HS.el("div", { class: "replay-map" }, top);
  var right = HS.el("div", { class: "replay-side" }, top);
  this.view = new HS.MapView(left, data.map, { hidden: data.hidden, groups: data.groups || [] });
  this.drawPath();
  this.robot = HS.svg("circle", { r: 0.2 * this.view.scale, class: "robot" }, this.view.layers.robot);

  var controls = HS.el("div", { class: "replay-controls" }, container);
  this.playButton = HS.el("button", { type: "button", class: "play", "aria-label": "play" }, controls, "Play");
  this.slider = HS.el("input", { type: "range", min: 0, max: this.duration, step: data.trace.dt || 0.1,
    value: 0, class: "time-slider", "aria-label": "time" }, controls);
  this.clock = HS.el("span", { class: "clock" }, controls, "0.0 s");
  var speed = HS.el("select", { class: "speed", "aria-label": "speed" }, controls);
  [1, 4, 10].forEach(function (s) {
    var option = HS.el("option", { value: s }, speed, s + "x");
    if (s === self.speed) option.selected = true;
  });
  speed.addEventListener("change", function () { self.speed = Number(speed.value); });
  this.playButton.addEventListener("click", function () { self.toggle(); });
  this.slider.addEventListener("input", function () { self.seek(Number(self.slider.value)); });

  HS.el("h4", {}, right, "Now");
  this.now = HS.el("div", { class: "now" }, right);
  HS.el("h4", {}, right, "Events");
  this.list = HS.el("ol", { class: "events" }, right);
  this.items = [];
  events.forEach(function (e) {
    if (e.kind === "state") return; // shown under "Now"; the list keeps what a reader looks for
    var item = HS.el("li", { class: "event ev-" + e.kind }, self.list);
    HS.el("span", { class: "t" }, item, e.t.toFixed(1) + " s");
    HS.el("span", { class: "what" }, item, HS.describeEvent(e));
    item.addEventListener("click", function () { self.seek(e.t); });
    self.items.push([e, item]);
  });
  this.drawTimeline(HS.el("div", { class: "timeline" }, container));
  this.seek(0);
};

HS.Replay.prototype.drawPath = function () {
  var poses = this.data.trace.poses, view = this.view, duration = this.duration || 1;
  for (var i = 1; i < poses.length; i++) {
    var a = poses[i - 1], b = poses[i];
    var line = HS.svg("line", { x1: view.x(a[1]), y1: view.y(a[2]), x2: view.x(b[1]), y2: view.y(b[2]), class: "path" },
      view.layers.path);
    line.style.stroke = HS.timeColour(a[0] / duration);
  }
  var self = this;
  this.data.trace.events.forEach(function (e) {
    if (["discovery", "resynthesis", "violation", "stuck"].indexOf(e.kind) < 0) return;
    var mark = HS.svg("circle", { cx: view.x(e.x), cy: view.y(e.y), r: 7, class: "mark mark-" + e.kind }, view.layers.marks);
    var title = HS.svg("title", {}, mark);
    title.textContent = e.t.toFixed(1) + " s: " + HS.describeEvent(e);
    mark.addEventListener("click", function () { self.seek(e.t); });
  });
};

HS.Replay.prototype.poseAt = function (t) {
  var poses = this.data.trace.poses;
  if (!poses.length) return [0, 0];
  var lo = 0, hi = poses.length - 1;
  if (t <= poses[0][0]) return [poses[0][1], poses[0][2]];
  if (t >= poses[hi][0]) return [poses[hi][1], poses[hi][2]];
  while (hi - lo > 1) {
    var mid = (lo + hi) >> 1;
    if (poses[mid][0] <= t) lo = mid; else hi = mid;
  }
  var a = poses[lo], b = poses[hi], f = (t - a[0]) / ((b[0] - a[0]) || 1);
  return [a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])];
};

HS.Replay.prototype.seek = function (t) {
  this.t = Math.max(0, Math.min(this.duration, t));
  this.slider.value = String(this.t);
  this.clock.textContent = this.t.toFixed(1) + " s / " + this.duration.toFixed(0) + " s";
  var pose = this.poseAt(this.t);
  this.robot.setAttribute("cx", this.view.x(pose[0]));
  this.robot.setAttribute("cy", this.view.y(pose[1]));
  var self = this;
  Array.prototype.forEach.call(this.view.layers.hidden.childNodes, function (node) {
    var at = self.reveals[node.dataset.region];
    node.classList.toggle("revealed", at !== undefined && self.t >= at);
  });
  var state = null, last = null;
  this.data.trace.events.forEach(function (e) {
    if (e.t <= self.t + 1e-9) {
      if (e.kind === "state") state = e;
      else last = e;
    }
  });
  this.items.forEach(function (pair) { pair[1].classList.toggle("past", pair[0].t <= self.t + 1e-9); });
  this.items.forEach(function (pair) { pair[1].classList.toggle("current", !!last && pair[0].t === last.t); });
  var now = this.now;
  while (now.firstChild) now.removeChild(now.firstChild);
  if (state) {
    HS.el("div", { class: "now-state" }, now, "automaton state " + state.detail.state + ", region " +
      state.detail.region + ", goal " + state.detail.goal);
    var goal = (this.data.goals || [])[state.detail.goal];
    if (goal) HS.el("div", { class: "now-goal" }, now, "pursuing: " + goal);
    HS.el("div", { class: "now-outputs" }, now, "true: " + (state.detail.outputs.length ? state.detail.outputs.join(", ") : "-"));
  }
  if (last) {  // every event of that tick: a discovery and its re-synthesis happen together
    this.data.trace.events.forEach(function (e) {
      if (e.kind !== "state" && e.t === last.t) HS.el("div", { class: "now-event ev-" + e.kind }, now, e.t.toFixed(1) + " s: " + HS.describeEvent(e));
    });
  }
  if (this.cursor) {
    var x = this.timeX(this.t);
    this.cursor.setAttribute("x1", x); this.cursor.setAttribute("x2", x);
  }
};

HS.Replay.prototype.toggle = function () {
  var self = this;
  this.playing = !this.playing;
  this.playButton.textContent = this.playing ? "Pause" : "Play";
  if (!this.playing) return;
  if (this.t >= this.duration) this.seek(0);
  var before = null;
  function frame(now) {
    if (!self.playing) return;
    if (before !== null) self.seek(self.t + (now - before) / 1000 * self.speed);
    before = now;
    if (self.t >= self.duration) { self.toggle(); return; }
    window.requestAnimationFrame(frame);
  }
  window.requestAnimationFrame(frame);
};

HS.Replay.prototype.timeX = function (t) { return 160 + (t / (this.duration || 1)) * 590; };

HS.Replay.prototype.drawTimeline = function (box) {
  var rows = this.data.timeline || [], self = this, height = 16;
  var svg = HS.svg("svg", { viewBox: "0 0 760 " + (rows.length * height + 24), class: "timeline-svg",
    role: "img", "aria-label": "timeline" }, box);
  rows.forEach(function (row, k) {
    var y = k * height;
    var label = HS.svg("text", { x: 154, y: y + 12, class: "tl-label tl-" + row.group }, svg);
    label.textContent = row.name;
    HS.svg("line", { x1: 160, x2: 750, y1: y + height - 1, y2: y + height - 1, class: "tl-rule" }, svg);
    row.intervals.forEach(function (span) {
      var x0 = self.timeX(span[0]), x1 = self.timeX(span[1]);
      var bar = HS.svg("rect", { x: x0, y: y + 3, width: Math.max(1.5, x1 - x0), height: height - 6,
        class: "tl-bar tl-" + row.group }, svg);
      var title = HS.svg("title", {}, bar);
      title.textContent = row.name + ": " + span[0].toFixed(1) + " - " + span[1].toFixed(1) + " s";
    });
  });
  var axis = rows.length * height + 14;
  for (var s = 0; s <= 5; s++) {
    var t = this.duration * s / 5;
    var tick = HS.svg("text", { x: this.timeX(t), y: axis, class: "tl-tick" }, svg);
    tick.textContent = t.toFixed(0) + " s";
  }
  this.cursor = HS.svg("line", { x1: 160, x2: 160, y1: 0, y2: rows.length * height, class: "tl-cursor" }, svg);
  svg.addEventListener("click", function (event) {
    var box = svg.getBoundingClientRect();
    var x = (event.clientX - box.left) / box.width * 760;
    if (x >= 160) self.seek((x - 160) / 590 * self.duration);
  });
};
