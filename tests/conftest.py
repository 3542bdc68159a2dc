"""Shared pytest configuration: tests marked `fuzz` run only when HINDSIGHT_FUZZ=1 (`make fuzz`)."""

from __future__ import annotations

import os

import pytest


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Skip the long fuzzing runs unless they were asked for."""
    if os.environ.get("HINDSIGHT_FUZZ") == "1":
        return
    skip = pytest.mark.skip(reason="long fuzzing run: set HINDSIGHT_FUZZ=1 (make fuzz)")
    for item in items:
        if "fuzz" in item.keywords:
            item.add_marker(skip)
