//! The simulation driver: static start, inputs ramped over each advance,
//! stepping onto the mesh events, sampling through the dense output.
//!
//! Between two calls of [`Simulation::advance_inputs`] the drive's two
//! inputs ramp linearly from their values at the start to the requested end
//! values (a first-order hold, what a co-simulation master's inputs amount
//! to). With the speed prescribed ([`Drive::Prescribed`]) the sun angle
//! relative to the carrier is then a quadratic in time and the next instant a
//! tooth pair enters or leaves contact is found in closed form. With a free
//! rotation ([`Drive::Torques`], [`Drive::ShaftSpeeds`]) the angle and its
//! rate are states of the integrator: the next event is predicted from the
//! state (angle, rate, acceleration) before every step, so the prediction
//! never looks further ahead than the step that reaches it, and the stages
//! of the step that ends on an event read the tables on its near side, those
//! of the next step on its far side ([`Sides`]), whatever the last bits of
//! the angle state say.

use std::f64::consts::PI;

use super::codec::{DecodeError, Decoder, Encoder};
use super::integrator::{Dopri5, IntegrationError};
use super::model::{DynamicModel, EndTorques, Inputs, Kinematics, Probe, Stiffness};
use super::outputs::{evaluate_outputs, OutputInputs};
use crate::gear::GearSetStiffness;
use crate::params::{out_of_range, BearingModel, Choice, MeshModel, Params, PARAMETERS};
use crate::system::{response_sample_rate, PlanetarySystem, SystemError};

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

/// How the set's rotation is driven, and what the two inputs of
/// [`Simulation::advance_inputs`] are (physics.md §6: a shaft end is either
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
    fn extra_states(self) -> usize {
        match self {
            Drive::Prescribed => 0,
            Drive::Torques => 2,
            Drive::ShaftSpeeds => 4,
        }
    }
}

/// The torsional shafts of [`Drive::ShaftSpeeds`], input then output.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Shafts {
    stiffness: [f64; 2],
    damping: [f64; 2],
}

impl Shafts {
    fn new(p: &Params) -> Shafts {
        Shafts {
            stiffness: [p.input_shaft_stiffness, p.output_shaft_stiffness],
            damping: [p.input_shaft_damping, p.output_shaft_damping],
        }
    }

    /// The torque shaft `k` transmits for its twist and twist rate: the
    /// input shaft's drives the sun (twist: shaft end ahead of the sun), the
    /// output shaft's is what the carrier delivers to it (twist: carrier
    /// ahead of the shaft end).
    fn torque(&self, k: usize, twist: f64, twist_rate: f64) -> f64 {
        self.stiffness[k] * twist + self.damping[k] * twist_rate
    }
}

/// The sun angle relative to the carrier as a quadratic in time from `t0`
/// to `t1`: exact over a segment with the speed prescribed, the prediction
/// over the next step with a free rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AnglePath {
    t0: f64,
    angle0: f64,
    rate0: f64,
    alpha: f64,
    t1: f64,
}

impl AnglePath {
    fn at(&self, t: f64) -> Kinematics {
        let tau = t - self.t0;
        Kinematics {
            angle: self.angle0 + self.rate0 * tau + 0.5 * self.alpha * tau * tau,
            rate: self.rate0 + self.alpha * tau,
            acceleration: self.alpha,
        }
    }

    /// The end of the stretch from `t` over which the angle moves one way:
    /// the instant the rate passes through zero, or the path's end.
    fn monotone_until(&self, t: f64) -> f64 {
        if self.alpha != 0.0 {
            let turn = self.t0 - self.rate0 / self.alpha;
            if turn > t && turn < self.t1 {
                return turn;
            }
        }
        self.t1
    }

    /// The direction the angle moves in just after `t`: +1, −1, or 0 at rest.
    fn direction(&self, t: f64) -> f64 {
        let kin = self.at(t);
        if kin.rate != 0.0 {
            kin.rate.signum()
        } else if self.alpha != 0.0 {
            self.alpha.signum()
        } else {
            0.0
        }
    }

