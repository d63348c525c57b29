"""Run-to-failure scenarios (`python -m study scenario FILE.toml`): a crack that grows during one
run on the real FMU, the Parquet files and their metadata, the per-window indicators following
the crack, the block-wise decimation, the scenario file's checks and the resume."""

import math
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
FMU = ROOT / "fmu" / "PlanetaryGearbox.fmu"
sys.path.insert(0, str(ROOT))

from study import scenario as scn  # noqa: E402
from study.runner import decimate_to_fs  # noqa: E402

needs_fmu = pytest.mark.skipif(not FMU.is_file(), reason=f"{FMU} missing: build it with `make fmu`")
LOAD = 274.2857142857143  # N.m: the study's assumed load (10 N.m on the sun x the ratio)


def scenario_text(depth_time, depth_value, width_mm=10.0, duration=1.3, extra=""):
    return f"""{extra}
duration = {duration}
[input_speed_hz]
time = [0.0]
value = [30.0]
[load_torque_nm]
time = [0.0]
value = [{LOAD}]
[crack_depth]
time = {list(depth_time)}
value = {list(depth_value)}
[crack_width_mm]
time = [0.0]
value = [{width_mm}]
"""


@pytest.fixture(scope="module")
def growing(tmp_path_factory):
    """A partial crack across the full 10 mm face width deepening from healthy (0.1 s) to 80 % of
    the maximal depth (1.3 s): six 0.2 s windows, the held crack over the fourth (0.7-0.9 s,
    updates at 0.7, 0.75, 0.8, 0.85 s) averaging 0.45; and the same crack held at 0.45 for the
    whole run, to measure how much a window's indicators move with no crack growth."""
    d = tmp_path_factory.mktemp("scenarios")
    files = {
        "growing": scenario_text([0.1, 1.3], [0.0, 0.8], extra='name = "growing"'),
        "constant": scenario_text([0.0], [0.45], extra='name = "constant"'),
    }
    paths = []
    for name, text in files.items():
        (d / f"{name}.toml").write_text(text)
        paths.append(d / f"{name}.toml")
    out = d / "out"
    done, failed = scn.run_scenarios(paths, FMU, out, n_workers=2, progress=False)
    return SimpleNamespace(done=done, failed=failed, out=out, paths=paths, texts=files)


def read(folder, name):
    import pyarrow.parquet as pq

    t = pq.read_table(folder / f"{name}.parquet")
    return {k: t[k].to_numpy() for k in t.column_names}, t.schema.metadata


