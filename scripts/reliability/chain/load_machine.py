"""Load machine, as a pythonfmu co-simulation slave.

The last FMU of the drivetrain chain (scripts/reliability/chain.py): an
inertia J driven by the gearbox FMU's output_torque against a viscous and
quadratic load torque b w + c w |w|. Explicit Euler sub-steps of at most 1e-5 s.
"""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class LoadMachine(Fmi2Slave):
    author = "planetary_gearbox reliability scripts"
    description = "Inertia with viscous and quadratic load torque (drivetrain chain)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.J, self.b, self.c = 1.0, 0.5, 0.1
        self.torque = 0.0
        self.speed0 = 0.0
        self.speed = 0.0
        self.load_torque = 0.0
        for name, causality, variability in (
            ("speed0", Fmi2Causality.parameter, Fmi2Variability.fixed),
            ("torque", Fmi2Causality.input, Fmi2Variability.continuous),
            ("speed", Fmi2Causality.output, Fmi2Variability.continuous),
            ("load_torque", Fmi2Causality.output, Fmi2Variability.continuous),
        ):
            self.register_variable(Real(name, causality=causality, variability=variability))

    def exit_initialization_mode(self):
        self.speed = self.speed0

    def do_step(self, current_time, step_size):
        n = max(1, int(step_size / 1e-5 + 0.5))
        h = step_size / n
        for _ in range(n):
            w = self.speed
            self.load_torque = self.b * w + self.c * w * abs(w)
            self.speed += h * (self.torque - self.load_torque) / self.J
        return True
