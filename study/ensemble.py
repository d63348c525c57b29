"""The ensemble: the paper's cases on N gearboxes drawn over the quantities the paper does not
publish, so that a verdict is a fraction of plausible gearboxes rather than one guess.

Each draw changes the base description (the FMU's `resources/gearbox.toml`, or `--gearbox`) in
the fields of `RANGES` and the load; docs/study.md ("The ensemble") gives each range's source or
reasoning. Tip relief is not drawn: the model has no tip relief.

Draw i takes its values from `numpy.random.default_rng([seed, i])`, in the order of `RANGES`:
a draw depends on the seed and its index only, so the first 8 draws of `--ensemble 64` are the
draws of `--ensemble 8`, and a larger ensemble resumes a smaller one from the run store.
"""

from __future__ import annotations

import copy
import csv
import hashlib
import math
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from study.claims import CLAIM_KEYS, FAILS, HOLDS, NOT_EVALUATED, Claim

DEFAULT_SEED = 0  # any fixed integer: the draws are reproducible; ensemble.csv records it


@dataclass(frozen=True)
class Range:
    """One drawn quantity: its column name, unit, distribution and bounds, and the base value it
    replaces (the paper gearbox's)."""

    name: str
    unit: str
    kind: str  # "uniform", "log" (log-uniform) or "choice" (equally likely values)
    low: float = math.nan
    high: float = math.nan
    choices: tuple[float, ...] = ()
    nominal: float = math.nan
    what: str = ""  # which description fields it sets

    def value(self, u: float) -> float:
        """The value at the quantile u in [0, 1)."""
        if self.kind == "uniform":
            return self.low + u * (self.high - self.low)
        if self.kind == "log":
            return math.exp(math.log(self.low) + u * (math.log(self.high) - math.log(self.low)))
        if self.kind == "choice":
            return self.choices[min(int(u * len(self.choices)), len(self.choices) - 1)]
        raise ValueError(f"range {self.name}: unknown kind {self.kind!r}")


# The ranges (docs/study.md, "The ensemble", says where each comes from).
RANGES: tuple[Range, ...] = (
    Range("stage2_module_mm", "mm", "choice", choices=(1.0, 1.25, 1.5), nominal=1.0,
          what="stage[1].module; stage[1].bores scaled with it, ring_torsional from its base radius"),
    Range("stage2_face_width_mm", "mm", "uniform", 10.0, 20.0, nominal=10.0, what="stage[1].face_width"),
    Range("bearing_stiffness", "N/m", "log", 10**7.5, 10**8.5, nominal=1e8,
          what="sun_bearing, planet_bearing, carrier_bearing of both stages"),
    Range("mesh_damping_ratio", "1", "uniform", 0.03, 0.17, nominal=0.05, what="damping.mesh_ratio"),
    Range("bearing_damping_ratio", "1", "uniform", 0.025, 0.10, nominal=0.05, what="damping.bearing_ratio"),
    Range("shaft_damping_ratio", "1", "uniform", 0.01, 0.05, nominal=0.02, what="shafts.damping_ratio"),
    Range("stage1_carrier_radius_mm", "mm", "uniform", 38.0, 50.0, nominal=45.0,
          what="stage[0].bores.carrier_radius"),
    Range("stage1_carrier_thickness_mm", "mm", "uniform", 10.0, 20.0, nominal=16.0,
          what="stage[0].bores.carrier_thickness"),
    Range("sun_torque_nm", "N.m", "uniform", 5.0, 11.7, nominal=10.0,
          what="the load: load_torque = this x the overall ratio"),
)

# Lin & Parker's (1999) ring torsional support per unit of r*theta (study default, default.rs).
RING_TORSIONAL_PER_R2 = 1.0e9
PRESSURE_ANGLE_BASE = "pressure_angle_deg"
STAGE2_SCALED_BORES = ("sun", "planet", "ring_outer", "carrier_radius")  # radial sizes


def draw(seed: int, index: int) -> dict[str, float]:
    """The values of draw `index` of the ensemble seeded `seed`."""
    rng = np.random.default_rng([int(seed), int(index)])
    return {r.name: r.value(float(rng.random())) for r in RANGES}


def draw_id(index: int) -> str:
    return f"draw{index:03d}"


