"""A synthetic stand-in for the FMU, for testing the sweep, analysis and report machinery only.

It is never the default runner and is not reachable from the command line. Its signals have a
known content: stage-1 mesh harmonics (strongest at 3, 6, 9 f_m1), crack sidebands k f_m1 +- f_g
whose amplitude grows with the crack, a crack impulse train at f_g that raises RMS and kurtosis,
stage-2 mesh harmonics 100x smaller, and a small deterministic noise floor.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from study.cases import Case
from study.gearbox import Gearbox, StageTeeth
from study.runner import CARRIER_OUTPUTS, SHAFT_OUTPUTS, CaseFailed, ExtractedFmu, RunSettings

PAPER_TEETH = Gearbox(
    name="synthetic",
    stages=(StageTeeth(20, 40, 100, 3), StageTeeth(28, 36, 100, 4)),
    crack_stage=0,
    source="synthetic",
)


def crack_severity(case: Case) -> float:
    """0 for healthy, growing with depth and width (through = 12 mm equivalent)."""
    if case.healthy:
        return 0.0
    width = 12e-3 if case.width is None else case.width
    return case.depth * width / 10e-3


@dataclass(frozen=True)
class SyntheticRunner:
    fail_labels: tuple[str, ...] = ()  # cases that raise, to test failure handling
    crack_gain: float = 1.0  # 0: the crack leaves no trace (the claims must then fail)
    delay_s: float = 0.0  # seconds each run takes at least (to interrupt a sweep part-way)
    log: str | None = None  # file to which each finished run appends its case_id

    def __call__(self, case: Case, settings: RunSettings, fmu: ExtractedFmu | None) -> dict:
        if case.label in self.fail_labels:
            raise CaseFailed(f"synthetic failure of {case.label}")
        f = PAPER_TEETH.characteristic(settings.input_speed / (2 * np.pi))
        n = settings.n_analysed
        t = (settings.n_discard + 1 + np.arange(n)) / settings.fs
        s = self.crack_gain * crack_severity(case)
        gain = 3.0 if not case.flexible else 1.0
        c1 = np.zeros(n)
        for k in range(1, 10):
            a = (100.0 if k % 3 == 0 else 10.0) * gain
            c1 += a * np.sin(2 * np.pi * k * f["f_m1"] * t + 0.1 * k)
            if case.flexible:
                for h in (-1, 1):
                    c1 += 20.0 * s * np.sin(2 * np.pi * (k * f["f_m1"] + h * f["f_g"]) * t)
        # A short impulse at each passage of the cracked tooth: raises RMS and kurtosis.
        phase = (t * f["f_g"]) % 1.0
        c1 += 400.0 * s * np.exp(-(((phase - 0.5) / 0.01) ** 2))
        rng = np.random.default_rng(12345)
        c1 += 0.01 * rng.standard_normal(n)
        c2 = sum(1.0 * np.sin(2 * np.pi * k * f["f_m2"] * t) for k in range(1, 5))
        c2 = c2 + 0.001 * rng.standard_normal(n)
        out = {CARRIER_OUTPUTS[0]: c1, CARRIER_OUTPUTS[1]: c2}
        speeds = {
            "input_shaft_speed": settings.input_speed,
            "output_shaft_speed": settings.input_speed * f["f_c2"] / f["f_r1"],
            "input_shaft_torque": 1.0,
            "output_shaft_torque": f["f_r1"] / f["f_c2"],
        }
        for name in SHAFT_OUTPUTS:
            out[name] = np.full(n, speeds[name])
        if self.delay_s:
            time.sleep(self.delay_s)
        if self.log is not None:
            with open(self.log, "a") as f:
                f.write(case.case_id + "\n")
        return out