@needs_fmu
def test_both_scenarios_run_and_write_parquet_with_the_model_identity(growing):
    import fmpy

    assert not growing.failed, growing.failed
    assert len(growing.done) == 2 and not any(d["resumed"] for d in growing.done)
    md = fmpy.read_model_description(str(FMU))
    for name in ("growing", "constant"):
        folder = growing.out / name
        sig, meta = read(folder, "signals")
        assert len(sig["time"]) == round(1.3 * 10240)
        for col in ("carrier1_angular_acceleration", "carrier2_angular_acceleration",
                    "input_shaft_speed", "output_shaft_speed", "crack_depth", "crack_width"):
            assert col in sig and np.all(np.isfinite(sig[col].astype(float))), col
        assert meta[b"fmu_guid"].decode() == md.guid
        assert meta[b"fmu_version"].decode() == md.version
        assert meta[b"scenario_toml"].decode() == growing.texts[name]
        assert b"[[stage]]" in meta[b"gearbox_toml"]
        # Stepped at fs: the FMU's filter delay (27 steps) moved the filtered columns back.
        assert meta[b"oversample"] == b"1" and meta[b"filtered_shift_samples"] == b"27"
        assert float(meta[b"antialias_delay_s"]) == pytest.approx(27 / 10240, rel=1e-12)
        for col in ("housing1_vibration", "housing2_vibration", "carrier1_angle"):
            assert col in sig, col
        _, imeta = read(folder, "indicators")
        assert imeta[b"fingerprint"] == meta[b"fingerprint"]
        assert (folder / "run_to_failure.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        # Kinematics: the input shaft follows the 30 Hz profile (after the start-up transient).
        assert np.mean(sig["input_shaft_speed"][1024:]) / (2 * math.pi) == pytest.approx(30.0, rel=1e-3)


@needs_fmu
def test_the_crack_in_force_follows_the_profile_at_each_update(growing):
    sig, _ = read(growing.out / "growing", "signals")
    j = np.arange(len(sig["time"]))
    t_update = (j // 512) * 512 / 10240  # crack_update = 0.05 s = 512 samples
    want = np.interp(t_update, [0.1, 1.3], [0.0, 0.8])
    assert np.array_equal(sig["crack_depth"], want)
    assert np.all(sig["crack_width"] == 10e-3) and not np.any(sig["crack_through"])


@needs_fmu
def test_the_sideband_follows_the_growing_crack(growing):
    """Paper Fig. 9: the amplitude at 3 f_m1 + f_g rises with the crack. Measured here (FMU of
    this branch stepped at fs, its anti-aliased outputs, 0.2 s windows): held at 0.45 the six
    windows read 21.9-22.7 dB (0.85 dB from the lowest to the highest: the carrier-2 turn,
    0.91 s, is not a whole number of windows); while the crack grows they read 3.7, 11.6, 18.6,
    21.9, 25.1, 28.2 dB, each window at least 3.1 dB over the one before (with the former 8x
    oversampling: 3.9, 11.7, 18.7, 22.0, 25.1, 28.2 dB, spread 0.86 dB)."""
    grow, _ = read(growing.out / "growing", "indicators")
    const, _ = read(growing.out / "constant", "indicators")
    assert len(grow["t_mid"]) == len(const["t_mid"]) == 6
    depth = grow["crack_depth"]
    assert np.all(np.diff(depth) > 0) and depth[3] == pytest.approx(0.45)
    spread = np.ptp(const["c1_dB_3fm1_plus_fg"])  # window-to-window movement with no growth
    assert 0 < spread < 3.0
    db = grow["c1_dB_3fm1_plus_fg"]
    steps = np.diff(db)
    assert np.all(steps > 2 * spread), (db, spread)  # rises window by window, beyond the spread
    assert db[-1] - db[0] > 10 * spread
    # The window with the crack at 0.45 reads what the run held at 0.45 reads in the same window:
    # the indicator is a function of the crack in force, not of how it got there.
    assert abs(db[3] - const["c1_dB_3fm1_plus_fg"][3]) < spread


@needs_fmu
def test_a_rerun_skips_the_scenarios_already_written(growing):
    done, failed = scn.run_scenarios(growing.paths, FMU, growing.out, progress=False)
    assert not failed and [d["resumed"] for d in done] == [True, True]


def test_block_wise_decimation_equals_filtering_the_whole_record():
    rng = np.random.default_rng(3)
    for q, n, block in ((8, 8 * 5000 + 24, 8 * 1000), (8, 8 * 300, 8 * 200), (4, 4 * 7777, 4 * 600)):
        x = rng.standard_normal((n, 3))
        dec = scn.StreamDecimator(q)
        parts = [dec.push(x[i : i + block]) for i in range(0, n, block)] + [dec.finish()]
        got = np.concatenate([p for p in parts if p.size])
        assert np.array_equal(got, decimate_to_fs(x, q))


def test_housing_and_tachometer_outputs_are_recorded_when_the_model_has_them():
    v = lambda c="output", t="Real": SimpleNamespace(causality=c, type=t)  # noqa: E731
    variables = {"carrier1_angular_acceleration": v(), "carrier2_angular_acceleration": v(),
                 "input_shaft_speed": v(), "housing_acceleration_x": v(), "tachometer_pulse": v(),
                 "housing_file": v("parameter", "String"), "sun1_planet1_mesh_force": v(),
                 "carrier1_angle": v(), "housing1_sensor_angle": v("parameter")}
    assert scn.recorded_outputs(variables) == [
        "carrier1_angular_acceleration", "carrier2_angular_acceleration", "input_shaft_speed",
        "carrier1_angle", "housing_acceleration_x", "tachometer_pulse"]


@needs_fmu
@pytest.mark.parametrize("bad, field", [
    (scenario_text([0.5, 0.2], [0.0, 0.8]), "crack_depth.time must increase"),
    (scenario_text([0.0, 1.0], [0.0, 1.2]), "crack_depth.value[1] must lie in [0, 1]"),
    (scenario_text([0.0], [0.2], width_mm=12.0), "crack_width_mm.value[0] must lie in [0, 10]"),
    (scenario_text([0.0], [0.2], extra="durration = 3.0"), "unknown field(s) durration"),
    (scenario_text([0.0], [0.2], duration=0.2), "no indicator window"),
    (scenario_text([0.0], [0.2]).replace("[load_torque_nm]\ntime = [0.0]\nvalue = [274.2857142857143]\n", ""),
     "the profile [load_torque_nm] is required"),
    (scenario_text([0.0], [0.2], extra='gearbox = "missing.toml"'), "cannot read gearbox file"),
])
def test_a_bad_scenario_is_refused_with_the_field_named(tmp_path, bad, field):
    with pytest.raises(scn.ScenarioError) as e:
        scn.parse_scenario(bad, "bad.toml", FMU, tmp_path)
    assert str(e.value).startswith("bad.toml: ") and field in str(e.value), str(e.value)


@needs_fmu
def test_the_command_reports_a_bad_file_and_exits_1(tmp_path, capsys):
    (tmp_path / "bad.toml").write_text(scenario_text([0.0], [1.5]))
    assert scn.main([str(tmp_path / "bad.toml"), "--fmu", str(FMU), "--out", str(tmp_path / "o")]) == 1
    assert "crack_depth.value[0] must lie in [0, 1]" in capsys.readouterr().err
