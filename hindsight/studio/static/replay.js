// @ts-check
// Hindsight Studio: the replay of a run (robot on the map, trajectory coloured by time, memory spans
// beside it, a time slider with play/pause, the events, the automaton state, a sensors/actions/memories
// timeline in the manner of the thesis's Fig. 5.2, and the run's summary). Shared by the Studio and
// `hindsight run --html`; needs map.js. Every number drawn comes from studio/replay.py.
"use strict";

/** @type {HSNamespace} */
var HS = window.HS || (window.HS = /** @type {HSNamespace} */ ({}));  // filled by the scripts in turn

// The memories' colours and dashes, in the spec's order (the run picture's, runtime/picture.py).
HS.MEMORY_STYLES = [["#d62728", "2 3"], ["#1f77b4", "8 4"], ["#ff7f0e", "12 4 2 4"], ["#8c564b", "4 4"],
  ["#e377c2", "16 6"], ["#17becf", "6 3 2 3"], ["#7f7f7f", "2 6"], ["#bcbd22", "10 3 3 3"]];

// A time in seconds as short as it is exact to the hundredth (a run cut short at 0.1 s is not "0 s").
HS.seconds = function (t) { return String(Math.round(t * 100) / 100) + " s"; };

// Round times for the timeline's axis: a step of 1, 2, 3 or 5 times a power of ten, at most 8 steps.
HS.ticks = function (duration) {
  if (!(duration > 0)) return [0];
  var step = Math.pow(10, Math.floor(Math.log10(duration / 8)));
  for (var i = 0; [1, 2, 3, 5, 10][i] * step * 8 < duration; i++);
  step *= [1, 2, 3, 5, 10][i];
  var ticks = [];
  for (var k = 0; k * step <= duration + 1e-9; k++) ticks.push(Math.round(k * step * 1000) / 1000);
  return ticks;
};

HS.describeEvent = function (event) {
  var d = event.detail || {};
  switch (event.kind) {
    case "state": return "state " + d.state + " in " + d.region + ", goal " + d.goal +
      (d.outputs && d.outputs.length ? " (" + d.outputs.join(", ") + ")" : "");
    case "sensor": return d.sensor + " = " + d.value + " (" + d.cause + ")";
    case "door": return "the door to " + d.region + " opened";
    case "discovery": return "discovered " + d.region + " (" + d.sensor +
      (d.area !== undefined && d.area !== null ? ": " + d.area + " m\u00b2" : "") + ")";
    case "actions": return "actions at once, heading for state " + d.state + ": " +
      (d.actions && d.actions.length ? d.actions.join(", ") + " on, the others off" : "all off");
    case "resynthesis": return "re-synthesized for " + d.region + ": " + d.states + " states";
    case "resynthesis-requested": return "re-synthesis requested for " + d.region;
    case "resynthesis-failed": return "re-synthesis failed for " + d.region + (d.reason ? ": " + d.reason : "");
    case "violation": return "environment assumption broken: " + d.reason;
    case "no-initial-state": return "no initial state: " + d.reason;
    case "stuck": return "stuck between " + d.from + " and " + d.to;
    case "end": return "end: " + d.reason;
    default: return event.kind;
  }
};

// The full explanation of a failed re-synthesis (the diagnosis: why, the core, the play-out), or null.
HS.explanationOf = function (event) {
  return event.kind === "resynthesis-failed" && event.detail && event.detail.explanation ? event.detail.explanation : null;
};

/**
 * @constructor
 * @param {HTMLElement} container
 * @param {ReplayData} data
 */
