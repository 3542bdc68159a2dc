// @ts-check
// Hindsight Studio: a code editor over a textarea. A highlighted copy of the text lies under a
// transparent textarea (same font, same scroll): YAML header keys, keywords, region, sensor, action
// and group names, comments; diagnostics underlined (hover for the message and hint); whole lines
// marked (the unrealizable core, the sentences a map click selects); completion of names.
"use strict";

/** @type {HSNamespace} */
var HS = window.HS || (window.HS = /** @type {HSNamespace} */ ({}));  // filled by the scripts in turn

/**
 * @constructor
 * @param {HTMLElement} container
 * @param {EditorHooks} [hooks]
 */
function Editor(container, hooks) {
  this.hooks = hooks || {};
  /** @type {EditorNames} */
  this.names = { regions: [], groups: [], sensors: [], actions: [] };
  /** @type {string[]} */
  this.keywords = [];
  /** @type {Diagnostic[]} */
  this.diagnostics = [];
  /** @type {Record<string, number[]>} */
  this.lineMarks = {};  // a class: the (1-based) lines it marks
  /** @type {number | null} */
  this.charWidth = null;
  var box = HS.el("div", { class: "editor" }, container);
  this.gutter = HS.el("div", { class: "gutter-lines" }, HS.el("div", { class: "gutter", "aria-hidden": "true" }, box));
  var body = HS.el("div", { class: "editor-body" }, box);
  this.layer = HS.el("div", { class: "highlight", "aria-hidden": "true" }, body);
  this.area = HS.el("textarea", { class: "source", spellcheck: "false", autocapitalize: "off",
    autocomplete: "off", wrap: "off", "aria-label": "mission text" }, body);
  this.container = container;  // holds the tooltip and the completion list
  this.tip = HS.el("div", { class: "tip", role: "tooltip" }, container);
  this.popup = HS.el("ul", { class: "completion", role: "listbox" }, container);
  /** @type {[string, string][]} */
  this.popupItems = [];  // [name, kind]
  this.choice = 0;
  var self = this;
  this.area.addEventListener("input", function () { self.render(); self.complete(); if (self.hooks.change) self.hooks.change(); });
  this.area.addEventListener("scroll", function () { self.syncScroll(); });
  this.area.addEventListener("keydown", function (event) { self.key(event); });
  ["click", "keyup"].forEach(function (name) {
    self.area.addEventListener(name, function (event) {
      if (name === "keyup" && event instanceof KeyboardEvent && ["ArrowUp", "ArrowDown", "ArrowLeft", "ArrowRight", "Home", "End", "PageUp", "PageDown"].indexOf(event.key) < 0) return;
      if (self.hooks.caret) self.hooks.caret(self.area.selectionStart);
    });
  });
  this.area.addEventListener("mousemove", function (event) { self.hover(event); });
  this.area.addEventListener("mouseleave", function () { self.tip.classList.remove("shown"); });
  this.area.addEventListener("blur", function () { window.setTimeout(function () { self.closePopup(); }, 150); });
}
HS.Editor = Editor;

Editor.prototype.value = function () { return this.area.value; };

/** @param {string} text */
Editor.prototype.setValue = function (text) {
  this.area.value = text;
  this.diagnostics = [];
  this.lineMarks = {};
  this.area.scrollTop = 0;
  this.render();
};

/** @param {Diagnostic[] | null | undefined} items */
Editor.prototype.setDiagnostics = function (items) { this.diagnostics = items || []; this.render(); };

// Mark lines (1-based numbers) with a class: marks are {className: [line, ...]}.
/**
 * @param {string} className
 * @param {number[]} [lines]
 */
Editor.prototype.markLines = function (className, lines) { this.lineMarks[className] = lines || []; this.render(); };

