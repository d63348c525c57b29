"""The examples print what their user asked for, and warnings, nothing else."""

from __future__ import annotations

import subprocess
import sys

import pytest

from conftest import ROOT

FMUS = [ROOT / "fmu" / f"{m}.fmu" for m in ("DcMotor", "PlanetaryGearbox", "MagneticBrake")]


def test_drivetrain_example_prints_its_three_lines_and_no_libcosim_log(tmp_path):
    missing = [p.name for p in FMUS if not p.is_file()]
    if missing:
        pytest.fail(f"{', '.join(missing)} missing: run `make fmu` first")
    png = tmp_path / "drivetrain.png"
    proc = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "drivetrain.py"), "--duration", "1", "--out", str(png)],
        cwd=tmp_path, capture_output=True, text=True, timeout=300,
    )
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    lines = proc.stdout.splitlines()
    assert [ln.split(" ", 2)[:2] for ln in lines] == [["motor", "speed"], ["motor", "torque"], ["wrote", str(png)]], lines[:20]
    for level in ("[trace]", "[debug]", "[info]"):
        assert level not in proc.stdout + proc.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
