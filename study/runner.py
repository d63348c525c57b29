"""Runs one case as an FMI 2.0 co-simulation of the FMU with fmpy, on whatever dask worker gets it.

The FMU (and the gearbox file, if any) travel as bytes (`FmuPayload`), so a worker needs no
shared file system: each worker process unpacks them once (`ExtractedFmu`, made by the worker
plugin of study/sweep.py) and every case it runs reuses that folder and the model description read
there.

The FMU is stepped at the analysis rate, h = 1/fs, and its anti-aliased outputs are read: the
carrier accelerations and the housing sensors go through the FMU's own anti-alias low-pass on its
internal substeps (docs/sensors.md: passband to 0.4 fs, 80 dB from 0.5 fs up), so the samples at
fs are alias-free with no oversampling here. That filter is linear-phase with a group delay of
`antialias_delay` (27 steps at 1/10240 s, 28 at 1/20480 s, read from the FMU after the first
step): the run goes on for that many steps after the analysed window, and each filtered output
is taken that many samples later than the point outputs (shaft speeds and torques), so that
every analysed sample of every output belongs to the same instant, t = (n_discard + 1 + i) / fs.

Two drivers, both fixed-step co-simulation at h:
- "slave": instantiation and setup through fmpy's FMU2Slave; the step loop calls the FMU's
  fmi2DoStep and fmi2GetReal through ctypes prototypes of the library fmpy loaded (`slave.dll`),
  with one getReal per step for every output, written straight into a preallocated array, and
  checks each status itself (docs/study.md: what each layer costs);
- "simulate_fmu": fmpy.simulate_fmu with output_interval = step_size = h.
They give the same samples; `--driver` picks one.
"""

from __future__ import annotations

import hashlib
import math
import os
import socket
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from study.cases import Case

CARRIER_OUTPUTS = ("carrier1_angular_acceleration", "carrier2_angular_acceleration")
# The housing sensors on the stage-1 and stage-2 rings (docs/sensors.md), anti-aliased like the
# carriers.
HOUSING_OUTPUTS = ("housing1_vibration", "housing2_vibration")
# The outputs that pass the FMU's anti-alias low-pass and lag by its group delay.
FILTERED_OUTPUTS = CARRIER_OUTPUTS + HOUSING_OUTPUTS
DELAY_OUTPUT = "antialias_delay"
SHAFT_OUTPUTS = (
    "input_shaft_speed",
    "output_shaft_speed",
    "input_shaft_torque",
    "output_shaft_torque",
)
DRIVE_MODE_SPEED = 1  # FMU parameter drive_mode: 1 = speed-driven input, 2 = torque-driven


class CaseFailed(RuntimeError):
    """A run did not produce usable samples; the message names the case and the reason."""


@dataclass(frozen=True)
class RunSettings:
    fs: float  # sampling rate = 1 / communication step, Hz
    discard: float  # start-up transient dropped, s
    analysed: float  # analysed length kept after the transient, s
    input_speed: float  # rad/s
    load_torque: float | None = None  # N.m; None: the FMU's default
    driver: str = "slave"
    outputs: tuple[str, ...] = field(default=FILTERED_OUTPUTS + SHAFT_OUTPUTS)
    # A gearbox description TOML for this run (an ensemble draw, study/ensemble.py). It travels
    # with the task and each worker writes it once into its FMU folder; None: the payload's
    # `--gearbox` file, or the FMU's built-in description.
    gearbox_text: str | None = None

    # Most steps of filter delay a run allows for (the simulate_fmu driver simulates this many
    # after the window; the slave driver only the delay the FMU states): 26 to 29 at the usual
    # steps (docs/sensors.md).
    MAX_DELAY = 64

    @property
    def n_discard(self) -> int:
        return int(round(self.discard * self.fs))

    @property
    def n_analysed(self) -> int:
        return int(round(self.analysed * self.fs))

    @property
    def n_samples(self) -> int:
        """Steps to the end of the analysed window (transient and window), before the delay."""
        return self.n_discard + self.n_analysed

    @property
    def step(self) -> float:
        return 1.0 / self.fs

    @property
    def stop_time(self) -> float:
        """End of the analysed window, s (the run itself goes on for the filter's delay)."""
        return self.n_samples * self.step

    @property
    def filtered(self) -> list[int]:
        """Indices in `outputs` of the outputs that lag by the filter's delay."""
        return [i for i, n in enumerate(self.outputs) if n in FILTERED_OUTPUTS]


