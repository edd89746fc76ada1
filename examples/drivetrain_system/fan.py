"""A fan load, as a pythonfmu co-simulation slave: speed in, torque out,
T = b w + c w |w| (the gearbox's `output_speed` in, its `load_torque` out).
The fan's inertia turns with the output shaft: the torque-ports gearbox
integrates it (`output_shaft.inertia`)."""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class Fan(Fmi2Slave):
    author = "planetary_gearbox examples"
    description = "Fan load T = b w + c w|w|, speed in and torque out (drivetrain system)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.b, self.c = 0.0, 0.0442
        self.speed = 0.0
        self.torque = 0.0
        for name in ("b", "c"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        self.register_variable(Real("speed", causality=Fmi2Causality.input, variability=Fmi2Variability.continuous))
        self.register_variable(Real("torque", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous))

    def do_step(self, current_time, step_size):
        w = self.speed
        self.torque = self.b * w + self.c * w * abs(w)
        return True