def apply(doc: dict, params: dict[str, float]) -> dict:
    """A copy of the description `doc` (parsed TOML) with the drawn values set."""
    d = copy.deepcopy(doc)
    s1, s2 = d["stage"][0], d["stage"][1]
    if "stage2_module_mm" in params:
        m_new = params["stage2_module_mm"] * 1e-3
        scale = m_new / float(s2["module"])
        s2["module"] = m_new
        # Geometric similarity: bores, ring rim and carrier grow with the teeth, so every rule of
        # docs/description.md (bores below the root circles, rim outside, carrier beyond the
        # planet centres) holds as it did for the base gearbox.
        for k in STAGE2_SCALED_BORES:
            s2["bores"][k] = float(s2["bores"][k]) * scale
        rb = 0.5 * s2["ring_teeth"] * m_new * math.cos(math.radians(s2[PRESSURE_ANGLE_BASE]))
        s2["supports"]["ring_torsional"] = RING_TORSIONAL_PER_R2 * rb * rb
    if "stage2_face_width_mm" in params:
        s2["face_width"] = params["stage2_face_width_mm"] * 1e-3
    if "bearing_stiffness" in params:
        for st in (s1, s2):
            for k in ("sun_bearing", "planet_bearing", "carrier_bearing"):
                st["supports"][k] = float(params["bearing_stiffness"])
    d.setdefault("damping", {})
    if "mesh_damping_ratio" in params:
        d["damping"]["mesh_ratio"] = float(params["mesh_damping_ratio"])
    if "bearing_damping_ratio" in params:
        d["damping"]["bearing_ratio"] = float(params["bearing_damping_ratio"])
    if "shaft_damping_ratio" in params:
        d.setdefault("shafts", {})["damping_ratio"] = float(params["shaft_damping_ratio"])
    if "stage1_carrier_radius_mm" in params:
        s1["bores"]["carrier_radius"] = params["stage1_carrier_radius_mm"] * 1e-3
    if "stage1_carrier_thickness_mm" in params:
        s1["bores"]["carrier_thickness"] = params["stage1_carrier_thickness_mm"] * 1e-3
    return d


def description(base_text: str, params: dict[str, float]) -> str:
    """The TOML text of the drawn gearbox."""
    import tomli_w

    return tomli_w.dumps(apply(tomllib.loads(base_text), params))