@dataclass(frozen=True)
class FmuPayload:
    """What a worker needs besides the code: the FMU's bytes and the `--gearbox` text, if any."""

    fmu: bytes
    gearbox_text: str | None = None  # TOML given with --gearbox (None: the FMU's built-in)

    @property
    def digest(self) -> str:
        """SHA-256 of the FMU and the gearbox text: names the unpacked copy on a worker."""
        h = hashlib.sha256(self.fmu)
        h.update(b"\0" + (self.gearbox_text or "").encode())
        return h.hexdigest()


class ExtractedFmu:
    """The payload unpacked once into `directory`: the FMU extracted, its model description read
    and the gearbox file written. Every case run in the process shares it (read only)."""

    def __init__(self, payload: FmuPayload, directory: str | Path):
        from fmpy import extract, read_model_description

        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        fmu_path = self.directory / "model.fmu"
        fmu_path.write_bytes(payload.fmu)
        self.unzip_dir = str(extract(str(fmu_path), unzipdir=str(self.directory / "unzipped")))
        self.description = read_model_description(str(fmu_path))
        self.variables = {v.name: v for v in self.description.modelVariables}
        self.gearbox_path: str | None = None
        if payload.gearbox_text is not None:
            path = self.directory / "gearbox.toml"
            path.write_text(payload.gearbox_text)
            self.gearbox_path = str(path)

    def gearbox_file(self, text: str) -> str:
        """A file holding `text` in this folder, named by its digest: written by the first run
        that needs it, reused by the others (an ensemble draw's description)."""
        path = self.directory / f"gearbox-{hashlib.sha256(text.encode()).hexdigest()[:16]}.toml"
        if not path.is_file():
            tmp = path.with_suffix(f".{os.getpid()}.part")
            tmp.write_text(text)
            os.replace(tmp, path)
        return str(path)


Runner = Callable[[Case, RunSettings, ExtractedFmu | None], dict[str, np.ndarray]]


def _start_values(case: Case, settings: RunSettings, gearbox_path: str | None) -> dict[str, object]:
    values: dict[str, object] = dict(case.start_values())
    values["drive_mode"] = DRIVE_MODE_SPEED
    values["input_speed"] = float(settings.input_speed)
    if settings.load_torque is not None:
        values["load_torque"] = float(settings.load_torque)
    if gearbox_path is not None:
        values["gearbox_file"] = gearbox_path
    return values


class FmuLog:
    """Callbacks whose logger keeps what the FMU reports (its status categories are on even
    without debug logging), so that a failed call is reported with the FMU's own message (the
    field of a refused gearbox description, the step that diverged) instead of a bare status.
    fmpy's native logger proxy keeps one logger per process, so with two instances stepping in
    one process at once a message may reach the other's log; the study runs one thread per
    worker process, one instance at a time."""

    def __init__(self):
        from ctypes import byref

        from fmpy.fmi2 import (
            calloc,
            fmi2CallbackAllocateMemoryTYPE,
            fmi2CallbackFreeMemoryTYPE,
            fmi2CallbackFunctions,
            fmi2CallbackLoggerTYPE,
            free,
        )
        from fmpy.logging import addLoggerProxy

        self.messages: list[tuple[int, str]] = []

        def logger(env, instance, status, category, message):
            self.messages.append((int(status), message.decode(errors="replace")))

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(cb))  # fmpy's native proxy formats the variadic arguments
        self.callbacks = cb  # kept alive with this object, as long as the instance

    def failure(self, exc, where: str = "") -> CaseFailed:
        """The CaseFailed for an FMICallException, with the FMU's error messages."""
        return self.failed_call(exc.function, exc.status, where)

    def failed_call(self, function: str, status: int, where: str = "") -> CaseFailed:
        """The CaseFailed for a call of `function` that returned `status`, with the FMU's error
        messages (or its last messages when none is an error)."""
        errors = [m for st, m in self.messages if st >= 3] or [m for _, m in self.messages[-3:]]
        said = f": {'; '.join(errors)[-1500:]}" if errors else ""
        return CaseFailed(f"{function}{where} returned status {status}{said}")


