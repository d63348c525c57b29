"""A user's own load, written with pythonfmu: a fan whose torque grows with the square of its speed,
T = k w |w|, with its rotor (the gearbox's `load_inertia` is the brake disc it is bolted to).

It returns the torque it exerts against the rotation (positive at positive speed: the gearbox's
`load_torque` convention) and its slope dT/dw = 2 k |w|, which a master can wire to the
gearbox's `load_torque_slope` so that the gearbox treats the fan implicitly within its step.
k = 274.29 N.m / (6.872 rad/s)^2: 274.29 N.m at the output speed of 1800 rpm at the input (the
gearbox's default load at its default speed; the speed ratio is 27.43).
"""

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class FanLoad(Fmi2Slave):
    author = "planetary_gearbox examples"
    description = "Fan load T = k w |w| (a user's model, for coupling examples)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.k = 274.2857142857143 / (1800 * 2 * 3.141592653589793 / 60 / 27.428571428571427) ** 2
        self.shaft_speed = 0.0
        self.torque = 0.0
        self.torque_slope = 0.0
        self.register_variable(Real("k", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.tunable,
                                    description="torque coefficient, N.m.s2/rad2"))
        self.register_variable(Real("shaft_speed", causality=Fmi2Causality.input,
                                    description="speed of the driven shaft, rad/s"))
        self.register_variable(Real("torque", causality=Fmi2Causality.output,
                                    description="torque against the rotation, N.m"))
        self.register_variable(Real("torque_slope", causality=Fmi2Causality.output,
                                    description="dT/dw, N.m.s/rad"))

    def _update(self):
        w = self.shaft_speed
        self.torque = self.k * w * abs(w)
        self.torque_slope = 2 * self.k * abs(w)

    def exit_initialization_mode(self):
        self._update()

    def do_step(self, current_time, step_size):
        self._update()
        return True
