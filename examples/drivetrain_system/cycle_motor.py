"""The drive cycle's motor (examples/drivetrain_cycle.py) as a pythonfmu co-simulation
slave: PI speed control of the air-gap torque on the cycle's speed command, the shaft
speed in (the torque-ports gearbox's `input_speed`), the torque out (its
`input_torque`). The rotor's inertia turns with the input shaft: the gearbox
integrates it (`input_shaft.inertia`). The command, the controller and its tuning are
drivetrain_cycle.py's, packed with this file."""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

from drivetrain_cycle import Controller, reference


class CycleMotor(Fmi2Slave):
    author = "planetary_gearbox examples"
    description = "PI speed-controlled motor on the drive cycle's command, torque out and speed in"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.ratio = 99.0 / 28.0
        self.speed = 0.0
        self.torque = 0.0
        self.control = None
        self.register_variable(Real("ratio", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        self.register_variable(Real("speed", causality=Fmi2Causality.input, variability=Fmi2Variability.continuous))
        self.register_variable(Real("torque", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous))

    def do_step(self, current_time, step_size):
        if self.control is None:
            self.control = Controller(self.ratio)
        # The torque for the step ahead from the speed at its start, as the
        # fmpy master's controller.
        self.torque = self.control.torque(reference(current_time + step_size), self.speed, step_size)
        return True
