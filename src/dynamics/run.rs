//! A run as the FMU and the CLI see it: the simulation, the condition
//! indicators that run with it, what its parameters determine (modal and
//! characteristic frequencies, the rigid set's ratio and inertia, the
//! resolving sample rate) and its state as bytes.
//!
//! ```
//! use planetary_gearbox::dynamics::{Drive, Run};
//! use planetary_gearbox::params::Params;
//!
//! let p = Params::default();
//! let inputs = [p.operating_input_torque, p.operating_input_speed];
//! let mut run = Run::start(&p, Drive::Prescribed, inputs).unwrap();
//! // Two milliseconds at the paper's point, the inputs held.
//! run.advance(2e-3, inputs, None).unwrap();
//! let derived = run.derived();
//! // The rigid set's ratio with 28 sun and 71 ring teeth.
//! assert_eq!(derived.ratio, 1.0 + 71.0 / 28.0);
//! // Ring fixed, sun input: f_m = z_s z_r/(z_s + z_r) · f_s.
//! let f_s = p.operating_input_speed / (2.0 * std::f64::consts::PI);
//! assert!((derived.characteristic.mesh - 28.0 * 71.0 / 99.0 * f_s).abs() < 1e-9);
//! assert!(run.outputs().iter().all(|x| x.is_finite()));
//! ```

use super::measurement::AntiAlias;
use super::simulation::{Reading, Simulation};
use crate::analysis::RevolutionIndicators;
use crate::gear::{PlanetaryGeometry, RatingValues};
use crate::params::{Params, Value};
use crate::system::{modal_analysis, response_sample_rate};

// What a user of a run needs besides it: the drive and its errors, the
// outputs' table, the state codec, the set's ratio and frequencies.
pub use super::codec::{DecodeError, Decoder, Encoder};
pub use super::drive::Drive;
pub use super::error::SimulationError;
pub use super::outputs::{output_specs, OutputSpec};
pub use crate::gear::speed_ratio;
pub use crate::system::CharacteristicFrequencies;

/// How many running indicators follow the outputs in [`Run::outputs`]:
/// RMS, peak, crest factor and kurtosis of the sensor signal over the last
/// whole carrier revolution.
pub const RUNNING_INDICATORS: usize = 4;

/// What a run's parameters determine, at its start's operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct Derived {
    /// Natural frequencies at the mean stiffnesses \[Hz\].
    pub modal: Vec<f64>,
    pub characteristic: CharacteristicFrequencies,
    /// Input over output speed of the rigid set.
    pub ratio: f64,
    /// Inertia of the rigid set referred to the input shaft \[kg·m²\].
    pub input_equivalent_inertia: f64,
    /// The sample rate that resolves every mode \[Hz\]: the running
    /// indicators sample the sensor at it.
    pub sample_rate: f64,
}

/// A simulation with its running indicators and derived quantities.
#[derive(Debug, Clone)]
pub struct Run {
    sim: Simulation,
    /// The parameters the simulation was built from, with the start's
    /// operating point.
    params: Params,
    /// The inputs it started with.
    start_inputs: [f64; 2],
    derived: Derived,
    indicators: RevolutionIndicators,
    /// Time of the last indicator sample \[s\].
    last_sample: f64,
    /// The outputs ([`output_specs`]) then the running indicators.
    outputs: Vec<f64>,
    /// Index of `sensor.acceleration` in the outputs.
    sensor: usize,
    /// Model-validity warnings and the start's notes.
    notes: Vec<String>,
}

impl Run {
    /// Starts the `drive` with its two `inputs` at t = 0 from the parameters
    /// `p` ([`Simulation::with_drive`]).
    pub fn start(p: &Params, drive: Drive, inputs: [f64; 2]) -> Result<Run, SimulationError> {
        let mut sim = Simulation::with_drive(p, drive, inputs)?;
        let params = sim.model.params().clone();
        let derived = derive(&sim, &params)?;
        let notes = sim
            .model
            .warnings()
            .iter()
            .chain(sim.notes())
            .cloned()
            .collect();
        let mut outputs = sim.current_outputs();
        outputs.extend([0.0; RUNNING_INDICATORS]);
        let sensor = output_specs(sim.model.system.planets.len())
            .iter()
            .position(|o| o.name == "sensor.acceleration")
            .expect("the sensor is an output");
        Ok(Run {
            sim,
            params,
            start_inputs: inputs,
            derived,
            indicators: RevolutionIndicators::default(),
            last_sample: 0.0,
            outputs,
            sensor,
            notes,
        })
    }

