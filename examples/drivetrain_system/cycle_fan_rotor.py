"""The drive cycle's fan with its inertia (examples/drivetrain_cycle.py) as a pythonfmu
co-simulation slave for the speed ports: the output shaft's torque in (the speed-ports
gearbox's `output_torque`), the fan's speed out (its `output_speed`, the shaft's far
end). The fan (0.5 kg.m2, c w|w| with c up 50 % at 0.5 s) is integrated here,
explicit Euler over the step on the torques of its start, as the fmpy master does."""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

from drivetrain_cycle import J_FAN, fan


class CycleFanRotor(Fmi2Slave):
    author = "planetary_gearbox examples"
    description = "Fan with its inertia, c w|w| with a +50 % step at 0.5 s, torque in and speed out"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.shaft_torque = 0.0
        self.speed = 0.0
        self.register_variable(Real("shaft_torque", causality=Fmi2Causality.input,
                                    variability=Fmi2Variability.continuous))
        self.register_variable(Real("speed", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous))

    def do_step(self, current_time, step_size):
        self.speed += step_size * (self.shaft_torque - fan(current_time, self.speed)) / J_FAN
        return True
