"""The documented install: `cmake --install <build> --component python
--prefix <venv>` into a virtual environment that sees Debian's NumPy."""
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

import objscan


def test_install_into_a_venv(tmp_path):
    if shutil.which("cmake") is None:
        pytest.skip("no cmake on PATH")
    build = pathlib.Path(objscan.__file__).resolve().parent.parent  # <build>/python/objscan*.so
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", str(venv)], check=True)
    subprocess.run(["cmake", "--install", str(build), "--component", "python", "--prefix", str(venv)], check=True,
                   capture_output=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    r = subprocess.run([str(venv / "bin" / "python"), "-c", "import objscan; print(objscan.__file__)"],
                       capture_output=True, text=True, env=env, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert pathlib.Path(r.stdout.strip()).resolve().is_relative_to(venv.resolve())
