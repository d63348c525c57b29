"""The user's path: a drive and a load of one's own (written with pythonfmu:
examples/user_models/servo_motor.py and fan_load.py) coupled to PlanetaryGearbox.fmu in
`drive_mode` 2, in libcosim and in fmpy (a Jacobi and a Gauss-Seidel loop).

    make fmu && .venv/bin/python examples/user_coupling.py [--master libcosim|jacobi|gauss-seidel]
        [--step 1e-4] [--duration 1.5] [--no-slope]

Wiring (docs/coupling.md, "Your own motor and load"):
    motor.shaft_torque     -> gearbox.input_torque
    gearbox.input_shaft_speed -> motor.shaft_speed
    gearbox.output_shaft_speed -> fan.shaft_speed
    fan.torque             -> gearbox.load_torque
    fan.torque_slope       -> gearbox.load_torque_slope   (left out with --no-slope)

Prints the steady state over the last 0.3 s: the speed ratio, the fan torque over the coupling
torque (both should equal the gearbox ratio, 27.43), and the ripple of the output speed.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
USER_MODELS = Path(__file__).resolve().parent / "user_models"
GEARBOX = ROOT / "fmu" / "PlanetaryGearbox.fmu"
RATIO = 27.428571428571427
CONNECTIONS = [
    ("motor", "shaft_torque", "gearbox", "input_torque"),
    ("gearbox", "input_shaft_speed", "motor", "shaft_speed"),
    ("gearbox", "output_shaft_speed", "fan", "shaft_speed"),
    ("fan", "torque", "gearbox", "load_torque"),
]
SLOPE = ("fan", "torque_slope", "gearbox", "load_torque_slope")
#: Driven by torque, from rest (initial_input_speed defaults to 0, as the motor's ramp starts),
#: with the fan's torque taken as it comes (load_convention 2: the fan computes it from the
#: speed it receives, so it already carries its sign).
GEARBOX_START = {"drive_mode": 2, "load_convention": 2, "load_torque": 0.0}
SIGNALS = [("gearbox", "input_shaft_speed"), ("gearbox", "output_shaft_speed"),
           ("motor", "shaft_torque"), ("fan", "torque"), ("gearbox", "output_shaft_torque")]


def build_user_fmus(out: Path) -> dict[str, Path]:
    """Builds ServoMotor.fmu and FanLoad.fmu with pythonfmu into `out`."""
    out.mkdir(parents=True, exist_ok=True)
    exe = Path(sys.executable).with_name("pythonfmu")
    for script in ("servo_motor.py", "fan_load.py"):
        subprocess.run([str(exe), "build", "-f", str(USER_MODELS / script), "-d", str(out)],
                       check=True, stdout=subprocess.DEVNULL)
    return {"motor": out / "ServoMotor.fmu", "fan": out / "FanLoad.fmu", "gearbox": GEARBOX}


def run_fmpy(fmus: dict[str, Path], scheme: str, step: float, duration: float,
             slope: bool) -> dict[str, np.ndarray]:
    """A fixed-step master: 'jacobi' (every FMU steps on the values of the last communication
    point) or 'gauss-seidel' (motor, gearbox, fan in turn, each on the newest values)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    slaves, refs, dirs = {}, {}, []
    for name, path in fmus.items():
        md = read_model_description(str(path))
        d = extract(str(path))
        dirs.append(d)
        s = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName=name)
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        refs[name] = {v.name: v.valueReference for v in md.modelVariables}
        slaves[name] = s
    for k, v in GEARBOX_START.items():
        r = refs["gearbox"][k]
        (slaves["gearbox"].setInteger if isinstance(v, int) else slaves["gearbox"].setReal)([r], [v])
    for s in slaves.values():
        s.enterInitializationMode()
        s.exitInitializationMode()
    links = CONNECTIONS + ([SLOPE] if slope else [])

    def get(c, v):
        return slaves[c].getReal([refs[c][v]])[0]

    def exchange(into=None):
        for a, va, b, vb in links:
            if into is None or b == into:
                slaves[b].setReal([refs[b][vb]], [get(a, va)])

    n = round(duration / step)
    out = {f"{c}.{v}": np.empty(n) for c, v in SIGNALS}
    t = 0.0
    for k in range(n):
        if scheme == "jacobi":
            exchange()
            for s in slaves.values():
                s.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        else:
            for name in ("motor", "gearbox", "fan"):
                exchange(into=name)
                slaves[name].doStep(currentCommunicationPoint=t, communicationStepSize=step)
        t = (k + 1) * step
        for c, v in SIGNALS:
            out[f"{c}.{v}"][k] = get(c, v)
    for s in slaves.values():
        s.terminate()
        s.freeInstance()
    for d in dirs:
        shutil.rmtree(d, ignore_errors=True)
    out["time"] = np.arange(1, n + 1) * step
    return out


