"""The user's path (docs/coupling.md, "Your own motor and load"): a motor and a fan load written
by the user with pythonfmu (examples/user_models), coupled to the gearbox in drive_mode 2 at a
communication step of 1e-4 s, as examples/user_coupling.py does.

- In libcosim (a Jacobi master) with the fan's dT/dw wired to load_torque_slope, the steady
  state is right: speed ratio within 0.2 % of the gearbox ratio, fan torque / coupling torque
  within 1 % of it, output speed ripple under 5 %; and the start from rest needs no torque above
  twice the rated 10 N.m at the input.
- Without the slope port the gearbox logs the coupling warning (the run then diverges, and the
  out-of-range load torque is refused with an error naming it: nothing is silent).
- The same wiring in an fmpy Gauss-Seidel loop agrees with libcosim.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples"))
import user_coupling  # noqa: E402

RATED_INPUT_TORQUE = 274.2857142857143 / user_coupling.RATIO  # 10 N.m


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    if not user_coupling.GEARBOX.exists():
        pytest.fail("fmu/PlanetaryGearbox.fmu missing: run make fmu")
    return user_coupling.build_user_fmus(tmp_path_factory.mktemp("user_fmus"))


@pytest.fixture(scope="module")
def libcosim_with_slope(fmus):
    return user_coupling.run_libcosim(fmus, 1e-4, 1.5, slope=True)


def test_a_stiff_fan_in_libcosim_with_the_slope_port_reaches_the_right_steady_state(libcosim_with_slope):
    s = user_coupling.steady_state(libcosim_with_slope)
    assert abs(s["speed_ratio"] / user_coupling.RATIO - 1) < 0.002, s
    assert abs(s["torque_ratio"] / user_coupling.RATIO - 1) < 0.01, s
    assert s["output_speed_ripple"] < 0.05, s
    assert abs(s["input_speed_rpm"] - 1800) < 5, s


def test_the_start_from_rest_takes_no_torque_spike(libcosim_with_slope):
    r = libcosim_with_slope
    for name in ("motor.shaft_torque", "gearbox.output_shaft_torque"):
        peak = abs(r[name]).max() / (RATED_INPUT_TORQUE * (user_coupling.RATIO if "output" in name else 1))
        assert peak < 2.0, (name, peak)
    # The train starts at rest with the motor.
    assert abs(r["gearbox.input_shaft_speed"][0]) < 1.0


def test_without_the_slope_port_libcosim_gets_the_coupling_warning(fmus):
    p = subprocess.run([sys.executable, str(ROOT / "examples" / "user_coupling.py"), "--master", "libcosim",
                        "--no-slope", "--duration", "0.6"], capture_output=True, text=True, timeout=300)
    log = p.stdout + p.stderr
    assert "load_torque oscillates near the communication rate" in log, log[-3000:]
    assert "connect the model's dT/dw to load_torque_slope" in log, log[-3000:]
    # Once only.
    assert log.count("load_torque oscillates") == 1


def test_a_gauss_seidel_loop_in_fmpy_agrees_with_libcosim(fmus, libcosim_with_slope):
    gs = user_coupling.steady_state(user_coupling.run_fmpy(fmus, "gauss-seidel", 1e-4, 1.5, slope=True))
    lc = user_coupling.steady_state(libcosim_with_slope)
    assert abs(gs["speed_ratio"] / lc["speed_ratio"] - 1) < 1e-3, (gs, lc)
    assert abs(gs["fan_torque"] / lc["fan_torque"] - 1) < 1e-2, (gs, lc)
