// @ts-check
// Hindsight Studio: drawing a map (regions, doors, groups, obstacles) as SVG, shared by the Studio and
// the static replay export. Every text from a file goes in through textContent, never as markup.
"use strict";

/** @type {HSNamespace} */
var HS = window.HS || (window.HS = /** @type {HSNamespace} */ ({}));  // filled by the scripts in turn

HS.svg = function (name, attributes, parent) {
  var node = document.createElementNS("http://www.w3.org/2000/svg", name), given = attributes || {};
  Object.keys(given).forEach(function (key) {
    node.setAttribute(key, String(given[key]));
  });
  if (parent) parent.appendChild(node);
  return node;
};

HS.el = function (name, attributes, parent, text) {
  var node = document.createElement(name), given = attributes || {};
  Object.keys(given).forEach(function (key) {
    if (key === "class") node.className = String(given[key]);
    else node.setAttribute(key, String(given[key]));
  });
  if (text !== undefined && text !== null) node.textContent = String(text);
  if (parent) parent.appendChild(node);
  return node;
};

/** The page's element with this id; a missing one is a bug in the page, said at once. */
HS.byId = /** @type {ById} */ (function (/** @type {string} */ id) {
  var node = document.getElementById(id);
  if (!node) throw new Error("the page has no element #" + id);
  return node;
});

HS.clear = function (node) {
  while (node.firstChild) node.removeChild(node.firstChild);
  return node;
};

HS.GROUP_COLOURS = ["#cfe3f7", "#f9dcc4", "#d8f0d2", "#eadcf5", "#fbf3c4", "#d4efee", "#f6d4dc"];

// A text's lines as tspans, centred on its (x, y): a long label stays inside a small room.
HS.setLines = function (text, lines) {
  while (text.firstChild) text.removeChild(text.firstChild);
  var x = text.getAttribute("x");
  lines.forEach(function (line, k) {
    var span = HS.svg("tspan", { x: x, dy: k === 0 ? (-(lines.length - 1) * 0.6) + "em" : "1.2em" }, text);
    if (k > 0) span.setAttribute("class", "label-note");
    span.textContent = line;
  });
};

HS.centroid = function (points) {
  var area = 0, cx = 0, cy = 0;
  for (var i = 0; i < points.length; i++) {
    var p = points[i], q = points[(i + 1) % points.length];
    var cross = p[0] * q[1] - q[0] * p[1];
    area += cross; cx += (p[0] + q[0]) * cross; cy += (p[1] + q[1]) * cross;
  }
  if (Math.abs(area) < 1e-12) return points[0];
  return [cx / (3 * area), cy / (3 * area)];
};

// A view of a map: world coordinates (metres, y up) to SVG coordinates (y down), with a margin.
/**
 * @constructor
 * @param {Element} container
 * @param {StudioMap} map
 * @param {MapViewOptions} [options]
 */
function MapView(container, map, options) {
  options = options || {};
  this.map = map;
  this.options = options;
  /** @type {Point[]} */
  var all = [];
  map.regions.concat(map.obstacles || [], options.hidden || []).forEach(function (r) {
    all = all.concat(r.points);
  });
  if (options.extent) all = all.concat(options.extent);  // corners the view must show (the map editor's room)
  var xs = all.map(function (p) { return p[0]; }), ys = all.map(function (p) { return p[1]; });
  this.minX = Math.min.apply(null, xs); this.maxX = Math.max.apply(null, xs);
  this.minY = Math.min.apply(null, ys); this.maxY = Math.max.apply(null, ys);
  var width = this.maxX - this.minX || 1, height = this.maxY - this.minY || 1;
  this.scale = 60;
  var margin = 0.5;
  this.root = HS.svg("svg", {
    viewBox: [(-margin) * this.scale, (-margin) * this.scale, (width + 2 * margin) * this.scale,
      (height + 2 * margin) * this.scale].join(" "),
    class: "map", role: "img", "aria-label": "map"
  });
  // region names keep a readable size on a large map (the SVG is scaled down to fit its box)
  this.ui = Math.max(1, (width + 2 * margin) * this.scale / 900);  // how much bigger marks and lines are drawn
  this.labelSize = Math.max(15, (width + 2 * margin) * this.scale / 50);
  this.root.style.setProperty("--label-size", this.labelSize.toFixed(1) + "px");
  this.root.style.setProperty("--ui", this.ui.toFixed(3));
  container.appendChild(this.root);
  var defs = HS.svg("defs", {}, this.root);
  var hatch = HS.svg("pattern", { id: "hatch" + MapView.count, width: 8, height: 8, patternUnits: "userSpaceOnUse",
    patternTransform: "rotate(45)" }, defs);
  HS.svg("line", { x1: 0, y1: 0, x2: 0, y2: 8, class: "hatch" }, hatch);
  this.hatchId = "hatch" + MapView.count++;
  /** @type {Record<string, SVGGElement>} */
  this.layers = {};
  var layers = this.layers, root = this.root;
  ["hidden", "regions", "doors", "obstacles", "labels", "path", "marks", "robot", "edit"].forEach(function (name) {
    layers[name] = HS.svg("g", { class: "layer-" + name }, root);
  });
  /** @type {Record<string, SVGPolygonElement>} */
  this.regionNodes = {};
  this.draw();
}
MapView.count = 0;
HS.MapView = MapView;

