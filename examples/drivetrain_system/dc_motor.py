"""DC motor fed with a voltage ramp, as a pythonfmu co-simulation slave.

Torque out, speed in: L di/dt = V(t) - R i - k w with w the shaft speed the
gearbox returns (its `input_speed`), air-gap torque k i to the gearbox's
`input_torque`. The rotor's inertia is not here: it turns with the input
shaft, and the torque-ports gearbox integrates it (`input_shaft.inertia`),
so nothing is reflected by hand. V ramps from 0 to `voltage` over `ramp`.
Explicit Euler sub-steps of at most 1e-5 s (L/R = 10 ms).
"""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class DcMotor(Fmi2Slave):
    author = "planetary_gearbox examples"
    description = "DC motor, voltage ramp, torque out and speed in (drivetrain system)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.R, self.L, self.k = 0.5, 5e-3, 0.5
        self.voltage, self.ramp = 60.0, 0.2
        self.speed = 0.0
        self.current = 0.0
        self.torque = 0.0
        for name in ("R", "L", "k", "voltage", "ramp"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        self.register_variable(Real("speed", causality=Fmi2Causality.input, variability=Fmi2Variability.continuous))
        for name in ("torque", "current"):
            self.register_variable(Real(name, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous))

    def do_step(self, current_time, step_size):
        n = max(1, int(step_size / 1e-5 + 0.5))
        h = step_size / n
        t = current_time
        for _ in range(n):
            v = self.voltage * min(t / self.ramp, 1.0)
            self.current += h * (v - self.R * self.current - self.k * self.speed) / self.L
            t += h
        self.torque = self.k * self.current
        return True
