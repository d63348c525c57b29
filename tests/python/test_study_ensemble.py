"""The ensemble (`python -m study --quick --ensemble 8`, what `make study QUICK=1 ENSEMBLE=8`
runs) on the real FMU: one row per draw with its parameters and every claim's verdict and value,
a description per draw, the report's section and figure; a failed draw reported; a rerun
resumed. Short records (0.1 s analysed, 0.02 s for the failure test): these check the machinery,
docs/study.md has the full-length numbers."""

import dataclasses
import json
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[2]
FMU = ROOT / "fmu" / "PlanetaryGearbox.fmu"
sys.path.insert(0, str(ROOT))

from study import ensemble as ens  # noqa: E402
from study.claims import CLAIM_KEYS, FAILS, HOLDS, NOT_EVALUATED  # noqa: E402

needs_fmu = pytest.mark.skipif(not FMU.is_file(), reason=f"{FMU} missing: build it with `make fmu`")
VERDICTS = {HOLDS, FAILS, NOT_EVALUATED}
SEED = 7


@pytest.fixture(scope="module")
def quick_ensemble(tmp_path_factory):
    out = tmp_path_factory.mktemp("ensemble")
    proc = subprocess.run(
        [sys.executable, "-m", "study", "--quick", "--ensemble", "8", "--seed", str(SEED),
         "--analysed", "0.1", "--no-progress", "--fmu", str(FMU), "--out", str(out)],
        cwd=ROOT, capture_output=True, text=True, timeout=600,
    )
    return proc, out


def test_draws_depend_on_the_seed_and_their_index_only():
    assert ens.draw(3, 5) == ens.draw(3, 5)
    assert ens.draw(3, 5) != ens.draw(4, 5) and ens.draw(3, 5) != ens.draw(3, 6)
    first8 = [ens.draw(0, i) for i in range(8)]
    assert first8 == [ens.draw(0, i) for i in range(64)][:8]  # a larger ensemble extends a smaller


def test_draws_cover_the_documented_ranges():
    draws = [ens.draw(0, i) for i in range(400)]
    for r in ens.RANGES:
        v = np.array([d[r.name] for d in draws])
        if r.kind == "choice":
            assert set(v) == set(r.choices), r.name
        else:
            assert v.min() >= r.low and v.max() <= r.high, r.name
            # 400 uniform draws: the extreme 10 % at each end are reached (chance of missing 2e-18)
            lo, hi = (np.log(r.low), np.log(r.high)) if r.kind == "log" else (r.low, r.high)
            x = np.log(v) if r.kind == "log" else v
            assert x.min() < lo + 0.1 * (hi - lo) and x.max() > hi - 0.1 * (hi - lo), r.name


def test_a_drawn_description_holds_the_drawn_values_and_keeps_the_rest():
    if not FMU.is_file():
        pytest.skip("needs the FMU's resources/gearbox.toml")
    import zipfile

    base = zipfile.ZipFile(FMU).read("resources/gearbox.toml").decode()
    p = ens.draw(0, 1)
    doc, old = tomllib.loads(ens.description(base, p)), tomllib.loads(base)
    s1, s2 = doc["stage"]
    assert s2["module"] == pytest.approx(p["stage2_module_mm"] * 1e-3)
    scale = p["stage2_module_mm"] * 1e-3 / old["stage"][1]["module"]
    for k in ens.STAGE2_SCALED_BORES:
        assert s2["bores"][k] == pytest.approx(old["stage"][1]["bores"][k] * scale)
    assert s2["face_width"] == pytest.approx(p["stage2_face_width_mm"] * 1e-3)
    assert s1["bores"]["carrier_radius"] == pytest.approx(p["stage1_carrier_radius_mm"] * 1e-3)
    assert {s["supports"]["planet_bearing"] for s in (s1, s2)} == {p["bearing_stiffness"]}
    assert doc["damping"]["mesh_ratio"] == p["mesh_damping_ratio"]
    # What is not drawn stays: tooth counts, the stage-1 gears, the crack path, the material.
    for k in ("sun_teeth", "planet_teeth", "ring_teeth", "planets", "module", "face_width"):
        assert s1[k] == old["stage"][0][k]
    assert doc["crack"] == old["crack"] and doc["material"] == old["material"]


@needs_fmu
def test_quick_ensemble_of_8_exits_cleanly(quick_ensemble):
    proc, _ = quick_ensemble
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]