/** @param {number} x */
MapView.prototype.x = function (x) { return (x - this.minX) * this.scale; };
/** @param {number} y */
MapView.prototype.y = function (y) { return (this.maxY - y) * this.scale; };
/**
 * @param {number} sx
 * @param {number} sy
 * @returns {Point}
 */
MapView.prototype.world = function (sx, sy) { return [sx / this.scale + this.minX, this.maxY - sy / this.scale]; };
/** @param {Point[]} points */
MapView.prototype.pointsAttr = function (points) {
  var self = this;
  return points.map(function (p) { return self.x(p[0]).toFixed(1) + "," + self.y(p[1]).toFixed(1); }).join(" ");
};

MapView.prototype.clear = function () {
  var layers = this.layers;
  Object.keys(layers).forEach(function (name) {
    var layer = layers[name];
    while (layer.firstChild) layer.removeChild(layer.firstChild);
  });
};

/** @param {string} name */
MapView.prototype.groupColour = function (name) {
  var groups = this.options.groups || [];
  for (var i = 0; i < groups.length; i++) {
    if (groups[i][1].indexOf(name) >= 0) return HS.GROUP_COLOURS[i % HS.GROUP_COLOURS.length];
  }
  return null;
};

MapView.prototype.draw = function () {
  var self = this, map = this.map;
  /** @type {[Region, SVGTextElement][]} */
  var labels = [];
  this.clear();
  this.regionNodes = {};
  (this.options.hidden || []).forEach(function (region) {
    var node = HS.svg("polygon", { points: self.pointsAttr(region.points), class: "hidden-region" }, self.layers.hidden);
    node.dataset.region = region.name;
    var c = HS.centroid(region.points);
    var label = HS.svg("text", { x: self.x(c[0]), y: self.y(c[1]), class: "label hidden-label" }, self.layers.labels);
    label.dataset.region = region.name;
    HS.setLines(label, region.opens_at !== undefined && region.opens_at !== null ?
      [region.name + " (hidden)", "door at " + region.opens_at + " s"] : [region.name + " (hidden)"]);
    if (region.doors && region.doors.length) node.classList.add("behind-door");
  });
  map.regions.forEach(function (region) {
    var node = HS.svg("polygon", { points: self.pointsAttr(region.points), class: "region" }, self.layers.regions);
    var colour = self.groupColour(region.name);
    if (colour) node.style.fill = colour;
    node.dataset.region = region.name;
    var title = HS.svg("title", {}, node);
    title.textContent = region.name;
    self.regionNodes[region.name] = node;
    var label = HS.svg("text", { class: "label" }, self.layers.labels);
    label.dataset.region = region.name;
    label.textContent = region.name;
    labels.push([region, label]);
  });
  this.placeLabels(labels);
  (map.doors || []).forEach(function (door) {
    var a = door.points[0], b = door.points[1];
    // a door: the middle of the shared edge, at most 1 m wide
    var length = Math.hypot(b[0] - a[0], b[1] - a[1]), half = Math.min(0.5, length / 2 - 0.05);
    if (half <= 0) return;
    var mx = (a[0] + b[0]) / 2, my = (a[1] + b[1]) / 2, ux = (b[0] - a[0]) / length, uy = (b[1] - a[1]) / length;
    var line = HS.svg("line", { x1: self.x(mx - ux * half), y1: self.y(my - uy * half), x2: self.x(mx + ux * half),
      y2: self.y(my + uy * half), class: "door" }, self.layers.doors);
    var title = HS.svg("title", {}, line);
    title.textContent = "door: " + door.between.join(" - ");
  });
  (map.obstacles || []).forEach(function (obstacle) {
    var node = HS.svg("polygon", { points: self.pointsAttr(obstacle.points), class: "obstacle" }, self.layers.obstacles);
    node.style.fill = "url(#" + self.hatchId + ")";
    var title = HS.svg("title", {}, node);
    title.textContent = obstacle.name;
  });
};

