"""The drive cycle's motor with its rotor (examples/drivetrain_cycle.py) as a pythonfmu
co-simulation slave for the speed ports: the torque the input shaft takes in (the
speed-ports gearbox's `input_torque`), the rotor's speed out (its `input_speed`, the
shaft's far end). The rotor (0.006 kg.m2) is integrated here, explicit Euler over the
step on the shaft torque of its start, under the PI speed control of the cycle's
command, as the fmpy master does (drivetrain_cycle.py, packed with this file)."""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

from drivetrain_cycle import J_MOTOR, Controller, reference


class CycleMotorRotor(Fmi2Slave):
    author = "planetary_gearbox examples"
    description = "PI speed-controlled motor with its rotor on the drive cycle's command, torque in and speed out"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.ratio = 99.0 / 28.0
        self.shaft_torque = 0.0
        self.speed = 0.0
        self.control = None
        self.register_variable(Real("ratio", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        self.register_variable(Real("shaft_torque", causality=Fmi2Causality.input,
                                    variability=Fmi2Variability.continuous))
        self.register_variable(Real("speed", causality=Fmi2Causality.output, variability=Fmi2Variability.continuous))

    def do_step(self, current_time, step_size):
        if self.control is None:
            self.control = Controller(self.ratio)
        motor = self.control.torque(reference(current_time), self.speed, step_size)
        self.speed += step_size * (motor - self.shaft_torque) / J_MOTOR
        return True