    /// Model-validity warnings and what the start had to decide for itself.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// The parameters the run was built from, the start's operating point included.
    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn derived(&self) -> &Derived {
        &self.derived
    }

    /// The longest communication step whose sampling the anti-alias
    /// filters protect \[s\] ([`AntiAlias::lowest_sample_rate_hz`] of the
    /// higher of `measurement.cutoff` and `ports.cutoff`); `None` without
    /// a filter (point samples).
    pub fn longest_protected_step(&self) -> Option<f64> {
        let top = self.params.measurement_cutoff.max(self.params.ports_cutoff);
        (top > 0.0).then(|| 1.0 / AntiAlias::butterworth(top).lowest_sample_rate_hz())
    }

    /// The outputs at the time reached, in the order of [`output_specs`],
    /// then the [`RUNNING_INDICATORS`].
    pub fn outputs(&self) -> &[f64] {
        &self.outputs
    }

    /// The first time derivatives of [`Run::outputs`] at the time reached,
    /// the inputs held ([`Simulation::output_rates`]); the running
    /// indicators change once a carrier revolution, so their rates are 0.
    pub fn output_rates(&mut self) -> Vec<f64> {
        let mut rates = self.sim.output_rates();
        rates.extend([0.0; RUNNING_INDICATORS]);
        rates
    }

    /// The ISO 6336 rating among [`Run::outputs`].
    pub fn rating(&self) -> RatingValues {
        let mut values = RatingValues::default();
        values.copy_from_slice(&self.outputs[self.sim.rating_range()]);
        values
    }

    /// Time since the start \[s\].
    pub fn time(&self) -> f64 {
        self.sim.time()
    }

    /// Sets the sensor position and window \[rad\] (they only shape outputs).
    pub fn set_sensor(&mut self, angle: f64, window: f64) {
        self.sim.set_sensor(angle, window);
    }

    /// Holds the inputs at `inputs` from now on: the next advance ramps from
    /// them instead of from the last advance's end (a master's extrapolation
    /// from the values it sets; [`Simulation::hold_inputs_at`]).
    pub fn hold_inputs_at(&mut self, inputs: [f64; 2]) {
        self.sim.hold_inputs_at(inputs);
    }

    /// Advances to `t_end` \[s since the start\] with the drive's inputs
    /// ramping to `inputs`, the indicators sampling the sensor at the
    /// resolving rate on the way, within a `budget` of evaluations of the
    /// equations of motion ([`Simulation::advance_inputs`]). When the budget
    /// runs out the outputs are those of the time reached.
    pub fn advance(
        &mut self,
        t_end: f64,
        inputs: [f64; 2],
        budget: Option<u64>,
    ) -> Result<(), SimulationError> {
        let rate = self.derived.sample_rate;
        let mut times: Vec<f64> = Vec::new();
        let mut next = self.last_sample + 1.0 / rate;
        while next < t_end {
            times.push(next);
            next += 1.0 / rate;
        }
        let zs_over_zr = self.sim.carrier_angle(1.0);
        let (sensor, outputs) = (self.sensor, &mut self.outputs);
        let (ind, last_sample) = (&mut self.indicators, &mut self.last_sample);
        let result = self.sim.advance_reading(
            t_end,
            inputs,
            Reading {
                times: &times,
                output: sensor,
            },
            budget,
            |time, angle, value| {
                ind.push(angle * zs_over_zr, value);
                *last_sample = time;
            },
            |smp| {
                outputs.clear();
                outputs.extend_from_slice(smp.outputs);
            },
        );
        match result {
            Ok(()) => {}
            // The budget stopped it mid-way: the outputs at where it stopped.
            Err(SimulationError::Budget { .. }) => self.outputs = self.sim.current_outputs(),
            Err(_) => return result,
        }
        self.outputs.extend(self.indicators.last);
        result
    }