function Replay(container, data) {
  this.data = data;
  this.duration = data.duration || 0;
  this.t = 0;
  this.playing = false;
  this.speed = 4;
  var self = this;
  var events = data.trace.events;
  this.track = HS.track(data.trace.poses, events);
  /** @type {Record<string, number>} */
  this.reveals = {};  // a hidden region's name: when its re-synthesis revealed it
  /** @type {Record<string, number>} */
  this.opened = {};  // a hidden region's name: when its door opened
  /** @type {SVGLineElement[]} */
  this.doorNodes = [];
  /** @type {SVGLineElement | null} */
  this.cursor = null;  // the timeline's, once drawn
  events.forEach(function (e) {
    if (e.kind === "resynthesis" && !(e.detail.region in self.reveals)) self.reveals[e.detail.region] = e.t;
    if (e.kind === "door" && !(e.detail.region in self.opened)) self.opened[e.detail.region] = e.t;
  });
  /** @type {Record<string, number>} */
  this.memoryStyle = {};
  (data.timeline || []).filter(function (row) { return row.group === "memories"; }).forEach(function (row, k) {
    self.memoryStyle[row.name] = k;
  });

  container.classList.add("replay");
  var top = HS.el("div", { class: "replay-top" }, container);
  var left = HS.el("div", { class: "replay-map" }, top);
  var right = HS.el("div", { class: "replay-side" }, top);
  this.view = new HS.MapView(left, data.map, { hidden: data.hidden, groups: data.groups || [] });
  this.drawDoors();
  this.drawMemorySpans();
  this.drawPath();
  this.robot = HS.svg("circle", { r: 0.2 * this.view.scale, class: "robot" }, this.view.layers.robot);
  // region names over the path and its marks (with a white halo), so a busy path never hides them
  this.view.root.insertBefore(this.view.layers.labels, this.view.layers.robot);
  this.drawLegend(left);

  var controls = HS.el("div", { class: "replay-controls" }, left);  // under the map, wherever the side goes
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
  // step a tick either way, or jump to the event before or after (the events the list shows)
  this.dt = data.trace.dt || 0.1;
  /** @type {[string, string, string, () => void][]} */
  var buttons = [["prev-event", "\u23ee", "previous event", function () { self.jump(-1); }],
    ["step-back", "\u25c0", "back one step", function () { self.step(-1); }],
    ["step", "\u25b6", "forward one step", function () { self.step(1); }],
    ["next-event", "\u23ed", "next event", function () { self.jump(1); }]];
  buttons.forEach(function (button) {
    var node = HS.el("button", { type: "button", class: "replay-" + button[0], title: button[2], "aria-label": button[2] }, controls, button[1]);
    node.addEventListener("click", function () { if (self.playing) self.toggle(); button[3](); });
  });
  this.playButton.addEventListener("click", function () { self.toggle(); });
  this.slider.addEventListener("input", function () { self.seek(Number(self.slider.value)); });

  HS.el("h4", {}, right, "Now");
  this.now = HS.el("div", { class: "now" }, right);
  HS.el("h4", {}, right, "Events");
  this.list = HS.el("ol", { class: "events" }, right);
  /** @type {[RunEvent, HTMLLIElement][]} */
  this.items = [];
  events.forEach(function (e) {
    if (e.kind === "state") return; // shown under "Now"; the list keeps what a reader looks for
    var item = HS.el("li", { class: "event ev-" + e.kind }, self.list);
    HS.el("span", { class: "t" }, item, e.t.toFixed(1) + " s");
    HS.el("span", { class: "what" }, item, HS.describeEvent(e));
    var why = HS.explanationOf(e);
    if (why) {
      var more = HS.el("details", { class: "event-why" }, item);
      HS.el("summary", {}, more, "why (the full explanation)");
      HS.el("pre", { class: "explanation" }, more, why);
      more.addEventListener("click", function (event) { event.stopPropagation(); });
    }
    item.addEventListener("click", function () { self.seek(e.t); });
    self.items.push([e, item]);
  });
  HS.el("h4", { class: "timeline-title" }, container, "Timeline: sensors, actions, memories");
  this.drawTimeline(HS.el("div", { class: "timeline" }, container));
  this.drawSummary(HS.el("div", { class: "run-summary" }, container));
  this.seek(0);
}
HS.Replay = Replay;

