"""`hindsight synth FILE -o DIR --symbolic`: write a checked symbolic strategy, not the explicit automaton.

In: a compiled `gr1.Spec` and the output directory. Out: for a realizable spec, `realizable` on stdout
and DIR/NAME.symbolic.json (docs/automaton.md, "Symbolic strategies"), checked first by the independent
symbolic checker (backends/verifier/symbolic.py), written whole or not at all; None for an unrealizable
one, so that the caller's usual path prints the verdict and the explanation. For specs whose explicit
automaton is too large to list (cinderella 14x6: ~383,000 states and ~900 inputs each).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from hindsight.common import closing_status, staging, write_text
from hindsight.compiler import gr1

if TYPE_CHECKING:
    from hindsight.backends.solver.limits import Limits, ProgressCallback

REALIZABLE, LIMIT = 0, 4
SUFFIX = ".symbolic.json"


def synthesize_symbolic(
    spec: gr1.Spec,
    out_dir: Path,
    *,
    reorder: bool = True,
    static_order: bool = True,
    limits: Limits | None = None,
    progress: ProgressCallback | None = None,
    stdout: TextIO | None = None,
) -> int | None:
    """Solve; for a realizable spec check and write its symbolic strategy and return the exit code.

    Returns None, having printed and written nothing, when the spec is unrealizable. Past a limit: one
    line on stderr, nothing written, exit code 4 (as `synth_command.synthesize`).
    """
    from hindsight.backends.explain import GENERATOR
    from hindsight.backends.solver.limits import LimitExceeded, Watch
    from hindsight.backends.solver.supervised import watched
    from hindsight.backends.solver.symbolic_strategy import solve_symbolic_watched
    from hindsight.backends.symbolic_json import SymbolicStrategy, emit_symbolic_json
    from hindsight.backends.synthesis import VerificationError
    from hindsight.backends.verifier.symbolic import verify_symbolic
    from hindsight.backends.verifier.verify import Verdict

    def solve_and_check(watch: Watch) -> tuple[SymbolicStrategy, Verdict] | None:
        """The solve, the extraction and the check, all under the same limits."""
        found, _ = solve_symbolic_watched(spec, watch, reorder=reorder, static_order=static_order)
        return None if found is None else (found, verify_symbolic(found, spec, attach=watch.attach))

    try:
        with closing_status(progress):
            checked = watched(limits, progress, solve_and_check)
    except LimitExceeded as stopped:
        print(f"hindsight synth: {stopped}", file=sys.stderr)
        return LIMIT
    if checked is None:
        return None
    strategy, verdict = checked
    if not verdict.ok:
        raise VerificationError(f"the solver's symbolic strategy fails verification: {verdict.problems[:3]}")
    text = emit_symbolic_json(strategy, GENERATOR)
    with staging(out_dir) as stage:  # written whole or not at all, as the automaton files are
        write_text(stage / f"{spec.name or 'strategy'}{SUFFIX}", text)
    print("realizable", file=stdout or sys.stdout)
    return REALIZABLE
