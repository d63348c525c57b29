"""`python -m study --quick` end to end on the real FMU: files, numbers and kinematics."""

import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[2]
FMU = ROOT / "fmu" / "PlanetaryGearbox.fmu"

pytestmark = pytest.mark.skipif(
    not FMU.is_file(), reason=f"{FMU.relative_to(ROOT)} missing: build it with `make fmu`"
)


@pytest.fixture(scope="module")
def quick(quick_study):
    return quick_study


def test_quick_study_exits_cleanly(quick):
    proc, _ = quick
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]


def test_cases_csv_columns_and_finite_values(quick):
    _, out = quick
    df = pd.read_csv(out / "cases.csv")
    assert len(df) == 6 and (df["status"] == "ok").all(), df[["label", "status", "error"]]
    for col in ("case_id", "label", "model", "depth_pct", "width_mm", "through",
                "c1_A_3fm1_plus_fg", "c1_dB_3fm1_plus_fg", "c1_A_fm1_plus_fg", "c1_dB_fm1_plus_fg"):
        assert col in df.columns
    num = [c for c in df.columns if c.startswith(("c1_", "c2_"))]
    assert len(num) == 4 + 2 * 12 * 2
    assert np.isfinite(df[num].to_numpy(dtype=float)).all()
    assert set(df["model"]) == {"flexible", "rigid"}


def test_healthy_rows_have_zero_relative_change(quick):
    _, out = quick
    df = pd.read_csv(out / "cases.csv")
    rel = [c for c in df.columns if c.endswith("_rel")]
    assert len(rel) == 24
    healthy = df[df["label"] == "H"]
    assert len(healthy) == 2
    assert (healthy[rel].to_numpy() == 0.0).all()


def test_shaft_speeds_follow_the_gear_ratio(quick):
    # Kinematics: input at 30 Hz (the paper's), output at f_c2 = 30 * 20/120 * 28/128 Hz.
    _, out = quick
    df = pd.read_csv(out / "cases.csv")
    assert np.allclose(df["input_speed_hz"], 30.0, rtol=1e-3)
    assert np.allclose(df["output_speed_hz"], 30.0 * 20 / 120 * 28 / 128, rtol=1e-2)


def test_figures_are_pngs_referenced_by_the_report(quick):
    _, out = quick
    html = (out / "report.html").read_text()
    pngs = sorted(out.glob("fig_*.png"))
    names = {p.name for p in pngs}
    for needed in ("fig_stage1_spectra.png", "fig_stage2_spectra.png", "fig_rigid_vs_flexible.png",
                   "fig_sideband_vs_crack.png", "fig_indicators_depth_major.png",
                   "fig_indicators_width_major.png"):
        assert needed in names
    for p in pngs:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"src='{p.name}'" in html
    assert "cases.csv" in html


def test_claims_and_timing_are_written(quick):
    _, out = quick
    claims = json.loads((out / "claims.json").read_text())
    assert len(claims) >= 10
    assert all(c["verdict"] in ("holds", "does not hold", "not evaluated") for c in claims)
    timing = json.loads((out / "timing.json").read_text())
    assert timing["cases_ok"] == 6 and timing["cases_per_s_per_core"] > 0
    assert timing["wall_s"] >= timing["sweep_wall_s"] > 0


def test_both_fmpy_drivers_give_the_same_samples(tmp_path):
    import math

    sys.path.insert(0, str(ROOT))
    from study.cases import Case
    from study.runner import ExtractedFmu, FmuPayload, RunSettings, run_fmu

    fmu = ExtractedFmu(FmuPayload(FMU.read_bytes()), tmp_path)
    case = Case(0.5, 5e-3)
    got = {}
    for driver in ("slave", "simulate_fmu"):
        s = RunSettings(fs=10240.0, discard=0.02, analysed=0.03, input_speed=2 * math.pi * 30,
                        load_torque=274.0, driver=driver)
        got[driver] = run_fmu(case, s, fmu)
    for name, x in got["slave"].items():
        y = got["simulate_fmu"][name]
        assert x.shape == y.shape == (round(0.03 * 10240),)
        assert np.max(np.abs(x - y)) <= 1e-6 * max(np.max(np.abs(x)), 1e-12), name


def test_each_worker_process_unpacks_the_fmu_once_and_reuses_it():
    import math
    import os

    sys.path.insert(0, str(ROOT))
    from study import cases as cs
    from study.runner import FmuPayload, RunSettings, run_fmu
    from study.sweep import run_sweep

    s = RunSettings(fs=10240.0, discard=0.01, analysed=0.01, input_speed=2 * math.pi * 30, load_torque=274.0)
    sweep = run_sweep(cs.quick_sweep(), s, run_fmu, FmuPayload(FMU.read_bytes()), n_workers=2, progress=False)
    assert not sweep.failures, sweep.failures
    dirs_of: dict[str, set[str]] = {}
    for r in sweep.results.values():
        dirs_of.setdefault(r["worker"], set()).add(r["fmu_dir"])
    assert len(sweep.results) == 6 and len(dirs_of) == 2
    assert all(len(d) == 1 for d in dirs_of.values()), dirs_of  # one folder per process, every case
    folders = set().union(*dirs_of.values())
    assert len(folders) == 2  # and not shared between processes
    assert not any(os.path.exists(d) for d in folders)  # removed after the sweep
