//! The simulation driver: static start, inputs ramped over each advance,
//! stepping onto the mesh events, sampling through the dense output.
//!
//! Between two calls of [`Simulation::advance`] the input speed and torque
//! ramp linearly from their values at the start to the requested end values
//! (a first-order hold, what a co-simulation master's inputs amount to), so
//! the sun angle relative to the carrier is a quadratic in time and the next
//! instant a tooth pair enters or leaves contact is found in closed form.

use super::codec::{DecodeError, Decoder, Encoder};
use super::integrator::{Dopri5, IntegrationError};
use super::model::{DynamicModel, Inputs, Kinematics, Probe, Stiffness};
use super::outputs::{evaluate_outputs, OutputInputs};
use crate::params::{BearingModel, Choice, MeshModel, Params};
use crate::system::SystemError;

/// Why a simulation failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    #[error(transparent)]
    Model(#[from] SystemError),
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    #[error("{0}")]
    Input(String),
    /// The advance stopped at `reached` [s] after using its work budget.
    #[error("the advance needs more than {budget} right-hand-side evaluations (its work budget); it reached t = {reached} s")]
    Budget { reached: f64, budget: u64 },
}

/// Inputs held at the ends of the current advance.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    t0: f64,
    angle0: f64,
    rate0: f64,
    torque0: f64,
    t1: f64,
    rate1: f64,
    torque1: f64,
}

impl Segment {
    fn kinematics(&self, t: f64) -> (Kinematics, f64) {
        let span = self.t1 - self.t0;
        let tau = t - self.t0;
        let (alpha, slope) = if span > 0.0 {
            (
                (self.rate1 - self.rate0) / span,
                (self.torque1 - self.torque0) / span,
            )
        } else {
            (0.0, 0.0)
        };
        (
            Kinematics {
                angle: self.angle0 + self.rate0 * tau + 0.5 * alpha * tau * tau,
                rate: self.rate0 + alpha * tau,
                acceleration: alpha,
            },
            self.torque0 + slope * tau,
        )
    }

    /// θ'' over the segment [rad/s²].
    fn angular_acceleration(&self) -> f64 {
        let span = self.t1 - self.t0;
        if span > 0.0 {
            (self.rate1 - self.rate0) / span
        } else {
            0.0
        }
    }

    /// The end of the stretch from `t` over which the angle moves one way:
    /// the instant the rate passes through zero, or the segment's end.
    fn monotone_until(&self, t: f64) -> f64 {
        let alpha = self.angular_acceleration();
        if alpha != 0.0 {
            let turn = self.t0 - self.rate0 / alpha;
            if turn > t && turn < self.t1 {
                return turn;
            }
        }
        self.t1
    }

    /// The direction the angle moves in just after `t`: +1, −1, or 0 at rest.
    fn direction(&self, t: f64) -> f64 {
        let (kin, _) = self.kinematics(t);
        if kin.rate != 0.0 {
            kin.rate.signum()
        } else {
            let alpha = self.angular_acceleration();
            if alpha != 0.0 {
                alpha.signum()
            } else {
                0.0
            }
        }
    }

    /// The instant in [t, until] when the angle, moving one way over that
    /// stretch, reaches `target`, if it does.
    fn time_of_angle(&self, t: f64, until: f64, target: f64) -> Option<f64> {
        let alpha = self.angular_acceleration();
        let (kin, _) = self.kinematics(t);
        let c = target - kin.angle;
        // kin.angle + r τ + ½ α τ² = target: the root of the monotone branch,
        // in the form without cancellation.
        let r = kin.rate;
        let disc = r * r + 2.0 * alpha * c;
        if disc < 0.0 {
            return None;
        }
        let denom = r + r.signum() * disc.sqrt();
        let tau = if denom != 0.0 {
            2.0 * c / denom
        } else if alpha != 0.0 {
            // From rest: ½ α τ² = c.
            (2.0 * c / alpha).max(0.0).sqrt()
        } else {
            return None;
        };
        (tau >= 0.0 && t + tau <= until).then_some(t + tau)
    }
}

