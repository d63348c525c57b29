"""The companion FMUs (DcMotor.fmu, MagneticBrake.fmu) as packages: they pass fmpy's validation,
declare min and max on every parameter and input, keep the promises of their capability flags
(FMU state get/set/serialize, variable communication steps), and each shared library exports
exactly one set of fmi2 functions, its own model's (each FMU is a crate of its own under fmus/,
and none depends on the gearbox's crate)."""

from __future__ import annotations

import re
import shutil
import subprocess
import zipfile

import fmpy
import numpy as np
import pytest
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from conftest import ROOT

MODELS = ["DcMotor", "MagneticBrake"]


@pytest.fixture(params=MODELS)
def model(request):
    path = ROOT / "fmu" / f"{request.param}.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `make fmu` first")
    return request.param, path


def test_passes_fmpy_validation(model):
    _, path = model
    assert validate_fmu(str(path)) == []
    md = fmpy.read_model_description(str(path), validate=True)
    assert md.fmiVersion == "2.0" and md.coSimulation is not None


def test_every_parameter_and_input_has_min_and_max(model):
    _, path = model
    md = fmpy.read_model_description(str(path))
    for v in md.modelVariables:
        if v.causality in ("parameter", "input") and v.type in ("Real", "Integer"):
            assert v.min is not None and v.max is not None, v.name
            assert float(v.min) <= float(v.start) <= float(v.max), v.name


def exports(so_path):
    out = subprocess.run(["nm", "-D", "--defined-only", str(so_path)], capture_output=True, text=True, check=True).stdout
    return [line.split()[-1] for line in out.splitlines() if " T fmi2" in line]


@pytest.mark.skipif(shutil.which("nm") is None, reason="nm (binutils) is not installed")
def test_each_library_exports_one_model(model, tmp_path):
    name, path = model
    with zipfile.ZipFile(path) as z:
        so = tmp_path / f"{name}.so"
        so.write_bytes(z.read(f"binaries/linux64/{name}.so"))
        guid = re.search(rb'guid="(\{[^}]+\})"', z.read("modelDescription.xml")).group(1)
    with zipfile.ZipFile(ROOT / "fmu" / "PlanetaryGearbox.fmu") as z:
        gearbox_so = tmp_path / "PlanetaryGearbox.so"
        gearbox_so.write_bytes(z.read("binaries/linux64/PlanetaryGearbox.so"))
    names = exports(so)
    # One definition of each fmi2 function (a second model's copy would repeat them), the same
    # API as the gearbox's library.
    assert names.count("fmi2DoStep") == 1
    assert len(names) == len(set(names))
    assert set(names) == set(exports(gearbox_so))
    # The binary carries this model's GUID (it answers fmi2Instantiate with it), not another's.
    data = so.read_bytes()
    assert guid in data
    gearbox_guid = fmpy.read_model_description(str(ROOT / "fmu" / "PlanetaryGearbox.fmu")).guid.encode()
    assert gearbox_guid not in data


def test_flags_are_kept_state_and_variable_steps(model, tmp_path):
    name, path = model
    md = fmpy.read_model_description(str(path))
    cs = md.coSimulation
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.canHandleVariableCommunicationStepSize
    assert not cs.canInterpolateInputs and cs.maxOutputDerivativeOrder == 0
    assert not cs.providesDirectionalDerivative
    unzipped = tmp_path / "unz"
    fmpy.extract(str(path), str(unzipped))
    s = FMU2Slave(
        guid=md.guid,
        unzipDirectory=str(unzipped),
        modelIdentifier=cs.modelIdentifier,
        instanceName="companion",
    )
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [v.valueReference for v in md.modelVariables if v.causality == "output"]
    speed = vr["shaft_speed"]
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([speed], [5.0])
    s.exitInitializationMode()
    t = 0.0
    # Variable communication steps.
    for h in (1e-4, 3e-4, 1e-3, 2.5e-5):
        s.doStep(t, h)
        t += h
    state = s.getFMUState()
    blob = s.serializeFMUstate(state)
    first = []
    for k in range(20):
        s.setReal([speed], [5.0 + k])
        s.doStep(t + k * 1e-4, 1e-4)
        first.append(s.getReal(outputs))
    # Back to the saved point, through the serialized bytes: the same continuation, bit for bit.
    s.setFMUState(s.deSerializeFMUstate(blob))
    for k in range(20):
        s.setReal([speed], [5.0 + k])
        s.doStep(t + k * 1e-4, 1e-4)
        assert s.getReal(outputs) == first[k]
    s.freeFMUState(state)
    assert np.isfinite(np.array(first)).all()
    s.terminate()
    s.freeInstance()