    /// The instant in [t, until] when the angle, moving one way over that
    /// stretch, reaches `target`, if it does.
    fn time_of_angle(&self, t: f64, until: f64, target: f64) -> Option<f64> {
        let alpha = self.alpha;
        let kin = self.at(t);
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

/// The drive's two inputs held at the ends of the current advance.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    t0: f64,
    /// Sun angle relative to the carrier at `t0` (integrated in closed form
    /// with the speed prescribed).
    angle0: f64,
    start: [f64; 2],
    t1: f64,
    end: [f64; 2],
}

impl Segment {
    fn inputs(&self, t: f64) -> [f64; 2] {
        let span = self.t1 - self.t0;
        let f = if span > 0.0 {
            (t - self.t0) / span
        } else {
            0.0
        };
        [0, 1].map(|k| self.start[k] + f * (self.end[k] - self.start[k]))
    }

    /// With the speed prescribed (inputs [torque, speed]): the angle over
    /// the segment, the relative rate ramping with the speed.
    fn path(&self, model: &DynamicModel) -> AnglePath {
        let span = self.t1 - self.t0;
        let (r0, r1) = (
            model.relative_rate(self.start[1]),
            model.relative_rate(self.end[1]),
        );
        AnglePath {
            t0: self.t0,
            angle0: self.angle0,
            rate0: r0,
            alpha: if span > 0.0 { (r1 - r0) / span } else { 0.0 },
            t1: self.t1,
        }
    }
}

/// A mesh event crossed or about to be: its position [mesh cycles of planet
/// 1's sun mesh] and the direction the angle crosses it in.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Event {
    cycles: f64,
    direction: f64,
}

impl Event {
    /// How far a stage near the event is set off it, and how close it must
    /// be to be set: above the rounding of the position, far below anything
    /// the tables resolve [mesh cycles].
    fn margin(&self) -> f64 {
        (8.0 * f64::EPSILON * self.cycles.abs()).max(1e-10)
    }
    const WINDOW: f64 = 1e-6;

    /// `cycles` moved to the near side of the event if it is within the window.
    fn near_side(&self, cycles: f64) -> f64 {
        let d = (cycles - self.cycles) * self.direction;
        if d > -self.margin() && d < Self::WINDOW {
            self.cycles - self.direction * self.margin()
        } else {
            cycles
        }
    }

    /// `cycles` moved to the far side of the event if it is within the window.
    fn far_side(&self, cycles: f64) -> f64 {
        let d = (cycles - self.cycles) * self.direction;
        if d < self.margin() && d > -Self::WINDOW {
            self.cycles + self.direction * self.margin()
        } else {
            cycles
        }
    }
}

/// With a free rotation, the side of the mesh events each evaluation
/// belongs to: the stages of a step that ends on an event (`ahead`) read the
/// tables just before it, those after the last event crossed (`crossed`)
/// just beyond it, as the one-sided evaluations in time do with the speed
/// prescribed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Sides {
    ahead: Option<Event>,
    crossed: Option<Event>,
}

impl Sides {
    fn cycles(&self, cycles: f64) -> f64 {
        let beyond = self.crossed.map_or(cycles, |e| e.far_side(cycles));
        self.ahead.map_or(beyond, |e| e.near_side(beyond))
    }
}

/// Everything one evaluation of the right-hand side reads besides the state.
#[derive(Clone, Copy)]
struct Rhs<'a> {
    model: &'a DynamicModel,
    drive: Drive,
    shafts: Shafts,
    segment: Segment,
    sides: Sides,
}

/// What an evaluation found besides the derivative: the kinematics (the
/// angle state itself, and θ'') and the torque on the sun.
struct Point {
    kin: Kinematics,
    input_torque: f64,
}