def _run_slave(fmu: ExtractedFmu, start: dict, settings: RunSettings) -> tuple[np.ndarray, int]:
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import FMU2Slave

    md = fmu.description
    if md.coSimulation is None:
        raise CaseFailed("the FMU has no co-simulation interface")
    by_name = fmu.variables
    missing = [n for n in list(start) + list(settings.outputs) + [DELAY_OUTPUT] if n not in by_name]
    if missing:
        raise CaseFailed(f"the FMU has no variable(s) {', '.join(missing)}")
    slave = FMU2Slave(
        guid=md.guid,
        unzipDirectory=fmu.unzip_dir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="study",
    )
    log = FmuLog()
    slave.instantiate(callbacks=log.callbacks)
    try:
        try:
            slave.setupExperiment(startTime=0.0)
            for name, value in start.items():
                v = by_name[name]
                if v.type == "Real":
                    slave.setReal([v.valueReference], [float(value)])
                elif v.type in ("Integer", "Enumeration"):
                    slave.setInteger([v.valueReference], [int(value)])
                elif v.type == "Boolean":
                    slave.setBoolean([v.valueReference], [bool(value)])
                else:
                    slave.setString([v.valueReference], [str(value)])
            slave.enterInitializationMode()
            slave.exitInitializationMode()
        except FMICallException as e:
            raise log.failure(e) from e
        vrs = [by_name[n].valueReference for n in settings.outputs]
        out = _step_loop(slave, vrs, by_name[DELAY_OUTPUT].valueReference, settings, log)
        slave.terminate()
    finally:
        slave.freeInstance()
    return out


FMI2_WARNING = 1  # fmi2Status: above it a call failed (fmi2Discard, fmi2Error, fmi2Fatal)


def _prototypes(slave):
    """fmi2DoStep and fmi2GetReal of the loaded FMU library as ctypes functions taking plain
    integers for the instance and the buffers (no per-call wrapper, cast or array object).

    PYFUNCTYPE: the calls keep the GIL (a step takes about 6 us). A CFUNCTYPE call releases and
    retakes it, 22 000 times a run, and each retake can wait for the dask worker's other threads
    (its event loop, its profiler): alternated sweeps under load 4-6 took 4.28 s against 5.19 s
    on average, inside their scatter (docs/performance.md). The FMU's logger callback takes the
    GIL itself, so it works either way."""
    from ctypes import PYFUNCTYPE, c_double, c_int, c_size_t, c_void_p, cast

    do_step = cast(slave.dll.fmi2DoStep, c_void_p).value
    get_real = cast(slave.dll.fmi2GetReal, c_void_p).value
    step_t = PYFUNCTYPE(c_int, c_void_p, c_double, c_double, c_int)
    get_t = PYFUNCTYPE(c_int, c_void_p, c_void_p, c_size_t, c_void_p)
    return step_t(do_step), get_t(get_real)


def _step_loop(slave, vrs: list[int], delay_vr: int, settings: RunSettings,
               log: FmuLog | None = None) -> tuple[np.ndarray, int]:
    """The run at h = 1/fs: the first step, the filter's delay d (steps) read after it, then the
    steps to the end of the window plus d, one fmi2GetReal of every output per step written
    straight into a preallocated array. Returns (the array, d)."""
    from ctypes import c_double

    from fmpy.fmi2 import fmi2True, fmi2ValueReference

    do_step, get_real = _prototypes(slave)
    n = len(vrs)
    vr_arr = (fmi2ValueReference * n)(*vrs)
    vr_ptr = ctypes_address(vr_arr)
    h = settings.step
    comp = slave.component  # the instance pointer, an int (fmi2Component is a c_void_p)

    def failed(function: str, status: int, k: int) -> CaseFailed:
        where = f" in step {k} (t = {k * h:.6g} s)"
        if log is not None:
            return log.failed_call(function, status, where)
        return CaseFailed(f"{function}{where} returned status {status}")

    status = do_step(comp, 0.0, h, fmi2True)
    if status > FMI2_WARNING:
        raise failed("fmi2DoStep", status, 0)
    delay = (c_double * 1)()
    delay_ref = (fmi2ValueReference * 1)(delay_vr)
    get_real(comp, ctypes_address(delay_ref), 1, ctypes_address(delay))
    d = int(round(delay[0] / h))
    if not (0 <= d <= settings.MAX_DELAY and abs(delay[0] - d * h) <= 1e-9 * h + 1e-15):
        raise CaseFailed(f"the FMU states a filter delay of {delay[0]:.6g} s, not a whole number "
                         f"of steps of {h:.6g} s up to {settings.MAX_DELAY}")
    n_steps = settings.n_samples + d
    out = np.empty((n_steps, n), dtype=np.float64)
    base = out.ctypes.data
    row = n * out.itemsize
    status = get_real(comp, vr_ptr, n, base)
    if status > FMI2_WARNING:
        raise failed("fmi2GetReal", status, 0)
    for k in range(1, n_steps):
        # The time is computed from the step index so that it does not drift.
        status = do_step(comp, k * h, h, fmi2True)
        if status > FMI2_WARNING:
            raise failed("fmi2DoStep", status, k)
        status = get_real(comp, vr_ptr, n, base + k * row)
        if status > FMI2_WARNING:
            raise failed("fmi2GetReal", status, k)
    return out, d


def ctypes_address(obj) -> int:
    from ctypes import addressof

    return addressof(obj)


