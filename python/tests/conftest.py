"""Shared helpers: the command line binary, the source tree and the examples, as CTest passes them."""

import importlib.util
import json
import os
import pathlib
import subprocess
import sys

import pytest

SOURCE = pathlib.Path(os.environ.get("STIGMERGY_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("STIGMERGY_BINARY", str(SOURCE / "build" / "stigmergy"))


def load_example(name):
    """Imports examples/<name>.py as a module (the examples are scripts, not a package)."""
    spec = importlib.util.spec_from_file_location(f"example_{name}", SOURCE / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # so that pickle finds its classes
    spec.loader.exec_module(module)
    return module


def run_cli(*args, cwd=None):
    """Runs `stigmergy ARGS...`; returns (status, stdout, stderr)."""
    p = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=120)
    return p.returncode, p.stdout, p.stderr


def cli_run_dir(tmp_path, *args):
    """`stigmergy run ARGS... --out DIR`: minutes.csv, pucks.csv and run.json of the run."""
    out = tmp_path / "run"
    status, _, err = run_cli("run", *args, "--out", out)
    assert status == 0, err
    return ((out / "minutes.csv").read_text(), (out / "pucks.csv").read_text(),
            json.loads((out / "run.json").read_text()))


@pytest.fixture(scope="session")
def random_walk_example():
    return load_example("random_walk")
