//! How the set's rotation is driven: the two inputs of each drive, the
//! torsional shafts of the speed-driven ports, and the inputs' checks.

use super::error::SimulationError;
use super::probe::ShaftProbe;
use crate::params::{Params, PARAMETERS};

/// How the set's rotation is driven, and what the two inputs of
/// [`super::Simulation::advance_inputs`] are (docs/model.md §6: a shaft end is either
/// torque in and speed out, or speed in and torque out).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Drive {
    /// Inputs [input torque, input speed]: motor and load hold the speed,
    /// the load's torque on the carrier is the reaction that keeps the rigid
    /// rotation at it (the CLI, the FMU with the original ports).
    Prescribed,
    /// Inputs [input torque, load torque]: the torque driving the sun and
    /// the torque the load applies to the carrier against positive rotation;
    /// the rigid rotation is integrated with the set's inertia, from the
    /// start speed `operating.input_speed`.
    Torques,
    /// Inputs [input speed, output speed]: the speeds imposed on the far ends
    /// of the input and output shafts, torsional springs and dampers
    /// (`input_shaft.*`, `output_shaft.*`) to sun and carrier whose torques
    /// drive the integrated rotation; at the start the sun turns at the input
    /// speed and the shafts carry `operating.input_torque`.
    ShaftSpeeds,
}

impl Drive {
    /// States the drive adds to the vibration's [q, q']: the sun angle
    /// relative to the carrier and its rate, and the shafts' twists.
    pub(super) fn extra_states(self) -> usize {
        match self {
            Drive::Prescribed => 0,
            Drive::Torques => 2,
            Drive::ShaftSpeeds => 4,
        }
    }
}

/// The torsional shafts of [`Drive::ShaftSpeeds`], input then output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Shafts {
    pub(super) stiffness: [f64; 2],
    pub(super) damping: [f64; 2],
}

impl Shafts {
    pub(super) fn new(p: &Params) -> Shafts {
        Shafts {
            stiffness: [p.input_shaft_stiffness, p.output_shaft_stiffness],
            damping: [p.input_shaft_damping, p.output_shaft_damping],
        }
    }

    /// The torque shaft `k` transmits for its twist and twist rate: the
    /// input shaft's drives the sun (twist: shaft end ahead of the sun), the
    /// output shaft's is what the carrier delivers to it (twist: carrier
    /// ahead of the shaft end).
    pub(super) fn torque(&self, k: usize, twist: f64, twist_rate: f64) -> f64 {
        self.stiffness[k] * twist + self.damping[k] * twist_rate
    }

    /// Both shafts at their far ends' speeds \[rad/s\], twists \[rad\] and
    /// twist rates \[rad/s\]: torques, elastic energy ½ k φ², dissipation c φ'².
    pub(super) fn probe(
        &self,
        far_end_speed: [f64; 2],
        twist: [f64; 2],
        rate: [f64; 2],
    ) -> ShaftProbe {
        let each = |k: usize| {
            (
                0.5 * self.stiffness[k] * twist[k] * twist[k],
                self.damping[k] * rate[k] * rate[k],
            )
        };
        let [(e0, d0), (e1, d1)] = [each(0), each(1)];
        ShaftProbe {
            far_end_speed,
            torque: [0, 1].map(|k| self.torque(k, twist[k], rate[k])),
            energy: e0 + e1,
            dissipation: d0 + d1,
        }
    }
}

/// The drive's inputs must be finite, and speeds within the model's range.
pub(super) fn check_inputs(drive: Drive, inputs: [f64; 2]) -> Result<(), SimulationError> {
    let names: [(&str, &str); 2] = match drive {
        Drive::Prescribed => [("input_torque", "N.m"), ("input_speed", "rad/s")],
        Drive::Torques => [("input_torque", "N.m"), ("load_torque", "N.m")],
        Drive::ShaftSpeeds => [("input_speed", "rad/s"), ("output_speed", "rad/s")],
    };
    for ((name, unit), x) in names.into_iter().zip(inputs) {
        if !x.is_finite() {
            return Err(SimulationError::Input(format!(
                "inputs must be finite: {name} = {x} {unit}"
            )));
        }
    }
    Ok(())
}

/// The input speed's range \[rad/s\]: `operating.input_speed`'s, the speeds
/// the model is meant for.
pub(super) fn speed_range() -> (f64, f64) {
    let spec = &PARAMETERS[Params::index_of("operating.input_speed").expect("a parameter row")];
    (spec.min, spec.max)
}