def run_libcosim(fmus: dict[str, Path], step: float, duration: float, slope: bool,
                 log_level: str = "warning") -> dict[str, np.ndarray]:
    """libcosim's fixed-step algorithm (every slave steps on the values of the last
    communication point, like a Jacobi loop). libcosim counts time in integer nanoseconds."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(getattr(CosimLogLevel, log_level.upper()))
    step_ns = round(step * 1e9)
    n = round(duration * 1e9 / step_ns)
    ex = CosimExecution.from_step_size(step_size=step_ns)
    index, refs = {}, {}
    for name, path in fmus.items():
        index[name] = ex.add_local_slave(CosimLocalSlave(fmu_path=str(path), instance_name=name))
        refs[name] = {v.name.decode(): v.reference for v in ex.slave_variables(index[name])}
    manipulator = CosimManipulator.create_override()
    ex.add_manipulator(manipulator=manipulator)
    gb = index["gearbox"]
    for k, v in GEARBOX_START.items():
        setter = ex.integer_initial_value if isinstance(v, int) else ex.real_initial_value
        setter(gb, refs["gearbox"][k], v)
    for a, va, b, vb in CONNECTIONS + ([SLOPE] if slope else []):
        ex.connect_real_variables(index[a], refs[a][va], index[b], refs[b][vb])
    observer = CosimObserver.create_time_series(buffer_size=n + 16)
    ex.add_observer(observer=observer)
    for c, v in SIGNALS:
        observer.start_time_series(index[c], refs[c][v], CosimVariableType.REAL)
    if not ex.step(step_count=n):
        raise RuntimeError("libcosim stopped with an error (see its log above)")
    out = {f"{c}.{v}": np.array(observer.time_series_real_samples(index[c], refs[c][v], 1, n)[2])
           for c, v in SIGNALS}
    out["time"] = np.arange(1, n + 1) * step_ns * 1e-9
    return out


def steady_state(r: dict[str, np.ndarray], window: float = 0.3) -> dict[str, float]:
    """Means over the last `window` seconds: speed ratio, fan torque / coupling torque, and the
    output speed's peak-to-peak ripple relative to its mean."""
    keep = r["time"] > r["time"][-1] - window
    w_in = r["gearbox.input_shaft_speed"][keep]
    w_out = r["gearbox.output_shaft_speed"][keep]
    return {
        "speed_ratio": float(np.mean(w_in) / np.mean(w_out)),
        "torque_ratio": float(np.mean(r["fan.torque"][keep]) / np.mean(r["motor.shaft_torque"][keep])),
        "output_speed_ripple": float(np.ptp(w_out) / np.mean(w_out)),
        "fan_torque": float(np.mean(r["fan.torque"][keep])),
        "input_speed_rpm": float(np.mean(w_in) * 60 / (2 * np.pi)),
    }


def plot(r: dict[str, np.ndarray], path: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = r["time"]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4), sharex=True)
    ax[0].plot(t, r["gearbox.input_shaft_speed"] * 60 / (2 * np.pi), label="gearbox input (rpm)")
    ax[0].plot(t, r["gearbox.output_shaft_speed"] * 60 / (2 * np.pi) * RATIO, "--",
               label="output x ratio (rpm)")
    ax[0].set_ylabel("speed (rpm)")
    ax[1].plot(t, r["motor.shaft_torque"], label="coupling torque at the input")
    ax[1].plot(t, r["fan.torque"] / RATIO, "--", label="fan torque / ratio")
    ax[1].axhline(2 * 274.2857142857143 / RATIO, color="k", lw=0.8, ls=":", label="twice the rated torque")
    ax[1].set_ylabel("torque (N.m)")
    for x in ax:
        x.set_xlabel("time (s)")
        x.grid(True, alpha=0.3)
        x.legend(fontsize=8)
    fig.suptitle(f"User's servo motor -> gearbox (drive_mode 2) -> fan, from rest ({title})")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--master", choices=["libcosim", "jacobi", "gauss-seidel"], default="libcosim")
    p.add_argument("--step", type=float, default=1e-4)
    p.add_argument("--duration", type=float, default=1.5)
    p.add_argument("--no-slope", action="store_true", help="leave load_torque_slope unconnected")
    p.add_argument("--plot", type=Path, help="write speeds and torques against time to this PNG")
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        fmus = build_user_fmus(Path(tmp))
        if a.master == "libcosim":
            r = run_libcosim(fmus, a.step, a.duration, slope=not a.no_slope)
        else:
            r = run_fmpy(fmus, a.master, a.step, a.duration, slope=not a.no_slope)
    if a.plot:
        plot(r, a.plot, f"{a.master}, step {a.step:g} s")
    s = steady_state(r)
    print(f"{a.master}, step {a.step:g} s, slope port {'unconnected' if a.no_slope else 'connected'}:")
    print(f"  input speed {s['input_speed_rpm']:.1f} rpm, speed ratio {s['speed_ratio']:.3f} "
          f"(gearbox {RATIO:.3f}), fan torque / coupling torque {s['torque_ratio']:.3f}")
    print(f"  fan torque {s['fan_torque']:.1f} N.m, output speed ripple {100 * s['output_speed_ripple']:.2f} %")


if __name__ == "__main__":
    main()
