"""Time-synchronous average of the stage-1 sun from the FMU's tachometer outputs.

    make fmu && .venv/bin/python examples/synchronous_average.py [--crack-depth 1.0] [--png out/tsa.png]

The sun of a planetary stage meshes with every planet, and each mesh sits at a fixed place in
the carrier's frame, so the sun's vibration repeats with the sun's angle *relative to the
carrier*, theta_s - theta_c (McFadden, "A technique for calculating the time domain averages of
the vibration of the individual planet gears and the sun gear in an epicyclic gearbox",
J. Sound Vib. 144(1), 1991). Steps:

1. run the FMU at the rig's 10240 Hz; read the anti-aliased `carrier1_angular_acceleration`, its
   `antialias_delay`, and the tachometer angles `input_shaft_angle` (the sun's drive end) and
   `carrier1_angle`;
2. shift the filtered signal back by `antialias_delay` (27 samples at 1/10240 s), so that it
   lines up with the angles;
3. the relative angle phi = unwrap(input_shaft_angle) - unwrap(carrier1_angle); resample the
   signal on a grid of POINTS per relative revolution: first 8 times finer in time (polyphase,
   exact for a signal band-limited as the filtered output is), then by cubic splines in phi
   (linear interpolation at 10240 Hz would smear the 1500 and 3000 Hz mesh lines, whose phase
   moves by 0.9 and 1.8 rad between samples, into every order);
4. average over the whole revolutions after the start-up: what is synchronous with phi stays
   (the mesh at Zs orders, a sun-tooth fault once per planet), the rest averages out;
5. the residual: the average with the mesh orders removed: the stage-1 mesh (multiples of Zs)
   and the stage-2 mesh harmonics that fall on whole orders of phi (the gearbox's frequencies are
   commensurate: at 30 Hz in, 16 f_m2 = 1750 Hz is order 70 of the 25 Hz relative rotation, so
   no averaging length separates it). A cracked sun tooth shows as one burst per planet,
   2 pi / N apart in phi.

Prints the residual's RMS and the angles of its bursts.
"""

from __future__ import annotations

import argparse
import tomllib
import zipfile
from pathlib import Path

import fmpy
import numpy as np
from scipy.interpolate import CubicSpline
from scipy.signal import resample_poly

ROOT = Path(__file__).resolve().parents[1]
FMU = ROOT / "fmu" / "PlanetaryGearbox.fmu"
FS = 10240.0
#: Points per relative revolution (410 samples per revolution at 30 Hz input: about 1.25 x).
POINTS = 512
START = 0.1
#: Upsampling in time before the angle-domain interpolation.
UP = 8
NAMES = ["carrier1_angular_acceleration", "antialias_delay", "input_shaft_angle", "carrier1_angle"]


def stages(fmu=FMU) -> list[dict]:
    """The stages of the gearbox the FMU ships (resources/gearbox.toml)."""
    with zipfile.ZipFile(fmu) as z:
        return tomllib.loads(z.read("resources/gearbox.toml").decode())["stage"]


def mesh_orders(stages, points=POINTS):
    """Orders of phi (per revolution of the stage-1 sun relative to its carrier) of the mesh
    harmonics of every stage that fall on whole orders, up to points / 2. Fixed rings, sun in:
    each carrier turns at Zs / (Zs + Zr) of its sun; a stage's mesh frequency is Zr f_c."""
    f_in = 1.0
    speeds = []
    for s in stages:
        f_c = f_in * s["sun_teeth"] / (s["sun_teeth"] + s["ring_teeth"])
        speeds.append((f_c, s["ring_teeth"] * f_c))
        f_in = f_c
    f_rel = 1.0 - speeds[0][0]
    orders = set()
    for _, f_m in speeds:
        k = 1
        while k * f_m / f_rel <= points / 2:
            o = k * f_m / f_rel
            if abs(o - round(o)) < 1e-9:
                orders.add(int(round(o)))
            k += 1
    return sorted(orders)


def run(fmu=FMU, seconds=1.1, **start_values):
    return fmpy.simulate_fmu(str(fmu), start_time=0.0, stop_time=seconds, step_size=1 / FS,
                             output_interval=1 / FS, output=NAMES, start_values=start_values)


