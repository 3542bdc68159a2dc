// @ts-check
// Hindsight Studio: a plain map editor. Drag a region's vertices, add a region (a square you then
// shape) or draw one corner by corner, rename or delete one, show a floor plan under the map at a
// scale (pixels per metre, its top-left corner at the map's top-left), and save the map as YAML;
// every edit is checked by the map reader's diagnostics (POST /api/check on the map file).
// Needs map.js and app.js.
"use strict";

/** @type {HSNamespace} */
var HS = window.HS || (window.HS = /** @type {HSNamespace} */ ({}));  // filled by the scripts in turn

(function () {
  var $ = HS.byId, clear = HS.clear;
  /**
   * @param {string} method
   * @param {string} url
   * @param {unknown} body
   */
  function send(method, url, body) { return HS.call(method, url, body); }

  /** @type {MapEditorState} */
  var editor = { active: false, map: null, path: null, view: null, selected: null, timer: undefined, drawing: null,
    image: null, imageSize: null, extent: [], ok: false };
  HS.mapEditor = editor;

  /** @param {number} v */
  function round(v) { return Math.round(v * 20) / 20; } // 5 cm grid
  /** @param {number} v */
  function number(v) { return String(round(v)); }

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
    editor.path = map.path || null;
    editor.map = JSON.parse(JSON.stringify(map));
    editor.selected = null;
    // the editor's view keeps the map's extent and a metre or two around it, so a deleted room leaves
    // its space to draw in and a new room fits beside the map
    /** @type {number[]} */
    var xs = [];
    /** @type {number[]} */
    var ys = [];
    map.regions.forEach(function (r) { r.points.forEach(function (p) { xs.push(p[0]); ys.push(p[1]); }); });
    if (!xs.length) { xs = [0, 4]; ys = [0, 4]; }
    var pad = Math.max(1, 0.1 * Math.max(Math.max.apply(null, xs) - Math.min.apply(null, xs), Math.max.apply(null, ys) - Math.min.apply(null, ys)));
    editor.extent = [[Math.min.apply(null, xs) - pad, Math.min.apply(null, ys) - pad], [Math.max.apply(null, xs) + pad, Math.max.apply(null, ys) + pad]];
    $("map-edit").classList.add("hidden");
    $("map-edit-tools").classList.remove("hidden");
    $("map-note").textContent = "editing " + map.path + ": drag the white vertices; click a region to select it";
    redraw();
    validate();
  }

  function stop() {
    editor.active = false;
    endDrawing(false);
    $("map-edit").classList.remove("hidden");
    $("map-edit-tools").classList.add("hidden");
    $("map-note").textContent = "Click a region to find the sentences that mention it.";
    clear($("map-problems"));
    HS.check();
  }

  function redraw() {
    if (!editor.map) return;
    var host = clear($("map"));
    var view = new HS.MapView(host, editor.map, { extent: editor.extent });
    editor.view = view;
    view.onRegionClick(function (name) {
      if (editor.drawing) return;
      editor.selected = name; view.highlight([name]); drawVertices();
    });
    if (editor.selected) view.highlight([editor.selected]);
    drawBackground();
    view.root.addEventListener("click", function (event) { if (editor.drawing) corner(event); });
    view.root.addEventListener("dblclick", function (event) { if (editor.drawing) { event.preventDefault(); endDrawing(true); } });
    drawVertices();
    drawCorners();
  }

  // Where a pointer event is on the map, in metres on the 5 cm grid.
  /**
   * @param {MapView} view
   * @param {MouseEvent} event
   * @returns {Point}
   */
  function worldAt(view, event) {
    var svg = view.root, point = svg.createSVGPoint(), screen = svg.getScreenCTM();
    point.x = event.clientX; point.y = event.clientY;
    var local = screen ? point.matrixTransform(screen.inverse()) : point;
    var world = view.world(local.x, local.y);
    return [round(world[0]), round(world[1])];
  }

  // ---------------------------------------------------------------- drawing a region corner by corner

  function draw() {
    editor.drawing = [];
    editor.selected = null;
    $("map-draw").classList.add("hidden");
    $("map-draw-done").classList.remove("hidden");
    $("map-note").textContent = "drawing a region: click each corner on the map; double-click, Finish or Enter closes it, Escape cancels";
    redraw();
  }

  /** @param {MouseEvent} event */
  function corner(event) {
    var drawing = editor.drawing;
    if (!drawing || !editor.view) return;
    var p = worldAt(editor.view, event), last = drawing[drawing.length - 1];
    if (last && last[0] === p[0] && last[1] === p[1]) return;  // the two clicks of a double-click
    drawing.push(p);
    drawCorners();
  }

  function drawCorners() {
    var drawing = editor.drawing, view = editor.view;
    if (!drawing || !view) return;
    var layer = view.layers.edit;
    layer.querySelectorAll(".drawing").forEach(function (node) { layer.removeChild(node); });
    if (drawing.length > 1) {
      HS.svg("polyline", { points: view.pointsAttr(drawing), class: "drawing drawing-line" }, layer);
    }
    for (var i = 0; i < drawing.length; i++) {
      HS.svg("circle", { cx: view.x(drawing[i][0]), cy: view.y(drawing[i][1]), r: 5, class: "drawing drawing-corner" }, layer);
    }
  }

  /** @param {boolean} keep */
  function endDrawing(keep) {
    var points = editor.drawing;
    editor.drawing = null;
    $("map-draw").classList.remove("hidden");
    $("map-draw-done").classList.add("hidden");
    if (!keep || !points || !editor.map) { if (editor.active) redraw(); return; }
    if (points.length < 3) { $("map-note").textContent = "a region needs three corners at least: nothing added"; redraw(); return; }
    var name = freeName("room");
    editor.map.regions.push({ name: name, points: points });
    editor.selected = name;
    $("map-note").textContent = "added " + name + " (" + points.length + " corners): Rename names it";
    redraw();
    validate();
  }

  function removeRegion() {
    if (!editor.map) return;
    if (!editor.selected) { $("map-note").textContent = "select a region first (click it)"; return; }
    var name = editor.selected;
    editor.map.regions = editor.map.regions.filter(function (r) { return r.name !== name; });
    editor.selected = null;
    $("map-note").textContent = "deleted " + name + " (Save map writes it; a mission that names it will say so)";
    redraw();
    validate();
  }

  // ---------------------------------------------------------------- a floor plan under the map

  function pickImage() {
    var files = $("map-image").files, file = files && files[0];
    if (!file) return;
    if (editor.image) URL.revokeObjectURL(editor.image);
    var url = URL.createObjectURL(file), name = file.name;
    editor.image = url;
    var probe = new Image();
    probe.onload = function () { editor.imageSize = [probe.naturalWidth, probe.naturalHeight]; drawBackground(); };
    probe.onerror = function () { $("map-note").textContent = name + " is not an image the browser can show"; };
    probe.src = url;
  }

  function drawBackground() {
    var view = editor.view;
    if (!view || !editor.image || !editor.imageSize) return;
    var old = view.root.querySelector(".map-image");
    if (old) old.remove();
    var perMetre = Number($("map-image-scale").value);
    if (!(perMetre > 0)) { $("map-note").textContent = "pixels per metre must be a number above 0"; return; }
    var width = editor.imageSize[0] / perMetre, height = editor.imageSize[1] / perMetre;  // metres
    var image = HS.svg("image", { x: view.x(view.minX), y: view.y(view.maxY), width: width * view.scale, height: height * view.scale,
      preserveAspectRatio: "none", class: "map-image" });
    image.setAttribute("href", editor.image);
    view.root.insertBefore(image, view.layers.hidden);
    $("map-note").textContent = "background: " + width.toFixed(2) + " m by " + height.toFixed(2) + " m at " + perMetre + " pixels per metre";
  }

  function drawVertices() {
    if (editor.view && editor.map) drawHandles(editor.view, editor.map);
  }

  /**
   * @param {MapView} view
   * @param {StudioMap} map
   */
  function drawHandles(view, map) {
    var layer = clear(view.layers.edit);
    if (editor.drawing) return;  // while drawing, a click is a corner, never a vertex to drag
    map.regions.forEach(function (region) {
      if (editor.selected && region.name !== editor.selected) return;
      region.points.forEach(function (p, k) {
        var handle = HS.svg("circle", { cx: view.x(p[0]), cy: view.y(p[1]), r: 7, class: "vertex" }, layer);
        handle.dataset.region = region.name;
        handle.dataset.index = String(k);
        handle.addEventListener("pointerdown", function (event) { drag(view, event, region, k, handle); });
      });
    });
  }

  /**
   * @param {MapView} view
   * @param {PointerEvent} event
   * @param {Region} region
   * @param {number} k
   * @param {SVGCircleElement} handle
   */
  function drag(view, event, region, k, handle) {
    event.preventDefault();
    handle.setPointerCapture(event.pointerId);
    /** @param {PointerEvent} e */
    function move(e) {
      region.points[k] = worldAt(view, e);
      handle.setAttribute("cx", String(view.x(region.points[k][0])));
      handle.setAttribute("cy", String(view.y(region.points[k][1])));
      var polygon = view.regionNodes[region.name];
      polygon.setAttribute("points", view.pointsAttr(region.points));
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
      if (!editor.map) return;
      send("POST", "/api/check", { path: editor.path, text: HS.mapYaml(editor.map) }).then(function (result) {
        var box = clear($("map-problems"));
        if (!result.diagnostics.length) HS.el("div", { class: "ok" }, box, "the map reads without problems");
        result.diagnostics.forEach(function (/** @type {Diagnostic} */ d) { HS.el("pre", { class: "problem " + d.severity }, box, d.rendered); });
        editor.ok = result.ok;
      }).catch(function (error) { $("map-note").textContent = error.message; });
    }, 150);
  }

  /** @param {string} base */
  function freeName(base) {
    var names = (editor.map ? editor.map.regions : []).map(function (r) { return r.name; }), k = 1;
    while (names.indexOf(base + k) >= 0) k++;
    return base + k;
  }

  function add() {
    var view = editor.view;
    if (!view || !editor.map) return;
    var x = view.maxX + 0.5, y = view.minY;
    var name = freeName("room");
    editor.map.regions.push({ name: name, points: [[x, y], [x + 2, y], [x + 2, y + 2], [x, y + 2]] });
    editor.selected = name;
    redraw();
    validate();
  }

  function rename() {
    var map = editor.map, selected = editor.selected;
    if (!map) return;
    if (!selected) { $("map-note").textContent = "select a region first (click it)"; return; }
    var name = window.prompt("new name for " + selected, selected);
    if (!name || name === selected) return;
    var renamed = name;
    map.regions.forEach(function (r) { if (r.name === selected) r.name = renamed; });
    editor.selected = name;
    redraw();
    validate();
  }

  function save() {
    if (!editor.map) return;
    send("PUT", "/api/file", { path: editor.path, text: HS.mapYaml(editor.map) }).then(function () {
      $("map-note").textContent = "saved " + editor.path + (editor.ok ? "" : " (it still has errors)");
    }).catch(function (error) { $("map-note").textContent = error.message; });
  }

  $("map-edit").addEventListener("click", start);
  $("map-done").addEventListener("click", stop);
  $("map-add").addEventListener("click", add);
  $("map-rename").addEventListener("click", rename);
  $("map-draw").addEventListener("click", draw);
  $("map-draw-done").addEventListener("click", function () { endDrawing(true); });
  $("map-delete").addEventListener("click", removeRegion);
  $("map-image").addEventListener("change", pickImage);
  $("map-image-scale").addEventListener("change", drawBackground);
  document.addEventListener("keydown", function (event) {
    if (!editor.drawing) return;
    if (event.key === "Enter") { event.preventDefault(); endDrawing(true); }
    if (event.key === "Escape") { event.preventDefault(); endDrawing(false); }
  });
  $("map-save").addEventListener("click", save);
})();
