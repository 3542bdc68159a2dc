"""The results table: rows in, parquet files out, written as runs finish, read back to resume.

While a campaign runs, finished rows go into `DIR/parts/part-NNNNNN.parquet`, each file written under a
temporary name and renamed, so a campaign stopped at any moment leaves only whole files. At the end
`DIR/results.parquet` holds every row, sorted by scenario (in campaign order) and run, and the parts
are removed. Resuming reads both (a row of a run found twice, as after a stop between the two steps,
counts once). The columns whose name starts with `wall_` are measured, not simulated: leaving them
out, a campaign's table is the same bytes on any cluster (`deterministic_bytes`).
"""

from __future__ import annotations

import io
import os
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import pyarrow as pa  # type: ignore[import-untyped]
import pyarrow.parquet as pq  # type: ignore[import-untyped]

Row = dict[str, Any]
RESULTS = "results.parquet"
PARTS = "parts"

GOAL = pa.struct(
    [
        pa.field("goal", pa.string()),
        pa.field("met", pa.int32()),
        pa.field("vacuous", pa.int32()),
        pa.field("first_s", pa.float64()),
    ]
)
SCHEMA = pa.schema(
    [
        pa.field("scenario", pa.string(), nullable=False),
        pa.field("run", pa.int64(), nullable=False),
        pa.field("seed", pa.int64()),
        pa.field("start", pa.string()),
        pa.field("speed", pa.float64()),
        pa.field("noise", pa.float64()),
        pa.field("duration", pa.float64()),
        pa.field("pulses", pa.string()),  # JSON: [[sensor, at, for], ...]
        pa.field("hidden", pa.string()),  # JSON: [[region, seen_from or null, opens_at or null], ...]
        pa.field("end", pa.string()),
        pa.field("ok", pa.bool_()),
        pa.field("error", pa.string()),
        pa.field("violations", pa.int32()),
        pa.field("stuck", pa.bool_()),
        pa.field("resyntheses", pa.int32()),
        pa.field("refused", pa.int32()),
        pa.field("discoveries", pa.int32()),
        pa.field("goals", pa.list_(GOAL)),
        pa.field("wall_time_s", pa.float64()),
        pa.field("wall_resynthesis_s", pa.list_(pa.float64())),
    ]
)
WALL = tuple(name for name in SCHEMA.names if name.startswith("wall_"))


def to_table(rows: Sequence[Row]) -> pa.Table:
    return pa.Table.from_pylist(list(rows), schema=SCHEMA)


def _write(table: pa.Table, path: Path) -> None:
    """Write a parquet file whole: under a temporary name in the same folder, then renamed."""
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    pq.write_table(table, temporary)
    os.replace(temporary, path)


def write_part(directory: Path, rows: Sequence[Row], number: int) -> Path:
    """Write finished rows as part `number`; return its path."""
    folder = directory / PARTS
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"part-{number:06d}.parquet"
    _write(to_table(rows), path)
    return path


def next_part(directory: Path) -> int:
    """Return the number of the next part to write."""
    numbers = [int(p.stem.removeprefix("part-")) for p in (directory / PARTS).glob("part-*.parquet")]
    return max(numbers, default=-1) + 1


def read_done(directory: Path) -> dict[str, Row]:
    """Return every row already written in the folder (results and parts), by run key, each once."""
    paths = [directory / RESULTS] if (directory / RESULTS).is_file() else []
    paths += sorted((directory / PARTS).glob("part-*.parquet"))
    done: dict[str, Row] = {}
    for path in paths:
        for row in pq.read_table(path, schema=SCHEMA).to_pylist():
            done.setdefault(f"{row['scenario']}/{row['run']}", row)
    return done


def write_results(directory: Path, rows: Iterable[Row], order: Sequence[str]) -> pa.Table:
    """Write `results.parquet`, sorted by scenario (in `order`) and run, then remove the parts."""
    rank = {name: k for k, name in enumerate(order)}
    ordered = sorted(
        rows, key=lambda row: (rank.get(row["scenario"], len(rank)), row["scenario"], row["run"])
    )
    table = to_table(ordered)
    _write(table, directory / RESULTS)
    for part in (directory / PARTS).glob("part-*.parquet"):
        part.unlink()
    if (directory / PARTS).is_dir() and not any((directory / PARTS).iterdir()):
        (directory / PARTS).rmdir()
    return table


def deterministic_bytes(table: pa.Table) -> bytes:
    """Return the table without its measured (`wall_`) columns, as parquet bytes (in the campaign's
    schema: a table read back from parquet names its list items `element`, one built here `item`)."""
    buffer = io.BytesIO()
    pq.write_table(table.cast(SCHEMA).drop_columns(list(WALL)), buffer)
    return buffer.getvalue()
