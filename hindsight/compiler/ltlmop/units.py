"""From LTLMoP's pixels (origin top-left, y down) to Hindsight's metres (y up): one affine map.

In: a scale in metres per pixel, or a calibration (LTLMoP's 3x3 lab->map matrix from a config, or an
old EXPERIMENT CONFIG's `Calibration:` line), and the pixel extent. Out: a `PixelTransform` whose
`apply` takes a pixel point to metres. Without a calibration, x' = scale * x and y' = scale * (ymax - y):
y is flipped about the lowest pixel row, so the map keeps its look and its coordinates stay >= 0.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

Point = tuple[float, float]

DEFAULT_SCALE = 0.01  # metres per pixel: LTLMoP's editor draws rooms of 100-400 px, so rooms of 1-4 m
DIGITS = 6  # metres are rounded to micrometres, so written maps are byte-stable
MAX_SCALE = 100.0  # metres per pixel accepted from --scale: beyond it a drawing is a continent
MIN_SCALE = 1e-6  # metres per pixel: finer than the micrometres a written map keeps (DIGITS)
MAX_METRES = 1e6  # the map's range, as map files have it (compiler/map_reader.py, MAX_COORDINATE)
MAX_PIXEL = MAX_METRES / MIN_SCALE  # |x|, |y| a .regions file may give: the map's range at MIN_SCALE


def scale_problem(scale: float) -> str | None:
    """Return why a --scale value cannot be used (None when it can): a number in [MIN_SCALE, MAX_SCALE].

    Both bounds hold on import and on export: a map exported at a scale below MIN_SCALE would have
    pixels beyond MAX_PIXEL, and one imported at it would lose its shape to the micrometre rounding.
    """
    if not MIN_SCALE <= scale <= MAX_SCALE:  # also false for nan
        return (
            f"--scale must be a number of metres per pixel from {MIN_SCALE:g} to {MAX_SCALE:g}, not {scale:g}"
        )
    return None


@dataclass(frozen=True, slots=True)
class PixelTransform:
    """x' = a x + b y + c, y' = d x + e y + f, then rounded to DIGITS."""

    a: float
    b: float
    c: float
    d: float
    e: float
    f: float
    description: str

    def apply(self, point: Point) -> Point:
        """Return a pixel point in metres."""
        x, y = point
        return (
            _clean(self.a * x + self.b * y + self.c),
            _clean(self.d * x + self.e * y + self.f),
        )

    @property
    def unit(self) -> float:
        """Return about how many metres one pixel is (for distances such as LTLMoP's 'near' 50 px)."""
        return float((abs(self.a * self.e - self.b * self.d)) ** 0.5)


def _clean(value: float) -> float:
    rounded = round(value, DIGITS)
    return 0.0 if rounded == 0 else rounded


def scaled(scale: float, points: Iterable[Point]) -> PixelTransform:
    """Return the plain transform: `scale` metres per pixel, y flipped about the lowest point."""
    ys = [y for _, y in points]
    ymax = max(ys) if ys else 0.0
    return PixelTransform(
        scale,
        0.0,
        0.0,
        0.0,
        -scale,
        scale * ymax,
        f"{scale:g} m per pixel, y flipped (y' = {scale:g} * ({ymax:g} - y))",
    )


def from_lab_to_map(matrix: tuple[float, ...]) -> PixelTransform | None:
    """Invert LTLMoP's CalibrationMatrix (lab -> map, 3x3 row-major) into map pixels -> lab metres."""
    a, b, c, d, e, f = matrix[:6]
    det = a * e - b * d
    if abs(det) < 1e-12:
        return None
    ia, ib, id_, ie = e / det, -b / det, -d / det, a / det
    ic, if_ = -(ia * c + ib * f), -(id_ * c + ie * f)
    return PixelTransform(ia, ib, ic, id_, ie, if_, "the config's CalibrationMatrix (inverted: map -> lab)")


def from_old_calibration(values: tuple[float, ...]) -> PixelTransform:
    """Read a pre-2012 `Calibration:` line: x scale, x offset, y scale, y offset (pixels -> lab)."""
    xs, xo, ys, yo = values[:4]
    return PixelTransform(xs, 0.0, xo, 0.0, ys, yo, "the EXPERIMENT CONFIG's Calibration line")