// A hidden region's door (its edges with the known map) is drawn shut until its `door` event.
Replay.prototype.drawDoors = function () {
  var view = this.view, self = this;
  (this.data.hidden || []).forEach(function (region) {
    (region.doors || []).forEach(function (edge) {
      var line = HS.svg("line", { x1: view.x(edge[0][0]), y1: view.y(edge[0][1]), x2: view.x(edge[1][0]),
        y2: view.y(edge[1][1]), class: "hidden-door" }, view.layers.doors);
      line.dataset.region = region.name;
      var title = HS.svg("title", {}, line);
      title.textContent = "the door to " + region.name + ": opens at " + region.opens_at + " s";
      line.addEventListener("click", function () { self.seek(region.opens_at || 0); });
      self.doorNodes.push(line);
    });
  });
};

// Each memory proposition: a line of its own colour and dashes beside the path while it is true.
Replay.prototype.drawMemorySpans = function () {
  var self = this, view = this.view;
  (this.data.timeline || []).forEach(function (row) {
    if (row.group !== "memories") return;
    var k = self.memoryStyle[row.name], style = HS.MEMORY_STYLES[k % HS.MEMORY_STYLES.length];
    row.intervals.forEach(function (span) {
      var points = [self.poseAt(span[0])];
      self.track.forEach(function (p) { if (p[0] > span[0] && p[0] < span[1]) points.push([p[1], p[2]]); });
      points.push(self.poseAt(span[1]));
      var screen = HS.beside(points.map(function (p) { return [view.x(p[0]), view.y(p[1])]; }), 6 * view.ui * (k + 1));
      if (screen.length < 2) return;
      var line = HS.svg("polyline", { points: screen.map(function (p) { return p[0].toFixed(1) + "," + p[1].toFixed(1); }).join(" "),
        class: "memory-span" }, view.layers.path);
      line.dataset.memory = row.name;
      line.style.stroke = style[0];
      line.style.strokeDasharray = style[1];
      var title = HS.svg("title", {}, line);
      title.textContent = row.name + " true: " + span[0].toFixed(1) + " - " + span[1].toFixed(1) + " s";
    });
  });
};

// A polyline moved `offset` units to its left (in screen coordinates, y down); standing points dropped.
HS.beside = function (points, offset) {
  var kept = points.filter(function (p, k) {
    return k === 0 || Math.hypot(p[0] - points[k - 1][0], p[1] - points[k - 1][1]) > 1e-6;
  });
  if (kept.length < 2) return kept;
  /** @type {Point[]} */
  var normals = [];
  for (var i = 1; i < kept.length; i++) {
    var dx = kept[i][0] - kept[i - 1][0], dy = kept[i][1] - kept[i - 1][1], n = Math.hypot(dx, dy);
    normals.push([dy / n, -dx / n]);
  }
  return kept.map(function (p, k) {
    var around = [normals[k - 1], normals[k]].filter(function (v) { return v; });
    var nx = around.reduce(function (s, v) { return s + v[0]; }, 0), ny = around.reduce(function (s, v) { return s + v[1]; }, 0);
    var norm = Math.hypot(nx, ny);
    if (norm < 1e-9) { nx = around[0][0]; ny = around[0][1]; norm = 1; }
    return [p[0] + nx / norm * offset, p[1] + ny / norm * offset];
  });
};

Replay.prototype.drawPath = function () {
  var poses = this.track, view = this.view, duration = this.duration || 1;
  for (var i = 1; i < poses.length; i++) {
    var a = poses[i - 1], b = poses[i];
    var line = HS.svg("line", { x1: view.x(a[1]), y1: view.y(a[2]), x2: view.x(b[1]), y2: view.y(b[2]), class: "path" },
      view.layers.path);
    line.style.stroke = HS.timeColour(a[0] / duration);
  }
  var self = this;
  (this.data.changes || []).forEach(function (c) {  // memories set (filled) and reset (open)
    var mark = HS.svg("circle", { cx: view.x(c.x), cy: view.y(c.y), r: 6 * view.ui,
      class: "mark memory-change " + (c.set ? "memory-set" : "memory-reset") }, view.layers.marks);
    HS.svg("title", {}, mark).textContent = c.text;
    mark.addEventListener("click", function () { self.seek(c.t); });
  });
  this.data.trace.events.forEach(function (e) {
    if (["discovery", "resynthesis", "resynthesis-failed", "violation", "stuck"].indexOf(e.kind) < 0) return;
    if (typeof e.x !== "number" || typeof e.y !== "number") return;  // an event without a place has no mark
    var mark = HS.svg("circle", { cx: view.x(e.x), cy: view.y(e.y), r: 7 * view.ui, class: "mark mark-" + e.kind }, view.layers.marks);
    var title = HS.svg("title", {}, mark);
    title.textContent = e.t.toFixed(1) + " s: " + HS.describeEvent(e);
    mark.addEventListener("click", function () { self.seek(e.t); });
  });
};