// Whether a point lies inside a polygon (even-odd), and its distance to the polygon's edges.
HS.inside = function (point, polygon) {
  var x = point[0], y = point[1], inside = false;
  for (var i = 0, j = polygon.length - 1; i < polygon.length; j = i++) {
    var a = polygon[i], b = polygon[j];
    if ((a[1] > y) !== (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0]) inside = !inside;
  }
  return inside;
};
HS.edgeDistance = function (point, polygon) {
  var best = Infinity;
  for (var i = 0, j = polygon.length - 1; i < polygon.length; j = i++) {
    var a = polygon[j], b = polygon[i], dx = b[0] - a[0], dy = b[1] - a[1], n = dx * dx + dy * dy;
    var f = n ? Math.max(0, Math.min(1, ((point[0] - a[0]) * dx + (point[1] - a[1]) * dy) / n)) : 0;
    best = Math.min(best, Math.hypot(point[0] - a[0] - f * dx, point[1] - a[1] - f * dy));
  }
  return best;
};

// Where a region's name goes: its centroid when that is well inside, else the inside point farthest
// from its edges on a grid (a thin or bent room of an imported LTLMoP map has its centroid outside).
HS.labelPoint = function (points) {
  var c = HS.centroid(points);
  var xs = points.map(function (p) { return p[0]; }), ys = points.map(function (p) { return p[1]; });
  var x0 = Math.min.apply(null, xs), x1 = Math.max.apply(null, xs), y0 = Math.min.apply(null, ys), y1 = Math.max.apply(null, ys);
  var wide = Math.min(x1 - x0, y1 - y0);
  if (HS.inside(c, points) && HS.edgeDistance(c, points) >= 0.25 * wide) return c;
  var best = c, clearance = HS.inside(c, points) ? HS.edgeDistance(c, points) : -1;
  for (var i = 0; i <= 16; i++) {
    for (var j = 0; j <= 16; j++) {
      /** @type {Point} */
      var p = [x0 + (x1 - x0) * (i + 0.5) / 17, y0 + (y1 - y0) * (j + 0.5) / 17];
      if (!HS.inside(p, points)) continue;
      var d = HS.edgeDistance(p, points);
      if (d > clearance) { best = p; clearance = d; }
    }
  }
  return best;
};

// Region names placed so that they stay readable and never overlap: each at its label point, made
// smaller (down to 60 %) to fit its room, moved up or down when another name is there, and left to the
// region's tooltip when there is no room at all. Sizes are estimated from the text (no layout needed,
// so a map drawn in a hidden tab is placed the same).
/** @param {[Region, SVGTextElement][]} labels */
MapView.prototype.placeLabels = function (labels) {
  var self = this, base = this.labelSize;
  /** @type {number[][]} */
  var placed = [];
  /**
   * @param {number} x
   * @param {number} y
   * @param {number} size
   * @param {string} text
   */
  function box(x, y, size, text) {
    var w = 0.6 * size * text.length, h = 1.2 * size;
    return [x - w / 2, y - h / 2, x + w / 2, y + h / 2];
  }
  /** @param {number[]} b */
  function free(b) {
    return placed.every(function (o) { return b[2] <= o[0] || b[0] >= o[2] || b[3] <= o[1] || b[1] >= o[3]; });
  }
  /** @param {Point[]} points */
  function area(points) {
    var sum = 0;
    for (var i = 0; i < points.length; i++) { var p = points[i], q = points[(i + 1) % points.length]; sum += p[0] * q[1] - q[0] * p[1]; }
    return Math.abs(sum) / 2;
  }
  labels.slice().sort(function (a, b) { return area(b[0].points) - area(a[0].points) || (a[0].name < b[0].name ? -1 : 1); })
    .forEach(function (pair) {
      var region = pair[0], label = pair[1], name = region.name, at = HS.labelPoint(region.points);
      var xs = region.points.map(function (p) { return self.x(p[0]); }), roomWide = Math.max.apply(null, xs) - Math.min.apply(null, xs);
      var size = Math.max(0.6 * base, Math.min(base, 1.1 * roomWide / (0.6 * name.length)));
      var x = self.x(at[0]), y = self.y(at[1]);
      /** @type {[number, number, number[]] | null} */
      var chosen = null;
      [size, 0.6 * base].some(function (s) {
        var h = 1.2 * s;
        return [0, -1, 1, -2, 2].some(function (k) {
          var b = box(x, y + k * h, s, name);
          if (free(b)) { chosen = [s, y + k * h, b]; return true; }
          return false;
        });
      });
      /** @type {[number, number, number[]] | null} */
      var found = /** @type {[number, number, number[]] | null} */ (chosen);  // set inside the callbacks above, which the checker does not follow
      if (!found) { label.classList.add("label-crowded"); return; }  // the region's tooltip still names it
      label.setAttribute("x", x.toFixed(1));
      label.setAttribute("y", found[1].toFixed(1));
      if (found[0] < base) label.style.fontSize = found[0].toFixed(1) + "px";
      placed.push(found[2]);
    });
};

