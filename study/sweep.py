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


@dataclass(frozen=True)
class Job:
    """One run: a case under settings of its own (an ensemble draw has its own gearbox text and
    load), filed under `name` (unique in a batch: the dask key and what messages print)."""

    name: str
    case: Case
    settings: RunSettings


@dataclass
class BatchResult:
    results: dict[str, dict] = field(default_factory=dict)  # job name -> timed_run's dict
    failures: dict[str, dict] = field(default_factory=dict)  # job name -> _failure's dict
    cluster_start_s: float = 0.0
    sweep_wall_s: float = 0.0
    n_workers: int = 0
    n_threads: int = 0
    scheduler: str = ""
    resumed: int = 0


def run_jobs(
    jobs: list[Job],
    runner: Runner,
    payload: FmuPayload | None,
    scheduler: str | None = None,
    n_workers: int | None = None,
    processes: bool = True,
    progress: bool = True,
    store: Path | None = None,
    on_done=None,
    keep: bool = True,
    desc: str = "crack study",
) -> BatchResult:
    """Runs every job on dask (stored ones are loaded instead) with one progress bar over all.

    `on_done(job, result, failure)` is called once per job as it finishes or is loaded (result
    None for a failure, failure None for a result); with `keep=False` the results are handed
    only to it, not kept (an ensemble's signals would not fit in memory)."""
    from distributed import Client, LocalCluster, as_completed

    out = BatchResult()
    stores: dict[RunSettings, RunStore] = {}

    def store_of(settings: RunSettings) -> RunStore | None:
        if store is None:
            return None
        if settings not in stores:
            stores[settings] = RunStore(store, settings, runner, payload)
        return stores[settings]

    def done(job: Job, result: dict | None, failure: dict | None) -> None:
        if result is not None and keep:
            out.results[job.name] = result
        if failure is not None:
            out.failures[job.name] = failure
        if on_done is not None:
            on_done(job, result, failure)

    names = [j.name for j in jobs]
    if len(set(names)) != len(names):
        raise ValueError("run_jobs: two jobs share a name")
    todo = []
    for job in jobs:
        runs = store_of(job.settings)
        stored = runs.load(job.case) if runs is not None else None
        if stored is not None:
            out.resumed += 1
            done(job, stored, None)
        else:
            todo.append(job)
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
                ByValue(functools.partial(run_case, runner, job.case, job.settings, plugin_name)),
                key=f"case-{job.name}",
                pure=False,
            ): job
            for job in todo
        }
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=len(jobs), initial=out.resumed, desc=desc, unit="run")
        for fut in as_completed(futures):
            job = futures[fut]
            try:
                result = fut.result()
            except Exception as exc:  # noqa: BLE001 - every failure is reported, none is fatal
                failure = _failure(job.case, exc)
                failure["job"] = job.name
                runs = store_of(job.settings)
                if runs is not None:
                    runs.save_failure(job.case, failure)
                if bar is not None:
                    bar.write(f"FAILED {job.name} ({job.case.label}): {exc}")
                done(job, None, failure)
            else:
                runs = store_of(job.settings)
                if runs is not None:
                    runs.save(job.case, result)
                done(job, result, None)
            fut.release()  # the result is on disk and handed over: the cluster need not keep it
            if bar is not None:
                bar.set_postfix_str(job.name)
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
    """The study's cases, all under one `settings` (run_jobs with one job per case)."""
    jobs = [Job(case.case_id, case, settings) for case in cases]
    batch = run_jobs(
        jobs, runner, payload, scheduler=scheduler, n_workers=n_workers, processes=processes,
        progress=progress, store=store, desc="crack study",
    )
    out = SweepResult(
        cluster_start_s=batch.cluster_start_s, sweep_wall_s=batch.sweep_wall_s,
        n_workers=batch.n_workers, n_threads=batch.n_threads, scheduler=batch.scheduler,
        resumed=batch.resumed,
    )
    for job in jobs:  # in the order of `cases`, as before
        if job.name in batch.results:
            out.results[job.case] = batch.results[job.name]
        elif job.name in batch.failures:
            failure = dict(batch.failures[job.name])
            failure.pop("job", None)
            out.failures.append(failure)
    return out
