"""Shared fixtures: the third-party benchmark maps beside the checkout.

The benchmarks live in ``../shared/benchmarks`` (next to the repository, never copied
into it); tests that need them skip with a clear reason when they are absent.
"""

from __future__ import annotations

from pathlib import Path

import pytest

BENCHMARKS = Path(__file__).resolve().parents[1].parent / "shared" / "benchmarks"


@pytest.fixture(scope="session")
def benchmarks_dir() -> Path:
    """``../shared/benchmarks`` beside the checkout (skip when it is not there)."""
    if not BENCHMARKS.is_dir():
        pytest.skip("../shared/benchmarks not found beside the checkout")
    return BENCHMARKS