def digest(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()[:16]


# --- ensemble.csv ---------------------------------------------------------------------------

PARAM_COLUMNS = [r.name for r in RANGES]
COLUMNS = (
    ["draw", "index", "seed", "status", "runs_ok", "runs_failed"]
    + PARAM_COLUMNS
    + ["load_torque_nm", "gearbox_digest"]
    + [c for k in CLAIM_KEYS for c in (k, f"{k}_value")]
    + ["error"]
)
DRAW_OK, DRAW_FAILED = "ok", "failed"


def row(index: int, seed: int, params: dict[str, float], load_torque: float, text: str,
        claims: list[Claim], runs_ok: int, failures: list[dict]) -> dict:
    """One ensemble.csv row: the draw, its parameters, each claim's verdict and value. A draw
    with a failed run is `failed` (its error listed); its claims are still decided on the cases
    that ran, "not evaluated" where a needed case is missing."""
    r = {
        "draw": draw_id(index), "index": index, "seed": seed,
        "status": DRAW_FAILED if failures or runs_ok == 0 else DRAW_OK,
        "runs_ok": runs_ok, "runs_failed": len(failures),
        **{k: params[k] for k in PARAM_COLUMNS},
        "load_torque_nm": load_torque, "gearbox_digest": digest(text),
        "error": draw_errors(draw_id(index), failures),
    }
    by_key = {c.key: c for c in claims}
    for k in CLAIM_KEYS:
        c = by_key.get(k)
        r[k] = c.verdict if c is not None else NOT_EVALUATED
        r[f"{k}_value"] = c.value if c is not None else math.nan
    return r


# The draw's description as a worker wrote it (study/runner.py, ExtractedFmu.gearbox_file).
_WORKER_GEARBOX = re.compile(r"\S*gearbox-[0-9a-f]{16}\.toml")


def draw_errors(did: str, failures: list[dict]) -> str:
    """The draw's errors, each distinct message once with the cases it hit; the worker's copy of
    the description is named as the submitter's `ensemble/<draw>.toml`."""
    grouped: dict[str, list[str]] = {}
    for f in failures:
        msg = _WORKER_GEARBOX.sub(f"ensemble/{did}.toml", str(f["error"]))
        grouped.setdefault(msg, []).append(f["label"] if f.get("case_id") in (None, "-") else
                                           f"{f['label']} {'flexible' if f['case_id'].startswith('flex') else 'rigid'}")
    return "; ".join(f"{msg} [{', '.join(cases)}]" for msg, cases in grouped.items())[:2000]


class CsvAppender:
    """ensemble.csv written as the draws finish (a killed ensemble keeps the rows of its finished
    draws); `rewrite` puts the rows in draw order at the end."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self.rows: list[dict] = []
        with open(self.path, "w", newline="") as f:
            csv.DictWriter(f, COLUMNS, lineterminator="\n").writeheader()

    def append(self, r: dict) -> None:
        self.rows.append(r)
        with open(self.path, "a", newline="") as f:
            csv.DictWriter(f, COLUMNS, lineterminator="\n").writerow(r)

    def rewrite(self) -> None:
        tmp = self.path.with_suffix(".csv.part")
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, COLUMNS, lineterminator="\n")
            w.writeheader()
            for r in sorted(self.rows, key=lambda r: r["index"]):
                w.writerow(r)
        tmp.replace(self.path)


# --- summary for the report ------------------------------------------------------------------

@dataclass
class ClaimSummary:
    key: str
    holds: int
    fails: int
    not_evaluated: int
    nominal: str  # the base gearbox's verdict
    disagree: list[str]  # draws whose verdict differs from the base gearbox's (both evaluated)
    value_name: str

    @property
    def evaluated(self) -> int:
        return self.holds + self.fails

    @property
    def fraction(self) -> float:
        return self.holds / self.evaluated if self.evaluated else math.nan


def summarize(rows: list[dict], nominal: list[Claim], value_names: dict[str, str]) -> list[ClaimSummary]:
    """Per claim: in how many draws it holds, fails or was not evaluated, and which draws
    disagree with the base gearbox. Failed draws count too, where their claim was evaluated."""
    by_key = {c.key: c for c in nominal}
    out = []
    for k in CLAIM_KEYS:
        verdicts = [(r["draw"], r[k]) for r in rows]
        nom = by_key[k].verdict if k in by_key else NOT_EVALUATED
        out.append(ClaimSummary(
            key=k,
            holds=sum(v == HOLDS for _, v in verdicts),
            fails=sum(v == FAILS for _, v in verdicts),
            not_evaluated=sum(v == NOT_EVALUATED for _, v in verdicts),
            nominal=nom,
            disagree=[d for d, v in verdicts if nom != NOT_EVALUATED and v != NOT_EVALUATED and v != nom],
            value_name=value_names.get(k, ""),
        ))
    return out


# --- running ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class Draw:
    index: int
    params: dict
    text: str  # the drawn gearbox description
    settings: object  # RunSettings with this draw's gearbox text and load

    @property
    def id(self) -> str:
        return draw_id(self.index)


def plan(base_text: str, n: int, seed: int, settings, ratio: float) -> list[Draw]:
    """The N draws: parameters, description text and run settings (the base settings with the
    draw's gearbox text and load torque = drawn sun torque x the overall ratio)."""
    import dataclasses

    draws = []
    for i in range(n):
        params = draw(seed, i)
        text = description(base_text, params)
        s = dataclasses.replace(settings, gearbox_text=text, load_torque=params["sun_torque_nm"] * ratio)
        draws.append(Draw(i, params, text, s))
    return draws


class Collector:
    """Gathers each draw's runs as they arrive; when the last of a draw is in, decides its claims,
    appends its row to ensemble.csv and drops its signals (N x 23 records would not fit in
    memory)."""

    def __init__(self, draws: list[Draw], cases: list, seed: int, evaluate_draw, csv_path: Path):
        self.draws = {d.id: d for d in draws}
        self.cases = list(cases)
        self.seed = seed
        self.evaluate_draw = evaluate_draw  # (results, failures) -> list[Claim]
        self.csv = CsvAppender(csv_path)
        self._results: dict[str, dict] = {d.id: {} for d in draws}
        self._failures: dict[str, list] = {d.id: [] for d in draws}
        self.value_names: dict[str, str] = {}
        self.wall_s: list[float] = []

    def jobs(self) -> list:
        from study.sweep import Job

        return [Job(f"{d.id}/{c.case_id}", c, d.settings) for d in self.draws.values() for c in self.cases]

    def owns(self, job) -> bool:
        return job.name.partition("/")[0] in self.draws

    def done(self, job, result: dict | None, failure: dict | None) -> None:
        did = job.name.partition("/")[0]
        if result is not None:
            self._results[did][job.case] = result
            self.wall_s.append(result["wall_s"])
        else:
            self._failures[did].append(failure)
        if len(self._results[did]) + len(self._failures[did]) == len(self.cases):
            self._finish(self.draws[did])

    def _finish(self, d: Draw) -> None:
        results, failures = self._results.pop(d.id), self._failures.pop(d.id)
        rank = {c.case_id: i for i, c in enumerate(self.cases)}
        failures.sort(key=lambda f: rank.get(f.get("case_id"), len(rank)))  # case order, not arrival
        claims: list[Claim] = []
        if results:
            try:
                claims = self.evaluate_draw(results, failures)
            except Exception as exc:  # noqa: BLE001 - an analysis failure fails the draw, visibly
                failures = failures + [{"label": "analysis", "case_id": "-", "error": f"{type(exc).__name__}: {exc}"}]
        for c in claims:
            if c.value_name:
                self.value_names.setdefault(c.key, c.value_name)
        load = d.settings.load_torque
        self.csv.append(row(d.index, self.seed, d.params, load, d.text, claims, len(results), failures))

    @property
    def rows(self) -> list[dict]:
        return sorted(self.csv.rows, key=lambda r: r["index"])