Editor.prototype.metrics = function () {
  var style = window.getComputedStyle(this.area);
  if (!this.charWidth) {
    var probe = HS.el("span", { class: "probe" }, this.layer, "MMMMMMMMMM");
    this.charWidth = probe.getBoundingClientRect().width / 10 || 8;
    this.layer.removeChild(probe);
  }
  return { line: parseFloat(style.lineHeight) || 20, pad: parseFloat(style.paddingLeft) || 8,
    top: parseFloat(style.paddingTop) || 8, char: this.charWidth };
};

/** @param {string} word */
Editor.prototype.classifyWord = function (word) {
  var n = this.names;
  if (n.regions.indexOf(word) >= 0) return "tok-region";
  if (n.groups.indexOf(word) >= 0) return "tok-group";
  if (n.sensors.indexOf(word) >= 0) return "tok-sensor";
  if (n.actions.indexOf(word) >= 0) return "tok-action";
  if (this.keywords.indexOf(word.toLowerCase()) >= 0) return "tok-keyword";
  return null;
};

// Per-character classes of the text: tokens, then diagnostics over them.
/** @param {string} text */
Editor.prototype.classes = function (text) {
  /** @type {(string | null | undefined)[]} */
  var classes = new Array(text.length), inHeader = /^\s*---\s*$/m.test(text), lineStart = 0, self = this;
  var lines = text.split("\n");
  lines.forEach(function (line) {
    var header = inHeader;
    if (/^---\s*$/.test(line)) { inHeader = false; for (var s = 0; s < line.length; s++) classes[lineStart + s] = "tok-separator"; lineStart += line.length + 1; return; }
    var hash = line.indexOf("#");
    var code = hash >= 0 ? line.slice(0, hash) : line;
    if (hash >= 0) for (var c = hash; c < line.length; c++) classes[lineStart + c] = "tok-comment";
    var key = null;
    if (header) {
      key = /^(\s*)([A-Za-z_][\w-]*)\s*:/.exec(code);
      if (key) for (var k = key[1].length; k < key[1].length + key[2].length; k++) classes[lineStart + k] = "tok-key";
    }
    var word = /[A-Za-z_]\w*/g, match;
    while ((match = word.exec(code))) {
      if (header && key && match.index < key[0].length) continue;
      var kind = header ? (self.classifyWord(match[0]) === "tok-keyword" ? null : self.classifyWord(match[0])) : self.classifyWord(match[0]);
      if (kind) for (var w = 0; w < match[0].length; w++) classes[lineStart + match.index + w] = kind;
    }
    lineStart += line.length + 1;
  });
  return classes;
};

Editor.prototype.render = function () {
  var text = this.area.value, classes = this.classes(text);
  /** @type {Record<number, string[]>} */
  var marks = {};  // a line: the classes that mark it
  /** @type {(number | undefined)[]} */
  var under = new Array(text.length + 1);  // a character: the diagnostic under it
  this.diagnostics.forEach(function (d, index) {
    if (d.start === null || d.start === undefined) return;
    var end = Math.max(d.end, d.start + 1);
    for (var i = d.start; i < end && i <= text.length; i++) if (under[i] === undefined || d.severity === "error") under[i] = index;
  });
  var lineMarks = this.lineMarks;
  Object.keys(lineMarks).forEach(function (name) {
    lineMarks[name].forEach(function (line) { (marks[line] = marks[line] || []).push(name); });
  });
  var layer = this.layer, gutter = this.gutter, self = this;
  while (layer.firstChild) layer.removeChild(layer.firstChild);
  while (gutter.firstChild) gutter.removeChild(gutter.firstChild);
  var offset = 0;
  text.split("\n").forEach(function (line, k) {
    var number = k + 1;
    var row = HS.el("div", { class: "line" + (marks[number] ? " " + marks[number].join(" ") : "") }, layer);
    HS.el("div", { class: "gutter-line" + (marks[number] ? " " + marks[number].join(" ") : "") }, gutter, number);
    var i = 0;
    while (i < line.length) {
      var j = i, cls = classes[offset + i], diag = under[offset + i];
      while (j < line.length && classes[offset + j] === cls && under[offset + j] === diag) j++;
      var span = HS.el("span", {}, row, line.slice(i, j));
      var names = [];
      if (cls) names.push(cls);
      if (diag !== undefined) { names.push(self.diagnostics[diag].severity === "error" ? "err" : "warn"); span.dataset.diagnostic = String(diag); }
      span.className = names.join(" ");
      i = j;
    }
    var atEnd = under[offset + line.length];
    if (atEnd !== undefined) {
      var mark = HS.el("span", { class: self.diagnostics[atEnd].severity === "error" ? "err" : "warn" }, row, " ");
      mark.dataset.diagnostic = String(atEnd);
    } else if (!line.length) {
      row.appendChild(document.createTextNode(" "));
    }
    offset += line.length + 1;
  });
  this.syncScroll();
};

