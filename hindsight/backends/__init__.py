"""Hindsight's backends: text emitters for GR(1) specs, the solver, the verifier, automaton writers.

`TARGETS` maps each text target's name to its emitter (a pure `gr1.Spec -> str`) and file suffix;
`REPORTS` does the same for the explanation reports, whose emitters (also pure) take the vacuous goals
the analysis found as well (`backends/vacuity.py`, which solves games within limits). The command
line offers exactly these names. Nothing is imported here: the tables are built (and the emitters
imported) on first use, so importing the package or one of its modules stays light (`hindsight
synth` reads a .slugsin without loading the SMV or explain writers).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from hindsight.backends.vacuity import VacuousGoal
    from hindsight.compiler.gr1 import Spec

Emitter = Callable[["Spec"], str]
ReportEmitter = Callable[["Spec", Sequence["VacuousGoal"]], str]
TARGETS: dict[str, tuple[Emitter, str]]  # an annotation only: the tables come from __getattr__
REPORTS: dict[str, tuple[ReportEmitter, str]]


def _targets() -> dict[str, tuple[Emitter, str]]:
    from hindsight.backends.gr1_text import emit_gr1
    from hindsight.backends.slugsin import emit_slugsin
    from hindsight.backends.smv import emit_ltl, emit_smv

    return {
        "gr1": (emit_gr1, ".gr1"),
        "slugsin": (emit_slugsin, ".slugsin"),
        "smv": (emit_smv, ".smv"),
        "ltl": (emit_ltl, ".ltl"),
    }


def _reports() -> dict[str, tuple[ReportEmitter, str]]:
    from hindsight.backends.explain import emit_explain, emit_explain_json

    return {
        "explain": (emit_explain, ".explain.txt"),
        "explain-json": (emit_explain_json, ".explain.json"),
    }


def __getattr__(name: str) -> Any:
    """`backends.TARGETS` and `backends.REPORTS`, each built once on first use (PEP 562)."""
    build = {"TARGETS": _targets, "REPORTS": _reports}.get(name)
    if build is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    table = build()
    globals()[name] = table
    return table
