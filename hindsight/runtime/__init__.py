"""Hindsight's runtime: synthesized automata executed in a pymunk world, re-synthesized as the map grows.

`executor` (the pure discrete step), `motion` (the region-to-region controller), `world` (pymunk),
`scenario` (the `*.scenario.yaml` files), `run` (the loop and its trace), `resynthesizer` (the hook that
rewrites, solves and verifies when a region is discovered) and `picture` (the drawing of a run).
"""
