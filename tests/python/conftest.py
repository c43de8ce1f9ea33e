"""Fixtures of the Python module's tests (docs/python.md): the source tree, the `papercraft`
program to compare with, and a runner for it. CTest sets PAPERCRAFT_SOURCE_DIR, PAPERCRAFT and
PYTHONPATH (the build tree's python/ folder); run by hand, the defaults are the checkout's build/."""

import json
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("PAPERCRAFT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
PROGRAM = pathlib.Path(os.environ.get("PAPERCRAFT", SOURCE / "build" / "bin" / "papercraft"))


@pytest.fixture(scope="session")
def source():
    return SOURCE


@pytest.fixture(scope="session")
def shelf():
    return SOURCE / "tests" / "fab" / "scenes" / "shelf.json"


@pytest.fixture(scope="session")
def run_cli():
    """Runs the program with the arguments; returns the completed process (output captured)."""
    if not PROGRAM.exists():
        pytest.fail(f"no program at {PROGRAM} (build it, or set PAPERCRAFT)")

    def run(*args, expect=0):
        done = subprocess.run([str(PROGRAM), *map(str, args)], capture_output=True, text=True, check=False)
        assert done.returncode == expect, f"papercraft {' '.join(map(str, args))}: {done.returncode}\n{done.stderr}"
        return done

    return run


def read_json(path):
    return json.loads(pathlib.Path(path).read_text())