/**
 * @param {string[]} names
 * @param {string} [className]
 */
MapView.prototype.highlight = function (names, className) {
  var chosen = className || "picked", nodes = this.regionNodes;
  Object.keys(nodes).forEach(function (name) {
    nodes[name].classList.toggle(chosen, names.indexOf(name) >= 0);
  });
};

/** @param {(name: string, event: MouseEvent) => void} handler */
MapView.prototype.onRegionClick = function (handler) {
  var self = this;
  this.layers.regions.addEventListener("click", function (event) {
    var target = event.target;
    var name = target instanceof SVGElement ? target.dataset.region : null;
    if (name) handler(name, event);
  });
  Object.keys(self.regionNodes).forEach(function (name) { self.regionNodes[name].classList.add("clickable"); });
};

// The colour of time t in [0, 1]: blue, through green, to red (the run picture's colour bar).
HS.timeColour = function (f) {
  var hue = 240 - 240 * Math.max(0, Math.min(1, f));
  return "hsl(" + hue.toFixed(0) + ",80%,45%)";
};

// The strategy drawn on the map: an arrow per move between regions, labelled with how many automaton
// transitions make it; the start regions ringed. Needs no Graphviz, so every machine gets a picture.
HS.drawStrategy = function (view, automaton) {
  /** @type {Record<string, number>} */
  var moves = {};
  /** @type {Record<string, boolean>} */
  var starts = {};
  /** @type {Record<string, Point>} */
  var centres = {};
  view.map.regions.forEach(function (r) { centres[r.name] = HS.centroid(r.points); });
  automaton.states.forEach(function (state) {
    state.successors.forEach(function (target) {
      var there = automaton.states[target].region;
      if (state.region && there && there !== state.region) {
        var key = state.region + "\u0000" + there;
        moves[key] = (moves[key] || 0) + 1;
      }
    });
  });
  automaton.initial.forEach(function (id) { if (automaton.states[id].region) starts[automaton.states[id].region] = true; });
  var defs = view.root.querySelector("defs");  // made by the view
  var marker = HS.svg("marker", { id: "arrow" + view.hatchId, viewBox: "0 0 10 10", refX: 9, refY: 5, markerWidth: 7, markerHeight: 7,
    orient: "auto-start-reverse" }, defs);
  HS.svg("path", { d: "M 0 0 L 10 5 L 0 10 z", class: "move-head" }, marker);
  Object.keys(moves).sort().forEach(function (key) {
    var pair = key.split("\u0000"), a = centres[pair[0]], b = centres[pair[1]];
    if (!a || !b) return;
    var ax = view.x(a[0]), ay = view.y(a[1]), bx = view.x(b[0]), by = view.y(b[1]);
    var dx = bx - ax, dy = by - ay, length = Math.hypot(dx, dy) || 1, nx = -dy / length * 7, ny = dx / length * 7;
    var shrink = Math.min(28, length / 3);
    var x1 = ax + dx / length * shrink + nx, y1 = ay + dy / length * shrink + ny;
    var x2 = bx - dx / length * shrink + nx, y2 = by - dy / length * shrink + ny;
    var line = HS.svg("line", { x1: x1, y1: y1, x2: x2, y2: y2, class: "move" }, view.layers.path);
    line.setAttribute("marker-end", "url(#arrow" + view.hatchId + ")");
    var title = HS.svg("title", {}, line);
    title.textContent = pair[0] + " -> " + pair[1] + ": " + moves[key] + " transitions";
    var label = HS.svg("text", { x: (x1 + x2) / 2 + nx * 1.6, y: (y1 + y2) / 2 + ny * 1.6, class: "move-count" }, view.layers.labels);
    label.textContent = String(moves[key]);
  });
  Object.keys(starts).forEach(function (name) {
    var c = centres[name];
    if (c) HS.svg("circle", { cx: view.x(c[0]), cy: view.y(c[1]) + 16, r: 6, class: "start-mark" }, view.layers.marks);
  });
  return Object.keys(moves).length;
};

