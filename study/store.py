"""Finished runs on disk, one file per case, written as each result arrives: a sweep that is
killed, or loses its client, keeps what finished, and a rerun loads those cases instead of
running them again (`--fresh` runs everything).

Each configuration (run settings, the FMU's and gearbox file's digest, the runner: its name or
repr and the source of its module) has a folder of its own, named by its digest, so the quick and
the full sweep, or two FMUs, keep their runs side by side. In it `<case_id>.npz` holds a case's
signals, run time and worker, and the fingerprint of what made them (the configuration and the
case's FMU parameters); a file whose fingerprint differs is not used, the case runs again and
replaces it. A failed case leaves `<case_id>.failed.json` (error and traceback) and runs again
next time.
"""

from __future__ import annotations

import dataclasses
import hashlib
import inspect
import json
import os
from pathlib import Path

import numpy as np

from study.cases import Case
from study.runner import FmuPayload, Runner, RunSettings

SIGNAL_PREFIX = "signal__"


def runner_identity(runner: Runner) -> str:
    """The runner's name (a function) or repr (a configured object) and its module's source."""
    name = getattr(runner, "__qualname__", None) or repr(runner)
    module = inspect.getmodule(runner if hasattr(runner, "__qualname__") else type(runner))
    try:
        source = inspect.getsource(module) if module is not None else ""
    except (OSError, TypeError):
        source = ""
    return f"{name}:{hashlib.sha256(source.encode()).hexdigest()}"


class RunStore:
    """The folder of finished runs of one sweep configuration (settings, runner, payload)."""

    def __init__(self, root: Path, settings: RunSettings, runner: Runner, payload: FmuPayload | None):
        self._common = {
            "settings": dataclasses.asdict(settings),
            "runner": runner_identity(runner),
            "payload": payload.digest if payload is not None else None,
        }
        config = hashlib.sha256(json.dumps(self._common, sort_keys=True, default=str).encode())
        self.folder = Path(root) / config.hexdigest()[:16]
        self.folder.mkdir(parents=True, exist_ok=True)

    def fingerprint(self, case: Case) -> str:
        doc = dict(self._common, case=case.start_values())
        return hashlib.sha256(json.dumps(doc, sort_keys=True, default=str).encode()).hexdigest()

    def _path(self, case: Case, suffix: str) -> Path:
        return self.folder / f"{case.case_id}{suffix}"

    def load(self, case: Case) -> dict | None:
        """The stored result of `case` (as timed_run returned it), or None if there is none that
        this configuration made."""
        path = self._path(case, ".npz")
        if not path.is_file():
            return None
        try:
            with np.load(path, allow_pickle=False) as z:
                if str(z["fingerprint"]) != self.fingerprint(case):
                    return None
                return {
                    "signals": {k[len(SIGNAL_PREFIX):]: z[k] for k in z.files if k.startswith(SIGNAL_PREFIX)},
                    "wall_s": float(z["wall_s"]),
                    "cpu_s": float(z["cpu_s"]) if "cpu_s" in z.files else float("nan"),
                    "worker": str(z["worker"]),
                    "resumed": True,
                }
        except (OSError, ValueError, KeyError):
            return None  # a truncated or foreign file: run the case again

    def save(self, case: Case, result: dict) -> None:
        """Writes the result atomically (a kill mid-write leaves no half file) and drops an
        earlier failure record of the case."""
        arrays = {f"{SIGNAL_PREFIX}{k}": np.asarray(v) for k, v in result["signals"].items()}
        tmp = self._path(case, ".npz.part")
        with open(tmp, "wb") as f:
            np.savez(f, fingerprint=self.fingerprint(case), wall_s=result["wall_s"],
                     cpu_s=result.get("cpu_s", float("nan")), worker=str(result["worker"]), **arrays)
        os.replace(tmp, self._path(case, ".npz"))
        self._path(case, ".failed.json").unlink(missing_ok=True)

    def save_failure(self, case: Case, failure: dict) -> None:
        record = {k: v for k, v in failure.items() if k != "case"}
        tmp = self._path(case, ".failed.json.part")
        tmp.write_text(json.dumps(record, indent=2, default=str))
        os.replace(tmp, self._path(case, ".failed.json"))