Editor.prototype.syncScroll = function () {
  this.layer.style.transform = "translate(" + (-this.area.scrollLeft) + "px," + (-this.area.scrollTop) + "px)";
  this.gutter.style.transform = "translateY(" + (-this.area.scrollTop) + "px)";
};

/**
 * @param {number} clientX
 * @param {number} clientY
 */
Editor.prototype.offsetAt = function (clientX, clientY) {
  var box = this.area.getBoundingClientRect(), m = this.metrics();
  var line = Math.floor((clientY - box.top - m.top + this.area.scrollTop) / m.line);
  var col = Math.floor((clientX - box.left - m.pad + this.area.scrollLeft) / m.char);
  var lines = this.area.value.split("\n");
  if (line < 0 || line >= lines.length || col < 0) return -1;
  var offset = 0;
  for (var k = 0; k < line; k++) offset += lines[k].length + 1;
  return offset + Math.min(col, lines[line].length);
};

/** @param {MouseEvent} event */
Editor.prototype.hover = function (event) {
  var offset = this.offsetAt(event.clientX, event.clientY);
  var found = this.diagnostics.filter(function (d) {
    return d.start !== null && d.start !== undefined && offset >= d.start && offset < Math.max(d.end, d.start + 1);
  })[0];
  var tip = this.tip;
  if (!found) { tip.classList.remove("shown"); return; }
  while (tip.firstChild) tip.removeChild(tip.firstChild);
  HS.el("div", { class: "tip-message " + found.severity }, tip, found.severity + ": " + found.message + " [" + found.code + "]");
  if (found.hint) HS.el("div", { class: "tip-hint" }, tip, "hint: " + found.hint);
  var host = this.container.getBoundingClientRect();
  tip.style.left = (event.clientX - host.left + 12) + "px";
  tip.style.top = (event.clientY - host.top + 16) + "px";
  tip.classList.add("shown");
};

// Put the caret at an offset and scroll it into view.
/**
 * @param {number} start
 * @param {number} [end]
 */
Editor.prototype.reveal = function (start, end) {
  this.area.focus();
  this.area.setSelectionRange(start, end === undefined ? start : end);
  var m = this.metrics(), line = this.area.value.slice(0, start).split("\n").length - 1;
  var top = line * m.line;
  if (top < this.area.scrollTop || top > this.area.scrollTop + this.area.clientHeight - 2 * m.line) {
    this.area.scrollTop = Math.max(0, top - this.area.clientHeight / 3);
  }
  if (this.hooks.caret) this.hooks.caret(start);
};

/** @param {number} line */
Editor.prototype.revealLine = function (line) {
  var lines = this.area.value.split("\n"), offset = 0;
  for (var k = 0; k < line - 1 && k < lines.length; k++) offset += lines[k].length + 1;
  this.reveal(offset);
};

// ------------------------------------------------------------------ completion

/**
 * @param {string} prefix
 * @returns {[string, string][]}
 */
