"""study/ is an installable package: its wheel holds every module of the folder and the
`crack-study` command, and the study imports from that wheel alone, outside the checkout."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_the_wheel_holds_every_module_and_runs_outside_the_checkout(tmp_path):
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--wheel-dir", str(tmp_path), str(ROOT / "study")],
        capture_output=True, text=True, timeout=300,
    )
    assert build.returncode == 0, build.stdout[-2000:] + build.stderr[-2000:]
    (wheel,) = tmp_path.glob("planetary_gearbox_study-*.whl")
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        entry_points = next(z.read(n).decode() for n in names if n.endswith("entry_points.txt"))
    modules = {f"study/{p.name}" for p in (ROOT / "study").glob("*.py")}
    assert modules and modules <= names, sorted(modules - names)
    assert "crack-study = study.cli:main" in entry_points
    # From an empty folder, with only the wheel on the path: the package is complete.
    run = subprocess.run(
        [sys.executable, "-c", "import study.cli, study.sweep; print(study.cli.__file__); "
         "study.cli.parse_args(['--quick', '--scheduler', 'tcp://127.0.0.1:1'])"],
        cwd=tmp_path, capture_output=True, text=True, timeout=120,
        env={"PYTHONPATH": str(wheel), "PATH": "/usr/bin:/bin"},
    )
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.strip().startswith(str(wheel))
