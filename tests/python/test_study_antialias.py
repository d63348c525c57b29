"""How the study reads alias-free signals: it steps the FMU at fs and reads its anti-aliased
outputs, lined up for the filter's group delay (study/runner.py::align); and the block decimation
that run-to-failure scenario files may still ask for (study/runner.py::decimate_to_fs)."""

import math
import sys
from pathlib import Path

import numpy as np

from study.analysis import line_amplitude
from study.runner import FILTERED_OUTPUTS, RunSettings, align, decimate_to_fs

FS = 10240.0
Q = 8
ROOT = Path(__file__).resolve().parents[2]
FMU = ROOT / "fmu" / "PlanetaryGearbox.fmu"


def test_settings_step_at_the_analysis_rate():
    s = RunSettings(fs=FS, discard=0.1, analysed=1.0, input_speed=1.0)
    assert s.step == 1.0 / FS
    assert s.n_samples == s.n_discard + s.n_analysed == 1024 + 10240
    assert [s.outputs[i] for i in s.filtered] == list(FILTERED_OUTPUTS)


def test_align_takes_the_filtered_outputs_the_delay_later():
    s = RunSettings(fs=FS, discard=0.001, analysed=0.002, input_speed=1.0,
                    outputs=("carrier1_angular_acceleration", "input_shaft_speed"))
    d = 26
    k = np.arange(s.n_samples + d, dtype=float)
    out = np.column_stack([k, 1000 + k])  # row k: the outputs after step k
    got = align(out, d, s)
    lo = s.n_discard
    assert np.array_equal(got["carrier1_angular_acceleration"], k[lo + d : lo + d + s.n_analysed])
    assert np.array_equal(got["input_shaft_speed"], 1000 + k[lo : lo + s.n_analysed])


def test_the_filtered_and_point_outputs_of_a_run_belong_to_the_same_instants(tmp_path):
    """On the FMU: the study's filtered carrier and housing signals against the same run's point
    values, at the dominant line 3 f_m1 = 1500 Hz, over 1 s: once aligned, equal in amplitude
    within 0.1 dB and in phase within 1 degree (measured 0.014 dB and 0.12 degree at most; the
    point values' aliases are what differs). Unaligned, the 27 steps of delay would turn the
    phase by 2 pi 1500 27 / 10240, i.e. 1424 degrees (344 modulo 360)."""
    sys.path.insert(0, str(ROOT))
    from study.cases import HEALTHY
    from study.runner import ExtractedFmu, FmuPayload, run_fmu

    fmu = ExtractedFmu(FmuPayload(FMU.read_bytes()), tmp_path)
    names = ("carrier1_angular_acceleration", "housing1_vibration")
    outputs = names + tuple(n + "_instantaneous" for n in names)
    s = RunSettings(fs=FS, discard=0.1, analysed=1.0, input_speed=2 * math.pi * 30,
                    load_torque=274.0, outputs=outputs)
    got = run_fmu(HEALTHY, s, fmu)

    def phasor(x, f=1500.0):
        t = np.arange(len(x)) / FS
        w = np.hanning(len(x))
        return np.sum(w * (x - x.mean()) * np.exp(-2j * np.pi * f * t))

    for name in names:
        x, p = got[name], got[name + "_instantaneous"]
        assert x.shape == p.shape == (s.n_analysed,)
        ratio = phasor(x) / phasor(p)
        db, deg = 20 * np.log10(abs(ratio)), np.degrees(np.angle(ratio))
        print(f"{name}: filtered / point at 1500 Hz: {db:+.4f} dB, {deg:+.3f} deg")
        assert abs(db) < 0.1 and abs(deg) < 1.0, (name, db, deg)


def _steps(freqs_amps, seconds=1.0):
    """A signal as the FMU would give it when stepped Q times per output sample: value after
    step k at t = (k + 1) h."""
    h = 1.0 / (FS * Q)
    t = (np.arange(int(seconds * FS * Q)) + 1) * h
    x = sum(a * np.sin(2 * np.pi * f * t) for f, a in freqs_amps)
    return t, x


def _line(x, f):
    return line_amplitude(x, FS, f)


def test_scenario_decimation_keeps_content_above_nyquist_off_the_sideband():
    # 8665 Hz folds exactly onto 3 f_m1 + f_g = 1575 Hz when sampled at 10240 Hz.
    _, x = _steps([(1575.0, 1.0), (8665.0, 5.0)])
    raw = x[Q - 1 :: Q]  # point samples at 10240 Hz
    # Sampled at 10240 Hz, sin(2 pi 8665 t) is -sin(2 pi 1575 t): the line reads 5 - 1 = 4.
    assert abs(_line(raw, 1575.0) - 4.0) < 0.02
    dec = decimate_to_fs(x[:, None], Q)[:, 0]
    assert len(dec) == len(x) // Q
    # Away from the record's ends the 1575 Hz line reads its true amplitude.
    assert abs(_line(dec[200:-200], 1575.0) - 1.0) < 0.02


def test_scenario_decimated_samples_sit_at_the_same_times_as_point_samples():
    t, x = _steps([(30.0, 1.0)])
    dec = decimate_to_fs(x[:, None], Q)[:, 0]
    point = x[Q - 1 :: Q]  # t = (j + 1) / fs
    assert np.allclose(t[Q - 1 :: Q][:5], (np.arange(5) + 1) / FS)
    assert np.max(abs(dec[100:-100] - point[100:-100])) < 1e-3
