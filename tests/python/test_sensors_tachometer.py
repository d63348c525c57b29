"""Tachometer outputs and the time-synchronous-average example (issue 12, point 3)."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from conftest import ROOT, H, frequencies

sys.path.insert(0, str(ROOT / "examples"))
import synchronous_average as tsa  # noqa: E402


@pytest.fixture(scope="module")
def runs(fmu_path):
    return {label: tsa.run(fmu_path, **start) for label, start in
            (("healthy", {}), ("cracked", {"crack_depth": 1.0, "crack_through": True}))}


def test_angles_are_wrapped_and_turn_at_the_kinematic_speeds(runs, gearbox):
    r = runs["healthy"]
    fq = frequencies(gearbox)
    for name, hz in (("input_shaft_angle", 30.0), ("carrier1_angle", fq["f_c1"])):
        a = r[name]
        assert np.all((a >= 0.0) & (a < 2 * np.pi)), name
        # Unwrapped, the angle advances at the kinematic speed (within 0.1 %; the shafts twist
        # only by a constant under the steady load).
        turns = np.unwrap(a)
        t = r["time"]
        m = t > 0.1
        speed = np.polyfit(t[m], turns[m], 1)[0] / (2 * np.pi)
        assert speed == pytest.approx(hz, rel=1e-3), name
        # One wrap per revolution.
        wraps = np.count_nonzero(np.diff(a) < -np.pi)
        assert abs(wraps - hz * t[-1]) <= 1.0, (name, wraps)


def test_the_synchronous_average_shows_one_burst_per_planet_for_a_cracked_sun_tooth(runs, gearbox):
    s = gearbox["stage"][0]
    teeth, planets = s["sun_teeth"], s["planets"]
    orders = tsa.mesh_orders(gearbox["stage"])
    # Every stage-1 mesh order is removed, and the stage-2 mesh harmonics on whole orders.
    assert set(range(teeth, tsa.POINTS // 2 + 1, teeth)) <= set(orders)
    out = {}
    for label, r in runs.items():
        avg, revs = tsa.synchronous_average(r)
        res = tsa.residual(avg, orders)
        out[label] = (avg, res, revs)
    revs = out["healthy"][2]
    # About 1 s of 25 relative revolutions per second (30 Hz - f_c1), whole ones only.
    assert revs >= 20
    rms = {k: np.sqrt(np.mean(v[1] ** 2)) for k, v in out.items()}
    # The healthy residual (the average without the mesh orders) is small against the crack's
    # (measured 17.8 against 558 rad/s^2, full-depth crack through the width).
    assert rms["cracked"] > 10.0 * rms["healthy"], rms
    # The cracked residual's bursts: one per planet, 2 pi / N apart in the relative angle
    # (each planet meets the cracked tooth once per relative revolution), within 5 degrees. The
    # envelope is averaged over half a mesh cycle: with the tooth contact the cracked pair's
    # burst rings over its whole contact, and single samples put two of three bursts 14 degrees
    # off (106.9, 118.1, 135.0 degrees apart).
    angles = np.sort(tsa.bursts(out["cracked"][1], planets, teeth))
    gaps = np.diff(np.concatenate([angles, [angles[0] + 2 * np.pi]]))
    assert np.allclose(np.degrees(gaps), 360.0 / planets, atol=5.0), np.degrees(gaps)
    # The mesh orders hold nearly all of the healthy average (residual 1.6 % of its RMS).
    avg = out["healthy"][0]
    assert rms["healthy"] < 0.05 * np.sqrt(np.mean((avg - avg.mean()) ** 2)), rms


def test_the_example_runs_as_documented(fmu_path, capsys, monkeypatch):
    monkeypatch.setattr(sys, "argv", ["synchronous_average.py", "--fmu", str(fmu_path)])
    tsa.main()
    text = capsys.readouterr().out
    assert "healthy:" in text and "cracked:" in text and "bursts at" in text


def test_the_filter_delay_is_whole_samples(runs):
    d = runs["healthy"]["antialias_delay"][1:]
    # 27 steps at 1/10240 s (docs/sensors.md).
    assert np.all(d == pytest.approx(27 * H, rel=1e-12))
