"""The independent strategy verifier: `verify(automaton, spec) -> Verdict`, explicit and BDD-free."""

from hindsight.backends.verifier.verify import Problem, Verdict, verify

__all__ = ["Problem", "Verdict", "verify"]
