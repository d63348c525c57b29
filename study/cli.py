"""Command line of the crack study and the `run_study` function it calls (also used by tests)."""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import shutil
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from study import cases as cs
from study.claims import FAILS, HOLDS, evaluate_claims
from study.evaluate import column_order, evaluate
from study.gearbox import Gearbox, GearboxError, load_gearbox
from study.runner import FmuPayload, RunSettings, Runner, run_fmu
from study.sweep import run_sweep

# Defaults and where they come from (docs/study.md repeats them).
DEFAULT_FMU = Path("fmu/PlanetaryGearbox.fmu")
DEFAULT_OUT = Path("out/study")
DEFAULT_FS = 10240.0  # Hz: the paper's sampling rate (section 4, rig); Table 1 (simulation) is missing
DEFAULT_DISCARD = 0.1  # s: the paper discards the first 0.1 s as start-up (section 3.1, Figs. 5-6)
DEFAULT_ANALYSED = 1.0  # s: assumed; 1 Hz resolution, 5 turns of carrier 1 (f_c1 = 5 Hz)
QUICK_ANALYSED = 0.2  # s: one turn of carrier 1; every stage-1 line (multiples of 5 Hz) on a bin
DEFAULT_INPUT_HZ = 30.0  # Hz: the paper's input speed (section 3, section 4)
# The paper's Table 1 (simulation settings) is missing, so the load is assumed: 10 N.m on the
# stage-1 sun, about the rated torque of a 2.2 kW (3 hp) drive motor at 1800 rpm (11.7 N.m), a
# motor size assumed for a laboratory drivetrain simulator like the paper's rig. The brake torque on the
# output is that times the overall ratio (lossless), computed from the description.
DEFAULT_SUN_TORQUE = 10.0  # N.m
# FMU steps per output sample, decimated with an anti-alias filter (study/runner.py): at 8 x 10240
# Hz the aliases measured at 10240 Hz (healthy lines at 27, 150, 575, 1575 Hz) are gone.
DEFAULT_OVERSAMPLE = 8


@dataclass
class StudyConfig:
    fmu: Path = DEFAULT_FMU
    out: Path = DEFAULT_OUT
    gearbox: Path | None = None
    fs: float = DEFAULT_FS
    discard: float = DEFAULT_DISCARD
    analysed: float | None = None  # None: DEFAULT_ANALYSED, or QUICK_ANALYSED with quick
    input_hz: float = DEFAULT_INPUT_HZ
    load_torque: float | None = None
    quick: bool = False
    scheduler: str | None = None
    workers: int | None = None
    driver: str = "slave"
    processes: bool = True
    progress: bool = True
    strict: bool = False
    oversample: int = DEFAULT_OVERSAMPLE
    fresh: bool = False  # run every case, ignoring the finished runs stored in out/runs


def parse_args(argv: list[str] | None) -> StudyConfig:
    p = argparse.ArgumentParser(
        prog="python -m study",
        description="The paper's crack study on the FMU: sweep on dask, spectra, sidebands, "
        "condition indicators, figures and report.html (docs/study.md).",
    )
    p.add_argument("--fmu", type=Path, default=DEFAULT_FMU, help="the FMU (default %(default)s)")
    p.add_argument("--gearbox", type=Path, help="gearbox description TOML (default: the FMU's built-in)")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output folder (default %(default)s)")
    p.add_argument("--fs", type=float, default=DEFAULT_FS, help="sampling rate = 1/communication step, Hz (default %(default)g, the paper's)")
    p.add_argument("--discard", type=float, default=DEFAULT_DISCARD, help="start-up transient dropped, s (default %(default)g, the paper's)")
    p.add_argument("--analysed", type=float, help=f"analysed length after the transient, s (default {DEFAULT_ANALYSED:g}; {QUICK_ANALYSED:g} with --quick)")
    p.add_argument("--input-hz", type=float, default=DEFAULT_INPUT_HZ, help="input shaft speed, Hz (default %(default)g, the paper's)")
    p.add_argument("--load-torque", type=float, help=f"brake torque on the output shaft, N.m (default: {DEFAULT_SUN_TORQUE:g} N.m on the sun times the overall ratio, 274.3 N.m for the paper's gearbox)")
    p.add_argument("--quick", action="store_true", help="reduced sweep (6 runs) and a shorter record")
    p.add_argument("--scheduler", help="address of an existing dask scheduler (default: a LocalCluster here)")
    p.add_argument("--workers", type=int, help="LocalCluster worker processes (default: the number of cores)")
    p.add_argument("--driver", choices=("slave", "simulate_fmu"), default="slave", help="fmpy driver (default %(default)s, the faster one here)")
    p.add_argument("--oversample", type=int, default=DEFAULT_OVERSAMPLE, help="FMU steps per output sample, decimated through an anti-alias low-pass (default %(default)s; 1: raw point samples, which alias)")
    p.add_argument("--strict", action="store_true", help="exit non-zero if any case fails")
    p.add_argument("--fresh", action="store_true", help="run every case again (default: a rerun loads the cases finished in OUT/runs with the same FMU, settings and runner)")
    p.add_argument("--no-progress", dest="progress", action="store_false", help="no progress bar")
    a = p.parse_args(argv)
    cfg = StudyConfig(
        fmu=a.fmu, out=a.out, gearbox=a.gearbox, fs=a.fs, discard=a.discard, analysed=a.analysed,
        input_hz=a.input_hz, load_torque=a.load_torque, quick=a.quick, scheduler=a.scheduler,
        workers=a.workers, driver=a.driver, progress=a.progress, strict=a.strict,
        oversample=a.oversample, fresh=a.fresh,
    )
    validate(cfg, p.error)
    return cfg