/** @param {HTMLElement} box */
Replay.prototype.drawLegend = function (box) {
  var legend = HS.el("div", { class: "legend replay-legend" }, box);
  var entry = HS.el("span", { class: "legend-entry" }, legend);
  HS.el("span", { class: "swatch time-swatch" }, entry);
  HS.el("span", {}, entry, "path: time, blue to red");
  var memories = Object.keys(this.memoryStyle), memoryStyle = this.memoryStyle;
  memories.forEach(function (name) {
    var style = HS.MEMORY_STYLES[memoryStyle[name] % HS.MEMORY_STYLES.length];
    var item = HS.el("span", { class: "legend-entry" }, legend);
    var sample = HS.svg("svg", { width: 26, height: 8, class: "memory-sample" }, item);
    var line = HS.svg("line", { x1: 1, y1: 4, x2: 25, y2: 4 }, sample);
    line.style.stroke = style[0]; line.style.strokeDasharray = style[1].split(" ").map(function (n) { return Number(n) / 2; }).join(" ");
    HS.el("span", { class: "memory-name" }, item, name + " true");
  });
  if ((this.data.changes || []).length) {
    var set = HS.el("span", { class: "legend-entry" }, legend);
    HS.el("span", { class: "dot memory-set" }, set);
    HS.el("span", {}, set, "memory set");
    var reset = HS.el("span", { class: "legend-entry" }, legend);
    HS.el("span", { class: "dot memory-reset" }, reset);
    HS.el("span", {}, reset, "reset");
  }
};

// The robot's track: the sampled poses with every event's own position put in at its time, so the dot
// stands where the event (an arrival, a discovery) happened, the place the Now panel names.
HS.track = function (poses, events) {
  /** @type {Record<string, [number, number, number]>} */
  var byTime = {};
  poses.forEach(function (p) { byTime[p[0].toFixed(6)] = p; });
  events.forEach(function (e) {
    if (typeof e.x === "number" && typeof e.y === "number") byTime[e.t.toFixed(6)] = [e.t, e.x, e.y];
  });
  return Object.keys(byTime).map(function (key) { return byTime[key]; }).sort(function (a, b) { return a[0] - b[0]; });
};

/** @param {number} direction */
Replay.prototype.step = function (direction) {
  var ticks = Math.round(this.t / this.dt) + direction;
  this.seek(Math.round(ticks * this.dt * 1000) / 1000);
};

/** @param {number} direction */
Replay.prototype.jump = function (direction) {
  var self = this, times = this.items.map(function (pair) { return pair[0].t; });
  var later = times.filter(function (t) { return t > self.t + 1e-9; }), earlier = times.filter(function (t) { return t < self.t - 1e-9; });
  if (direction > 0) this.seek(later.length ? later[0] : this.duration);
  else this.seek(earlier.length ? earlier[earlier.length - 1] : 0);
};

/**
 * @param {number} t
 * @returns {Point}
 */
