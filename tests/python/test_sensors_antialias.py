"""The carrier outputs are alias-free at the master's step (issue 12, point 1).

Each case runs the FMU at a communication step h (1/10240 s and 1/20480 s) and compares the
spectrum of the default output `carrier1_angular_acceleration` with alias-free references: the
same FMU stepped faster, its point output `carrier1_angular_acceleration_instantaneous`
low-passed ideally (FFT brick wall at 0.5 / h) and decimated to h, analysed below the original
Nyquist frequency. Spectra: 1 s after a 0.1 s start-up, Hann window, 1 Hz bins.

References and criteria:
- 16 times faster (the issue's reference): strong lines (f_m1 = 1500 Hz, 2 f_m1 = 3000 Hz)
  within 1 dB; weak healthy lines (575 Hz and 1575 Hz, the lines the issue measured, 105-110 dB
  below the mesh line) not lifted by aliases: at most 3 dB above the reference, plus the
  amount the line moves between the two alias-free references (this one and the next, whose
  internal steps differ: h/16 against h/n). Lines this weak move with the internal step (up to
  4.6 dB with linear meshes, docs/sensors.md; 7 dB at 1575 Hz with the tooth contact, whose
  kinks where a pair starts or stops touching the step resolves to first order). The point
  output lifts every one of them beyond the 3 dB bound and at least one by more than 10 dB
  (here 6.5-63 dB per line, the largest of each case 52 and 63 dB), so the check tells aliased
  from alias-free samples. A lower
  bound is not asked of this reference;
- n times faster, n the FMU's internal steps per step (read from its log): one communication
  step per internal step of the same length, so both runs integrate alike and only the filter
  differs: every line, strong and weak, within 1 dB, and in the time domain the filtered output
  shifted by `antialias_delay` equals the reference below 0.4 / h within 1 % RMS.
"""

from __future__ import annotations

import fmpy
import numpy as np
import pytest

import re

from conftest import Slave

FAST = 16
START, LENGTH = 0.1, 1.0
#: Run length: a whole number of steps at both rates, so that no shorter last step restarts
#: the filter.
SECONDS = 1.125
STRONG = (1500.0, 3000.0)
WEAK = (575.0, 1575.0)


def simulate(fmu_path, h, names, seconds):
    return fmpy.simulate_fmu(str(fmu_path), start_time=0.0, stop_time=seconds, step_size=h,
                             output_interval=h, output=list(names))


def amplitude_db(x, fs, freqs):
    """Line amplitudes (dB re 1 rad/s^2) at exact bin frequencies, Hann window."""
    x = x - x.mean()
    w = np.hanning(len(x))
    spec = np.abs(np.fft.rfft(x * w)) * 2.0 / w.sum()
    df = fs / len(x)
    return np.array([20 * np.log10(spec[int(round(f / df))]) for f in freqs])


def record(t, x, fs):
    m = t >= START - 1e-12
    return x[m][: int(round(LENGTH * fs))]


def substeps(unzipped, md, h):
    """The internal steps per communication step, from the FMU's log of its filter design."""
    s = Slave(unzipped, md, "design", logging_on=True)
    s.init()
    s.fmu.doStep(0.0, h)
    s.close()
    found = [(c, m) for _, c, m in s.messages if "anti-alias filter designed" in m]
    assert len(found) == 1, s.messages
    category, message = found[0]
    assert category == "logEvents"
    return int(re.search(r"(\d+) internal steps", message).group(1))


#: The point outputs the references are made of (the carrier and both housing sensors: the
#: housing tests, test_sensors_housing.py, read the same runs).
POINT = ("carrier1_angular_acceleration_instantaneous", "housing1_vibration_instantaneous",
         "housing2_vibration_instantaneous")
FILTERED = ("carrier1_angular_acceleration", "housing1_vibration", "housing2_vibration")


def reference(fmu_path, h, fast, names=POINT):
    """The point outputs `names` stepped `fast` times faster, ideally low-passed, at the times
    k h: (time, {name: samples})."""
    r = simulate(fmu_path, h / fast, list(names), SECONDS)
    out = {}
    for name in names:
        x = r[name]
        spec = np.fft.rfft(x - x.mean())
        spec[np.fft.rfftfreq(len(x), h / fast) >= 0.5 / h] = 0.0
        out[name] = (np.fft.irfft(spec, len(x)) + x.mean())[::fast]
    return r["time"][::fast], out  # row 0 is t = 0


_RUNS: dict = {}


