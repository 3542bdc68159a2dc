"""Hindsight's runtime: executing synthesized automata step by step (and, later, in a pymunk world)."""
