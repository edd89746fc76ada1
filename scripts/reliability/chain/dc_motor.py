"""DC motor with a PI speed controller, as a pythonfmu co-simulation slave.

The first FMU of the drivetrain chain (scripts/reliability/chain.py):
armature L di/dt = V - R i - k w, rotor J dw/dt = k i - load_torque, a PI
speed controller with back-EMF feed-forward sets V. Outputs the shaft speed
and the torque the shaft delivers (air-gap torque minus the rotor's inertia
torque), which the chain feeds to the gearbox FMU's input_speed and
input_torque. Explicit Euler sub-steps of at most 1e-5 s.
"""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class DcMotor(Fmi2Slave):
    author = "planetary_gearbox reliability scripts"
    description = "DC motor with a PI speed controller (drivetrain chain)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.R, self.L, self.k, self.J = 0.5, 5e-3, 1.5, 0.01
        self.Kp, self.Ki = 1.0, 20.0
        self.w_ref = 20.943951  # 200 rpm
        self.load_torque = 0.0
        self.current = 0.0
        self.speed = self.w_ref
        self.torque = 0.0
        self.integral = 0.0
        for name, causality, variability in (
            ("w_ref", Fmi2Causality.parameter, Fmi2Variability.tunable),
            ("load_torque", Fmi2Causality.input, Fmi2Variability.continuous),
            ("speed", Fmi2Causality.output, Fmi2Variability.continuous),
            ("torque", Fmi2Causality.output, Fmi2Variability.continuous),
            ("current", Fmi2Causality.output, Fmi2Variability.continuous),
        ):
            self.register_variable(Real(name, causality=causality, variability=variability))

    def do_step(self, current_time, step_size):
        n = max(1, int(step_size / 1e-5 + 0.5))
        h = step_size / n
        for _ in range(n):
            e = self.w_ref - self.speed
            v = min(max(self.k * self.w_ref + self.Kp * e + self.Ki * self.integral, -400.0), 400.0)
            di = (v - self.R * self.current - self.k * self.speed) / self.L
            dw = (self.k * self.current - self.load_torque) / self.J
            self.current += h * di
            self.speed += h * dw
            self.integral += h * e
            self.torque = self.k * self.current - self.J * dw
        return True
