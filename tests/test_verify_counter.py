"""`hindsight verify CS.json SPEC` checks a counter-strategy that `synth --counter-strategy` wrote with
`verify_counter`, as it checks a strategy: ok for the spec it defeats, the problems for one it does not,
exit 2 for a broken file."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.golden_update import run_cli

ROOT = Path(__file__).resolve().parent.parent
UNREALIZABLE = ROOT / "specs" / "firefighting_unrealizable.spec"
REALIZABLE = ROOT / "specs" / "firefighting.spec"


@pytest.fixture(scope="module")
def counter(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("cs") / "cs.json"
    code, stdout, _ = run_cli("synth", str(UNREALIZABLE), "--counter-strategy", str(path))
    assert code == 1 and stdout.startswith("unrealizable")
    assert json.loads(path.read_text())["format"] == "hindsight-counter-strategy"
    return path


def test_the_counter_strategy_of_an_unrealizable_spec_verifies(counter: Path) -> None:
    code, stdout, stderr = run_cli("verify", str(counter), str(UNREALIZABLE))
    assert (code, stderr) == (0, "")
    assert stdout.startswith("ok: counter-strategy, 1 initial states, ")
    assert "the environment wins against every robot for firefighting_unrealizable" in stdout


def test_against_a_realizable_spec_it_has_problems(counter: Path) -> None:
    code, stdout, _ = run_cli("verify", str(counter), str(REALIZABLE))
    assert code == 1
    assert stdout.splitlines()[-1].endswith("the counter-strategy does not defeat firefighting")


def test_a_broken_counter_strategy_is_a_usage_error(counter: Path, tmp_path: Path) -> None:
    data = json.loads(counter.read_text())
    data["semantics"] = "sometimes"
    broken = tmp_path / "broken.json"
    broken.write_text(json.dumps(data))
    code, stdout, stderr = run_cli("verify", str(broken), str(UNREALIZABLE))
    assert (code, stdout) == (2, "")
    assert (
        stderr
        == f"hindsight verify: error: {broken}: not a counter-strategy: unknown semantics 'sometimes'\n"
    )
