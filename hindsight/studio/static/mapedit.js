// Hindsight Studio: a plain map editor. Drag a region's vertices, add a region (a square you then
// shape), rename one, and save the map as YAML; every edit is checked by the map reader's diagnostics
// (POST /api/check on the map file). Needs map.js and app.js.
"use strict";

var HS = window.HS || (window.HS = {});

(function () {
  var $ = function (id) { return document.getElementById(id); };
  function clear(node) { while (node.firstChild) node.removeChild(node.firstChild); return node; }
  function send(method, url, body) { return HS.call(method, url, body); }

  var editor = { active: false, map: null, path: null, view: null, selected: null, timer: null };
  HS.mapEditor = editor;

  function round(v) { return Math.round(v * 20) / 20; } // 5 cm grid
  function number(v) { var s = String(round(v)); return s.indexOf(".") >= 0 ? s : s; }

  // The map as YAML, in the reader's layout (regions in order, then obstacles).
  HS.mapYaml = function (map) {
    var lines = ["# edited in Hindsight Studio", "regions:"];
    map.regions.forEach(function (r) {
      lines.push("  - name: " + r.name);
      lines.push("    points: [" + r.points.map(function (p) { return "[" + number(p[0]) + ", " + number(p[1]) + "]"; }).join(", ") + "]");
    });
    if (map.obstacles && map.obstacles.length) {
      lines.push("obstacles:");
      map.obstacles.forEach(function (r) {
        lines.push("  - name: " + r.name);
        lines.push("    points: [" + r.points.map(function (p) { return "[" + number(p[0]) + ", " + number(p[1]) + "]"; }).join(", ") + "]");
      });
    }
    return lines.join("\n") + "\n";
  };

  function start() {
    var map = HS.currentMap();
    if (!map) { $("map-note").textContent = "this mission has no map to edit"; return; }
    editor.active = true;
    editor.path = map.path;
    editor.map = JSON.parse(JSON.stringify(map));
    editor.selected = null;
    $("map-edit").classList.add("hidden");
    $("map-edit-tools").classList.remove("hidden");
    $("map-note").textContent = "editing " + map.path + ": drag the white vertices; click a region to select it";
    redraw();
    validate();
  }

  function stop() {
    editor.active = false;
    $("map-edit").classList.remove("hidden");
    $("map-edit-tools").classList.add("hidden");
    $("map-note").textContent = "Click a region to find the sentences that mention it.";
    clear($("map-problems"));
    HS.check();
  }

  function redraw() {
    var host = clear($("map"));
    var view = new HS.MapView(host, editor.map, {});
    editor.view = view;
    view.onRegionClick(function (name) { editor.selected = name; view.highlight([name]); drawVertices(); });
    if (editor.selected) view.highlight([editor.selected]);
    drawVertices();
  }

  function drawVertices() {
    var view = editor.view, layer = clear(view.layers.edit);
    editor.map.regions.forEach(function (region) {
      if (editor.selected && region.name !== editor.selected) return;
      region.points.forEach(function (p, k) {
        var handle = HS.svg("circle", { cx: view.x(p[0]), cy: view.y(p[1]), r: 7, class: "vertex" }, layer);
        handle.dataset.region = region.name;
        handle.dataset.index = k;
        handle.addEventListener("pointerdown", function (event) { drag(event, region, k, handle); });
      });
    });
  }

  function drag(event, region, k, handle) {
    event.preventDefault();
    var svg = editor.view.root;
    handle.setPointerCapture(event.pointerId);
    function move(e) {
      var point = svg.createSVGPoint();
      point.x = e.clientX; point.y = e.clientY;
      var local = point.matrixTransform(svg.getScreenCTM().inverse());
      var world = editor.view.world(local.x, local.y);
      region.points[k] = [round(world[0]), round(world[1])];
      handle.setAttribute("cx", editor.view.x(region.points[k][0]));
      handle.setAttribute("cy", editor.view.y(region.points[k][1]));
      var polygon = editor.view.regionNodes[region.name];
      polygon.setAttribute("points", editor.view.pointsAttr(region.points));
    }
    function up() {
      handle.removeEventListener("pointermove", move);
      handle.removeEventListener("pointerup", up);
      redraw();
      validate();
    }
    handle.addEventListener("pointermove", move);
    handle.addEventListener("pointerup", up);
  }

  function validate() {
    window.clearTimeout(editor.timer);
    editor.timer = window.setTimeout(function () {
      send("POST", "/api/check", { path: editor.path, text: HS.mapYaml(editor.map) }).then(function (result) {
        var box = clear($("map-problems"));
        if (!result.diagnostics.length) HS.el("div", { class: "ok" }, box, "the map reads without problems");
        result.diagnostics.forEach(function (d) { HS.el("pre", { class: "problem " + d.severity }, box, d.rendered); });
        editor.ok = result.ok;
      }).catch(function (error) { $("map-note").textContent = error.message; });
    }, 150);
  }

  function freeName(base) {
    var names = editor.map.regions.map(function (r) { return r.name; }), k = 1;
    while (names.indexOf(base + k) >= 0) k++;
    return base + k;
  }

  function add() {
    var view = editor.view;
    var x = view.maxX + 0.5, y = view.minY;
    var name = freeName("room");
    editor.map.regions.push({ name: name, points: [[x, y], [x + 2, y], [x + 2, y + 2], [x, y + 2]] });
    editor.selected = name;
    redraw();
    validate();
  }

  function rename() {
    if (!editor.selected) { $("map-note").textContent = "select a region first (click it)"; return; }
    var name = window.prompt("new name for " + editor.selected, editor.selected);
    if (!name || name === editor.selected) return;
    editor.map.regions.forEach(function (r) { if (r.name === editor.selected) r.name = name; });
    editor.selected = name;
    redraw();
    validate();
  }

  function save() {
    send("PUT", "/api/file", { path: editor.path, text: HS.mapYaml(editor.map) }).then(function () {
      $("map-note").textContent = "saved " + editor.path + (editor.ok ? "" : " (it still has errors)");
    }).catch(function (error) { $("map-note").textContent = error.message; });
  }

  $("map-edit").addEventListener("click", start);
  $("map-done").addEventListener("click", stop);
  $("map-add").addEventListener("click", add);
  $("map-rename").addEventListener("click", rename);
  $("map-save").addEventListener("click", save);
})();
