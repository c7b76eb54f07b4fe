"""Shared fixtures: the command line binary the answers are compared with."""

import os
import pathlib
import shutil

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli() -> str:
    """The `ballpass` binary: $BALLPASS_BIN, else the workspace's release build, else PATH.
    Missing, the comparison cannot be made: that fails (CI builds it first)."""
    for c in [os.environ.get("BALLPASS_BIN"), ROOT / "target" / "release" / "ballpass"]:
        if c and pathlib.Path(c).is_file():
            return str(c)
    found = shutil.which("ballpass")
    if found:
        return found
    pytest.fail("no ballpass binary: run `cargo build --release` or set BALLPASS_BIN")
