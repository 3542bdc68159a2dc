"""`hindsight lsp` driven by the editors' own clients over stdio: the VS Code extension's client
(editors/vscode/client.js, under Node.js), Neovim's built-in client (headless) and Emacs's eglot
(batch, with editors/emacs/hindsight.el). Each skips, with the reason, when its program is not
installed.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from pygls.uris import from_fs_path

ROOT = Path(__file__).resolve().parent.parent
SPECS = ROOT / "specs"
SERVER = [sys.executable, "-m", "hindsight", "lsp"]
REGIONS = ["porch", "deck", "living", "kitchen", "bedroom", "hallway"]  # maps/firefighting.map.yaml


def uri(path: Path) -> str:
    found = from_fs_path(str(path))
    assert isinstance(found, str)
    return found


def mission(tmp_path: Path) -> tuple[Path, str, int]:
    """A copy of firefighting.spec with its map; returns the path, the text and the line of 'Visit deck'."""
    shutil.copytree(SPECS / "maps", tmp_path / "maps")
    path = tmp_path / "mission.spec"
    text = (SPECS / "firefighting.spec").read_text(encoding="utf-8")
    path.write_text(text, encoding="utf-8")
    return path, text, text.split("\n").index("Visit deck")


def polygon_line(found: dict[str, object], map_path: Path) -> str:
    assert found["uri"] == uri(map_path)
    where = found["range"]
    assert isinstance(where, dict)
    line: int = where["start"]["line"]
    return map_path.read_text(encoding="utf-8").split("\n")[line]


@pytest.mark.skipif(shutil.which("node") is None, reason="Node.js (node) is not installed")
def test_the_vscode_extensions_client(tmp_path: Path) -> None:
    path, text, line = mission(tmp_path)
    kitchen = text.split("\n").index("Go to kitchen")
    job = {
        "command": SERVER,
        "cwd": str(ROOT),
        "rootUri": uri(tmp_path),
        "uri": uri(path),
        "text": text,
        "change": {  # 'Visit deck' -> 'Visit dek'
            "range": {"start": {"line": line, "character": 6}, "end": {"line": line, "character": 10}},
            "text": "dek",
        },
        "completionAt": {"line": kitchen, "character": 6},
        "definitionAt": {"line": kitchen, "character": 8},
    }
    (tmp_path / "job.json").write_text(json.dumps(job), encoding="utf-8")
    smoke = ROOT / "editors" / "vscode" / "test" / "smoke.js"
    done = subprocess.run(
        ["node", str(smoke), str(tmp_path / "job.json")], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert result["capabilities"]["completionProvider"] is not None
    assert [d for d in result["opened"] if d["severity"] == 1] == []
    [diagnostic] = result["changed"]
    assert diagnostic["code"] == "unknown-name"
    assert diagnostic["range"] == {
        "start": {"line": line, "character": 6},
        "end": {"line": line, "character": 9},
    }
    values = [item["label"] for item in result["completion"] if item["kind"] == 12]  # Value: a region
    assert values == REGIONS
    assert (
        polygon_line(result["definition"], tmp_path / "maps" / "firefighting.map.yaml") == "  - name: kitchen"
    )
    [action] = result["actions"]
    assert action["title"] == "Change 'dek' to 'deck'"
    assert action["edit"]["changes"][uri(path)] == [{"range": diagnostic["range"], "newText": "deck"}]


NEOVIM = """
local out = {}
vim.cmd("edit " .. vim.fn.fnameescape(arg_path))
local buf = vim.api.nvim_get_current_buf()
local id = vim.lsp.start_client({ name = "hindsight", cmd = arg_cmd, root_dir = vim.fn.getcwd() })
vim.lsp.buf_attach_client(buf, id)
vim.api.nvim_buf_set_text(buf, arg_line, 6, arg_line, 10, { "dek" })
vim.wait(60000, function() return #vim.diagnostic.get(buf) > 0 end, 50)
for _, d in ipairs(vim.diagnostic.get(buf)) do
  table.insert(out, { kind = "diagnostic", line = d.lnum, col = d.col, end_col = d.end_col, code = d.code })
end
local client = vim.lsp.get_client_by_id(id)
local function ask(method, line, character)
  local document = { uri = vim.uri_from_bufnr(buf) }
  local params = { textDocument = document, position = { line = line, character = character } }
  local answer = client.request_sync(method, params, 60000, buf)
  return answer and answer.result
end
local completion = ask("textDocument/completion", arg_kitchen, 6)
for _, item in ipairs(completion.items or completion) do
  if item.kind == 12 then table.insert(out, { kind = "region", label = item.label }) end
end
local found = ask("textDocument/definition", arg_kitchen, 8)
table.insert(out, { kind = "definition", uri = found.uri, line = found.range.start.line })
vim.fn.writefile({ vim.fn.json_encode(out) }, arg_out)
client.stop()
vim.cmd("qa!")
"""


@pytest.mark.skipif(shutil.which("nvim") is None, reason="Neovim (nvim) is not installed")
def test_neovims_client(tmp_path: Path) -> None:
    path, text, line = mission(tmp_path)
    kitchen = text.split("\n").index("Go to kitchen")
    command = "{" + ", ".join(json.dumps(word) for word in SERVER) + "}"  # a Lua list of strings
    settings = (
        f"arg_path = {json.dumps(str(path))}\narg_cmd = {command}\narg_line = {line}\n"
        f"arg_kitchen = {kitchen}\narg_out = {json.dumps(str(tmp_path / 'out.json'))}\n"
    )
    (tmp_path / "init.lua").write_text(settings + NEOVIM, encoding="utf-8")
    done = subprocess.run(
        ["nvim", "--headless", "--clean", "-u", str(tmp_path / "init.lua")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert done.returncode == 0, done.stderr
    found = json.loads((tmp_path / "out.json").read_text(encoding="utf-8"))
    [diagnostic] = [f for f in found if f["kind"] == "diagnostic"]
    assert (diagnostic["line"], diagnostic["col"], diagnostic["end_col"]) == (line, 6, 9)
    assert diagnostic["code"] == "unknown-name"
    assert [f["label"] for f in found if f["kind"] == "region"] == REGIONS
    [definition] = [f for f in found if f["kind"] == "definition"]
    map_path = tmp_path / "maps" / "firefighting.map.yaml"
    assert definition["uri"] == uri(map_path)
    assert map_path.read_text(encoding="utf-8").split("\n")[definition["line"]] == "  - name: kitchen"


EMACS = r"""
(load (expand-file-name "editors/emacs/hindsight.el" hindsight-root))
(find-file hindsight-mission)
(run-hooks 'post-command-hook)  ; eglot-ensure connects after a command, which batch Emacs never runs
(let ((deadline (+ (float-time) 60)))
  (while (and (< (float-time) deadline) (null (flymake-diagnostics)))
    (accept-process-output nil 0.1)))
(let ((found nil))
  (dolist (d (flymake-diagnostics (point-min) (point-max)))
    (push (format "diagnostic %d %d %d"
                  (1- (line-number-at-pos (flymake-diagnostic-beg d)))
                  (save-excursion (goto-char (flymake-diagnostic-beg d)) (current-column))
                  (save-excursion (goto-char (flymake-diagnostic-end d)) (current-column)))
          found))
  (goto-char (point-min))
  (search-forward "Go to kitchen")
  (backward-char 3)
  (dolist (item (xref-backend-definitions 'eglot (xref-backend-identifier-at-point 'eglot)))
    (let ((location (xref-item-location item)))
      (push (format "definition %s %d" (xref-location-group location) (xref-location-line location))
            found)))
  (with-temp-file hindsight-out (insert (mapconcat #'identity (nreverse found) "
"))))
(kill-emacs 0)
"""


def _eglot() -> bool:
    if shutil.which("emacs") is None:
        return False
    found = subprocess.run(
        ["emacs", "--batch", "--eval", '(princ (if (require \'eglot nil t) "yes" "no"))'],
        capture_output=True,
        text=True,
        timeout=60,
    )
    return found.stdout.strip().endswith("yes")


@pytest.mark.skipif(not _eglot(), reason="Emacs with eglot (Emacs 29, or elpa-eglot) is not installed")
def test_emacs_eglot(tmp_path: Path) -> None:
    path, text, line = mission(tmp_path)
    path.write_text(text.replace("Visit deck", "Visit dek"), encoding="utf-8")
    (tmp_path / ".git").mkdir()  # the project eglot finds
    command = " ".join(json.dumps(word) for word in SERVER)
    settings = (
        f"(setq hindsight-root {json.dumps(str(ROOT))} hindsight-mission {json.dumps(str(path))}\n"
        f"      hindsight-out {json.dumps(str(tmp_path / 'out.txt'))})\n"
        f"(setq hindsight-lsp-command (list {command}))\n"
    )
    (tmp_path / "check.el").write_text(settings + EMACS, encoding="utf-8")
    done = subprocess.run(
        ["emacs", "--batch", "-l", str(tmp_path / "check.el")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert done.returncode == 0, done.stderr
    found = (tmp_path / "out.txt").read_text(encoding="utf-8").split("\n")
    map_path = tmp_path / "maps" / "firefighting.map.yaml"
    lines = map_path.read_text(encoding="utf-8").split("\n")
    [definition] = [f.split() for f in found if f.startswith("definition ")]
    assert definition[1] == str(map_path) and lines[int(definition[2]) - 1] == "  - name: kitchen"
    assert [f for f in found if f.startswith("diagnostic ")] == [f"diagnostic {line} 6 9"]


def test_shutdown_and_exit_end_the_server_cleanly() -> None:
    def frame(message: dict[str, object]) -> bytes:
        body = json.dumps({"jsonrpc": "2.0", **message}).encode()
        return b"Content-Length: %d\r\n\r\n" % len(body) + body

    messages: list[dict[str, object]] = [
        {"id": 1, "method": "initialize", "params": {"capabilities": {}}},
        {"method": "initialized", "params": {}},
        {"id": 2, "method": "shutdown"},
        {"method": "exit"},
    ]
    done = subprocess.run(SERVER, input=b"".join(map(frame, messages)), capture_output=True, timeout=120)
    assert (done.returncode, done.stderr) == (0, b"")
    answers = done.stdout.split(b"Content-Length: ")[1:]
    assert len(answers) == 2 and b'"name":"hindsight"' in answers[0].replace(b" ", b"")