impl Rhs<'_> {
    /// dy = f(t, y) for the state y = [q, q', (θ, θ', (twist_in, twist_out))].
    fn eval(&self, t: f64, y: &[f64], dy: &mut [f64], probe: Option<&mut Probe>) -> Point {
        let model = self.model;
        let n = model.dofs();
        let (q, v) = (&y[..n], &y[n..2 * n]);
        dy[..n].copy_from_slice(v);
        let inputs = self.segment.inputs(t);
        if self.drive == Drive::Prescribed {
            let kin = self.segment.path(model).at(t);
            let model_inputs = Inputs {
                kinematics: kin,
                input_torque: inputs[0],
                stiffness: Stiffness::Instantaneous,
            };
            model.accelerations(&model_inputs, q, v, &mut dy[n..2 * n], probe);
            return Point {
                kin,
                input_torque: inputs[0],
            };
        }
        let (angle, rate) = (y[2 * n], y[2 * n + 1]);
        let cycles = self.sides.cycles(model.mesh_position(angle));
        let sided = Kinematics {
            angle: cycles / model.mesh_position(1.0),
            rate,
            acceleration: 0.0,
        };
        let (sun, load) = match self.drive {
            Drive::ShaftSpeeds => {
                let twist_rate = [
                    inputs[0] - model.sun_speed(rate, v),
                    model.carrier_speed(rate, v) - inputs[1],
                ];
                dy[2 * n + 2..2 * n + 4].copy_from_slice(&twist_rate);
                (
                    self.shafts.torque(0, y[2 * n + 2], twist_rate[0]),
                    self.shafts.torque(1, y[2 * n + 3], twist_rate[1]),
                )
            }
            _ => (inputs[0], inputs[1]),
        };
        let torques = EndTorques { sun, load };
        let alpha = model.accelerations_free(&sided, torques, q, v, &mut dy[n..2 * n], probe);
        dy[2 * n] = rate;
        dy[2 * n + 1] = alpha;
        Point {
            kin: Kinematics {
                angle,
                rate,
                acceleration: alpha,
            },
            input_torque: sun,
        }
    }
}

