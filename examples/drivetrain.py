"""Runs the drivetrain (DC motor -> planetary gearbox -> eddy-current brake) from
systems/drivetrain.ssp in libcosim (libcosimpy) and plots its speeds and torques to a PNG.

    make fmu && .venv/bin/python examples/drivetrain.py [--duration 2.5] [--out out/drivetrain.png]

The SSP is built from fmu/*.fmu on the way (systems/build_ssp.py). Prints the steady state (the
mean over the last 0.5 s): the motor's speed against its set-point, and the torque balance
brake torque / motor torque against the overall ratio. libcosim's own log shows its warnings and
errors only (`--libcosim-log debug` shows all of it).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from libcosimpy.CosimEnums import CosimVariableType  # noqa: E402
from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "systems"))
import build_ssp  # noqa: E402

#: libcosim counts time in integer nanoseconds: 1/10240 s (the rig's sampling rate) is 97656 ns.
STEP_NS = 97656

SIGNALS = [
    ("motor", "rotor_speed"),
    ("motor", "speed_setpoint"),
    ("motor", "shaft_torque"),
    ("gearbox", "input_shaft_speed"),
    ("gearbox", "output_shaft_speed"),
    ("brake", "brake_torque"),
]


def simulate(ssp: Path, duration: float) -> dict[str, np.ndarray]:
    n = round(duration * 1e9 / STEP_NS)
    ex = CosimExecution.from_ssp_file(ssp_path=str(ssp), step_size=STEP_NS)
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    ref = {(c, v.name.decode()): v.reference for c, i in index.items() for v in ex.slave_variables(i)}
    observer = CosimObserver.create_time_series(buffer_size=n + 16)
    ex.add_observer(observer=observer)
    for c, v in SIGNALS:
        observer.start_time_series(index[c], ref[(c, v)], CosimVariableType.REAL)
    if not ex.step(step_count=n):
        raise SystemExit("libcosim stopped with an error (see its log above)")
    out = {f"{c}.{v}": np.array(observer.time_series_real_samples(index[c], ref[(c, v)], 1, n)[2]) for c, v in SIGNALS}
    out["time"] = np.arange(1, n + 1) * STEP_NS * 1e-9
    return out


def plot(r: dict[str, np.ndarray], path: Path) -> None:
    t = r["time"]
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    ax[0, 0].plot(t, r["motor.rotor_speed"] * 60 / (2 * np.pi), label="motor rotor")
    ax[0, 0].plot(t, r["gearbox.input_shaft_speed"] * 60 / (2 * np.pi), "--", label="gearbox input")
    ax[0, 0].plot(t, r["motor.speed_setpoint"] * 60 / (2 * np.pi), ":", label="set-point")
    ax[0, 0].set_ylabel("input speed (rpm)")
    ax[0, 1].plot(t, r["gearbox.output_shaft_speed"] * 60 / (2 * np.pi), color="C2")
    ax[0, 1].set_ylabel("output speed (rpm)")
    ax[1, 0].plot(t, r["motor.shaft_torque"], label="motor (coupling)")
    ax[1, 0].plot(t, r["brake.brake_torque"] / build_ssp.RATIO, label=f"brake / ratio {build_ssp.RATIO:.3f}")
    ax[1, 0].set_ylabel("torque at the input (N.m)")
    ax[1, 1].plot(t, r["brake.brake_torque"], color="C3")
    ax[1, 1].set_ylabel("brake torque (N.m)")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    for a in ax[1]:
        a.set_xlabel("time (s)")
    ax[0, 0].legend()
    ax[1, 0].legend()
    fig.suptitle("DC motor (PI speed control) -> planetary gearbox -> eddy-current brake (libcosim)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)


def main() -> None:
    ap = argparse.ArgumentParser(description="Run the drivetrain SSP in libcosim and plot it.")
    ap.add_argument("--duration", type=float, default=2.5, help="simulated time, s")
    ap.add_argument("--fmu-dir", type=Path, default=ROOT / "fmu")
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "drivetrain.png")
    ap.add_argument("--libcosim-log", choices=[lv.name.lower() for lv in CosimLogLevel], default="warning",
                    help="least severe libcosim log message shown (default %(default)s)")
    args = ap.parse_args()
    # libcosim logs at debug level unless told otherwise: every FMI Library step of every load.
    log_output_level(CosimLogLevel[args.libcosim_log.upper()])
    if args.duration <= 0.5:
        raise SystemExit(f"--duration must exceed the 0.5 s averaged for the steady state, got {args.duration}")
    with tempfile.TemporaryDirectory() as tmp:
        r = simulate(build_ssp.build(args.fmu_dir, Path(tmp) / "drivetrain.ssp"), args.duration)
    plot(r, args.out)
    last = r["time"] >= r["time"][-1] - 0.5
    w, w_set = r["motor.rotor_speed"][last].mean(), r["motor.speed_setpoint"][-1]
    t_m, t_b = r["motor.shaft_torque"][last].mean(), r["brake.brake_torque"][last].mean()
    print(f"motor speed {w:.5f} rad/s (set-point {w_set:.5f}, error {w - w_set:+.2e})")
    print(f"motor torque {t_m:.5f} N.m, brake torque {t_b:.4f} N.m, ratio {t_b / t_m:.5f} (gearbox {build_ssp.RATIO:.5f})")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
