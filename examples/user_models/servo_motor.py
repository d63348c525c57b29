"""A user's own drive, written with pythonfmu: a speed-controlled motor (a PI speed loop commanding
the motor torque through an ideal current loop, saturating at `torque_limit`), its rotor, and a
torsional coupling to the driven shaft, with a set-point ramp from rest to `final_speed` over
`ramp_time`.

Power-bond causality, as the gearbox's `drive_mode` = 2 expects: it receives the driven shaft's
speed (the gearbox's `input_shaft_speed`) and returns the coupling torque (the gearbox's
`input_torque`). The coupling twist is integrated here from the two speeds. Integration: the
classical Runge-Kutta scheme in `substeps` equal substeps per communication step, the inputs held.

Defaults (assumed, those of the project's DcMotor.fmu where they overlap: docs/coupling.md):
rotor 0.012 kg.m^2, coupling 2000 N.m/rad and 0.3 N.m.s/rad, PI gains 2 N.m.s/rad and
20 N.m/rad, torque limit 40 N.m (four times the 10 N.m the gearbox's default load needs at its
input), ramp to 1800 rpm in 0.5 s.
"""

import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real


class ServoMotor(Fmi2Slave):
    author = "planetary_gearbox examples"
    description = "PI speed-controlled motor with rotor and torsional coupling (a user's model)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.rotor_inertia = 0.012
        self.coupling_stiffness = 2000.0
        self.coupling_damping = 0.3
        self.kp = 2.0
        self.ki = 20.0
        self.torque_limit = 40.0
        self.final_speed = 1800 * 2 * math.pi / 60
        self.ramp_time = 0.5
        self.substeps = 10
        self.shaft_speed = 0.0
        self.shaft_torque = 0.0
        self.rotor_speed = 0.0
        self.speed_setpoint = 0.0
        self.motor_torque = 0.0
        self._twist = 0.0
        self._integral = 0.0
        for name, desc in [("rotor_inertia", "kg.m2"), ("coupling_stiffness", "N.m/rad"),
                           ("coupling_damping", "N.m.s/rad"), ("kp", "N.m.s/rad"),
                           ("ki", "N.m/rad"), ("torque_limit", "N.m"),
                           ("final_speed", "rad/s"), ("ramp_time", "s")]:
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.fixed, description=desc))
        self.register_variable(Integer("substeps", causality=Fmi2Causality.parameter,
                                       variability=Fmi2Variability.fixed))
        self.register_variable(Real("shaft_speed", causality=Fmi2Causality.input,
                                    description="driven shaft speed, rad/s"))
        for name, desc in [("shaft_torque", "coupling torque on the driven shaft, N.m"),
                           ("rotor_speed", "rad/s"), ("speed_setpoint", "rad/s"),
                           ("motor_torque", "air-gap torque, N.m")]:
            self.register_variable(Real(name, causality=Fmi2Causality.output, description=desc))

    def _setpoint(self, t):
        return self.final_speed * min(max(t / self.ramp_time, 0.0), 1.0)

    def _motor_torque(self, t, w, integral):
        return max(-self.torque_limit,
                   min(self.torque_limit, self.kp * (self._setpoint(t) - w) + integral))

    def _derivatives(self, t, x):
        w, twist, integral = x
        tc = self.coupling_stiffness * twist + self.coupling_damping * (w - self.shaft_speed)
        tm = self._motor_torque(t, w, integral)
        error = self._setpoint(t) - w
        # Conditional integration (anti-windup): hold while saturated and the error drives further out.
        unsaturated = abs(self.kp * error + integral) < self.torque_limit
        return ((tm - tc) / self.rotor_inertia, w - self.shaft_speed,
                self.ki * error if unsaturated else 0.0)

    def _outputs(self, t):
        self.shaft_torque = (self.coupling_stiffness * self._twist
                             + self.coupling_damping * (self.rotor_speed - self.shaft_speed))
        self.speed_setpoint = self._setpoint(t)
        self.motor_torque = self._motor_torque(t, self.rotor_speed, self._integral)

    def exit_initialization_mode(self):
        self._outputs(0.0)

    def do_step(self, current_time, step_size):
        dt = step_size / self.substeps
        x = (self.rotor_speed, self._twist, self._integral)
        t = current_time
        for _ in range(self.substeps):
            k1 = self._derivatives(t, x)
            k2 = self._derivatives(t + dt / 2, tuple(a + dt / 2 * b for a, b in zip(x, k1)))
            k3 = self._derivatives(t + dt / 2, tuple(a + dt / 2 * b for a, b in zip(x, k2)))
            k4 = self._derivatives(t + dt, tuple(a + dt * b for a, b in zip(x, k3)))
            x = tuple(a + dt / 6 * (p + 2 * q + 2 * r + s) for a, p, q, r, s in zip(x, k1, k2, k3, k4))
            t += dt
        self.rotor_speed, self._twist, self._integral = x
        self._outputs(current_time + step_size)
        return True