def runs(fmu_path, unzipped, md, fs):
    """The run at h = 1/fs (filtered and point outputs, the delay), its internal steps per step
    n, and the 16x and nx references; simulated once per FMU and step for the whole session."""
    key = (str(fmu_path), fs)
    if key not in _RUNS:
        h = 1.0 / fs
        r = simulate(fmu_path, h, list(FILTERED + POINT) + ["antialias_delay"], SECONDS)
        n = substeps(unzipped, md, h)
        _RUNS[key] = (r, n, reference(fmu_path, h, FAST), reference(fmu_path, h, n))
    return _RUNS[key]


@pytest.fixture(scope="module", params=[10240.0, 20480.0], ids=["h=1/10240", "h=1/20480"])
def case(request, fmu_path, unzipped, md):
    fs = request.param
    r, n, (t16, ref16), (tn, refn) = runs(fmu_path, unzipped, md, fs)
    name = POINT[0]
    return fs, 1.0 / fs, r, n, (t16, ref16[name]), (tn, refn[name])


def lines_db(fs, t, x):
    return amplitude_db(record(t, x, fs), fs, STRONG + WEAK)


def test_lines_match_the_16_times_faster_reference(case):
    fs, h, r, _, (t16, ref16), (tn, refn) = case
    want = lines_db(fs, t16, ref16)
    # How much the alias-free lines move between the two references' internal steps.
    spread = np.abs(lines_db(fs, tn, refn) - want)
    got = lines_db(fs, r["time"], r["carrier1_angular_acceleration"])
    point = lines_db(fs, r["time"], r["carrier1_angular_acceleration_instantaneous"])
    report = {f: (round(w, 2), round(g, 2), round(p, 2)) for f, w, g, p in
              zip(STRONG + WEAK, want, got, point)}
    print(f"h = 1/{fs:.0f} s, 16x reference; (reference, filtered, point) dB re 1 rad/s^2: {report}")
    strong, weak = slice(0, len(STRONG)), slice(len(STRONG), None)
    assert np.all(np.abs(got[strong] - want[strong]) < 1.0), report
    assert np.all(got[weak] - want[weak] < 3.0 + spread[weak]), (report, spread)
    # The check tells aliased from alias-free samples: the point samples, aliases included,
    # would fail it on every weak line (beyond its 3 dB bound), and by more than 10 dB on one.
    # (Per line the lift is what the folded modes put there: at 1/20480 s and 1575 Hz it is
    # 6.5 dB with the carriers' pins, 575 Hz 62 dB; docs/validation.md, "Carrier inertia from
    # its geometry".)
    lift = point[weak] - want[weak] - spread[weak]
    assert np.min(lift) > 3.0 and np.max(lift) > 10.0, (report, spread)


def test_lines_match_the_same_internal_step_reference(case):
    fs, h, r, n, _, (tn, refn) = case
    want = lines_db(fs, tn, refn)
    got = lines_db(fs, r["time"], r["carrier1_angular_acceleration"])
    report = {f: (round(w, 2), round(g, 2)) for f, w, g in zip(STRONG + WEAK, want, got)}
    print(f"h = 1/{fs:.0f} s, {n}x reference; (reference, filtered) dB re 1 rad/s^2: {report}")
    assert np.all(np.abs(got - want) < 1.0), report


#: The filter's group delay in steps (docs/sensors.md): 27 at 1/10240 s (15 internal steps, two
#: stages), 28 at 1/20480 s (8 internal steps, two stages).
DELAY_STEPS = {10240: 27, 20480: 28}


def test_the_delay_output_states_whole_steps(case):
    fs, h, r, _, _, _ = case
    assert r["antialias_delay"][0] == 0.0
    k = DELAY_STEPS[int(round(fs))]
    assert np.all(r["antialias_delay"][1:] == pytest.approx(k * h, rel=1e-12))


def test_the_filtered_output_is_the_reference_delayed(case):
    """Shifted back by antialias_delay (27 or 28 samples), the filtered output equals the
    same-step reference's band below 0.4 / h (where the filter's gain is 1 within 0.002 dB) within
    1 % of its RMS."""
    fs, h, r, _, _, (_, ref) = case
    x = r["carrier1_angular_acceleration"]
    k = int(round(r["antialias_delay"][1] / h))

    def band(y):
        s = np.fft.rfft(y - y.mean())
        s[np.fft.rfftfreq(len(y), h) > 0.4 * fs] = 0.0
        return np.fft.irfft(s, len(y))

    n = min(len(x) - k, len(ref))
    a, b = band(x[k : k + n]), band(ref[:n])
    mid = slice(int(START * fs), n - 200)
    err = np.sqrt(np.mean((a[mid] - b[mid]) ** 2)) / np.sqrt(np.mean(b[mid] ** 2))
    print(f"h = 1/{fs:.0f} s: RMS difference {err:.2e}")
    assert err < 0.01, err
