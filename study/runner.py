"""Runs one case as an FMI 2.0 co-simulation of the FMU with fmpy, on whatever dask worker gets it.

The FMU (and the gearbox file, if any) travel as bytes (`FmuPayload`), so a worker needs no
shared file system: each worker process unpacks them once (`ExtractedFmu`, made by the worker
plugin of study/sweep.py) and every case it runs reuses that folder and the model description read
there. Only fmpy's public API is used.

Two drivers, both fmpy co-simulation with a fixed communication step of 1/(fs * oversample):
- "slave": fmpy's low-level FMU2Slave (instantiate, set parameters, doStep + getReal per step);
- "simulate_fmu": fmpy.simulate_fmu with output_interval = step_size = 1/(fs * oversample).
They give the same samples; `--driver` picks one (docs/study.md reports which is faster).

Anti-aliasing: the FMU's outputs are point samples of the state, and the carrier accelerations
carry content up to the model's highest modes (tens of kHz). Sampled straight at 10240 Hz, that
content folds back below 5120 Hz (measured: healthy "lines" at 27, 150, 575 and 1575 Hz that vanish
at 81920 Hz). So the FMU is stepped `oversample` times faster than fs and the record is decimated
to fs with a zero-phase FIR low-pass (scipy.signal.decimate), as a data-acquisition system's
anti-alias filter would do. `oversample = 1` gives the raw point samples.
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
    outputs: tuple[str, ...] = field(default=CARRIER_OUTPUTS + SHAFT_OUTPUTS)
    oversample: int = 8  # FMU steps per output sample (anti-aliasing; see the module doc)
    # A gearbox description TOML for this run (an ensemble draw, study/ensemble.py). It travels
    # with the task and each worker writes it once into its FMU folder; None: the payload's
    # `--gearbox` file, or the FMU's built-in description.
    gearbox_text: str | None = None

    # Output samples simulated after the analysed window and dropped, so that the decimation
    # filter's end effects fall outside it (its start effects fall in the discarded transient).
    TAIL = 64

    @property
    def n_discard(self) -> int:
        return int(round(self.discard * self.fs))

    @property
    def n_analysed(self) -> int:
        return int(round(self.analysed * self.fs))

    @property
    def n_tail(self) -> int:
        return self.TAIL if self.oversample > 1 else 0

    @property
    def n_samples(self) -> int:
        """Output samples simulated at fs: transient, analysed window and filter tail."""
        return self.n_discard + self.n_analysed + self.n_tail

    @property
    def n_steps(self) -> int:
        """FMU communication steps."""
        return self.n_samples * self.oversample

    @property
    def step(self) -> float:
        return 1.0 / (self.fs * self.oversample)

    @property
    def stop_time(self) -> float:
        return self.n_steps * self.step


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
        errors = [m for st, m in self.messages if st >= 3] or [m for _, m in self.messages[-3:]]
        said = f": {'; '.join(errors)[-1500:]}" if errors else ""
        return CaseFailed(f"{exc.function}{where} returned status {exc.status}{said}")


def _run_slave(fmu: ExtractedFmu, start: dict, settings: RunSettings) -> np.ndarray:
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import FMU2Slave

    md = fmu.description
    if md.coSimulation is None:
        raise CaseFailed("the FMU has no co-simulation interface")
    by_name = fmu.variables
    missing = [n for n in list(start) + list(settings.outputs) if n not in by_name]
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
            slave.setupExperiment(startTime=0.0, stopTime=settings.stop_time)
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
        out = _step_loop(slave, [by_name[n].valueReference for n in settings.outputs], settings, log)
        slave.terminate()
    finally:
        slave.freeInstance()
    return out


def _step_loop(slave, vrs: list[int], settings: RunSettings, log: FmuLog | None = None) -> np.ndarray:
    """doStep + getReal for every sample, written straight into a preallocated array.

    Calls fmpy's public wrappers of the C functions (FMU2Slave.fmi2DoStep, .fmi2GetReal) with
    ctypes arrays built once, instead of FMU2Slave.doStep/getReal, which build new arrays and
    lists on every call. fmpy checks every status (above fmi2Warning raises FMICallException)."""
    from ctypes import POINTER, c_double, cast

    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import fmi2True, fmi2ValueReference

    do_step = slave.fmi2DoStep
    get_real = slave.fmi2GetReal
    n = len(vrs)
    vr_arr = (fmi2ValueReference * n)(*vrs)
    out = np.empty((settings.n_steps, n), dtype=np.float64)
    base = out.ctypes.data
    row_bytes = n * np.dtype(np.float64).itemsize
    h = settings.step
    comp = slave.component
    k = 0
    try:
        for k in range(settings.n_steps):
            # The time is computed from the step index so that it does not drift.
            do_step(comp, k * h, h, fmi2True)
            get_real(comp, vr_arr, n, cast(base + k * row_bytes, POINTER(c_double)))
    except FMICallException as e:
        where = f" in step {k} (t = {k * h:.6g} s)"
        if log is not None:
            raise log.failure(e, where) from e
        raise CaseFailed(f"{e.function}{where} returned status {e.status}") from e
    return out


def _run_simulate_fmu(fmu: ExtractedFmu, start: dict, settings: RunSettings) -> np.ndarray:
    from fmpy import simulate_fmu

    h = settings.step
    res = simulate_fmu(
        fmu.unzip_dir,
        start_values=start,
        stop_time=settings.stop_time,
        step_size=h,
        output_interval=h,
        output=list(settings.outputs),
        fmi_type="CoSimulation",
        model_description=fmu.description,
    )
    # Row 0 is t = 0; the rest are the communication points h, 2h, ...
    out = np.column_stack([res[n] for n in settings.outputs])[1:]
    return out


def run_fmu(case: Case, settings: RunSettings, fmu: ExtractedFmu | None) -> dict[str, np.ndarray]:
    """Simulates `case` on the unpacked FMU and returns the analysed window (transient dropped)
    of every output."""
    if fmu is None:
        raise CaseFailed("no FMU was given to the runner")
    gearbox = fmu.gearbox_file(settings.gearbox_text) if settings.gearbox_text is not None else fmu.gearbox_path
    start = _start_values(case, settings, gearbox)
    if settings.driver == "slave":
        out = _run_slave(fmu, start, settings)
    elif settings.driver == "simulate_fmu":
        out = _run_simulate_fmu(fmu, start, settings)
    else:
        raise CaseFailed(f"unknown driver {settings.driver!r} (slave or simulate_fmu)")
    if out.shape[0] < settings.n_steps:
        raise CaseFailed(f"{out.shape[0]} steps came back, {settings.n_steps} needed")
    out = decimate_to_fs(out[: settings.n_steps], settings.oversample)
    end = settings.n_discard + settings.n_analysed
    window = out[settings.n_discard : end]
    return {name: window[:, i].copy() for i, name in enumerate(settings.outputs)}


def decimate_to_fs(steps: np.ndarray, oversample: int) -> np.ndarray:
    """Every `oversample`-th sample of a zero-phase FIR low-passed copy of `steps` (rows = time),
    the filter's cut-off at 0.8 of the output Nyquist frequency (scipy.signal.decimate)."""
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
