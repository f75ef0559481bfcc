"""Fresh virtual environments for the tests that run ifd as a user would (the wheel, the README's commands).

A new venv without pip sees the test runner's site-packages through a ``.pth`` file (a path line; it does not
run the editable finder of the runner's own ``ifd``), so the dependencies need no download while ``ifd`` itself
comes from what the test installs into the new environment.
"""
from __future__ import annotations

import subprocess
import sys
import sysconfig
from pathlib import Path


def run(cmd, cwd, env, timeout=600) -> subprocess.CompletedProcess:
    return subprocess.run([str(c) for c in cmd], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


def venv_with_runner_packages(venv: Path, cwd: Path, env: dict) -> Path:
    """Create ``venv`` (no pip) that imports the runner's third-party packages; returns its python."""
    r = run([sys.executable, "-m", "venv", "--without-pip", venv], cwd, env)
    assert r.returncode == 0, r.stderr
    py = venv / "bin" / "python"
    purelib = Path(run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], cwd, env).stdout.strip())
    runner = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    (purelib / "_ifd_test_runner_site.pth").write_text("".join(f"{p}\n" for p in sorted(runner)))
    return py


def pip_install(py: Path, cwd: Path, env: dict, *args) -> None:
    """``pip install --no-deps`` into the environment of ``py`` with the runner's pip."""
    r = run([sys.executable, "-m", "pip", "--python", py, "install", "--no-deps", "--quiet", *args], cwd, env)
    assert r.returncode == 0, r.stderr