def validate(cfg: StudyConfig, error) -> None:
    for name in ("fs", "input_hz"):
        v = getattr(cfg, name)
        if not (math.isfinite(v) and v > 0):
            error(f"--{name.replace('_', '-')} must be a positive number, got {v}")
    if not (math.isfinite(cfg.discard) and cfg.discard >= 0):
        error(f"--discard must be >= 0 s, got {cfg.discard}")
    if cfg.analysed is not None and not (math.isfinite(cfg.analysed) and cfg.analysed > 0):
        error(f"--analysed must be a positive number of seconds, got {cfg.analysed}")
    if cfg.oversample < 1:
        error(f"--oversample must be >= 1, got {cfg.oversample}")
    if cfg.workers is not None and cfg.workers < 1:
        error(f"--workers must be >= 1, got {cfg.workers}")


def run_study(cfg: StudyConfig, runner: Runner | None = None, gearbox: Gearbox | None = None) -> int:
    """Runs the study and writes the outputs; returns the exit status (docs/study.md)."""
    t_start = time.perf_counter()
    out = Path(cfg.out)
    out.mkdir(parents=True, exist_ok=True)
    analysed = cfg.analysed or (QUICK_ANALYSED if cfg.quick else DEFAULT_ANALYSED)
    fmu_bytes = None
    if runner is None:
        runner = run_fmu
        if not Path(cfg.fmu).is_file():
            print(f"error: FMU {cfg.fmu} not found (build it with `make fmu`)", file=sys.stderr)
            return 2
        fmu_bytes = Path(cfg.fmu).read_bytes()
    if gearbox is None:
        try:
            gearbox = load_gearbox(Path(cfg.fmu), cfg.gearbox)
        except GearboxError as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
    payload = None
    if fmu_bytes is not None:
        payload = FmuPayload(fmu_bytes, Path(cfg.gearbox).read_text() if cfg.gearbox else None)
    freqs = gearbox.characteristic(cfg.input_hz)
    if 3 * freqs["f_m1"] + freqs["f_g"] >= cfg.fs / 2:
        print(f"error: 3 f_m1 + f_g = {3 * freqs['f_m1'] + freqs['f_g']:g} Hz is above the Nyquist "
              f"frequency {cfg.fs / 2:g} Hz of --fs {cfg.fs:g}", file=sys.stderr)
        return 2
    n_stages = len(gearbox.stages)
    ratio = freqs["f_r1"] / freqs[f"f_c{n_stages}"]
    load_torque = cfg.load_torque if cfg.load_torque is not None else DEFAULT_SUN_TORQUE * ratio
    settings = RunSettings(
        fs=cfg.fs,
        discard=cfg.discard,
        analysed=analysed,
        input_speed=2 * math.pi * cfg.input_hz,
        load_torque=load_torque,
        driver=cfg.driver,
        oversample=cfg.oversample,
    )
    case_list = cs.quick_sweep() if cfg.quick else cs.full_sweep()
    runs = out / "runs"
    if cfg.fresh:
        shutil.rmtree(runs, ignore_errors=True)
    sweep = run_sweep(
        case_list, settings, runner, payload, scheduler=cfg.scheduler, n_workers=cfg.workers,
        processes=cfg.processes, progress=cfg.progress, store=runs,
    )
    if sweep.resumed:
        print(f"{sweep.resumed} of {len(case_list)} cases loaded from {runs} (finished earlier with "
              "the same FMU, settings and runner; --fresh runs them again)")
    order = cs.in_order(case_list, cs.depth_major()) + [c for c in case_list if not c.flexible]
    t0 = settings.n_discard / cfg.fs + 1 / cfg.fs  # the first kept sample is step n_discard + 1
    data = evaluate(cfg.fs, freqs, sweep.results, sweep.failures, order, t0=t0)

    if not data.rows.empty:
        data.rows[column_order(data.rows)].to_csv(out / "cases.csv", index=False)
    if data.signals:
        np.savez_compressed(
            out / "signals.npz",
            fs=cfg.fs,
            t0=t0,
            **{f"{c.case_id}__{k}": v for c, sig in data.signals.items() for k, v in sig.items()},
        )
    claims = evaluate_claims(data) if data.spectra else []
    from study.figures import draw_all

    t_fig = time.perf_counter()
    figures = draw_all(data, out) if data.spectra else []
    figures_s = time.perf_counter() - t_fig

    wall = time.perf_counter() - t_start
    n_ok = len(sweep.results)
    cores = sweep.n_threads or 1
    run_times = [r["wall_s"] for r in sweep.results.values()]
    timing = {
        "wall_s": wall,
        "sweep_wall_s": sweep.sweep_wall_s,
        "cluster_start_s": sweep.cluster_start_s,
        "figures_s": figures_s,
        "cases_total": len(case_list),
        "cases_ok": n_ok,
        "cases_failed": len(sweep.failures),
        "cases_resumed": sweep.resumed,
        "n_workers": sweep.n_workers,
        "cores": cores,
        "cases_per_s": n_ok / sweep.sweep_wall_s if sweep.sweep_wall_s else 0.0,
        "cases_per_s_per_core": n_ok / sweep.sweep_wall_s / cores if sweep.sweep_wall_s else 0.0,
        "mean_case_s": float(np.mean(run_times)) if run_times else float("nan"),
        "max_case_s": float(np.max(run_times)) if run_times else float("nan"),
        "simulated_s_per_case": settings.stop_time,
        "realtime_factor": settings.stop_time / float(np.mean(run_times)) if run_times else float("nan"),
        "driver": cfg.driver,
        "quick": cfg.quick,
        "scheduler": sweep.scheduler,
        "host": platform.node(),
        "machine": platform.machine(),
        "python": platform.python_version(),
        "cpu_count": os.cpu_count(),
    }
    (out / "timing.json").write_text(json.dumps(timing, indent=2))
    settings_shown = {
        "FMU": str(cfg.fmu),
        "gearbox description": gearbox.source,
        "sampling rate fs [Hz]": cfg.fs,
        "FMU steps per sample (anti-alias oversampling)": cfg.oversample,
        "discarded start-up [s]": cfg.discard,
        "analysed length [s]": analysed,
        "stop time [s]": settings.stop_time,
        "input speed [Hz]": cfg.input_hz,
        "load torque [N.m]": load_torque if cfg.load_torque is not None else f"{load_torque:.4g} (assumed: {DEFAULT_SUN_TORQUE:g} N.m on the sun x ratio {ratio:.4g})",
        "drive mode": "speed (1)",
        "spectrum": "one-sided, periodic Hann, amplitude-scaled (sine A reads A)",
        "dB reference": "1 rad/s²",
        "driver": f"fmpy {cfg.driver}",
        "cases": f"{len(case_list)} ({'quick' if cfg.quick else 'full'} sweep)",
    }
    from study.report import write_report

    write_report(out, claims, figures, data.rows, freqs, settings_shown, timing, sweep.failures, cfg.quick)
    (out / "claims.json").write_text(json.dumps([c.__dict__ for c in claims], indent=2))

    for c in claims:
        print(f"[{c.verdict:^13}] {c.key}: {c.measured}")
    print(f"{n_ok}/{len(case_list)} cases in {sweep.sweep_wall_s:.1f} s sweep, {wall:.1f} s total; "
          f"{sum(c.verdict == HOLDS for c in claims)} claims hold, "
          f"{sum(c.verdict == FAILS for c in claims)} do not; report: {out / 'report.html'}")
    for f in sweep.failures:
        print(f"FAILED {f['label']} ({f['case_id']}) {f['parameters']}: {f['error']}", file=sys.stderr)
    if n_ok == 0:
        print("error: every case failed", file=sys.stderr)
        return 1
    if cs.HEALTHY not in sweep.results:
        print("error: the healthy reference case failed: no relative change can be computed", file=sys.stderr)
        return 1
    if cfg.strict and sweep.failures:
        return 1
    return 0


def main(argv: list[str] | None = None) -> int:
    return run_study(parse_args(argv))
