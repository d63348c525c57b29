"""Distributes the cases over dask.distributed and collects what comes back.

Default: a LocalCluster on this machine, worker processes with one thread each, as many workers
as cores (each FMU run is single-threaded, so more threads per worker would only contend).
`scheduler` connects to an existing cluster instead. A failed case is recorded with its
parameters and the error; the other cases go on. With a `store` (study/store.py) every result is
written as it arrives, and the cases already stored are loaded instead of run.

The scheduler and workers need only the third-party packages of requirements.txt, not this
package and not the submitter's files (docs/study.md, "On a cluster"):
- the code travels pickled by value (cloudpickle): every task is wrapped in `ByValue`, so the
  scheduler and the workers rebuild the study's functions and classes from the task itself;
- the FMU travels in a worker plugin (`FmuPlugin`): the scheduler hands it to every worker,
  present or joining later, and its `setup` unpacks the FMU once per worker process.
"""

from __future__ import annotations

import functools
import logging
import os
import shutil
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

import cloudpickle
from distributed.diagnostics.plugin import WorkerPlugin

from study.cases import Case
from study.runner import ExtractedFmu, FmuPayload, Runner, RunSettings, timed_run
from study.store import RunStore


@dataclass
class SweepResult:
    results: dict[Case, dict] = field(default_factory=dict)  # case -> timed_run's dict
    failures: list[dict] = field(default_factory=list)  # case, parameters, error
    cluster_start_s: float = 0.0
    sweep_wall_s: float = 0.0
    n_workers: int = 0
    n_threads: int = 0
    scheduler: str = ""
    resumed: int = 0  # cases loaded from the store instead of run


def _failure(case: Case, exc: BaseException) -> dict:
    return {
        "case": case,
        "case_id": case.case_id,
        "label": case.label,
        "parameters": case.start_values(),
        "error": f"{type(exc).__name__}: {exc}",
        "traceback": "".join(traceback.format_exception(exc))[-4000:],
    }


class FmuPlugin(WorkerPlugin):
    """The FMU for every worker: `setup` runs once in each worker process (and in each worker that
    joins later) and unpacks the payload into the worker's local directory; `teardown` removes it."""

    def __init__(self, payload: FmuPayload):
        self.payload = payload
        self.name = f"planetary-gearbox-fmu-{payload.digest[:16]}"
        self.fmu: ExtractedFmu | None = None

    def setup(self, worker) -> None:
        self.fmu = ExtractedFmu(self.payload, Path(worker.local_directory) / self.name)

    def teardown(self, worker) -> None:
        if self.fmu is not None:
            shutil.rmtree(self.fmu.directory, ignore_errors=True)


def run_case(runner: Runner, case: Case, settings: RunSettings, plugin: str | None) -> dict:
    """The task: one case on the FMU that the worker plugin `plugin` unpacked in this process."""
    fmu = None
    if plugin is not None:
        from distributed import get_worker

        fmu = get_worker().plugins[plugin].fmu
    result = timed_run(runner, case, settings, fmu)
    result["fmu_dir"] = str(fmu.directory) if fmu is not None else None
    return result


class ByValue:
    """A callable that pickles as `cloudpickle.loads(<its cloudpickle bytes>)`.

    dask pickles a task graph with the standard pickler, which refers to the study's functions by
    module name, so a scheduler without this package cannot even read the graph. Wrapped, the
    graph refers only to cloudpickle; the bytes carry the code of the study package by value."""

    def __init__(self, fn):
        self.fn = fn

    def __call__(self, *args, **kwargs):
        return self.fn(*args, **kwargs)

    def __reduce__(self):
        return cloudpickle.loads, (cloudpickle.dumps(self.fn),)


def ship_code_by_value() -> None:
    """From now on cloudpickle copies the study package's code into what it pickles. Each loaded
    submodule is named too: dask picks cloudpickle for an object (the worker plugin) only when
    the object's own module is in cloudpickle's registry."""
    package = __name__.partition(".")[0]
    registered = set(cloudpickle.list_registry_pickle_by_value())
    for name, module in list(sys.modules.items()):
        if (name == package or name.startswith(package + ".")) and name not in registered:
            cloudpickle.register_pickle_by_value(module)


def run_sweep(
    cases: list[Case],
    settings: RunSettings,
    runner: Runner,
    payload: FmuPayload | None,
    scheduler: str | None = None,
    n_workers: int | None = None,
    processes: bool = True,
    progress: bool = True,
    store: Path | None = None,
) -> SweepResult:
    from distributed import Client, LocalCluster, as_completed

    out = SweepResult()
    runs = RunStore(store, settings, runner, payload) if store is not None else None
    todo = []
    for case in cases:
        stored = runs.load(case) if runs is not None else None
        if stored is not None:
            out.results[case] = stored
        else:
            todo.append(case)
    out.resumed = len(out.results)
    if not todo:
        return out
    t0 = time.perf_counter()
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        n = n_workers or os.cpu_count() or 1
        cluster = LocalCluster(
            n_workers=min(n, len(todo)),
            threads_per_worker=1,
            processes=processes,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        )
        client = Client(cluster)
    try:
        out.cluster_start_s = time.perf_counter() - t0
        nthreads = client.nthreads()
        out.n_workers = len(nthreads)
        out.n_threads = sum(nthreads.values())
        out.scheduler = client.scheduler.address
        t1 = time.perf_counter()
        ship_code_by_value()
        plugin = None
        if payload is not None:
            plugin = FmuPlugin(payload)
            client.register_plugin(plugin)
        plugin_name = plugin.name if plugin is not None else None
        futures = {
            client.submit(
                ByValue(functools.partial(run_case, runner, case, settings, plugin_name)),
                key=f"case-{case.case_id}",
                pure=False,
            ): case
            for case in todo
        }
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=len(cases), initial=out.resumed, desc="crack study", unit="case")
        for fut in as_completed(futures):
            case = futures[fut]
            try:
                result = fut.result()
            except Exception as exc:  # noqa: BLE001 - every failure is reported, none is fatal
                out.failures.append(_failure(case, exc))
                if runs is not None:
                    runs.save_failure(case, out.failures[-1])
                if bar is not None:
                    bar.write(f"FAILED {case.label} ({case.case_id}): {exc}")
            else:
                out.results[case] = result
                if runs is not None:
                    runs.save(case, result)
            if bar is not None:
                bar.set_postfix_str(case.label)
                bar.update()
        if bar is not None:
            bar.close()
        out.sweep_wall_s = time.perf_counter() - t1
        if plugin is not None:
            client.unregister_worker_plugin(plugin.name)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return out
