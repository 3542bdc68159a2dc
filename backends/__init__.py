"""Hindsight's backends: text emitters for GR(1) specs, the solver, the verifier, automaton writers."""