// The automaton drawn by the page itself, for when Graphviz cannot: states in columns by their distance
// from the initial states, each a box with its number, region, true actions and goal; an arrow per
// transition. Plain SVG, readable up to a hundred or so transitions.
HS.drawAutomaton = function (container, automaton) {
  /** @type {Record<number, number>} */
  var depth = {};
  /** @type {number[][]} */
  var columns = [];
  var queue = automaton.initial.slice();
  queue.forEach(function (id) { depth[id] = 0; });
  for (var head = 0; head < queue.length; head++) {
    var id = queue[head];
    automaton.states[id].successors.forEach(function (next) {
      if (!(next in depth)) { depth[next] = depth[id] + 1; queue.push(next); }
    });
  }
  automaton.states.forEach(function (s) { if (!(s.id in depth)) { depth[s.id] = 0; queue.push(s.id); } });
  queue.forEach(function (id) { (columns[depth[id]] = columns[depth[id]] || []).push(id); });
  var bits = automaton.regions ? automaton.regions.bits : [], names = automaton.inputs.concat(automaton.outputs);
  var width = 118, height = 46, gapX = 56, gapY = 18;
  /** @type {Record<number, Point>} */
  var place = {};
  var tallest = Math.max.apply(null, columns.map(function (c) { return c.length; }));
  var svg = HS.svg("svg", { viewBox: "0 0 " + (columns.length * (width + gapX) + 10) + " " + (tallest * (height + gapY) + 30),
    class: "automaton-svg", role: "img", "aria-label": "automaton" }, container);
  var defs = HS.svg("defs", {}, svg);
  var marker = HS.svg("marker", { id: "state-arrow", viewBox: "0 0 10 10", refX: 9, refY: 5, markerWidth: 6, markerHeight: 6, orient: "auto" }, defs);
  HS.svg("path", { d: "M 0 0 L 10 5 L 0 10 z", class: "edge-head" }, marker);
  columns.forEach(function (column, c) {
    column.forEach(function (id, r) { place[id] = [5 + c * (width + gapX), 22 + r * (height + gapY)]; });
  });
  var edges = HS.svg("g", {}, svg), nodes = HS.svg("g", {}, svg);
  automaton.states.forEach(function (state) {
    var a = place[state.id];
    state.successors.forEach(function (next) {
      var b = place[next];
      if (next === state.id) {
        HS.svg("path", { d: "M " + (a[0] + width - 20) + " " + a[1] + " c 10 -16 26 -6 16 6", class: "edge" }, edges).setAttribute("marker-end", "url(#state-arrow)");
        return;
      }
      var forward = b[0] > a[0];
      var line = HS.svg("line", { x1: a[0] + (forward ? width : width / 2), y1: a[1] + height / 2 + (forward ? 0 : height / 2),
        x2: b[0] + (forward ? 0 : width / 2), y2: b[1] + (forward ? height / 2 : height), class: "edge" }, edges);
      line.setAttribute("marker-end", "url(#state-arrow)");
    });
    /** @type {Record<string, boolean>} */
    var values = {};
    names.forEach(function (name, k) { values[name] = state.values[k]; });
    var actions = automaton.outputs.filter(function (n) { return values[n] && bits.indexOf(n) < 0; });
    var sensors = automaton.inputs.filter(function (n) { return values[n]; });
    var box = HS.svg("rect", { x: a[0], y: a[1], width: width, height: height, rx: 6,
      class: "state-box" + (automaton.initial.indexOf(state.id) >= 0 ? " initial" : "") }, nodes);
    var title = HS.svg("title", {}, box);
    title.textContent = "state " + state.id + ": sensors " + (sensors.join(", ") || "-") + "; successors " + state.successors.join(", ");
    [state.id + (state.region ? "  " + state.region : "") + "  goal " + state.goal, actions.join(", ") || "-", sensors.length ? "sensing " + sensors.join(", ") : ""].forEach(function (text, k) {
      var label = HS.svg("text", { x: a[0] + 6, y: a[1] + 14 + k * 13, class: "state-text" + (k === 0 ? " state-head" : "") }, nodes);
      label.textContent = text.length > 22 ? text.slice(0, 21) + "\u2026" : text;
    });
  });
  return svg;
};
