"""Shared helpers: the command-line binary the Python results are held against."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def fullcar_bin():
    """The `fullcar` binary: $FULLCAR_BIN, or the workspace's release build (built if absent)."""
    path = os.environ.get("FULLCAR_BIN")
    if path:
        return pathlib.Path(path)
    binary = ROOT / "target" / "release" / "fullcar"
    if not binary.exists():
        subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "fullcar-cli"], cwd=ROOT, check=True)
    return binary
