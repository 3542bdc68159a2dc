"""Hindsight's backends: text emitters for GR(1) specs, the solver, the verifier, automaton writers.

`TARGETS` maps each text target's name to its emitter (a pure `gr1.Spec -> str`) and file suffix; the
command line offers exactly these names. Only the text emitters are imported here, so importing the
package stays light (the solver's BDD library loads only when the solver is used).
"""

from collections.abc import Callable

from backends.explain import emit_explain, emit_explain_json
from backends.gr1_text import emit_gr1
from backends.slugsin import emit_slugsin
from backends.smv import emit_ltl, emit_smv
from compiler.gr1 import Spec

TARGETS: dict[str, tuple[Callable[[Spec], str], str]] = {
    "gr1": (emit_gr1, ".gr1"),
    "slugsin": (emit_slugsin, ".slugsin"),
    "smv": (emit_smv, ".smv"),
    "ltl": (emit_ltl, ".ltl"),
    "explain": (emit_explain, ".explain.txt"),
    "explain-json": (emit_explain_json, ".explain.json"),
}
