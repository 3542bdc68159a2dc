"""Hindsight's backends: text emitters for GR(1) specs, the solver, the verifier, automaton writers.

`TARGETS` maps each text target's name to its emitter (a pure `gr1.Spec -> str`) and file suffix; the
command line offers exactly these names. Nothing is imported here: `TARGETS` is built (and the text
emitters imported) on first use, so importing the package or one of its modules stays light
(`hindsight synth` reads a .slugsin without loading the SMV or explain writers; docs/solver.md,
"Start-up").
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from hindsight.compiler.gr1 import Spec

Emitter = Callable[["Spec"], str]


def _targets() -> dict[str, tuple[Emitter, str]]:
    from hindsight.backends.explain import emit_explain, emit_explain_json
    from hindsight.backends.gr1_text import emit_gr1
    from hindsight.backends.slugsin import emit_slugsin
    from hindsight.backends.smv import emit_ltl, emit_smv

    return {
        "gr1": (emit_gr1, ".gr1"),
        "slugsin": (emit_slugsin, ".slugsin"),
        "smv": (emit_smv, ".smv"),
        "ltl": (emit_ltl, ".ltl"),
        "explain": (emit_explain, ".explain.txt"),
        "explain-json": (emit_explain_json, ".explain.json"),
    }


def __getattr__(name: str) -> dict[str, tuple[Emitter, str]]:
    """`backends.TARGETS`, built once on first use (PEP 562)."""
    if name == "TARGETS":
        targets = _targets()
        globals()["TARGETS"] = targets
        return targets
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
