// @ts-check
// Hindsight Studio: the page. Files, live checks, explanations, the map, synthesis, simulation, play.
// Talks to the server's JSON API only; every text from a file or a result is put in as text. Past 400 lines
// because it is the page's wiring in one place (tabs, files, checks, synthesis, simulation), each small.
"use strict";

/** @type {HSNamespace} */
var HS = window.HS || (window.HS = /** @type {HSNamespace} */ ({}));  // filled by the scripts in turn

(function () {
  /** @type {App} */
  var app = { path: null, kind: null, check: null, synth: null, saved: "", seq: 0, files: null, runs: {}, listed: "", session: "",
    exported: null };
  HS.app = app;
  var $ = HS.byId, clear = HS.clear;
  var UNREACHABLE = "The Studio is not answering: it has stopped, or it was restarted on another port. " +
    "Start `hindsight studio` again if it is not running, and open the URL (with its token) that it prints; " +
    "unsaved edits in this tab are still here to copy.";

  // Every call to the server: a refusal becomes an Error with the server's own message (never a bare
  // status), an ended session (a restarted Studio) and an unreachable server are said in the banner.
  /**
   * @param {string} method
   * @param {string} url
   * @param {unknown} [body]
   * @returns {Promise<any>}
   */
  function call(method, url, body) {
    /** @type {Record<string, string>} */
    var headers = {};
    /** @type {RequestInit} */
    var init = { method: method, credentials: "same-origin", headers: headers };
    if (body !== undefined) { headers["Content-Type"] = "application/json"; init.body = JSON.stringify(body); }
    return fetch(url, init).then(null, function () {
      session("unreachable", UNREACHABLE);
      throw new Error(UNREACHABLE);
    }).then(function (response) {
      return response.text().then(function (raw) {
        var data = null;
        try { data = JSON.parse(raw); } catch (ignored) { data = null; }
        if (!response.ok) {
          var message = (data && data.error) || raw.trim().slice(0, 400) ||
            ("the Studio answered " + response.status + " " + response.statusText + " without a message");
          if (data && data.session === "ended") session("ended", message);
          throw Object.assign(new Error(message), { status: response.status, data: data });
        }
        if (app.session === "unreachable") session("", "");
        if (data === null) throw new Error("the Studio's answer to " + url.split("?")[0] + " is not JSON: " + raw.slice(0, 200));
        return data;
      });
    });
  }
  HS.call = call;

  /**
   * @param {string} state
   * @param {string} message
   */
  function session(state, message) {
    if (app.session === "ended" && state !== "ended") return;  // a new token is needed: nothing else helps
    app.session = state;
    var node = $("session");
    node.textContent = message;
    node.classList.toggle("hidden", !state);
  }
  /**
   * @param {string} text
   * @param {boolean} [isError]
   */
  function status(text, isError) {
    var node = $("status");
    node.textContent = text;
    node.title = text;  // the whole sentence, when the bar has room for its start only
    node.classList.toggle("error", !!isError);
  }

  // ---------------------------------------------------------------- tabs

  /** @param {string} name */
  function showTab(name) {
    document.querySelectorAll(".tab").forEach(function (tab) {
      if (tab instanceof HTMLElement) tab.classList.toggle("active", tab.dataset.tab === name);
    });
    document.querySelectorAll(".panel").forEach(function (panel) {
      panel.classList.toggle("active", panel.id === "panel-" + name);
    });
  }
  HS.showTab = showTab;
  document.querySelectorAll(".tab").forEach(function (tab) {
    if (tab instanceof HTMLElement) tab.addEventListener("click", function () { showTab(tab.dataset.tab || ""); });
  });

  // ---------------------------------------------------------------- editor and files

  /** @type {number | undefined} */
  var timer;
  var editor = new HS.Editor($("editor-host"), {
    change: function () {
      markDirty();
      markStale();
      window.clearTimeout(timer);
      timer = window.setTimeout(check, 300);
    },
    caret: function (offset) { explainAt(offset); },
    save: function () { save(); }
  });
  HS.editor = editor;

  /** @type {[FileKind, string, string][]} */
  var KINDS = [["spec", "Missions", ".spec"], ["map", "Maps", ".map.yaml"], ["scenario", "Scenarios", ".scenario.yaml"]];
  /** @param {string} path */
  function kindOf(path) {
    for (var i = 0; i < KINDS.length; i++) if (path.slice(-KINDS[i][2].length) === KINDS[i][2]) return KINDS[i][0];
    return null;
  }
  function allFiles() { return app.files ? app.files.spec.concat(app.files.map, app.files.scenario) : []; }

  // The folder's files, asked for again every few seconds and on focus: a change on disk shows up.
  function loadFiles() {
    return call("GET", "/api/files").then(function (data) {
      var listed = JSON.stringify([data.files, data.runs]);
      var gone = app.path && app.kind && allFiles().indexOf(app.path) >= 0 && data.files[app.kind].indexOf(app.path) < 0;
      app.files = data.files; app.runs = data.runs || {};
      if (listed !== app.listed) { app.listed = listed; fillFiles(); fillScenarios(); }
      if (gone) status(app.path + " is no longer in the folder (deleted or renamed outside the Studio); Save writes it again", true);
      return data;
    });
  }
  HS.loadFiles = loadFiles;

  function fillFiles() {
    var select = clear($("file")), files = app.files;
    KINDS.forEach(function (kind) {
      var group = HS.el("optgroup", { label: kind[1] }, select);
      if (files) files[kind[0]].forEach(function (path) { HS.el("option", { value: path }, group, path); });
    });
    if (app.path && allFiles().indexOf(app.path) < 0) {  // the file in the editor stays named, on disk or not
      HS.el("option", { value: app.path }, HS.el("optgroup", { label: "Not on disk" }, select), app.path);
    }
    select.value = app.path || "";
    markDirty();
  }

  // The scenario menu follows the mission: the scenarios that run it come first, the first one chosen.
  function fillScenarios() {
    var select = $("scenario"), before = select.value;
    if (!app.files) return;
    var mission = app.kind === "spec" ? app.path : null;
    /** @type {string[]} */
    var mine = [];  // the scenarios that run the mission
    /** @type {string[]} */
    var others = [];
    app.files.scenario.forEach(function (path) { (mission && app.runs[path] === mission ? mine : others).push(path); });
    clear(select);
    if (mission) {
      var group = HS.el("optgroup", { label: "runs " + mission }, select);
      mine.forEach(function (path) { HS.el("option", { value: path }, group, path); });
      if (!mine.length) HS.el("option", { value: "", disabled: "disabled" }, group, "(none: make one below, or New)");
    }
    var rest = HS.el("optgroup", { label: mission ? "other scenarios" : "scenarios" }, select);
    others.forEach(function (path) { HS.el("option", { value: path }, rest, path); });
    if (app.kind === "scenario") select.value = app.path || "";
    else if (mine.length) select.value = mine.indexOf(before) >= 0 ? before : mine[0];
    else if (allFiles().indexOf(before) >= 0) select.value = before;
  }

  function dirty() { return app.path !== null && editor.value() !== app.saved; }
  HS.dirty = dirty;
  function markDirty() {
    var unsaved = dirty();
    $("save").disabled = !unsaved || !app.path;
    $("dirty").classList.toggle("hidden", !unsaved);
    document.body.classList.toggle("unsaved", unsaved);
    Array.prototype.forEach.call($("file").options, function (option) {
      option.textContent = option.value + (unsaved && option.value === app.path ? "  \u25cf unsaved" : "");
    });
    document.title = (unsaved ? "\u25cf " : "") + (app.path ? app.path + " - " : "") + "Hindsight Studio";
  }
  // Before unsaved edits would be lost: true when there are none or the user agrees to lose them.
  /** @param {string} doing */
  function mayLeave(doing) {
    if (!dirty()) return true;
    return window.confirm(app.path + " has unsaved edits. " + doing + " and lose them?");
  }
  window.addEventListener("beforeunload", function (event) {
    if (!dirty()) return;
    event.preventDefault();
    event.returnValue = "";  // the browser asks, in its own words, whether to leave
  });

  // An open is all or nothing: until the file has been read, the editor, the dropdown and Save stay on
  // the file that was open.
  /** @param {string} path */
  function open(path) {
    return call("GET", "/api/file?path=" + encodeURIComponent(path)).then(function (data) {
      app.path = data.path; app.kind = data.kind; app.saved = data.text; app.synth = null; app.check = null;
      editor.setValue(data.text);
      fillFiles();
      fillScenarios();
      clear($("synth-result")); clear($("verdict")); clear($("explain")); clear($("replay")); clear($("sim-status"));
      $("verdict").className = "verdict";
      $("export").disabled = true; app.exported = null;
      HS.setupPlay();
      markStale();
      status("opened " + data.path);
      return true;
    }, function (error) {
      $("file").value = app.path || "";
      status("could not open " + path + ": " + error.message + (app.path ? " (still editing " + app.path + ")" : ""), true);
      return false;
    }).then(function (opened) { if (opened) return check(); });
  }
  HS.open = open;
  $("file").addEventListener("change", function () {
    var wanted = $("file").value;
    if (wanted === app.path) return;
    if (!mayLeave("Open " + wanted)) { $("file").value = app.path || ""; return; }
    open(wanted);
  });

  function save() {
    if (!app.path) return;
    var text = editor.value(), path = app.path;
    call("PUT", "/api/file", { path: path, text: text }).then(function () {
      if (app.path === path) app.saved = text;
      markDirty();
      status("saved " + path);
      return loadFiles();
    }).catch(function (error) { status("not saved: " + error.message, true); });
  }
  $("save").addEventListener("click", save);

  // ---------------------------------------------------------------- new, save as, rename, delete

  /** @param {string | null} path */
  function folderOf(path) { return path && path.indexOf("/") >= 0 ? path.slice(0, path.lastIndexOf("/") + 1) : ""; }
  /**
   * @param {string} folder
   * @param {string} stem
   * @param {string} suffix
   */
  function freeName(folder, stem, suffix) {
    var taken = allFiles();
    for (var k = 1; ; k++) {
      var name = folder + stem + (k > 1 ? "-" + k : "") + suffix;
      if (taken.indexOf(name) < 0) return name;
    }
  }
  /**
   * @param {string} question
   * @param {string} suggestion
   */
  function askName(question, suggestion) {
    var name = window.prompt(question, suggestion);
    return name === null ? null : name.trim() || null;
  }
  /** @param {FileKind | null} kind */
  function suffixOf(kind) { return KINDS.filter(function (k) { return k[0] === kind; })[0][2]; }

  function newFile() {
    var path = askName("A new file in the folder: its name ends in .spec (a mission), .map.yaml (a map) or " +
      ".scenario.yaml (a scenario). It starts from a template that reads without errors.", freeName(folderOf(app.path), "new-mission", ".spec"));
    if (!path) return;
    if (!kindOf(path)) { status("not made: the name must end in .spec, .map.yaml or .scenario.yaml", true); return; }
    if (!mayLeave("Open the new file " + path)) return;
    var mission = app.kind === "spec" ? app.path : null;
    var made = path;
    call("POST", "/api/files/new", { path: made, mission: mission }).then(function () {
      return loadFiles().then(function () { return open(made); });
    }).then(function () { if (app.path === made) status("made " + made + " from a template"); })
      .catch(function (error) { status("not made: " + error.message, true); });
  }

  function saveAs() {
    if (!app.path) return;
    var path = askName("Save as: a new name in the folder (ending in " + suffixOf(app.kind) + ")",
      freeName(folderOf(app.path), (app.path.split("/").pop() || "").slice(0, -suffixOf(app.kind).length) + "-copy", suffixOf(app.kind)));
    if (!path) return;
    if (kindOf(path) !== app.kind) { status("not saved: a " + app.kind + " keeps its ending " + suffixOf(app.kind), true); return; }
    var text = editor.value();
    call("PUT", "/api/file", { path: path, text: text, exclusive: true }).then(function () {
      app.path = path; app.saved = text;
      status("saved as " + path);
      return loadFiles().then(function () { fillFiles(); fillScenarios(); });
    }).catch(function (error) { status("not saved: " + error.message, true); });
  }

  function rename() {
    if (!app.path) return;
    var from = app.path, to = askName("Rename " + from + " to (ending in " + suffixOf(app.kind) + ")", from);
    if (!to || to === from) return;
    call("POST", "/api/files/rename", { path: from, to: to }).then(function () {
      if (app.path === from) app.path = to;  // unsaved edits stay in the editor, for the new name
      status("renamed " + from + " to " + to);
      return loadFiles().then(function () { fillFiles(); fillScenarios(); });
    }).catch(function (error) { status("not renamed: " + error.message, true); });
  }

  function remove() {
    if (!app.path) return;
    var path = app.path;
    if (!window.confirm("Delete " + path + " from the folder? This cannot be undone" + (dirty() ? ", and its unsaved edits are lost too." : "."))) return;
    call("POST", "/api/files/delete", { path: path }).then(function () {
      app.path = null; app.kind = null; app.saved = ""; app.synth = null;
      editor.setValue("");
      editor.setDiagnostics([]); showProblems([]);
      return loadFiles().then(function (data) {
        fillFiles();
        var next = data.files.spec[0];
        return next ? open(next) : null;
      });
    }).then(function () { status("deleted " + path); })
      .catch(function (error) { status("not deleted: " + error.message, true); });
  }

  $("file-new").addEventListener("click", newFile);
  $("file-save-as").addEventListener("click", saveAs);
  $("file-rename").addEventListener("click", rename);
  $("file-delete").addEventListener("click", remove);
  window.setInterval(function () {
    if (document.visibilityState === "visible" && app.session !== "ended") loadFiles().catch(function () {});
  }, 3000);
  window.addEventListener("focus", function () { if (app.session !== "ended") loadFiles().catch(function () {}); });

  // ---------------------------------------------------------------- stale results

  // After an edit, the verdict, the strategy and the Play controller are of another text: marked so.
  function markStale() {
    var synth = app.synth;
    var stale = !!synth && (synth.path !== app.path || synth.text !== editor.value());
    ["verdict", "synth-result", "play"].forEach(function (id) { $(id).classList.toggle("stale", stale); });
    Array.prototype.forEach.call(document.querySelectorAll(".stale-note"), function (note) { note.classList.toggle("hidden", !stale); });
  }
  HS.markStale = markStale;

  // ---------------------------------------------------------------- live checks

  function check() {
    if (!app.path || app.kind === "scenario") { editor.setDiagnostics([]); showProblems([]); return Promise.resolve(); }
    var seq = ++app.seq, text = editor.value();
    return call("POST", "/api/check", { path: app.path, text: text }).then(function (result) {
      if (seq !== app.seq) return;
      app.check = result;
      if (result.names) { editor.names = result.names; editor.keywords = result.keywords || []; }
      editor.setDiagnostics(result.diagnostics);
      showProblems(result.diagnostics);
      drawMap(result.map);
      explainAt(editor.area.selectionStart);
      makeForm();
    }).catch(function (error) { status(error.message, true); });
  }
  HS.check = check;

  /** @param {Diagnostic[]} items */
  function showProblems(items) {
    var box = clear($("problems"));
    if (!items.length) {
      HS.el("div", { class: "ok" }, box, app.kind === "scenario" ? "" : "no problems");
      return;
    }
    items.forEach(function (d) {
      var node = HS.el("pre", { class: "problem " + d.severity }, box, d.rendered);
      node.addEventListener("click", function () { if (d.start !== null) editor.reveal(d.start, d.end); });
    });
  }

  // ---------------------------------------------------------------- explain

  /** @param {number} offset */
  function sentenceAt(offset) {
    var places = (app.check && app.check.sentences) || [];
    for (var i = 0; i < places.length; i++) {
      if (offset >= places[i].start && offset <= places[i].end) return places[i];
    }
    return null;
  }

  /** @param {number} offset */
  function explainAt(offset) {
    if (!app.check || !app.check.explain) return;
    var place = sentenceAt(offset), box = $("explain");
    if (!place) return;
    var index = place.index;
    var explain = app.check.explain;
    var sentence = explain.sentences.filter(function (s) { return s.index === index; })[0];
    if (!sentence) return;
    clear(box);
    HS.el("div", { class: "explain-sentence" }, box, "s" + sentence.number + " (line " + sentence.line + "): " + sentence.text);
    if (sentence.memory.length) HS.el("div", { class: "memory" }, box, "memory introduced: " + sentence.memory.join(", "));
    if (!sentence.parts.length) HS.el("div", { class: "muted" }, box, "(no GR(1) conjuncts)");
    sentence.parts.forEach(function (part) {
      var block = HS.el("div", { class: "explain-part" }, box);
      HS.el("div", { class: "part" }, block, part.part.replace("_", " "));
      part.conjuncts.forEach(function (c) {
        var line = HS.el("div", { class: "conjunct" }, block, c.formula);
        if (c.origin !== "sentence" || c.note) HS.el("span", { class: "origin" }, line, "   [" + c.origin + (c.note ? ": " + c.note : "") + "]");
      });
    });
    var goals = explain.goals.filter(function (g) { return g.sentence === sentence.number; });
    goals.forEach(function (g) { HS.el("div", { class: "muted" }, box, "system goal " + g.goal + (g.note ? " (" + g.note + ")" : "")); });
  }

  // ---------------------------------------------------------------- map

  /** @type {MapView | null} */
  var mapView = null;
  /** @returns {Group[]} */
  function groupsOf() { return (app.check && app.check.explain && app.check.groups) || (app.check && app.check.groups) || []; }
  /** @param {StudioMap | null | undefined} map */
  function drawMap(map) {
    if (HS.mapEditor && HS.mapEditor.active) return;
    var host = clear($("map"));
    mapView = null;
    if (!map) { HS.el("p", { class: "muted" }, host, "no map"); return; }
    mapView = new HS.MapView(host, map, { groups: groupsOf() });
    mapView.onRegionClick(function (name) { mentions(name); });
    var groups = groupsOf();
    if (groups.length) {
      var legend = HS.el("div", { class: "legend" }, host);
      groups.forEach(function (group, k) {
        var swatch = HS.el("span", { class: "swatch" }, legend);
        swatch.style.background = HS.GROUP_COLOURS[k % HS.GROUP_COLOURS.length];
        legend.appendChild(document.createTextNode(group[0] + ": " + group[1].join(", ") + "   "));
      });
    }
  }
  HS.currentMap = function () { return (app.check && app.check.map) || null; };

  /** @param {string} region */
  function mentions(region) {
    if (mapView) mapView.highlight([region]);
    var places = (app.check && app.check.sentences) || [], box = clear($("mentions"));
    /** @type {number[]} */
    var lines = [];
    var text = editor.value();
    HS.el("h4", {}, box, "sentences that mention " + region);
    var list = HS.el("ul", {}, box);
    places.forEach(function (p) {
      if (p.regions.indexOf(region) < 0) return;
      var line = text.slice(0, p.start).split("\n").length;
      lines.push(line);
      var item = HS.el("li", { class: "mention-item" }, list, "line " + line + ": " + text.slice(p.start, p.end));
      item.addEventListener("click", function () { editor.reveal(p.start, p.end); });
    });
    if (!lines.length) HS.el("li", { class: "muted" }, list, "none");
    editor.markLines("mention", lines);
  }
  HS.mentions = mentions;

  // ---------------------------------------------------------------- jobs

  // A job's view, asked for until it is no longer running.
  /**
   * @param {{id: string}} job
   * @param {(view: any) => void} onProgress
   * @returns {Promise<any>}
   */
  function poll(job, onProgress) {
    return new Promise(function (resolve, reject) {
      function again() {
        call("GET", "/api/jobs/" + job.id).then(function (view) {
          onProgress(view);
          if (view.status === "running") window.setTimeout(again, 120);
          else resolve(view);
        }).catch(reject);
      }
      again();
    });
  }

  // ---------------------------------------------------------------- synthesize

  /** @type {{id: string} | null} */
  var running = null;
  $("synthesize").addEventListener("click", synthesize);
  $("cancel").addEventListener("click", function () {
    if (running) call("DELETE", "/api/jobs/" + running.id).catch(function (error) { status("not cancelled: " + error.message, true); });
  });

  function synthesize() {
    if (!app.path || app.kind !== "spec") { status("open a mission (.spec) to synthesize", true); return; }
    var verdict = $("verdict");
    verdict.className = "verdict"; verdict.textContent = "solving...";
    clear($("synth-result"));
    editor.markLines("core", []);
    $("synthesize").disabled = true; $("cancel").disabled = false;
    var asked = { path: app.path, text: editor.value() };
    app.synth = null; markStale();
    call("POST", "/api/synthesize", asked).then(function (job) {
      running = job;
      return poll(job, function (view) {
        $("progress-bar").style.width = (100 * view.progress).toFixed(0) + "%";
        $("stage").textContent = view.stage + " " + view.elapsed.toFixed(1) + " s";
      });
    }).then(function (view) { showSynthesis(view, asked); }).catch(function (error) {
      verdict.className = "verdict failed"; verdict.textContent = error.message;
    }).then(function () { running = null; $("synthesize").disabled = false; $("cancel").disabled = true; });
  }
  HS.synthesize = synthesize;

  /**
   * @param {any} view
   * @param {{path: string, text: string}} asked
   */
  function showSynthesis(view, asked) {
    if (asked.path !== app.path) return;  // another file was opened meanwhile
    var verdict = $("verdict"), box = clear($("synth-result"));
    if (view.status !== "done") {
      verdict.className = "verdict failed";
      verdict.textContent = view.status + ": " + (view.error || "");
      return;
    }
    var result = view.result;
    if (result.kind === "error") {
      verdict.className = "verdict failed";
      verdict.textContent = "the mission has errors: fix them first";
      return;
    }
    if (result.kind === "limit") {
      verdict.className = "verdict failed";
      verdict.textContent = "no verdict: " + result.message;
      return;
    }
    verdict.className = "verdict " + result.kind;
    verdict.textContent = result.kind + " (solved in " + result.seconds.toFixed(2) + " s; " + view.elapsed.toFixed(1) + " s in all)";
    app.synth = { job: view.id, result: result, path: asked.path, text: asked.text };
    if (result.kind === "realizable") showRealizable(result, box);
    else showUnrealizable(result, box);
    HS.setupPlay();
    markStale();
  }

  /**
   * @param {string} svgText
   * @param {HTMLElement} box
   * @param {string} label
   */
  function picture(svgText, box, label) {
    var url = URL.createObjectURL(new Blob([svgText], { type: "image/svg+xml" }));
    var image = HS.el("img", { class: "picture", alt: label, src: url }, box);
    image.addEventListener("click", function () { image.classList.toggle("zoomed"); });
    return image;
  }

  /**
   * @param {SynthesisResult} result
   * @param {HTMLElement} box
   */
  function showRealizable(result, box) {
    HS.el("p", { class: "muted" }, box, result.automaton.states.length + " states, checked by the independent verifier.");
    result.warnings.forEach(function (w) { HS.el("p", { class: "problem warning" }, box, "warning: " + w); });
    var pictures = result.pictures || {};
    var map = HS.currentMap();
    if (map && result.automaton.regions) {
      HS.el("h4", {}, box, "the strategy on the map");
      var host = HS.el("div", { class: "map-host strategy-map" }, box);
      var view = new HS.MapView(host, map, { groups: groupsOf() });
      HS.drawStrategy(view, result.automaton);
    }
    if (pictures.regions) { HS.el("h4", {}, box, "moves between regions"); picture(pictures.regions, box, "region-level strategy"); }
    if (pictures.automaton) { HS.el("h4", {}, box, "automaton (click to zoom)"); picture(pictures.automaton, box, "automaton"); }
    else if (result.automaton.states.reduce(function (n, s) { return n + s.successors.length; }, 0) <= 150) {
      HS.el("h4", {}, box, "automaton (drawn without Graphviz)");
      HS.drawAutomaton(HS.el("div", { class: "automaton-host" }, box), result.automaton);
    }
    if (pictures.note) HS.el("p", { class: "muted picture-note" }, box, pictures.note);
    HS.el("h4", {}, box, "states by goal");
    result.by_goal.forEach(function (row) {
      var details = HS.el("details", { class: "goal-states" }, box);
      HS.el("summary", {}, details, "goal " + row.goal + ": " + row.text + " (" + row.states.length + " states)");
      row.states.forEach(function (s) {
        HS.el("span", { class: "state-chip" }, details, s.id + " " + (s.region || "") + (s.actions.length ? " [" + s.actions.join(",") + "]" : ""));
      });
    });
  }

  /**
   * @param {SynthesisResult} result
   * @param {HTMLElement} box
   */
  function showUnrealizable(result, box) {
    var diagnosis = result.diagnosis;
    if (!diagnosis) { HS.el("pre", { class: "explanation" }, box, result.reason); return; }
    HS.el("p", { class: "why" }, box, "why: " + diagnosis.category.message);
    var core = diagnosis.core;
    if (core) {
      var lines = core.sentences.map(function (u) { return u.line; }).filter(function (l) { return l; });
      editor.markLines("core", lines);
      HS.el("h4", {}, box, "core: these sentences cannot all be met");
      var list = HS.el("ul", { class: "core-list" }, box);
      core.sentences.forEach(function (u) {
        var item = HS.el("li", {}, list, "line " + u.line + ": " + u.text);
        item.addEventListener("click", function () { editor.revealLine(u.line); });
      });
      if (core.alternatives.length) HS.el("p", { class: "muted" }, box, core.alternatives.length + " other core(s): see the explanation below");
      if (lines.length) editor.revealLine(lines[0]);
    }
    var playout = diagnosis.playout;
    if (playout) {
      HS.el("h4", {}, box, "how the environment wins");
      var table = HS.el("table", { class: "playout" }, box);
      var head = HS.el("tr", {}, HS.el("thead", {}, table));
      ["step", "sensors", "region", "actions", "what happens"].forEach(function (h) { HS.el("th", {}, head, h); });
      var body = HS.el("tbody", {}, table);
      playout.steps.forEach(function (step) {
        var row = HS.el("tr", { class: step.stuck ? "stuck" : "" }, body);
        [step.index, step.sensors.join(", ") || "-", step.region || "?", step.actions.join(", ") || "-", step.note].forEach(function (v) { HS.el("td", {}, row, v); });
      });
      HS.el("p", {}, box, playout.summary);
    }
    HS.el("h4", {}, box, "explanation");
    HS.el("pre", { class: "explanation" }, box, result.text);
  }

  // ---------------------------------------------------------------- simulate

  $("run").addEventListener("click", function () {
    var path = $("scenario").value;
    if (!path) return;
    // the scenario open in the editor runs as it stands there, saved or not
    if (app.kind === "scenario" && app.path === path) simulate({ path: path, text: editor.value() });
    else simulate({ path: path });
  });
  $("make-add").addEventListener("click", function () { addEventRow(); });
  $("make-add-hidden").addEventListener("click", function () { addHiddenRow(); });
  $("make-run").addEventListener("click", function () {
    var made = madeScenario();
    if (made) simulate(made);
  });

  function makeForm() {
    var map = app.check && app.check.map, start = $("make-start");
    if (!map) return;
    var chosen = start.value;
    clear(start);
    map.regions.forEach(function (r) { HS.el("option", { value: r.name }, start, r.name); });
    if (chosen) start.value = chosen;
  }

  function addEventRow() {
    var sensors = (app.check && app.check.names && app.check.names.sensors) || [];
    var row = HS.el("tr", {}, $("make-events"));
    var sensor = HS.el("select", { class: "ev-sensor" }, HS.el("td", {}, row));
    sensors.forEach(function (s) { HS.el("option", { value: s }, sensor, s); });
    var value = HS.el("select", { class: "ev-value" }, HS.el("td", {}, row));
    HS.el("option", { value: "true" }, value, "true"); HS.el("option", { value: "false" }, value, "false");
    HS.el("input", { class: "ev-at", type: "number", min: 0, step: 0.5, value: 10 }, HS.el("td", {}, row));
    HS.el("input", { class: "ev-for", type: "number", min: 0, step: 0.5, value: 5 }, HS.el("td", {}, row));
    var remove = HS.el("button", { type: "button" }, HS.el("td", {}, row), "remove");
    remove.addEventListener("click", function () { row.remove(); });
  }

  function addHiddenRow() {
    var sensors = (app.check && app.check.names && app.check.names.sensors) || [];
    var row = HS.el("tr", {}, $("make-hidden"));
    HS.el("input", { class: "hid-name", type: "text", value: "room1", size: 8 }, HS.el("td", {}, row));
    var sensor = HS.el("select", { class: "hid-sensor" }, HS.el("td", {}, row));
    sensors.forEach(function (s) { HS.el("option", { value: s }, sensor, s); });
    HS.el("input", { class: "hid-points", type: "text", size: 20, placeholder: "[[6, 3], [8, 3], [8, 5], [6, 5]]" }, HS.el("td", {}, row));
    HS.el("input", { class: "hid-seen", type: "text", size: 8, placeholder: "r2" }, HS.el("td", {}, row));
    HS.el("input", { class: "hid-opens", type: "number", min: 0, step: 0.5, placeholder: "open", "aria-label": "door opens at (s)" }, HS.el("td", {}, row));
    var remove = HS.el("button", { type: "button" }, HS.el("td", {}, row), "remove");
    remove.addEventListener("click", function () { row.remove(); });
  }

  // The value a row of the scenario form holds in one of its fields.
  /**
   * @param {Element} row
   * @param {string} selector
   */
  function fieldValue(row, selector) {
    var node = row.querySelector(selector);
    return node instanceof HTMLInputElement || node instanceof HTMLSelectElement ? node.value : "";
  }

  function madeScenario() {
    if (!app.path || app.kind !== "spec") { status("open a mission to make a scenario for it", true); return null; }
    var name = app.path.split("/").pop();
    var lines = ["# made in Hindsight Studio", "spec: " + JSON.stringify(name), "start: " + JSON.stringify($("make-start").value),
      "duration: " + Number($("make-duration").value || 60)];
    var rows = document.querySelectorAll("#make-events tr");
    if (rows.length) {
      lines.push("events:");
      Array.prototype.forEach.call(rows, function (row) {
        var forValue = Number(fieldValue(row, ".ev-for"));
        lines.push("  - {sensor: " + JSON.stringify(fieldValue(row, ".ev-sensor")) + ", value: " + fieldValue(row, ".ev-value") +
          ", at: " + Number(fieldValue(row, ".ev-at")) + (forValue > 0 ? ", for: " + forValue : "") + "}");
      });
    }
    var hidden = document.querySelectorAll("#make-hidden tr");
    if (hidden.length) {
      lines.push("hidden:");
      Array.prototype.forEach.call(hidden, function (row) {
        var seen = fieldValue(row, ".hid-seen").split(",").map(function (w) { return w.trim(); }).filter(function (w) { return w; });
        // the points go in as the user typed them: the scenario reader checks them (YAML flow syntax)
        lines.push("  - {name: " + JSON.stringify(fieldValue(row, ".hid-name")) + ", sensor: " +
          JSON.stringify(fieldValue(row, ".hid-sensor")) + ", points: " + (fieldValue(row, ".hid-points").replace(/[\n{}]/g, " ") || "[]") +
          (seen.length ? ", seen_from: " + JSON.stringify(seen) : "") +
          (fieldValue(row, ".hid-opens") !== "" ? ", opens_at: " + Number(fieldValue(row, ".hid-opens")) : "") + "}");
      });
    }
    var folder = app.path.indexOf("/") >= 0 ? app.path.slice(0, app.path.lastIndexOf("/") + 1) : "";
    return { path: folder + "studio.scenario.yaml", text: lines.join("\n") + "\n" };
  }

  /** @param {{path: string, text?: string}} body */
  function simulate(body) {
    var note = $("sim-status");
    var unsaved = app.kind === "spec" && editor.value() !== app.saved;
    note.textContent = "running..." + (unsaved ? " (the run uses the saved mission: your unsaved changes are not in it)" : "");
    clear($("replay"));
    $("run").disabled = true;
    $("export").disabled = true; app.exported = null;
    call("POST", "/api/simulate", body).then(function (job) {
      return poll(job, function (view) { note.textContent = view.stage + " " + view.elapsed.toFixed(1) + " s"; });
    }).then(function (view) {
      if (view.status !== "done") { note.textContent = view.status + ": " + (view.error || ""); return; }
      var result = view.result;
      if (result.kind === "error") {
        note.textContent = "the scenario has errors:";
        var box = $("replay");
        result.diagnostics.forEach(function (/** @type {Diagnostic} */ d) { HS.el("pre", { class: "problem " + d.severity }, box, d.rendered); });
        return;
      }
      if (result.kind !== "run") { note.textContent = result.message; return; }
      note.textContent = result.replay.name + ": " + result.replay.duration + " simulated s, ended by " + result.replay.end +
        (unsaved ? " (from the saved mission, not your unsaved changes)" : "");
      result.replay.groups = groupsOf();
      HS.replay = new HS.Replay($("replay"), result.replay);
      app.exported = result.html || null;
      $("export").disabled = !app.exported;
    }).catch(function (error) { note.textContent = error.message; }).then(function () { $("run").disabled = false; });
  }
  HS.simulate = simulate;

  // The run as one HTML file, the bytes `hindsight run --html` writes for it, downloaded by the browser.
  $("export").addEventListener("click", function () {
    if (!app.exported) return;
    var link = HS.el("a", { href: URL.createObjectURL(new Blob([app.exported.text], { type: "text/html" })), download: app.exported.name }, document.body);
    link.click();
    document.body.removeChild(link);
    status("exported " + app.exported.name + " (a replay that plays without a server)");
  });

  // ---------------------------------------------------------------- start

  loadFiles().then(function (data) {
    var first = data.files.spec.filter(function (/** @type {string} */ p) { return p.indexOf("errors/") !== 0; })[0] || data.files.spec[0];
    var wanted = new URLSearchParams(window.location.hash.slice(1)).get("open");
    if (wanted) return open(wanted);
    if (first) return open(first);
  }).catch(function (error) { status(error.message, true); });
})();