Editor.prototype.candidates = function (prefix) {
  var n = this.names;
  /** @type {Record<string, boolean>} */
  var seen = {};
  /** @type {[string, string][]} */
  var out = [];
  /** @type {[string, string[]][]} */
  var kinds = [["region", n.regions], ["group", n.groups], ["sensor", n.sensors], ["action", n.actions], ["keyword", this.keywords]];
  kinds.forEach(function (pair) {
    pair[1].forEach(function (name) {
      if (!seen[name] && name.toLowerCase().indexOf(prefix.toLowerCase()) === 0 && name !== prefix) {
        seen[name] = true; out.push([name, pair[0]]);
      }
    });
  });
  return out.slice(0, 10);
};

Editor.prototype.wordBefore = function () {
  var caret = this.area.selectionStart, text = this.area.value;
  var match = /[A-Za-z_]\w*$/.exec(text.slice(0, caret));
  return match ? { word: match[0], start: caret - match[0].length, end: caret } : null;
};

Editor.prototype.complete = function () {
  var found = this.wordBefore();
  if (!found || this.area.selectionStart !== this.area.selectionEnd) { this.closePopup(); return; }
  var items = this.candidates(found.word);
  if (!items.length) { this.closePopup(); return; }
  var popup = this.popup, self = this;
  while (popup.firstChild) popup.removeChild(popup.firstChild);
  this.popupItems = items;
  this.choice = 0;
  items.forEach(function (item, k) {
    var li = HS.el("li", { class: "option" + (k === 0 ? " chosen" : ""), role: "option" }, popup);
    HS.el("span", { class: "name" }, li, item[0]);
    HS.el("span", { class: "kind" }, li, item[1]);
    li.addEventListener("mousedown", function (event) { event.preventDefault(); self.choice = k; self.accept(); });
  });
  var m = this.metrics(), text = this.area.value.slice(0, found.start).split("\n");
  var line = text.length - 1, col = text[text.length - 1].length;
  var area = this.area.getBoundingClientRect(), host = this.container.getBoundingClientRect();
  popup.style.left = (area.left - host.left + m.pad + col * m.char - this.area.scrollLeft) + "px";
  popup.style.top = (area.top - host.top + m.top + (line + 1) * m.line - this.area.scrollTop + 2) + "px";
  popup.classList.add("shown");
};

Editor.prototype.closePopup = function () { this.popup.classList.remove("shown"); this.popupItems = []; };

Editor.prototype.accept = function () {
  var found = this.wordBefore(), item = this.popupItems[this.choice];
  if (!found || !item) { this.closePopup(); return; }
  this.area.setRangeText(item[0], found.start, found.end, "end");
  this.closePopup();
  this.render();
  if (this.hooks.change) this.hooks.change();
};

/** @param {KeyboardEvent} event */
Editor.prototype.key = function (event) {
  var open = this.popup.classList.contains("shown") && this.popupItems.length;
  if (open && (event.key === "ArrowDown" || event.key === "ArrowUp")) {
    event.preventDefault();
    this.choice = (this.choice + (event.key === "ArrowDown" ? 1 : this.popupItems.length - 1)) % this.popupItems.length;
    var choice = this.choice;
    Array.prototype.forEach.call(this.popup.children, function (/** @type {Element} */ li, /** @type {number} */ k) { li.classList.toggle("chosen", k === choice); });
  } else if (open && (event.key === "Enter" || event.key === "Tab")) {
    event.preventDefault();
    this.accept();
  } else if (open && event.key === "Escape") {
    this.closePopup();
  } else if (event.key === "Tab") {
    event.preventDefault();
    this.area.setRangeText("  ", this.area.selectionStart, this.area.selectionEnd, "end");
    this.render();
  } else if ((event.ctrlKey || event.metaKey) && event.key === "s") {
    event.preventDefault();
    if (this.hooks.save) this.hooks.save();
  }
};