@needs_fmu
def test_ensemble_csv_has_one_row_per_draw_with_parameters_verdicts_and_values(quick_ensemble):
    _, out = quick_ensemble
    df = pd.read_csv(out / "ensemble.csv")
    assert len(df) == 8
    assert list(df["draw"]) == [f"draw{i:03d}" for i in range(8)]
    assert (df["seed"] == SEED).all() and (df["status"] == "ok").all() and (df["runs_ok"] == 6).all()
    for i, r in df.iterrows():
        want = ens.draw(SEED, i)
        for name, v in want.items():
            assert r[name] == pytest.approx(v, rel=1e-12), (i, name)
        assert r["load_torque_nm"] == pytest.approx(want["sun_torque_nm"] * 30 / (30 * 20 / 120 * 28 / 128))
    for k in CLAIM_KEYS:
        assert set(df[k]) <= VERDICTS, k
        evaluated = df[k] != NOT_EVALUATED
        assert np.isfinite(df.loc[evaluated, f"{k}_value"]).all(), k
    # The quick cases decide every claim but the 5 mm depth series (it needs H and four 5 mm cracks).
    assert (df["rises_fm1_plus_fg_5mm"] == NOT_EVALUATED).all()
    assert (df["stage1_harmonics"] != NOT_EVALUATED).all()
    # The draws differ in what decides the claims (otherwise the ensemble would measure nothing).
    assert df["stage2_value"].nunique() == 8


@needs_fmu
def test_each_draw_has_its_description_and_the_fmu_ran_it(quick_ensemble):
    _, out = quick_ensemble
    df = pd.read_csv(out / "ensemble.csv")
    for _, r in df.iterrows():
        doc = tomllib.loads((out / "ensemble" / f"{r['draw']}.toml").read_text())
        assert doc["stage"][1]["face_width"] == pytest.approx(r["stage2_face_width_mm"] * 1e-3)
        assert ens.digest((out / "ensemble" / f"{r['draw']}.toml").read_text()) == r["gearbox_digest"]
    # Each draw's runs are stored in a folder of their own (its settings hold its description).
    folders = [p for p in (out / "runs").iterdir() if p.is_dir()]
    assert len(folders) == 9 and all(len(list(f.glob("*.npz"))) == 6 for f in folders)


@needs_fmu
def test_report_has_the_ensemble_section_and_figure(quick_ensemble):
    _, out = quick_ensemble
    html = (out / "report.html").read_text()
    assert "id='ensemble'" in html and "The ensemble" in html
    assert "src='fig_ensemble_claims.png'" in html
    assert (out / "fig_ensemble_claims.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for k in CLAIM_KEYS:
        assert f"<td>{k}</td>" in html
    timing = json.loads((out / "timing.json").read_text())
    assert timing["runs_total"] == 6 * 9 and timing["runs_ok"] == 6 * 9 and timing["ensemble_seed"] == SEED


@needs_fmu
def test_a_failed_draw_is_reported_and_a_rerun_resumes(tmp_path, monkeypatch, capsys):
    """Carrier radii drawn from 20..40 mm: below the planet centres (30 mm) the FMU refuses the
    description, so those draws fail, with the FMU's message; they are listed, never dropped. A
    rerun loads every run that finished and runs only the failed ones again."""
    from study.cli import StudyConfig, run_study

    ranges = tuple(
        dataclasses.replace(r, low=20.0, high=40.0) if r.name == "stage1_carrier_radius_mm" else r
        for r in ens.RANGES
    )
    monkeypatch.setattr(ens, "RANGES", ranges)
    radius = [ens.draw(0, i)["stage1_carrier_radius_mm"] for i in range(4)]
    assert min(radius) < 30 < max(radius)  # both kinds among the 4 draws (seed 0)
    cfg = StudyConfig(fmu=FMU, out=tmp_path, quick=True, analysed=0.02, discard=0.02, ensemble=4,
                      seed=0, workers=2, progress=False, figures=False)
    assert run_study(cfg) == 0
    df = pd.read_csv(tmp_path / "ensemble.csv")
    assert len(df) == 4
    bad = df["stage1_carrier_radius_mm"] < 30
    assert (df.loc[bad, "status"] == "failed").all() and (df.loc[bad, "runs_ok"] == 0).all()
    # One message per draw, naming the field and the draw's file, with the six cases it stopped.
    want = "stage[0].bores.carrier_radius: must exceed the planet centre radius"
    for _, r in df[bad].iterrows():
        assert r["error"].count(want) == 1 and f"ensemble/{r['draw']}.toml" in r["error"], r["error"]
        assert "H flexible" in r["error"] and "10%/5mm rigid" in r["error"]
    assert (df.loc[~bad, "status"] == "ok").all()
    html = (tmp_path / "report.html").read_text()
    assert "Failed draws" in html and all(d in html for d in df.loc[bad, "draw"])
    err = capsys.readouterr().err
    assert all(f"FAILED draw {d}" in err for d in df.loc[bad, "draw"])
    assert run_study(dataclasses.replace(cfg, strict=True)) == 1  # --strict: a failed draw fails
    timing = json.loads((tmp_path / "timing.json").read_text())
    n_ok = 6 * (1 + int((~bad).sum()))
    assert timing["runs_resumed"] == n_ok and timing["runs_failed"] == 6 * int(bad.sum())
    again = pd.read_csv(tmp_path / "ensemble.csv")
    pd.testing.assert_frame_equal(df, again)
