"""The drive cycle's fan (examples/drivetrain_cycle.py) as a pythonfmu co-simulation
slave: speed in (the torque-ports gearbox's `output_speed`), torque out (its
`load_torque`), c w|w| with c up 50 % at 0.5 s. Its inertia turns with the output
shaft: the gearbox integrates it (`output_shaft.inertia`)."""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

from drivetrain_cycle import fan


class CycleFan(Fmi2Slave):
    author = "planetary_gearbox examples"
    description = "Fan c w|w| with a +50 % step at 0.5 s, speed in and torque out"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.speed = 0.0
        self.torque = 0.0
        self.register_variable(Real("speed", causality=Fmi2Causality.input, variability=Fmi2Variability.continuous))
        self.register_variable(Real("torque", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous))

    def do_step(self, current_time, step_size):
        self.torque = fan(current_time + step_size, self.speed)
        return True
