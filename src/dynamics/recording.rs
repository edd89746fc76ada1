//! Recordings: a run from the static start, settled, then sampled at a fixed
//! rate, every output as a series.

use super::error::SimulationError;
use super::simulation::Simulation;
use crate::gear::GearSetStiffness;
use crate::params::Params;
use crate::system::{response_sample_rate, PlanetarySystem, SystemError};

/// A run's sampled outputs after the settling time.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Sample times since the start \[s\], after the settling.
    pub time: Vec<f64>,
    /// Output names, as in [`super::outputs::output_specs`].
    pub names: Vec<String>,
    /// One series per name.
    pub series: Vec<Vec<f64>>,
    /// Sun angle relative to the carrier at each sample \[rad\] (for order tracking).
    pub angle: Vec<f64>,
    /// Accepted and rejected steps, right-hand-side evaluations.
    pub stats: [u64; 3],
    /// The start's notes ([`Simulation::notes`]).
    pub notes: Vec<String>,
}

impl Recording {
    /// The series called `name`.
    pub fn series(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.series[i].as_slice())
    }
}

/// What to run: settle, then record `duration` seconds at `sample_rate`
/// while the input speed ramps from the parameters' value to `final_speed`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSpec {
    pub settle: f64,
    pub duration: f64,
    pub sample_rate: f64,
    /// Input speed at the end of the recording \[rad/s\]; the parameters'
    /// speed for a constant-speed run.
    pub final_speed: f64,
}

/// The sample rate \[Hz\] at which a recording of `p` resolves every mode:
/// [`response_sample_rate`] of its system (the CLI's default, the tests' and
/// the benchmark's).
pub fn resolving_sample_rate(p: &Params) -> Result<f64, SimulationError> {
    let gears = GearSetStiffness::new(p).map_err(|e| SystemError::Invalid(e.to_string()))?;
    let sys = PlanetarySystem::new(p, &gears)?;
    response_sample_rate(&sys).map_err(|e| SimulationError::Input(e.to_string()))
}

/// Runs the parameter set and records every output.
pub fn record(p: &Params, run: &RunSpec) -> Result<Recording, SimulationError> {
    let bad = |what: &str, v: f64, range: &str| {
        SimulationError::Input(format!("{what} = {v} is out of range: allowed {range}"))
    };
    if !(run.settle.is_finite() && run.settle >= 0.0) {
        return Err(bad("settle time", run.settle, "0 s or more"));
    }
    if !(run.duration.is_finite() && run.duration > 0.0 && run.duration <= 3600.0) {
        return Err(bad("duration", run.duration, "above 0 up to 3600 s"));
    }
    if !(run.sample_rate.is_finite() && run.sample_rate >= 100.0 && run.sample_rate <= 1e7) {
        return Err(bad("sample rate", run.sample_rate, "100 Hz to 10 MHz"));
    }
    let mut sim = Simulation::new(p)?;
    let specs = super::outputs::output_specs(sim.model.system.planets.len());
    let (speed, torque) = (p.operating_input_speed, p.operating_input_torque);
    sim.advance(run.settle, speed, torque, &[], None, |_| {})?;
    let count = (run.duration * run.sample_rate).round() as usize;
    let times: Vec<f64> = (1..=count)
        .map(|i| run.settle + i as f64 / run.sample_rate)
        .collect();
    let mut rec = Recording {
        time: Vec::with_capacity(count),
        names: specs.iter().map(|s| s.name.clone()).collect(),
        series: vec![Vec::with_capacity(count); specs.len()],
        angle: Vec::with_capacity(count),
        stats: [0; 3],
        notes: sim.notes().to_vec(),
    };
    sim.advance(
        run.settle + run.duration,
        run.final_speed,
        torque,
        &times,
        None,
        |s| {
            rec.time.push(s.time);
            rec.angle.push(s.kinematics.angle);
            for (series, v) in rec.series.iter_mut().zip(s.outputs) {
                series.push(*v);
            }
        },
    )?;
    rec.stats = sim.solver.stats;
    Ok(rec)
}
