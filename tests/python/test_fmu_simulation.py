"""Simulation through fmpy: the default experiment gives finite outputs whose spectra carry the
stage-1 mesh lines computed from the tooth counts of resources/gearbox.toml; a crack changes the
signal, and a crack set between two steps changes it from that step on."""

from __future__ import annotations

import numpy as np

from conftest import FS, H, TWO_PI, frequencies, line, spectrum

OUTPUTS = [
    "carrier1_angular_acceleration",
    "carrier2_angular_acceleration",
    "input_shaft_speed",
    "output_shaft_speed",
    "input_shaft_torque",
    "output_shaft_torque",
    "sun1_planet1_mesh_stiffness",
    "sun1_planet1_mesh_force",
    "carrier1_mean_angular_acceleration",
    "carrier2_mean_angular_acceleration",
]


def test_default_run_is_finite_and_on_the_fmu_clock(healthy):
    t = healthy["time"]
    assert len(t) == round(1.1 * FS) + 1
    assert abs(t[-1] - 1.1) < 1e-9
    for name in OUTPUTS:
        assert np.isfinite(healthy[name]).all(), name
    assert np.abs(healthy["carrier1_angular_acceleration"]).max() > 0


def test_kinematics_follow_the_tooth_counts(healthy, gearbox):
    # Rigid kinematics of the two stages (sun in, ring fixed, carrier out): the mean output
    # speed over the last second equals input_speed * prod(zs / (zs + zr)).
    ratio = np.prod([s["sun_teeth"] / (s["sun_teeth"] + s["ring_teeth"]) for s in gearbox["stage"]])
    m = healthy["time"] >= 0.1
    w_in = healthy["input_shaft_speed"][m].mean()
    w_out = healthy["output_shaft_speed"][m].mean()
    assert abs(w_in - TWO_PI * 30.0) < 1e-3 * w_in
    assert abs(w_out / w_in - ratio) < 1e-3 * ratio


def test_mesh_stiffness_varies_at_the_stage1_mesh_frequency(healthy, gearbox):
    # The sun / planet-1 mesh stiffness alternates between one and two tooth pairs once per
    # tooth: its strongest line is f_m1 = z_r * f_c1 (500 Hz for the paper's gearbox).
    fq = frequencies(gearbox)
    f, a = spectrum(healthy["time"], healthy["sun1_planet1_mesh_stiffness"])
    band = f > 10
    assert abs(f[band][np.argmax(a[band])] - fq["f_m1"]) <= 1.0
    assert line(f, a, 2 * fq["f_m1"]) > 10 * np.median(a[band])


def test_carrier_acceleration_shows_the_stage1_mesh_family(healthy, gearbox):
    # Sequentially phased planets (z_s / N not an integer) pass to the carrier rotation only the
    # mesh harmonics k * f_m1 with k * z_s divisible by N: for 20 teeth and 3 planets, 3 f_m1 =
    # 1500 Hz, the line the paper follows (with its sideband 3 f_m1 + f_g).
    fq = frequencies(gearbox)
    f, a = spectrum(healthy["time"], healthy["carrier1_angular_acceleration"])
    band = (f > 10) & (f < 5000)
    noise = np.median(a[band])
    k = fq["k_carrier"]
    assert line(f, a, k * fq["f_m1"]) > 50 * noise
    # It stands out of the stage-1 family: every other harmonic below 5 kHz is weaker.
    family = [line(f, a, j * fq["f_m1"]) for j in range(1, int(5000 // fq["f_m1"]))]
    assert max(family) == line(f, a, k * fq["f_m1"])


def test_a_crack_changes_the_signal_and_raises_its_sideband(healthy, cracked, gearbox):
    a0 = healthy["carrier1_angular_acceleration"]
    a1 = cracked["carrier1_angular_acceleration"]
    assert np.isfinite(a1).all()
    assert np.abs(a1 - a0).max() > 1e-3 * np.abs(a0).max()
    fq = frequencies(gearbox)
    f, s0 = spectrum(healthy["time"], a0)
    _, s1 = spectrum(cracked["time"], a1)
    sideband = fq["k_carrier"] * fq["f_m1"] + fq["f_g"]
    # Paper (Fig. 9): the 3 f_m1 + f_g = 1575 Hz sideband grows with the crack.
    assert line(f, s1, sideband) > 3 * line(f, s0, sideband)


def test_a_crack_set_between_steps_takes_effect_from_the_next_step(slave):
    a, b = slave("a"), slave("b")
    for s in (a, b):
        s.init()
    n1, n2 = 2048, 4096
    ya = a.run(0.0, n1)
    yb = b.run(0.0, n1)
    assert np.array_equal(ya, yb)
    t1 = n1 * H
    b.set(crack_depth=1.0, crack_through=True)
    za = a.run(t1, n2)
    zb = b.run(t1, n2)
    # Identical up to the change, different after it (once the cracked tooth meshes).
    assert not np.array_equal(za, zb)
    assert np.abs(za - zb).max() > 1e-3 * np.abs(za).max()


def test_the_mean_acceleration_is_the_point_signal_box_filtered(cracked, gearbox):
    # The point signal is carrier1_angular_acceleration_instantaneous (the default output is
    # anti-aliased: test_sensors_antialias.py). carrier1_mean_angular_acceleration is the speed change over each step / step: a box
    # filter of one step, which scales a line at f by sinc(f H) (0.965 at 3 f_m1 = 1500 Hz) and
    # keeps the model's 20-40 kHz modes from folding into the band: its floor between the
    # lines sits well below that of the point samples (measured 4 times lower, full crack).
    fq = frequencies(gearbox)
    t = cracked["time"]
    f, point = spectrum(t, cracked["carrier1_angular_acceleration_instantaneous"])
    _, mean = spectrum(t, cracked["carrier1_mean_angular_acceleration"])
    f3 = 3 * fq["f_m1"]
    ratio = line(f, mean, f3) / line(f, point, f3)
    assert abs(ratio / np.sinc(f3 * H) - 1) < 0.01, ratio
    band = (f > 50) & (f < 4000)
    assert np.median(mean[band]) < 0.5 * np.median(point[band])
