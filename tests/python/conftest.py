"""Shared fixtures of the Python module's tests: the committed fixtures, the
built CLI (the module is compared with it) and a small synthetic scan."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("OBJSCAN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
DATA = SOURCE / "tests" / "data"


def objscan_binary():
    path = os.environ.get("OBJSCAN_BINARY")
    return pathlib.Path(path) if path and pathlib.Path(path).exists() else None


def run_cli(*args, check=True):
    """Runs the objscan CLI; returns (exit code, stdout, stderr)."""
    binary = objscan_binary()
    if binary is None:
        pytest.skip("the objscan CLI is not built (OBJSCAN_BINARY)")
    r = subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"objscan {' '.join(map(str, args))}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r.returncode, r.stdout, r.stderr


def cli_error(*args):
    """The message of a failing CLI run (stderr without the "objscan: error: " prefix)."""
    code, _, err = run_cli(*args, check=False)
    assert code != 0
    line = err.strip().splitlines()[-1]
    for prefix in ("objscan: error: ", "objscan: "):
        if line.startswith(prefix):
            return line[len(prefix):]
    return line


def cli_json(*args):
    return json.loads(run_cli(*args)[1])


@pytest.fixture(scope="session")
def synth_scan(tmp_path_factory):
    """A 30-frame synthetic orbit at 320x240 (Redwood zip) with exact ground truth."""
    scan = tmp_path_factory.mktemp("synth") / "scan.zip"
    run_cli("synth", "--frames", 30, "--speed", 0.1, "--width", 320, "--height", 240, "--noise", "carmine", "-o", scan)
    return scan


@pytest.fixture
def io_data():
    return DATA / "io"


@pytest.fixture
def recordings():
    return DATA / "recordings"