/// A running simulation: model, integrator state and current inputs.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub model: DynamicModel,
    pub solver: Dopri5,
    drive: Drive,
    shafts: Shafts,
    segment: Segment,
    /// Free rotation: θ'' at the current state (from the last evaluation),
    /// for predicting the next event.
    alpha: f64,
    /// Free rotation: the last mesh event crossed.
    crossed: Option<Event>,
    /// Sun-mesh positions within a cycle where the stiffness jumps.
    events: Vec<f64>,
    sensor: (f64, f64),
    /// Largest displacement magnitude before the run counts as diverged [m].
    divergence_limit: f64,
    /// Largest static displacement per N·m of input torque [m/(N·m)]: the
    /// limit grows with the torque actually applied.
    compliance_per_torque: f64,
    probe: Probe,
    dy: Vec<f64>,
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
        Simulation::with_drive(
            p,
            Drive::Prescribed,
            [p.operating_input_torque, p.operating_input_speed],
        )
    }

    /// Starts the `drive` with its two inputs at t = 0 (see [`Drive`]; they
    /// replace the operating point's input torque and, for the prescribed
    /// and the shaft speeds, its input speed), from the equilibrium of t = 0:
    /// static, or, for the torques, quasi-static in the acceleration they
    /// give the set at rest, so the first accelerations of the vibration are
    /// zero.
    pub fn with_drive(
        p: &Params,
        drive: Drive,
        inputs: [f64; 2],
    ) -> Result<Simulation, SimulationError> {
        check_inputs(drive, inputs)?;
        let mut p = p.clone();
        match drive {
            Drive::Prescribed => {
                p.operating_input_torque = inputs[0];
                p.operating_input_speed = inputs[1];
            }
            Drive::Torques => p.operating_input_torque = inputs[0],
            Drive::ShaftSpeeds => p.operating_input_speed = inputs[0],
        }
        let mut model = DynamicModel::new(&p)?;
        if drive != Drive::Prescribed && !model.has_rigid_mode() {
            return Err(SimulationError::Input(format!(
                "sun.torsional_stiffness = {} N.m/rad and carrier.torsional_stiffness = {} N.m/rad: the free rotation of the ports needs both 0 (the shafts are the ports)",
                p.sun_torsional_stiffness, p.carrier_torsional_stiffness
            )));
        }
        let n = model.dofs();
        let rate = model.relative_rate(p.operating_input_speed);
        let torque = p.operating_input_torque;
        if p.bearing_model == BearingModel::Linearised {
            // The linearised run then starts from its own equilibrium.
            model.linearise_bearings(rate, torque)?;
        }
        let kin0 = Kinematics {
            angle: 0.0,
            rate,
            acceleration: 0.0,
        };
        let alpha = if drive == Drive::Torques {
            // θ'' of the set at rest in its equilibrium position: the
            // springs take no part in it.
            let zero = vec![0.0; n];
            let mut acc = vec![0.0; n];
            let torques = EndTorques {
                sun: torque,
                load: inputs[1],
            };
            model.accelerations_free(&kin0, torques, &zero, &zero, &mut acc, None)
        } else {
            0.0
        };
        let mut q0 =
            model.quasi_static_equilibrium(rate, alpha, torque, Stiffness::Instantaneous)?;
        model.remove_rigid(&mut q0);
        let scale = q0.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-9);
        // Absolute tolerances on the scale of the static deflection, and of
        // the velocity of such a displacement at the mesh frequency.
        let teeth = f64::from(model.system.geometry.sun.teeth);
        let mesh_rate = (rate.abs() * teeth).max(1.0);
        let mut atol = vec![p.simulation_tolerance * scale; n];
        atol.extend(vec![p.simulation_tolerance * scale * mesh_rate; n]);
        let mut y = q0.clone();
        y.extend(vec![0.0; n]);
        let shafts = Shafts::new(&p);
        if drive != Drive::Prescribed {
            // The angle to a millionth of a mesh cycle per unit tolerance,
            // the rate on its own scale.
            y.extend([0.0, rate]);
            atol.extend([
                p.simulation_tolerance * 2.0 * PI / teeth,
                p.simulation_tolerance * rate.abs().max(1.0),
            ]);
        }
        if drive == Drive::ShaftSpeeds {
            // Twists carrying the start torque: i T on the output shaft.
            let twist = [
                torque / shafts.stiffness[0],
                model.ratio() * torque / shafts.stiffness[1],
            ];
            let r_s = model.system.radius[2];
            for t in twist {
                y.push(t);
                atol.push(p.simulation_tolerance * t.abs().max(scale / r_s));
            }
        }
        assert_eq!(y.len(), 2 * n + drive.extra_states());
        // A step never spans more than a tenth of a mesh cycle: at the start
        // speed, or, with a free rotation, at the top of the speed range.
        let top = if drive == Drive::Prescribed {
            rate.abs()
        } else {
            model.relative_rate(speed_range().1)
        };
        let h_max = if top != 0.0 {
            0.1 * 2.0 * PI / (top * teeth)
        } else {
            1e-4
        };
        let solver = Dopri5::new(0.0, y, p.simulation_tolerance, atol, h_max);
        let mut notes = start_notes(&model, &q0, rate, torque);
        notes.extend(ignored_crack(&p));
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
            dy: vec![0.0; 2 * n + drive.extra_states()],
            state: vec![0.0; 2 * n + drive.extra_states()],
            values: Vec::new(),
            notes,
            segment: Segment {
                t0: 0.0,
                angle0: 0.0,
                start: inputs,
                t1: 0.0,
                end: inputs,
            },
            drive,
            shafts,
            alpha,
            crossed: None,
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

    pub fn drive(&self) -> Drive {
        self.drive
    }

    /// Writes the evolving state: integrator, input segment and the free
    /// rotation's event bookkeeping. The model itself is rebuilt from the
    /// parameters it was made from.
    pub fn save(&self, e: &mut Encoder) {
        self.solver.save(e);
        let s = &self.segment;
        for x in [
            s.t0, s.angle0, s.start[0], s.start[1], s.t1, s.end[0], s.end[1],
        ] {
            e.f64(x);
        }
        e.f64(self.alpha);
        e.bool(self.crossed.is_some());
        let crossed = self.crossed.unwrap_or(Event {
            cycles: 0.0,
            direction: 0.0,
        });
        e.f64(crossed.cycles);
        e.f64(crossed.direction);
    }

    /// Restores a state written by [`Simulation::save`] into a simulation
    /// built from the same parameters, drive and start inputs.
    pub fn load(&mut self, d: &mut Decoder<'_>) -> Result<(), DecodeError> {
        self.solver.load(d)?;
        let mut x = [0.0; 8];
        for v in x.iter_mut() {
            *v = d.f64()?;
            if !v.is_finite() {
                return Err(DecodeError("non-finite input segment".into()));
            }
        }
        let [t0, angle0, s0, s1, t1, e0, e1, alpha] = x;
        check_inputs(self.drive, [s0, s1])
            .and(check_inputs(self.drive, [e0, e1]))
            .map_err(|e| DecodeError(e.to_string()))?;
        let crossed = d.bool()?;
        let (cycles, direction) = (d.f64()?, d.f64()?);
        if !(cycles.is_finite() && [-1.0, 0.0, 1.0].contains(&direction)) {
            return Err(DecodeError("invalid mesh event".into()));
        }
        self.segment = Segment {
            t0,
            angle0,
            start: [s0, s1],
            t1,
            end: [e0, e1],
        };
        self.alpha = alpha;
        self.crossed = crossed.then_some(Event { cycles, direction });
        Ok(())
    }

    /// The outputs at the current time, from the integrator's state itself.
    pub fn current_outputs(&mut self) -> Vec<f64> {
        self.state.copy_from_slice(&self.solver.y);
        self.fill_outputs(self.solver.t);
        self.values.clone()
    }

    /// Evaluates the outputs of the state in `self.state` at time `t` into
    /// `self.values` (and the derivative into `self.dy`).
    fn fill_outputs(&mut self, t: f64) -> Point {
        let n = self.model.dofs();
        let rhs = Rhs {
            model: &self.model,
            drive: self.drive,
            shafts: self.shafts,
            segment: self.segment,
            sides: Sides::default(),
        };
        let point = rhs.eval(t, &self.state, &mut self.dy, Some(&mut self.probe));
        evaluate_outputs(
            &OutputInputs {
                model: &self.model,
                kin: point.kin,
                q: &self.state[..n],
                v: &self.state[n..2 * n],
                a: &self.dy[n..2 * n],
                probe: &self.probe,
                input_torque: point.input_torque,
                sensor: self.sensor,
            },
            &mut self.values,
        );
        point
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

    /// [`Simulation::advance_inputs`] with the speed prescribed: the speed
    /// ramps to `input_speed` [rad/s] and the torque to `input_torque` [N·m].
    pub fn advance(
        &mut self,
        t_end: f64,
        input_speed: f64,
        input_torque: f64,
        sample_times: &[f64],
        budget: Option<u64>,
        sample: impl FnMut(&Sample<'_>),
    ) -> Result<(), SimulationError> {
        if self.drive != Drive::Prescribed {
            return Err(SimulationError::Input(format!(
                "advance(speed, torque) prescribes the speed; this simulation's drive is {:?}: use advance_inputs",
                self.drive
            )));
        }
        self.advance_inputs(
            t_end,
            [input_torque, input_speed],
            sample_times,
            budget,
            sample,
        )
    }

    /// Integrates to `t_end` with the drive's two inputs ([`Drive`]) ramping
    /// to `inputs`; calls `sample` at each time of `sample_times`
    /// (ascending, within the advance) through the dense output.
    ///
    /// With a `budget` of right-hand-side evaluations, the advance stops at
    /// the end of the solver step that uses it up, with
    /// [`SimulationError::Budget`]: the state is then a consistent one at
    /// that time, and the samples up to it have been delivered. The budget
    /// bounds the work of one call whatever the speed, tolerance and span.
    pub fn advance_inputs(
        &mut self,
        t_end: f64,
        inputs: [f64; 2],
        sample_times: &[f64],
        budget: Option<u64>,
        mut sample: impl FnMut(&Sample<'_>),
    ) -> Result<(), SimulationError> {
        check_inputs(self.drive, inputs)?;
        let t0 = self.solver.t;
        if t_end - t0 <= 1e-14 * t0.abs().max(1.0) {
            // Below the resolution of the time itself: nothing moves.
            self.solver.t = t_end.max(t0);
            for &ts in sample_times {
                self.state.copy_from_slice(&self.solver.y);
                self.emit_current(ts, &mut sample);
            }
            return Ok(());
        }
        // Held inputs, the last advance's as well, and the solver at its end:
        // the right-hand side is the one the last step ended with, so its
        // first-same-as-last stage stays valid across the communication point.
        let held = self.segment.start == self.segment.end
            && self.segment.end == inputs
            && self.segment.t1 == t0;
        let angle0 = self.path(t0).at(t0).angle;
        self.segment = Segment {
            t0,
            angle0,
            start: self.segment.inputs(t0),
            t1: t_end,
            end: inputs,
        };
        if !held {
            self.solver.invalidate();
        }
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
            let t = self.solver.t;
            let (stop, event) = match self.next_event(t) {
                Some((te, event)) if te < t_end => (te, event),
                _ => (t_end, None),
            };
            let free = self.drive != Drive::Prescribed;
            let sides = Sides {
                ahead: event.filter(|_| free),
                crossed: self.crossed.filter(|_| free),
            };
            let rhs = Rhs {
                model: &self.model,
                drive: self.drive,
                shafts: self.shafts,
                segment: self.segment,
                sides,
            };
            let mut alpha = self.alpha;
            let mut f = |t: f64, y: &[f64], dy: &mut [f64]| {
                alpha = rhs.eval(t, y, dy, None).kin.acceleration;
            };
            self.solver.step(&mut f, stop, event.is_some())?;
            self.alpha = alpha;
            if free && event.is_some() && self.solver.t == stop {
                self.crossed = event;
            }
            self.check_divergence()?;
            let (_, t1) = self.solver.last_step;
            while next_sample < sample_times.len() && sample_times[next_sample] <= t1 {
                self.emit(sample_times[next_sample], &mut sample);
                next_sample += 1;
            }
        }
        Ok(())
    }

    /// The angle ahead of `t` as a quadratic: over the whole segment with
    /// the speed prescribed; predicted from the state with a free rotation
    /// (a turn closer than a nanosecond taken as done: the rate is then
    /// nothing and the angle moves the way θ'' points).
    fn path(&self, t: f64) -> AnglePath {
        if self.drive == Drive::Prescribed {
            return self.segment.path(&self.model);
        }
        let n = self.model.dofs();
        let (angle, rate) = (self.solver.y[2 * n], self.solver.y[2 * n + 1]);
        let alpha = self.alpha;
        let turning = alpha != 0.0 && (-rate / alpha) > 0.0 && (-rate / alpha) <= 1e-9;
        AnglePath {
            t0: t,
            angle0: angle,
            rate0: if turning { 0.0 } else { rate },
            alpha,
            t1: self.segment.t1.max(t),
        }
    }

    fn check_divergence(&self) -> Result<(), SimulationError> {
        let n = self.model.dofs();
        let y = &self.solver.y;
        let worst = y[..n].iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let torque = self.torque_scale();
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
        if self.drive != Drive::Prescribed {
            let speed = self.model.sun_speed(y[2 * n + 1], &y[n..2 * n]);
            let (lo, hi) = speed_range();
            if !(lo..=hi).contains(&speed) {
                return Err(IntegrationError::Diverged {
                    time: self.solver.t,
                    what: format!(
                        "the set's speed left the model's range: {} (the torques at the shaft ends do not hold it)",
                        out_of_range("input_speed", speed, "rad/s", lo, hi)
                    ),
                }
                .into());
            }
        }
        Ok(())
    }

    /// The torque the set transmits now, referred to the sun [N·m]: the
    /// input torque, the load's referred through the ratio, or the shafts'.
    fn torque_scale(&self) -> f64 {
        let s = &self.segment;
        let i = self.model.ratio();
        match self.drive {
            Drive::Prescribed => s.start[0].abs().max(s.end[0].abs()),
            Drive::Torques => [s.start[0], s.end[0]]
                .into_iter()
                .chain([s.start[1] / i, s.end[1] / i])
                .fold(0.0, |m, x| m.max(x.abs())),
            Drive::ShaftSpeeds => {
                let n = self.model.dofs();
                let twist = &self.solver.y[2 * n + 2..];
                (self.shafts.stiffness[0] * twist[0])
                    .abs()
                    .max((self.shafts.stiffness[1] * twist[1] / i).abs())
            }
        }
    }

    /// The next instant after `t` to stop at: a mesh event (with the event),
    /// or the instant the sun's relative rotation turns round (no event: no
    /// jump, but the events ahead change direction). With a free rotation
    /// the event just crossed is not taken again in the same direction
    /// (the predicted stop lands on it only to the prediction's accuracy).
    fn next_event(&self, t: f64) -> Option<(f64, Option<Event>)> {
        let path = self.path(t);
        let until = path.monotone_until(t);
        let direction = path.direction(t);
        let turn = (until < path.t1).then_some((until, None));
        if direction == 0.0 || self.events.is_empty() {
            return turn;
        }
        let cycles = self.model.mesh_position(path.at(t).angle);
        let base = cycles.floor();
        // Strictly ahead, with a margin against landing on the same event twice.
        let margin = 1e-9;
        let crossed = self
            .crossed
            .filter(|e| e.direction == direction && self.drive != Drive::Prescribed);
        let candidates = (-1..=1)
            .flat_map(|k| self.events.iter().map(move |&e| base + k as f64 + e))
            .filter(|&x| crossed.is_none_or(|c| (x - c.cycles).abs() > Event::WINDOW));
        let next = if direction > 0.0 {
            candidates
                .filter(|&x| x > cycles + margin)
                .fold(f64::INFINITY, f64::min)
        } else {
            candidates
                .filter(|&x| x < cycles - margin)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let angle = next / self.model.mesh_position(1.0);
        match path.time_of_angle(t, until, angle) {
            Some(te) => Some((
                te,
                Some(Event {
                    cycles: next,
                    direction,
                }),
            )),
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
        let point = self.fill_outputs(t);
        sample(&Sample {
            time: t,
            kinematics: point.kin,
            input_torque: point.input_torque,
            q: &self.state[..n],
            v: &self.state[n..2 * n],
            a: &self.dy[n..2 * n],
            outputs: &self.values,
        });
    }
}

/// The drive's inputs must be finite, and speeds within the model's range.
fn check_inputs(drive: Drive, inputs: [f64; 2]) -> Result<(), SimulationError> {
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

/// The input speed's range [rad/s]: `operating.input_speed`'s, the speeds
/// the model is meant for.
fn speed_range() -> (f64, f64) {
    let spec = &PARAMETERS[Params::index_of("operating.input_speed").expect("a parameter row")];
    (spec.min, spec.max)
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

/// The sample rate [Hz] at which a recording of `p` resolves every mode:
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
