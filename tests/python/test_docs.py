"""The README's "Python" example and docs/python.md's walk-through, run as
written: their shell lines (with the built objscan on PATH), then their
Python blocks in order, in a fresh folder."""
import os
import pathlib
import re
import subprocess
import sys

import pytest

from conftest import SOURCE, objscan_binary


def blocks(text, language):
    return re.findall(r"```" + language + r"\n(.*?)```", text, re.S)


def run_as_written(section, tmp_path):
    binary = objscan_binary()
    if binary is None:
        pytest.skip("the objscan CLI is not built (OBJSCAN_BINARY)")
    env = dict(os.environ)
    env["PATH"] = f"{binary.parent}{os.pathsep}{env.get('PATH', '')}"
    env["MPLBACKEND"] = "Agg"
    for sh in blocks(section, "sh"):
        for line in sh.splitlines():
            if line.startswith("objscan "):
                subprocess.run(line, shell=True, check=True, cwd=tmp_path, env=env, capture_output=True)
    script = tmp_path / "example.py"
    script.write_text("\n".join(blocks(section, "python")))
    r = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True,
                       timeout=240)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


def test_readme_python_section(tmp_path):
    readme = (SOURCE / "README.md").read_text()
    section = readme[readme.index("## Python\n"):]
    section = section[:section.index("\n## ", 1)]
    out = run_as_written(section, tmp_path)
    assert "success" in out and "ATE" in out
    assert (tmp_path / "out" / "mesh.ply").exists()


def test_python_walkthrough(tmp_path):
    doc = (SOURCE / "docs" / "python.md").read_text()
    walk = doc[doc.index("## A walk-through"):doc.index("## Errors")]
    # The walk-through's scan: the command its introduction names.
    intro = re.search(r"`(objscan synth [^`]*)`", walk).group(1)
    out = run_as_written(f"```sh\n{intro}\n```\n" + walk, tmp_path)
    assert "ATE" in out and "F-score" in out
    assert (tmp_path / "fused.ply").exists()
