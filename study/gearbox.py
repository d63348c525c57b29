"""Characteristic frequencies computed from the gearbox description (never typed in).

The description is the TOML file the FMU ships as `resources/gearbox.toml` (or the file given
with `--gearbox`): `[[stage]]` tables with `sun_teeth`, `planet_teeth`, `ring_teeth`, `planets`,
and a `[crack]` table naming the stage that carries the cracked sun (0-based, default 0).

Kinematics of a planetary stage with a fixed ring, sun input and carrier output:
    f_c = f_sun * Zs / (Zs + Zr)                      (carrier rotation)
    f_m = Zr * f_c = Zs * (f_sun - f_c)               (mesh frequency)
    f_g = N * (f_sun - f_c)                           (local sun fault: a sun tooth meets one of
                                                       the N planets N times per relative turn)
Stage k+1's sun turns with carrier k. These are the formulas the paper cites (its Ref. [32]).
"""

from __future__ import annotations

import tomllib
import zipfile
from dataclasses import dataclass
from pathlib import Path

FMU_GEARBOX_RESOURCE = "resources/gearbox.toml"


class GearboxError(ValueError):
    """The gearbox description cannot be read or lacks a field the study needs."""


@dataclass(frozen=True)
class StageTeeth:
    sun: int
    planet: int
    ring: int
    planets: int


@dataclass(frozen=True)
class StageFrequencies:
    """Frequencies of one stage in Hz."""

    sun: float  # rotation of the sun (stage 1: the input shaft)
    carrier: float  # rotation of the carrier
    mesh: float  # mesh frequency
    sun_fault: float  # local fault frequency of one sun tooth


@dataclass(frozen=True)
class Gearbox:
    name: str
    stages: tuple[StageTeeth, ...]
    crack_stage: int
    source: str  # where the description was read from

    def frequencies(self, input_hz: float) -> tuple[StageFrequencies, ...]:
        """Stage frequencies for the input shaft turning at `input_hz`."""
        out = []
        f_sun = input_hz
        for st in self.stages:
            f_c = f_sun * st.sun / (st.sun + st.ring)
            out.append(
                StageFrequencies(
                    sun=f_sun,
                    carrier=f_c,
                    mesh=st.ring * f_c,
                    sun_fault=st.planets * (f_sun - f_c),
                )
            )
            f_sun = f_c
        return tuple(out)

    def characteristic(self, input_hz: float) -> dict[str, float]:
        """The named frequencies of the paper: f_r1, f_c1, f_m1, f_g, f_m2, f_c2, ... in Hz.

        f_g is the fault frequency of the stage whose sun carries the crack.
        """
        fr = self.frequencies(input_hz)
        named = {"f_r1": fr[0].sun}
        for i, s in enumerate(fr, start=1):
            named[f"f_c{i}"] = s.carrier
            named[f"f_m{i}"] = s.mesh
        named["f_g"] = fr[self.crack_stage].sun_fault
        return named


def parse_gearbox(text: str, source: str) -> Gearbox:
    """Reads the fields the study needs from description TOML text; errors name the field."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise GearboxError(f"{source}: not valid TOML: {e}") from e
    stages_raw = doc.get("stage")
    if not isinstance(stages_raw, list) or not stages_raw:
        raise GearboxError(f"{source}: no [[stage]] table")
    stages = []
    for i, st in enumerate(stages_raw):
        vals = {}
        for key in ("sun_teeth", "planet_teeth", "ring_teeth", "planets"):
            v = st.get(key)
            if not isinstance(v, int) or isinstance(v, bool) or v <= 0:
                raise GearboxError(
                    f"{source}: stage[{i}].{key} must be a positive integer, got {v!r}"
                )
            vals[key] = v
        stages.append(
            StageTeeth(vals["sun_teeth"], vals["planet_teeth"], vals["ring_teeth"], vals["planets"])
        )
    crack_stage = doc.get("crack", {}).get("stage", 0)
    if not isinstance(crack_stage, int) or not 0 <= crack_stage < len(stages):
        raise GearboxError(
            f"{source}: crack.stage must be a stage index 0..{len(stages) - 1}, got {crack_stage!r}"
        )
    return Gearbox(
        name=str(doc.get("name", "")),
        stages=tuple(stages),
        crack_stage=crack_stage,
        source=source,
    )


def description_text(fmu: Path, gearbox_file: Path | None = None) -> tuple[str, str]:
    """The description TOML text the run uses and where it was read: `gearbox_file` if given,
    else the FMU's `resources/gearbox.toml`."""
    if gearbox_file is not None:
        try:
            return Path(gearbox_file).read_text(), str(gearbox_file)
        except OSError as e:
            raise GearboxError(f"cannot read gearbox file {gearbox_file}: {e}") from e
    try:
        with zipfile.ZipFile(fmu) as z:
            return z.read(FMU_GEARBOX_RESOURCE).decode(), f"{fmu}!{FMU_GEARBOX_RESOURCE}"
    except (OSError, KeyError, zipfile.BadZipFile) as e:
        raise GearboxError(f"cannot read {FMU_GEARBOX_RESOURCE} from {fmu}: {e}") from e


def load_gearbox(fmu: Path, gearbox_file: Path | None = None) -> Gearbox:
    """The description used by the run: `gearbox_file` if given, else the one inside the FMU."""
    text, source = description_text(fmu, gearbox_file)
    return parse_gearbox(text, source)