    /// Writes the start inputs, the tolerance, the simulation's evolving
    /// state, the outputs and the indicators.
    pub fn save(&self, e: &mut Encoder) {
        for &x in &self.start_inputs {
            e.f64(x);
        }
        e.f64(self.params.simulation_tolerance);
        self.sim.save(e);
        e.f64s(&self.outputs);
        let ind = &self.indicators;
        e.f64(ind.start_angle);
        e.f64(self.last_sample);
        e.f64s(&ind.last);
        e.u64(ind.samples.len() as u64);
        for &x in &ind.samples {
            e.f64(x);
        }
    }

    /// Reads a run written by [`Run::save`] of a run of `p` with `drive`;
    /// `check_inputs` vets its start inputs before it is rebuilt.
    pub fn load(
        p: &Params,
        drive: Drive,
        d: &mut Decoder<'_>,
        check_inputs: impl Fn(&[f64]) -> Result<(), DecodeError>,
    ) -> Result<Run, DecodeError> {
        let start_inputs = [d.f64()?, d.f64()?];
        if !start_inputs.iter().all(|x| x.is_finite()) {
            return Err(DecodeError("non-finite start inputs".into()));
        }
        check_inputs(&start_inputs)?;
        let mut p = p.clone();
        p.set_by_name("simulation.tolerance", Value::Real(d.f64()?))
            .map_err(|e| DecodeError(e.to_string()))?;
        let mut run =
            Run::start(&p, drive, start_inputs).map_err(|e| DecodeError(e.to_string()))?;
        run.sim.load(d)?;
        let planets = run.sim.model.system.planets.len();
        run.outputs = d.f64s(output_specs(planets).len() + RUNNING_INDICATORS)?;
        let start_angle = d.f64()?;
        run.last_sample = d.f64()?;
        let last = d.f64s(RUNNING_INDICATORS)?;
        let n = d.u64()?;
        if n > (d.bytes.len() / 8) as u64 {
            return Err(DecodeError(format!(
                "{n} indicator samples announced, fewer stored"
            )));
        }
        let samples = (0..n).map(|_| d.f64()).collect::<Result<Vec<_>, _>>()?;
        run.indicators = RevolutionIndicators {
            start_angle,
            samples,
            last: [last[0], last[1], last[2], last[3]],
        };
        let ind = &run.indicators;
        let finite = run
            .outputs
            .iter()
            .chain(&ind.samples)
            .chain(&ind.last)
            .all(|x| x.is_finite());
        if !finite {
            return Err(DecodeError(
                "non-finite outputs or indicator samples".into(),
            ));
        }
        Ok(run)
    }
}

/// The characteristic frequencies of the parameters' set at their operating
/// point, without starting a run.
pub fn characteristic_frequencies(
    p: &Params,
) -> Result<CharacteristicFrequencies, SimulationError> {
    let g = PlanetaryGeometry::new(p).map_err(|e| SimulationError::Input(e.to_string()))?;
    Ok(CharacteristicFrequencies::new(p, &g))
}

/// Modal and characteristic frequencies at the start's operating point, the
/// rigid set's ratio and inertia, the resolving sample rate.
fn derive(sim: &Simulation, p: &Params) -> Result<Derived, SimulationError> {
    let sys = &sim.model.system;
    let sample_rate =
        response_sample_rate(sys).map_err(|e| SimulationError::Input(e.to_string()))?;
    Ok(Derived {
        modal: modal_analysis(sys).frequencies_hz,
        characteristic: CharacteristicFrequencies::new(p, &sys.geometry),
        ratio: sys.geometry.ratio(),
        input_equivalent_inertia: sys.input_equivalent_inertia(),
        sample_rate,
    })
}