def synchronous_average(r, points=POINTS):
    """(average over relative revolutions on `points` angles, number of revolutions averaged)."""
    delay = int(round(r["antialias_delay"][1] * FS))
    x = r["carrier1_angular_acceleration"][delay:]  # x[j] now belongs to the time t[j]
    t = r["time"][: len(x)]
    phi = np.unwrap(r["input_shaft_angle"]) - np.unwrap(r["carrier1_angle"])
    phi = phi[: len(x)]
    fine_t = t[0] + np.arange(len(x) * UP) / (FS * UP)
    fine_x = resample_poly(x, UP, 1)
    fine_phi = np.interp(fine_t, t, phi)  # the angle is smooth: linear is exact enough
    keep = (fine_t >= START) & (fine_t <= t[-1] - 0.01)  # clear of the resampler's ends
    phi, x = fine_phi[keep], fine_x[keep]
    first = np.ceil(phi[0] / (2 * np.pi))
    revs = int(np.floor(phi[-1] / (2 * np.pi)) - first)
    grid = 2 * np.pi * (first + np.arange(revs * points) / points)
    resampled = CubicSpline(phi, x)(grid).reshape(revs, points)
    return resampled.mean(axis=0), revs


def residual(average, orders):
    """The average without its mean and the given orders."""
    spec = np.fft.rfft(average)
    spec[0] = 0.0
    spec[orders] = 0.0
    return np.fft.irfft(spec, len(average))


def bursts(res, planets, teeth=None):
    """Angle (rad) of the largest |residual| in each of `planets` equal sectors, starting at the
    overall largest. With `teeth` (the sun's), |residual| is first averaged over half a mesh
    cycle (n / (2 teeth) points, circularly): a burst rings at the gearbox's modes, and the
    largest single sample of the ringing can fall on either end of the cracked pair's contact."""
    n = len(res)
    env = np.abs(res)
    if teeth:
        w = max(1, int(round(n / (2 * teeth))))
        padded = np.concatenate([env[-w:], env, env[:w]])
        env = np.convolve(padded, np.ones(w) / w, "same")[w:-w]
    top = int(np.argmax(env))
    out = []
    for k in range(planets):
        centre = top + k * n // planets
        idx = (centre + np.arange(-n // (2 * planets), n // (2 * planets))) % n
        out.append(2 * np.pi * idx[np.argmax(env[idx])] / n)
    return np.array(out)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--fmu", default=str(FMU))
    p.add_argument("--crack-depth", type=float, default=1.0)
    p.add_argument("--png", default=None)
    a = p.parse_args()
    st = stages(a.fmu)
    orders = mesh_orders(st)
    print(f"mesh orders removed: {orders}")
    results = {}
    for label, start in (("healthy", {}), ("cracked", {"crack_depth": a.crack_depth,
                                                        "crack_through": True})):
        avg, revs = synchronous_average(run(a.fmu, **start))
        res = residual(avg, orders)
        results[label] = (avg, res)
        angles = np.degrees(bursts(res, st[0]["planets"], st[0]["sun_teeth"]))
        print(f"{label}: {revs} revolutions of the sun relative to the carrier averaged; "
              f"RMS of the average {np.sqrt(np.mean(avg**2)):.3g} rad/s^2, of the residual "
              f"{np.sqrt(np.mean(res**2)):.3g} rad/s^2; bursts at {np.round(angles, 1)} deg")
    if a.png:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
        deg = np.arange(POINTS) * 360.0 / POINTS
        for label, (avg, res) in results.items():
            axes[0].plot(deg, avg, label=label, lw=0.8)
            axes[1].plot(deg, res, label=label, lw=0.8)
        axes[0].set_ylabel("average, rad/s$^2$")
        axes[1].set_ylabel("residual, rad/s$^2$")
        axes[1].set_xlabel("sun angle relative to the carrier, deg")
        axes[0].legend()
        fig.tight_layout()
        Path(a.png).parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(a.png, dpi=120)
        print(f"wrote {a.png}")


if __name__ == "__main__":
    main()