Replay.prototype.poseAt = function (t) {
  var poses = this.track;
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

/** @param {HiddenRegion} region */
Replay.prototype.hiddenLines = function (region) {
  var revealed = this.reveals[region.name], opens = this.opened[region.name];
  if (revealed !== undefined && this.t >= revealed) return [region.name, "revealed at " + revealed.toFixed(1) + " s"];
  if (region.opens_at !== undefined && region.opens_at !== null) {
    if (opens !== undefined && this.t >= opens) return [region.name + " (hidden)", "door opened " + opens.toFixed(1) + " s"];
    return [region.name + " (hidden)", "door at " + region.opens_at + " s"];
  }
  return [region.name + " (hidden)"];
};

/** @param {number} t */
Replay.prototype.seek = function (t) {
  this.t = Math.max(0, Math.min(this.duration, t));
  this.slider.value = String(this.t);
  this.clock.textContent = this.t.toFixed(1) + " s / " + HS.seconds(this.duration);
  var pose = this.poseAt(this.t);
  this.robot.setAttribute("cx", String(this.view.x(pose[0])));
  this.robot.setAttribute("cy", String(this.view.y(pose[1])));
  var self = this;
  Array.prototype.forEach.call(this.view.layers.hidden.children, function (/** @type {SVGElement} */ node) {
    var at = self.reveals[node.dataset.region || ""];
    node.classList.toggle("revealed", at !== undefined && self.t >= at);
  });
  /** @type {Record<string, HiddenRegion>} */
  var byName = {};
  (this.data.hidden || []).forEach(function (region) { byName[region.name] = region; });
  Array.prototype.forEach.call(this.view.layers.labels.querySelectorAll(".hidden-label"), function (/** @type {SVGTextElement} */ label) {
    var region = byName[label.dataset.region || ""];
    if (region) HS.setLines(label, self.hiddenLines(region));
  });
  this.doorNodes.forEach(function (line) {
    var at = self.opened[line.dataset.region || ""];
    line.classList.toggle("open", at !== undefined && self.t >= at);
  });
  /** @type {RunEvent | null} */
  var state = null;
  /** @type {RunEvent | null} */
  var last = null;
  /** @type {RunEvent | null} */
  var acting = null;
  for (var k = 0; k < this.data.trace.events.length; k++) {
    var e = this.data.trace.events[k];
    if (e.t <= self.t + 1e-9) {
      if (e.kind === "state") { state = e; acting = null; }
      else last = e;
      if (e.kind === "actions") acting = e;
    }
  }
  this.items.forEach(function (pair) { pair[1].classList.toggle("past", pair[0].t <= self.t + 1e-9); });
  this.items.forEach(function (pair) { pair[1].classList.toggle("current", !!last && pair[0].t === last.t); });
  var now = this.now;
  while (now.firstChild) now.removeChild(now.firstChild);
  if (state) {  // the state's region is where the robot is bound; until it arrives, it is elsewhere
    var bound = state.detail.region, here = this.near(pose, bound) ? bound : this.regionAt(pose);
    HS.el("div", { class: "now-state" }, now, "automaton state " + state.detail.state + ", " +
      (here === null || here === bound ? "region " + bound : "heading for " + bound + " from " + here) + ", goal " + state.detail.goal);
    var goal = this.goalsAt(state.t)[state.detail.goal];
    if (goal) HS.el("div", { class: "now-goal" }, now, "pursuing: " + goal);
    HS.el("div", { class: "now-outputs" }, now, "true: " + (state.detail.outputs.length ? state.detail.outputs.join(", ") : "-"));
    if (acting) {  // immediate actions: the successor's actions are in effect before the robot arrives
      HS.el("div", { class: "now-actions" }, now, "actions in effect (at once, for state " + acting.detail.state + "): " +
        (acting.detail.actions.length ? acting.detail.actions.join(", ") : "none"));
    }
  }
  if (last) {  // every event of that tick: a discovery and its re-synthesis happen together
    var tick = last.t;
    this.data.trace.events.forEach(function (e) {
      if (e.kind === "state" || e.t !== tick) return;
      HS.el("div", { class: "now-event ev-" + e.kind }, now, e.t.toFixed(1) + " s: " + HS.describeEvent(e));
      var why = HS.explanationOf(e);
      if (why) HS.el("pre", { class: "explanation now-why" }, now, why);
    });
  }
  if (this.cursor) {
    var x = this.timeX(this.t);
    this.cursor.setAttribute("x1", String(x)); this.cursor.setAttribute("x2", String(x));
  }
};

// Whether a point is in a region or on its edge (an arrival is at the edge, within 5 cm).
/**
 * @param {Point} point
 * @param {string} name
 */
Replay.prototype.near = function (point, name) {
  var regions = this.data.map.regions.concat(this.data.hidden || []);
  for (var i = 0; i < regions.length; i++) {
    if (regions[i].name === name) return HS.inside(point, regions[i].points) || HS.edgeDistance(point, regions[i].points) < 0.05;
  }
  return false;
};

// The region the robot is in at a point: a known one, or a hidden one once revealed; null on a wall.
/**
 * @param {Point} point
 * @returns {string | null}
 */
Replay.prototype.regionAt = function (point) {
  var regions = this.data.map.regions, hidden = this.data.hidden || [];
  for (var i = 0; i < regions.length; i++) if (HS.inside(point, regions[i].points)) return regions[i].name;
  for (var j = 0; j < hidden.length; j++) {
    var at = this.reveals[hidden[j].name];
    if (at !== undefined && this.t >= at && HS.inside(point, hidden[j].points)) return hidden[j].name;
  }
  return null;
};

// The goals in force at time t: the first mission's, then each successful re-synthesis's (goal order
// changes with Algorithm 3, so a state's goal number is read in the mission it ran in).
/** @param {number} t */
Replay.prototype.goalsAt = function (t) {
  var goals = this.data.goals || [];
  (this.data.resyntheses || []).forEach(function (step) {
    if (step.states !== null && step.states !== undefined && step.goals && step.goals.length && step.time <= t + 1e-9) goals = step.goals;
  });
  return goals;
};

Replay.prototype.toggle = function () {
  var self = this;
  this.playing = !this.playing;
  this.playButton.textContent = this.playing ? "Pause" : "Play";
  if (!this.playing) return;
  if (this.t >= this.duration) this.seek(0);
  /** @type {number | null} */
  var before = null;
  /** @param {number} now */
  function frame(now) {
    if (!self.playing) return;
    if (before !== null) self.seek(self.t + (now - before) / 1000 * self.speed);
    before = now;
    if (self.t >= self.duration) { self.toggle(); return; }
    window.requestAnimationFrame(frame);
  }
  window.requestAnimationFrame(frame);
};

/** @param {number} t */
Replay.prototype.timeX = function (t) { return 160 + (t / (this.duration || 1)) * 590; };

HS.TIMELINE_MARKS = { door: "door opened", discovery: "discovery", resynthesis: "re-synthesis",
  "resynthesis-failed": "re-synthesis failed", violation: "assumption broken" };

/** @param {HTMLElement} box */
Replay.prototype.drawTimeline = function (box) {
  var rows = this.data.timeline || [], self = this, height = 16, top = 18;
  var svg = HS.svg("svg", { viewBox: "0 0 760 " + (top + rows.length * height + 24), class: "timeline-svg",
    role: "img", "aria-label": "timeline" }, box);
  // the top row: the run's events (doors, discoveries, re-syntheses), each a mark at its time
  HS.svg("text", { x: 154, y: 12, class: "tl-label tl-events" }, svg).textContent = "events";
  this.data.trace.events.forEach(function (e) {
    if (!(e.kind in HS.TIMELINE_MARKS)) return;
    var x = self.timeX(e.t);
    var mark = HS.svg("path", { d: "M" + x + " 14 l-4 -9 h8 z", class: "tl-mark tl-mark-" + e.kind }, svg);
    HS.svg("title", {}, mark).textContent = e.t.toFixed(1) + " s: " + HS.describeEvent(e);
  });
  rows.forEach(function (row, k) {
    var y = top + k * height;
    var label = HS.svg("text", { x: 154, y: y + 12, class: "tl-label tl-" + row.group }, svg);
    label.textContent = row.name;
    HS.svg("line", { x1: 160, x2: 750, y1: y + height - 1, y2: y + height - 1, class: "tl-rule" }, svg);
    var colour = row.group === "memories" ? HS.MEMORY_STYLES[self.memoryStyle[row.name] % HS.MEMORY_STYLES.length][0] : null;
    row.intervals.forEach(function (span) {
      var x0 = self.timeX(span[0]), x1 = self.timeX(span[1]);
      var bar = HS.svg("rect", { x: x0, y: y + 3, width: Math.max(1.5, x1 - x0), height: height - 6,
        class: "tl-bar tl-" + row.group }, svg);
      if (colour) bar.style.fill = colour;
      var title = HS.svg("title", {}, bar);
      title.textContent = row.name + ": " + span[0].toFixed(1) + " - " + span[1].toFixed(1) + " s";
    });
  });
  var axis = top + rows.length * height + 14;
  HS.ticks(this.duration).forEach(function (t) {
    var tick = HS.svg("text", { x: self.timeX(t), y: axis, class: "tl-tick" }, svg);
    if (self.timeX(t) > 735) tick.style.textAnchor = "end";  // the last tick stays inside the picture
    tick.textContent = HS.seconds(t);
  });
  this.cursor = HS.svg("line", { x1: 160, x2: 160, y1: 0, y2: top + rows.length * height, class: "tl-cursor" }, svg);
  svg.addEventListener("click", function (event) {
    var box = svg.getBoundingClientRect();
    var x = (event.clientX - box.left) / box.width * 760;
    if (x >= 160) self.seek((x - 160) / 590 * self.duration);
  });
};

// The run's summary, as `hindsight run` prints it: each re-synthesis (a failed one with its full
// explanation) and how often each goal was met, the vacuous visits counted apart.
/** @param {HTMLElement} box */
Replay.prototype.drawSummary = function (box) {
  var data = this.data, summary = data.summary, self = this;
  HS.el("h4", {}, box, "Summary");
  var line = data.duration + " simulated s, ended by " + data.end;
  if (summary) line += "; " + summary.states + " automaton states entered" +
    (summary.violations ? ", " + summary.violations + " environment-assumption violations" : "");
  if (data.actions === "immediate") line += "; actions take effect at once (fast-slow)";
  HS.el("p", { class: "summary-line" }, box, line);
  var steps = data.resyntheses || [];
  if (steps.length) {
    var list = HS.el("ol", { class: "resyntheses" }, box);
    steps.forEach(function (step) {
      var item = HS.el("li", { class: step.states === null || step.states === undefined ? "step-failed" : "step-done" }, list);
      var head = HS.el("span", { class: "step-head" }, item, step.time + " s: found " + step.region + " (" + step.sensor + "): " +
        (step.states === null || step.states === undefined ? "re-synthesis failed: " + step.failure : "re-synthesized, " + step.states + " states"));
      head.addEventListener("click", function () { self.seek(step.time); });
      if (step.explanation) HS.el("pre", { class: "explanation step-why" }, item, step.explanation);
      if (step.goals && step.goals.length) {
        var goals = HS.el("details", { class: "step-goals" }, item);
        HS.el("summary", {}, goals, "the goals now (" + step.goals.length + ")");
        var ordered = HS.el("ol", { start: 0 }, goals);
        step.goals.forEach(function (goal) { HS.el("li", {}, ordered, goal); });
      }
    });
  }
  if (!summary || !summary.goals.length) return;
  var known = summary.vacuous_known;
  var table = HS.el("table", { class: "goals-met" }, box);
  var head = HS.el("tr", {}, HS.el("thead", {}, table));
  HS.el("th", {}, head, "met");
  HS.el("th", {}, head, summary.vacuous_known ? "vacuously" : "");
  HS.el("th", {}, head, "goal");
  var body = HS.el("tbody", {}, table);
  summary.goals.forEach(function (goal) {
    var row = HS.el("tr", { class: goal.met ? "" : "never" }, body);
    HS.el("td", { class: "num" }, row, goal.met ? goal.met : "never");
    HS.el("td", { class: "num" }, row, known ? (goal.vacuous ? goal.vacuous : "-") : "");
    HS.el("td", {}, row, goal.text);
  });
  HS.el("p", { class: "muted goals-note" }, box, summary.vacuous_known ?
    "A goal \u201cIf C then visit R\u201d met while C was false asked nothing of the robot: it is counted as vacuous, not as met." :
    "Here a goal met only because its condition was false is counted as met: this page was written without the run's first automaton, which tells such visits apart.");
};
