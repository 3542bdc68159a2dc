"""Generate the grid benchmark: a robot on an N x N grid visits k corners while avoiding a moving obstacle.

Out: a `compiler.gr1.Spec`. Cells are binary-encoded (row bits, then column bits, most significant first).
The environment moves the obstacle to a neighbouring cell every step and visits the centre infinitely
often; the robot moves to a neighbouring cell or stays, never shares the obstacle's cell, and visits the
first k corners (clockwise from the robot's start, the top-left corner) infinitely often.
"""

from __future__ import annotations

import math

from hindsight.compiler import gr1
from hindsight.compiler.gr1 import And, Conjunct, Implies, Next, Not, Or, Provenance, Var, Variable

Cell = tuple[int, int]


def grid_spec(n: int, goals: int, initial: gr1.Initial = "robotics") -> gr1.Spec:
    """Return the grid game of side n with `goals` corners (1 to 4) as system goals."""
    assert n >= 2 and 1 <= goals <= 4
    width = max(1, math.ceil(math.log2(n)))
    obstacle, robot = _Position("obstacle", n, width), _Position("robot", n, width)
    centre = (n // 2, n // 2)
    corners = ((0, 0), (0, n - 1), (n - 1, n - 1), (n - 1, 0))[:goals]
    why = Provenance("sentence", note="grid benchmark")
    cells = [(row, col) for row in range(n) for col in range(n)]
    obstacle_moves = tuple(
        Conjunct(Implies(obstacle.at(cell), obstacle.among(_neighbours(cell, n), primed=True)), why)
        for cell in cells
    )
    robot_moves = tuple(
        Conjunct(Implies(robot.at(cell), robot.among((cell, *_neighbours(cell, n)), primed=True)), why)
        for cell in cells
    )
    return gr1.Spec(
        variables=tuple(Variable(name, "sensor") for name in obstacle.bits)
        + tuple(Variable(name, "custom") for name in robot.bits),
        env_init=(Conjunct(obstacle.at(centre), why),),
        env_safety=(Conjunct(obstacle.valid(primed=True), why), *obstacle_moves),
        env_liveness=(Conjunct(obstacle.at(centre), why),),
        sys_init=(Conjunct(robot.at((0, 0)), why),),
        sys_safety=(
            Conjunct(robot.valid(primed=True), why),
            Conjunct(_apart(obstacle, robot), why),
            *robot_moves,
        ),
        sys_liveness=tuple(Conjunct(robot.at(corner), why) for corner in corners),
        initial=initial,
        name=f"grid{n}x{n}_k{goals}",
    )


class _Position:
    """A cell held in binary: `<name>_row<b>` then `<name>_col<b>`, bit 0 most significant."""

    def __init__(self, name: str, n: int, width: int) -> None:
        self.n, self.width = n, width
        self.rows = tuple(f"{name}_row{b}" for b in range(width))
        self.cols = tuple(f"{name}_col{b}" for b in range(width))
        self.bits = self.rows + self.cols

    def at(self, cell: Cell, primed: bool = False) -> gr1.Formula:
        row, col = cell
        return And(_number(self.rows, row, self.width, primed) + _number(self.cols, col, self.width, primed))

    def among(self, cells: tuple[Cell, ...], primed: bool) -> gr1.Formula:
        return gr1.disj(self.at(cell, primed) for cell in cells)

    def valid(self, primed: bool) -> gr1.Formula:
        if self.n == 2**self.width:
            return gr1.TRUE
        return self.among(tuple((row, col) for row in range(self.n) for col in range(self.n)), primed)


def _number(bits: tuple[str, ...], value: int, width: int, primed: bool) -> tuple[gr1.Formula, ...]:
    literals: list[gr1.Formula] = []
    for b, name in enumerate(bits):
        atom: gr1.Formula = Next(Var(name)) if primed else Var(name)
        literals.append(atom if (value >> (width - 1 - b)) & 1 else Not(atom))
    return tuple(literals)


def _neighbours(cell: Cell, n: int) -> tuple[Cell, ...]:
    row, col = cell
    steps = ((row - 1, col), (row, col - 1), (row, col + 1), (row + 1, col))
    return tuple((r, c) for r, c in steps if 0 <= r < n and 0 <= c < n)


def _apart(obstacle: _Position, robot: _Position) -> gr1.Formula:
    """The robot's next cell differs from the obstacle's next cell in some bit."""
    return Or(
        tuple(
            Not(gr1.Iff(Next(Var(mine)), Next(Var(theirs))))
            for mine, theirs in zip(robot.bits, obstacle.bits, strict=True)
        )
    )
