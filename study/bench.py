"""Which fmpy driver is faster for one study run: `python -m study.bench [--fmu F] [--repeat N]`.

Runs the healthy flexible case with both drivers in this process (no dask), prints the best wall
time of each and checks that both return the same samples. A benchmark script, not a test.
"""

from __future__ import annotations

import argparse
import json
import math
import tempfile
import time
from pathlib import Path

import numpy as np

from study.cases import HEALTHY
from study.cli import DEFAULT_ANALYSED, DEFAULT_DISCARD, DEFAULT_FMU, DEFAULT_FS, DEFAULT_SUN_TORQUE
from study.gearbox import load_gearbox
from study.runner import ExtractedFmu, FmuPayload, RunSettings, run_fmu


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m study.bench")
    p.add_argument("--fmu", type=Path, default=DEFAULT_FMU)
    p.add_argument("--analysed", type=float, default=DEFAULT_ANALYSED)
    p.add_argument("--repeat", type=int, default=3)
    a = p.parse_args(argv)
    tmp = tempfile.TemporaryDirectory(prefix="study-bench-")
    fmu = ExtractedFmu(FmuPayload(a.fmu.read_bytes()), tmp.name)  # unpacked once, as on a worker
    f = load_gearbox(a.fmu).characteristic(30.0)
    result = {}
    samples = {}
    for driver in ("slave", "simulate_fmu"):
        s = RunSettings(
            fs=DEFAULT_FS, discard=DEFAULT_DISCARD, analysed=a.analysed,
            input_speed=2 * math.pi * 30.0, load_torque=DEFAULT_SUN_TORQUE * 30.0 / f["f_c2"],
            driver=driver,
        )
        times = []
        for _ in range(a.repeat):
            t0 = time.perf_counter()
            samples[driver] = run_fmu(HEALTHY, s, fmu)
            times.append(time.perf_counter() - t0)
        result[driver] = {"best_s": min(times), "all_s": times, "simulated_s": s.stop_time}
        print(f"{driver:>13}: best {min(times):.3f} s of {a.repeat} for {s.stop_time:g} s simulated")
    diff = max(
        float(np.max(np.abs(samples["slave"][k] - samples["simulate_fmu"][k]))
              / max(float(np.max(np.abs(samples["slave"][k]))), 1e-300))
        for k in samples["slave"]
    )
    result["max_relative_difference"] = diff
    print(f"max |slave - simulate_fmu| / max |slave| over all outputs: {diff:.3g}")
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
