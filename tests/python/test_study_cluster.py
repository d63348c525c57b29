"""The quick study on a dask cluster that holds only the packages of requirements.txt, as a cluster
image would, and cannot read the submitter's files (issue 13, point 1).

A scheduler and two workers run as another Unix user (`study-worker`, created if missing), each
started from an empty folder of that user, in a virtual environment that holds requirements.txt
and nothing else (no study package), while the checkout is unreadable to that user. The study,
submitted from the checkout with `--scheduler tcp://127.0.0.1:PORT`, must run every quick case
there and give the numbers the LocalCluster run gives. Needs root (to switch user).

The cluster's virtual environment is built once per requirements.txt and Python (about 25 s) and
kept in the temporary folder for later runs.
"""

from __future__ import annotations

import hashlib
import json
import os
import pwd
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd
import pytest

from conftest import FMU, ROOT

USER = "study-worker"
PY_VERSION = f"{sys.version_info.major}.{sys.version_info.minor}"

pytestmark = [
    pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Linux only (runuser, /proc)"),
    pytest.mark.skipif(os.geteuid() != 0, reason="needs root to run the cluster as another user"),
    pytest.mark.skipif(shutil.which("runuser") is None, reason="needs runuser (util-linux)"),
]


def as_user(home: Path, venv: Path | None = None) -> list[str]:
    """The command prefix that runs as USER with a clean environment (nothing of ours inherited)."""
    path = (f"{venv}/bin:" if venv else "") + "/usr/local/bin:/usr/bin:/bin"
    return ["runuser", "-u", USER, "--", "env", "-i", f"HOME={home}", f"PATH={path}", "LANG=C.UTF-8"]


@pytest.fixture(scope="module")
def worker_user():
    try:
        return pwd.getpwnam(USER)
    except KeyError:
        subprocess.run(
            ["useradd", "--system", "--no-create-home", "--shell", "/usr/sbin/nologin", USER], check=True
        )
        return pwd.getpwnam(USER)


def python_for_user(home: Path) -> str:
    """A Python of this minor version that USER can run (pickled code needs the same bytecode):
    ours if USER can reach it, else the system's."""
    for c in (sys._base_executable, os.path.realpath(sys._base_executable),
              shutil.which(f"python{PY_VERSION}"), f"/usr/bin/python{PY_VERSION}",
              f"/usr/local/bin/python{PY_VERSION}"):
        if c and os.path.isfile(c):
            probe = subprocess.run(as_user(home) + [c, "-c", "import ensurepip, venv"], capture_output=True)
            if probe.returncode == 0:
                return c
    pytest.skip(f"no Python {PY_VERSION} with venv that {USER} can run")


@pytest.fixture(scope="module")
def cluster_venv(worker_user):
    """A venv with requirements.txt only, readable by USER; built once, kept in the temp folder."""
    home = Path(tempfile.gettempdir())
    python = python_for_user(home)
    requirements = (ROOT / "requirements.txt").read_bytes()
    key = hashlib.sha256(requirements + python.encode() + sys.version.encode()).hexdigest()[:12]
    venv = Path(tempfile.gettempdir()) / f"study-cluster-venv-{key}"
    if not (venv / ".complete").is_file():
        shutil.rmtree(venv, ignore_errors=True)
        old = os.umask(0o022)
        try:
            subprocess.run([python, "-m", "venv", str(venv)], check=True)
            subprocess.run(
                [str(venv / "bin" / "python"), "-m", "pip", "install", "--quiet", "--no-compile",
                 "--disable-pip-version-check", "-r", str(ROOT / "requirements.txt")],
                check=True, timeout=900,
            )
        finally:
            os.umask(old)
        (venv / ".complete").write_text("requirements.txt only\n")
    return venv


@pytest.fixture
def hidden_checkout():
    """The checkout unreadable to anyone but its owner for the test's duration."""
    mode = ROOT.stat().st_mode & 0o7777
    os.chmod(ROOT, 0o700)
    try:
        yield ROOT
    finally:
        os.chmod(ROOT, mode)


@pytest.fixture
def cluster(worker_user, cluster_venv, hidden_checkout, tmp_path):
    """A scheduler and two workers as USER, each from a fresh empty folder; yields the address."""
    home = Path(tempfile.mkdtemp(prefix="study-cluster-"))
    os.chown(home, worker_user.pw_uid, worker_user.pw_gid)
    prefix = as_user(home, cluster_venv)
    dask = str(cluster_venv / "bin" / "dask")
    procs: list[subprocess.Popen] = []

    def start(name: str, args: list[str]) -> None:
        log = open(tmp_path / f"{name}.log", "wb")
        procs.append(subprocess.Popen(prefix + [dask] + args, cwd=home, stdout=log, stderr=subprocess.STDOUT,
                                      start_new_session=True))

    try:
        sched_file = home / "scheduler.json"
        start("scheduler", ["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                            "--scheduler-file", str(sched_file)])
        deadline = time.monotonic() + 90
        while not sched_file.is_file() and time.monotonic() < deadline:
            assert procs[0].poll() is None, (tmp_path / "scheduler.log").read_text()[-3000:]
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        for i in (1, 2):
            start(f"worker{i}", ["worker", address, "--nthreads", "1", "--host", "127.0.0.1",
                                 "--no-dashboard", "--name", f"w{i}", "--local-directory", str(home / f"w{i}")])
        from distributed import Client

        with Client(address, timeout=60) as c:
            c.wait_for_workers(2, timeout=120)
        yield address, home, prefix
    finally:
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        shutil.rmtree(home, ignore_errors=True)


def uid_of(pid: int) -> int:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("Uid:"):
            return int(line.split()[1])
    raise AssertionError(f"no Uid line for process {pid}")


def test_quick_study_runs_on_a_cluster_without_the_package_or_the_checkout(cluster, worker_user, quick_study, tmp_path):
    if not FMU.is_file():
        pytest.fail(f"{FMU} is missing: run `make fmu` first")
    address, home, prefix = cluster
    # What the cluster's processes can see: no study package, no checkout.
    probe = subprocess.run(
        prefix + ["python", "-c", "import importlib.util, os, sys\n"
                  "print(importlib.util.find_spec('study'))\n"
                  f"try:\n    os.listdir({str(ROOT)!r}); print('readable')\n"
                  "except PermissionError:\n    print('unreadable')"],
        cwd=home, capture_output=True, text=True, timeout=60,
    )
    assert probe.stdout.split() == ["None", "unreadable"], probe.stdout + probe.stderr

    out = tmp_path / "out"
    run = subprocess.run(
        [sys.executable, "-m", "study", "--quick", "--no-progress", "--scheduler", address,
         "--fmu", str(FMU), "--out", str(out)],
        cwd=ROOT, capture_output=True, text=True, timeout=600,
    )
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    df = pd.read_csv(out / "cases.csv")
    assert len(df) == 6 and (df["status"] == "ok").all(), df[["label", "status", "error"]]
    # Every case ran in one of the two workers, processes of USER.
    workers = set(df["worker"])
    assert len(workers) == 2, workers
    assert {uid_of(int(w.rsplit(":", 1)[1])) for w in workers} == {worker_user.pw_uid}
    # And gave the numbers of the LocalCluster run.
    proc, local_out = quick_study
    assert proc.returncode == 0, proc.stderr[-3000:]
    local = pd.read_csv(local_out / "cases.csv")
    same = [c for c in df.columns if c not in ("sim_wall_s", "worker")]
    pd.testing.assert_frame_equal(df[same], local[same], check_exact=True)
