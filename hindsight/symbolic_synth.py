"""`hindsight synth FILE -o DIR --symbolic` / `--ranks`: write a checked strategy as BDDs, not the automaton.

In: a compiled `gr1.Spec` and the output directory. Out: for a realizable spec, `realizable` on stdout
and DIR/NAME.symbolic.json (the moves, docs/automaton.md "Symbolic strategies") or DIR/NAME.ranks.json
(the fixpoint's iterates, "Rank strategies"), checked first by the independent checker of its kind
(backends/verifier/symbolic.py, ranks.py), written whole or not at all; None for an unrealizable one,
so that the caller's usual path prints the verdict and the explanation. For specs whose explicit
automaton is too large to list (cinderella 14x6: ~383,000 states and ~900 inputs each), and, with
`--ranks`, for those whose moves are too large to build as one BDD (cinderella n7c1_33_by_10).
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
RANKS_SUFFIX = ".ranks.json"


def synthesize_symbolic(
    spec: gr1.Spec,
    out_dir: Path,
    *,
    ranks: bool = False,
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
    from hindsight.backends.solver.rank_strategy import solve_ranks_watched
    from hindsight.backends.solver.supervised import watched
    from hindsight.backends.solver.symbolic_strategy import solve_symbolic_watched
    from hindsight.backends.symbolic_json import SymbolicStrategy, emit_symbolic_json
    from hindsight.backends.synthesis import VerificationError
    from hindsight.backends.verifier.ranks import verify_ranks
    from hindsight.backends.verifier.symbolic import verify_symbolic
    from hindsight.backends.verifier.verify import Verdict

    solve, check = (solve_ranks_watched, verify_ranks) if ranks else (solve_symbolic_watched, verify_symbolic)

    def solve_and_check(watch: Watch) -> tuple[SymbolicStrategy, Verdict] | None:
        """The solve, the extraction and the check, all under the same limits."""
        found, _ = solve(spec, watch, reorder=reorder, static_order=static_order)
        return None if found is None else (found, check(found, spec, attach=watch.attach))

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
        kind = "rank" if ranks else "symbolic"
        raise VerificationError(f"the solver's {kind} strategy fails verification: {verdict.problems[:3]}")
    text = emit_symbolic_json(strategy, GENERATOR)
    with staging(out_dir) as stage:  # written whole or not at all, as the automaton files are
        write_text(stage / f"{spec.name or 'strategy'}{RANKS_SUFFIX if ranks else SUFFIX}", text)
    print("realizable", file=stdout or sys.stdout)
    return REALIZABLE