def _run_simulate_fmu(fmu: ExtractedFmu, start: dict, settings: RunSettings) -> tuple[np.ndarray, int]:
    from fmpy import simulate_fmu

    h = settings.step
    names = list(settings.outputs) + [DELAY_OUTPUT]
    res = simulate_fmu(
        fmu.unzip_dir,
        start_values=start,
        stop_time=(settings.n_samples + settings.MAX_DELAY) * h,
        step_size=h,
        output_interval=h,
        output=names,
        fmi_type="CoSimulation",
        model_description=fmu.description,
    )
    # Row 0 is t = 0; the rest are the communication points h, 2h, ...
    out = np.column_stack([res[n] for n in names])[1:]
    d = int(round(out[0, -1] / h))
    return out[:, :-1], d


def align(out: np.ndarray, d: int, settings: RunSettings) -> dict[str, np.ndarray]:
    """The analysed window of every output from the steps `out` (row k: the outputs after step k,
    at t = (k + 1) h): point outputs rows n_discard .. n_discard + n_analysed, filtered ones the
    same rows d later (their value at row k + d is the band-limited signal at row k's time)."""
    lo, hi = settings.n_discard, settings.n_samples
    if out.shape[0] < hi + d:
        raise CaseFailed(f"{out.shape[0]} steps came back, {hi + d} needed")
    filtered = set(settings.filtered)
    return {
        name: out[lo + d * (i in filtered) : hi + d * (i in filtered), i].copy()
        for i, name in enumerate(settings.outputs)
    }


def run_fmu(case: Case, settings: RunSettings, fmu: ExtractedFmu | None) -> dict[str, np.ndarray]:
    """Simulates `case` on the unpacked FMU and returns the analysed window (transient dropped)
    of every output."""
    if fmu is None:
        raise CaseFailed("no FMU was given to the runner")
    gearbox = fmu.gearbox_file(settings.gearbox_text) if settings.gearbox_text is not None else fmu.gearbox_path
    start = _start_values(case, settings, gearbox)
    if settings.driver == "slave":
        out, d = _run_slave(fmu, start, settings)
    elif settings.driver == "simulate_fmu":
        out, d = _run_simulate_fmu(fmu, start, settings)
    else:
        raise CaseFailed(f"unknown driver {settings.driver!r} (slave or simulate_fmu)")
    return align(out, d, settings)


def decimate_to_fs(steps: np.ndarray, oversample: int) -> np.ndarray:
    """Every `oversample`-th sample of a zero-phase FIR low-passed copy of `steps` (rows = time),
    the filter's cut-off at 0.8 of the output Nyquist frequency (scipy.signal.decimate). The
    study steps at fs and needs none of this; a run-to-failure scenario file may still ask for
    oversampling (study/scenario.py)."""
    if oversample == 1:
        return steps
    from scipy.signal import decimate

    # decimate(x, q) keeps samples 0, q, 2q, ...; step k ends at t = (k + 1) h, so shifting by
    # q - 1 makes output sample j the value at t = (j + 1) / fs, as without oversampling.
    shifted = steps[oversample - 1 :]
    return decimate(shifted, oversample, ftype="fir", axis=0, zero_phase=True)[: steps.shape[0] // oversample]


def timed_run(runner: Runner, case: Case, settings: RunSettings, fmu: ExtractedFmu | None) -> dict:
    """What a dask task returns: the signals, the run's own wall time and where it ran.
    Non-finite samples fail the case (they would poison every indicator)."""
    t0, c0 = time.perf_counter(), time.thread_time()
    signals = runner(case, settings, fmu)
    wall = time.perf_counter() - t0
    # CPU time of this thread (the run is single-threaded): the run's cost without the waiting
    # that other processes on a shared host add to its wall time.
    cpu = time.thread_time() - c0
    for name in CARRIER_OUTPUTS:
        if name not in signals:
            raise CaseFailed(f"{case.label} ({case.case_id}): output {name} missing")
        x = np.asarray(signals[name])
        if x.size != settings.n_analysed:
            raise CaseFailed(
                f"{case.label} ({case.case_id}): {name} has {x.size} samples, "
                f"{settings.n_analysed} expected"
            )
        bad = int(np.count_nonzero(~np.isfinite(x)))
        if bad:
            raise CaseFailed(f"{case.label} ({case.case_id}): {name} has {bad} non-finite samples")
    return {
        "signals": signals,
        "wall_s": wall,
        "cpu_s": cpu,
        "worker": f"{socket.gethostname()}:{os.getpid()}",
    }


def default_input_speed(hz: float) -> float:
    return 2.0 * math.pi * hz