/// A running simulation: model, integrator state and current inputs.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub model: DynamicModel,
    pub solver: Dopri5,
    segment: Segment,
    /// Sun-mesh positions within a cycle where the stiffness jumps.
    events: Vec<f64>,
    sensor: (f64, f64),
    /// Largest displacement magnitude before the run counts as diverged [m].
    divergence_limit: f64,
    /// Largest static displacement per N·m of input torque [m/(N·m)]: the
    /// limit grows with the torque actually applied.
    compliance_per_torque: f64,
    probe: Probe,
    acc: Vec<f64>,
    state: Vec<f64>,
    values: Vec<f64>,
    /// What the start had to decide for itself (for the log).
    notes: Vec<String>,
}

/// One sampled instant: the state and the output values in the order of
/// [`super::outputs::output_specs`].
pub struct Sample<'a> {
    pub time: f64,
    pub kinematics: Kinematics,
    pub input_torque: f64,
    pub q: &'a [f64],
    pub v: &'a [f64],
    pub a: &'a [f64],
    pub outputs: &'a [f64],
}

impl Simulation {
    /// Starts at t = 0 from the static equilibrium at the parameters'
    /// operating point (input speed and torque), with the stiffness and
    /// transmission error of t = 0, so the first accelerations are zero.
    /// With `bearing.model = linearised` the bearings are first linearised
    /// about the operating point ([`DynamicModel::linearise_bearings`]).
    pub fn new(p: &Params) -> Result<Simulation, SimulationError> {
        let mut model = DynamicModel::new(p)?;
        let n = model.dofs();
        let rate = model.relative_rate(p.operating_input_speed);
        let torque = p.operating_input_torque;
        if p.bearing_model == BearingModel::Linearised {
            // The linearised run then starts from its own equilibrium.
            model.linearise_bearings(rate, torque)?;
        }
        let mut q0 = model.static_equilibrium(rate, torque, Stiffness::Instantaneous)?;
        model.remove_rigid(&mut q0);
        let scale = q0.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-9);
        // Absolute tolerances on the scale of the static deflection, and of
        // the velocity of such a displacement at the mesh frequency.
        let mesh_rate = (rate.abs() * model.system.geometry.sun.teeth as f64).max(1.0);
        let mut atol = vec![p.simulation_tolerance * scale; n];
        atol.extend(vec![p.simulation_tolerance * scale * mesh_rate; n]);
        let mut y = q0.clone();
        y.extend(vec![0.0; n]);
        // A step never spans more than a tenth of a mesh cycle.
        let h_max = if rate != 0.0 {
            0.1 * 2.0 * std::f64::consts::PI / mesh_rate
        } else {
            1e-4
        };
        let solver = Dopri5::new(0.0, y, p.simulation_tolerance, atol, h_max);
        let mut notes = start_notes(&model, &q0, rate, torque);
        notes.extend(ignored_crack(p));
        Ok(Simulation {
            events: model.event_fractions(),
            sensor: (p.sensor_angle, p.sensor_window),
            // A thousand times the static deflection, and never below 1 mm or
            // twenty backlashes: far beyond what rattling in the backlash and
            // the clearances can reach.
            divergence_limit: (1e3 * scale)
                .max(1e-3)
                .max(20.0 * p.mesh_sun_planet_backlash.max(p.mesh_ring_planet_backlash)),
            compliance_per_torque: compliance_per_torque(&model),
            probe: model.probe(),
            acc: vec![0.0; n],
            state: vec![0.0; 2 * n],
            values: Vec::new(),
            notes,
            segment: Segment {
                t0: 0.0,
                angle0: 0.0,
                rate0: rate,
                torque0: torque,
                t1: 0.0,
                rate1: rate,
                torque1: torque,
            },
            model,
            solver,
        })
    }

    /// Notes on the start: e.g. that no unique equilibrium existed, or that
    /// the mesh model cannot represent the crack that was set.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    pub fn time(&self) -> f64 {
        self.solver.t
    }

    /// Writes the evolving state: integrator and input segment. The model
    /// itself is rebuilt from the parameters it was made from.
    pub fn save(&self, e: &mut Encoder) {
        self.solver.save(e);
        let s = &self.segment;
        for x in [s.t0, s.angle0, s.rate0, s.torque0, s.t1, s.rate1, s.torque1] {
            e.f64(x);
        }
    }

    /// Restores a state written by [`Simulation::save`] into a simulation
    /// built from the same parameters.
    pub fn load(&mut self, d: &mut Decoder<'_>) -> Result<(), DecodeError> {
        self.solver.load(d)?;
        let mut x = [0.0; 7];
        for v in x.iter_mut() {
            *v = d.f64()?;
            if !v.is_finite() {
                return Err(DecodeError("non-finite input segment".into()));
            }
        }
        let [t0, angle0, rate0, torque0, t1, rate1, torque1] = x;
        self.segment = Segment {
            t0,
            angle0,
            rate0,
            torque0,
            t1,
            rate1,
            torque1,
        };
        Ok(())
    }

    /// The outputs at the current time, from the integrator's state itself.
    pub fn current_outputs(&mut self) -> Vec<f64> {
        self.state.copy_from_slice(&self.solver.y);
        self.fill_outputs(self.solver.t);
        self.values.clone()
    }

    /// Evaluates the outputs of the state in `self.state` at time `t` into
    /// `self.values` (and the accelerations into `self.acc`).
    fn fill_outputs(&mut self, t: f64) -> (Kinematics, f64) {
        let n = self.model.dofs();
        let (kin, torque) = self.segment.kinematics(t);
        let (q, v) = self.state.split_at(n);
        let inputs = Inputs {
            kinematics: kin,
            input_torque: torque,
            stiffness: Stiffness::Instantaneous,
        };
        self.model
            .accelerations(&inputs, q, v, &mut self.acc, Some(&mut self.probe));
        evaluate_outputs(
            &OutputInputs {
                model: &self.model,
                kin,
                q,
                v,
                a: &self.acc,
                probe: &self.probe,
                input_torque: torque,
                sensor: self.sensor,
            },
            &mut self.values,
        );
        (kin, torque)
    }

    /// Sets the sensor position and window (tunable: they only shape outputs).
    pub fn set_sensor(&mut self, angle: f64, window: f64) {
        self.sensor = (angle, window);
    }

    /// Carrier angle [rad] for a sun angle relative to the carrier.
    pub fn carrier_angle(&self, relative_sun_angle: f64) -> f64 {
        self.model
            .carrier(&Kinematics {
                angle: relative_sun_angle,
                rate: 0.0,
                acceleration: 0.0,
            })
            .0
    }

    /// Integrates to `t_end` with the speed ramping to `input_speed` [rad/s]
    /// and the torque to `input_torque` [N·m]; calls `sample` at each time of
    /// `sample_times` (ascending, within the advance) through the dense output.
    ///
    /// With a `budget` of right-hand-side evaluations, the advance stops at
    /// the end of the solver step that uses it up, with
    /// [`SimulationError::Budget`]: the state is then a consistent one at
    /// that time, and the samples up to it have been delivered. The budget
    /// bounds the work of one call whatever the speed, tolerance and span.
    pub fn advance(
        &mut self,
        t_end: f64,
        input_speed: f64,
        input_torque: f64,
        sample_times: &[f64],
        budget: Option<u64>,
        mut sample: impl FnMut(&Sample<'_>),
    ) -> Result<(), SimulationError> {
        if !(input_speed.is_finite() && input_torque.is_finite()) {
            return Err(SimulationError::Input(format!(
                "inputs must be finite: input_speed = {input_speed} rad/s, input_torque = {input_torque} N.m"
            )));
        }
        let t0 = self.solver.t;
        let (kin0, torque0) = self.segment.kinematics(t0);
        if t_end - t0 <= 1e-14 * t0.abs().max(1.0) {
            // Below the resolution of the time itself: nothing moves.
            self.solver.t = t_end.max(t0);
            for &ts in sample_times {
                self.state.copy_from_slice(&self.solver.y);
                self.emit_current(ts, &mut sample);
            }
            return Ok(());
        }
        self.segment = Segment {
            t0,
            angle0: kin0.angle,
            rate0: kin0.rate,
            torque0,
            t1: t_end,
            rate1: self.model.relative_rate(input_speed),
            torque1: input_torque,
        };
        self.solver.invalidate();
        let mut next_sample = 0;
        let evaluations_at_start = self.solver.stats[2];
        while self.solver.t < t_end {
            if let Some(budget) = budget {
                if self.solver.stats[2] - evaluations_at_start >= budget {
                    return Err(SimulationError::Budget {
                        reached: self.solver.t,
                        budget,
                    });
                }
            }
            let (stop, jump) = match self.next_event(self.solver.t) {
                Some((te, jump)) if te < t_end => (te, jump),
                _ => (t_end, false),
            };
            let seg = self.segment;
            let model = &self.model;
            let n = model.dofs();
            let mut rhs = |t: f64, y: &[f64], dy: &mut [f64]| {
                let (kin, torque) = seg.kinematics(t);
                dy[..n].copy_from_slice(&y[n..]);
                let (q, v) = y.split_at(n);
                model.accelerations(
                    &Inputs {
                        kinematics: kin,
                        input_torque: torque,
                        stiffness: Stiffness::Instantaneous,
                    },
                    q,
                    v,
                    &mut dy[n..],
                    None,
                );
            };
            self.solver.step(&mut rhs, stop, jump)?;
            self.check_divergence()?;
            let (_, t1) = self.solver.last_step;
            while next_sample < sample_times.len() && sample_times[next_sample] <= t1 {
                self.emit(sample_times[next_sample], &mut sample);
                next_sample += 1;
            }
        }
        Ok(())
    }

    fn check_divergence(&self) -> Result<(), SimulationError> {
        let n = self.model.dofs();
        let worst = self.solver.y[..n]
            .iter()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let torque = self.segment.torque0.abs().max(self.segment.torque1.abs());
        // Ten times the static deflection of the torque now applied (a step in
        // torque overshoots at most twice its static deflection), and never
        // below the limit set at the start.
        let limit = self
            .divergence_limit
            .max(10.0 * self.compliance_per_torque * torque);
        if !worst.is_finite() || worst > limit {
            return Err(IntegrationError::Diverged {
                time: self.solver.t,
                what: format!(
                    "a displacement reached {worst:e} m, beyond the limit {limit:e} m (1000 times the initial static deflection and 10 times that of the current torque, at least 1 mm and 20 backlashes): an unstable parameter set or an undamped resonance"
                ),
            }
            .into());
        }
        Ok(())
    }

    /// The next instant after `t` to stop at: a mesh event (`true`), or the
    /// instant the sun's relative rotation turns round (`false`: no jump, but
    /// the events ahead change direction).
    fn next_event(&self, t: f64) -> Option<(f64, bool)> {
        let until = self.segment.monotone_until(t);
        let direction = self.segment.direction(t);
        let turn = (until < self.segment.t1).then_some((until, false));
        if direction == 0.0 || self.events.is_empty() {
            return turn;
        }
        let (kin, _) = self.segment.kinematics(t);
        let cycles = self.model.mesh_position(kin.angle);
        let base = cycles.floor();
        // Strictly ahead, with a margin against landing on the same event twice.
        let margin = 1e-9;
        let candidates =
            (-1..=1).flat_map(|k| self.events.iter().map(move |&e| base + k as f64 + e));
        let next = if direction > 0.0 {
            candidates
                .filter(|&x| x > cycles + margin)
                .fold(f64::INFINITY, f64::min)
        } else {
            candidates
                .filter(|&x| x < cycles - margin)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let angle =
            next * 2.0 * std::f64::consts::PI / f64::from(self.model.system.geometry.sun.teeth);
        match self.segment.time_of_angle(t, until, angle) {
            Some(te) => Some((te, true)),
            None => turn,
        }
    }

    fn emit(&mut self, t: f64, sample: &mut impl FnMut(&Sample<'_>)) {
        self.solver.interpolate(t, &mut self.state);
        self.emit_current(t, sample);
    }

    /// Samples the state already in `self.state` at time `t`.
    fn emit_current(&mut self, t: f64, sample: &mut impl FnMut(&Sample<'_>)) {
        let n = self.model.dofs();
        let (kin, torque) = self.fill_outputs(t);
        let (q, v) = self.state.split_at(n);
        sample(&Sample {
            time: t,
            kinematics: kin,
            input_torque: torque,
            q,
            v,
            a: &self.acc,
            outputs: &self.values,
        });
    }
}

/// Where every mesh lies inside its backlash at the start (no torque to
/// close one), the equilibrium is not unique: the planets may sit anywhere in
/// their gaps. The static solve started them with the gaps centred and kept
/// them there; say so.
fn start_notes(model: &DynamicModel, q0: &[f64], rate: f64, torque: f64) -> Vec<String> {
    let n = model.dofs();
    let mut probe = model.probe();
    let mut acc = vec![0.0; n];
    let inputs = Inputs {
        kinematics: Kinematics {
            angle: 0.0,
            rate,
            acceleration: 0.0,
        },
        input_torque: torque,
        stiffness: Stiffness::Instantaneous,
    };
    model.accelerations(&inputs, q0, &vec![0.0; n], &mut acc, Some(&mut probe));
    if probe.mesh_contact.iter().flatten().all(|&c| c == 0.0) {
        vec![format!(
            "no unique static equilibrium at input torque {torque} N.m: every mesh lies inside its backlash, so the run starts at rest with the planets' gaps centred"
        )]
    } else {
        Vec::new()
    }
}

/// A crack acts only through the tooth-by-tooth mesh stiffness: the cracked
/// pair's table replaces the healthy one while the cracked tooth is in
/// contact. `mesh.model = constant` holds every mesh at one stiffness, so a
/// crack set with it changes nothing and the run is the healthy gearbox's;
/// say so rather than let the results pass for a cracked gearbox's.
fn ignored_crack(p: &Params) -> Option<String> {
    if p.mesh_model != MeshModel::Constant || !p.has_crack() {
        return None;
    }
    Some(format!(
        "crack.gear = {} with crack.depth = {} m has no effect: mesh.model = constant holds each mesh at one stiffness (mesh.sun_planet_stiffness = {} N/m, mesh.ring_planet_stiffness = {} N/m) with no tooth-by-tooth variation, so the cracked tooth's loss of stiffness is not represented and the results are the healthy gearbox's; mesh.model = potential_energy models the crack",
        p.crack_gear.name(),
        p.crack_depth,
        p.mesh_sun_planet_stiffness,
        p.mesh_ring_planet_stiffness
    ))
}

/// A bound on the static displacement per N·m of input torque [m/(N·m)]:
/// the mesh deflection of the torque shared by the planets on a tenth of the
/// softer mean mesh stiffness (the supports are stiffer than that at any
/// load that deflects them). Only the divergence check uses it.
fn compliance_per_torque(model: &DynamicModel) -> f64 {
    let sys = &model.system;
    let k = 0.1 * sys.mesh_stiffness[0].min(sys.mesh_stiffness[1]);
    1.0 / (sys.planets.len() as f64 * sys.radius[2] * k)
}

/// A run's sampled outputs after the settling time.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Sample times [s], from the end of settling.
    pub time: Vec<f64>,
    /// Output names, as in [`super::outputs::output_specs`].
    pub names: Vec<String>,
    /// One series per name.
    pub series: Vec<Vec<f64>>,
    /// Sun angle relative to the carrier at each sample [rad] (for order tracking).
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
    /// Input speed at the end of the recording [rad/s]; the parameters'
    /// speed for a constant-speed run.
    pub final_speed: f64,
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
