"""Shared fixtures: the repository (for its committed models and golden systems) and the
`anfis` binary the parity tests compare against (ANFIS_BIN; the Rust harness
tests/python.rs sets both)."""

import os
import pathlib
import shutil

import pytest

REPO = pathlib.Path(os.environ.get("ANFIS_REPO", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture
def repo():
    return REPO


@pytest.fixture
def cli():
    exe = os.environ.get("ANFIS_BIN") or shutil.which("anfis")
    if not exe:
        pytest.fail("the anfis binary is needed for the parity tests: set ANFIS_BIN")
    return exe


@pytest.fixture
def sinc():
    """A smooth two-input surface on a seeded sample (the CLI tests' kind of data)."""
    import numpy as np

    rng = np.random.default_rng(7)
    x = np.column_stack([rng.uniform(-1, 1, 600), rng.uniform(-2, 2, 600)])
    y = np.sin(3 * x[:, 0]) * x[:, 1] + 0.3 * x[:, 0] ** 2
    return x, y
