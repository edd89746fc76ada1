//! The simulation driver: static start, inputs ramped over each advance
//! (see [`super::mesh_events`]), stepping onto the mesh events, sampling
//! through the dense output.

use std::f64::consts::PI;

use super::drive::{check_inputs, speed_range, Drive, Shafts};
use super::error::SimulationError;
use super::integrator::{Dopri5, IntegrationError, Sampling};
use super::kinematics::{EndTorques, Inputs, Kinematics, Stiffness};
use super::measurement::Chain;
use super::mesh_events::{AnglePath, Event, Segment, Sides};
use super::model::DynamicModel;
use super::outputs::{evaluate_outputs, output_specs, OutputInputs, RatingSlots};
use super::probe::Probe;
use super::start::{compliance_per_torque, ignored_crack, start_notes};
use crate::params::{out_of_range, BearingModel, Params};

/// Everything one evaluation of the right-hand side reads besides the state.
#[derive(Clone, Copy)]
struct Rhs<'a> {
    model: &'a DynamicModel,
    drive: Drive,
    shafts: Shafts,
    segment: Segment,
    sides: Sides,
    chain: Option<&'a Chain>,
    sensor: (f64, f64),
}

/// What an evaluation found besides the derivative: the kinematics (the
/// angle state itself, and θ'') and the torque on the sun.
struct Point {
    kin: Kinematics,
    input_torque: f64,
}

impl Rhs<'_> {
    /// [`Rhs::eval`], and with a measurement chain its filter states' rates:
    /// the outputs at (t, y), computed into `values` with the forces in
    /// `probe`, feed the filters.
    fn eval_measured(
        &self,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
        probe: &mut Probe,
        values: &mut Vec<f64>,
    ) -> Point {
        let Some(chain) = self.chain else {
            return self.eval(t, y, dy, None);
        };
        let point = self.eval(t, y, dy, Some(probe));
        self.outputs(&point, y, dy, probe, values);
        chain.derivative(values, y, dy);
        point
    }

    /// The outputs at the evaluated point into `values` (raw: before the
    /// measurement chain).
    fn outputs(&self, point: &Point, y: &[f64], dy: &[f64], probe: &Probe, values: &mut Vec<f64>) {
        let n = self.model.dofs();
        evaluate_outputs(
            &OutputInputs {
                model: self.model,
                kin: point.kin,
                q: &y[..n],
                v: &y[n..2 * n],
                a: &dy[n..2 * n],
                probe,
                input_torque: point.input_torque,
                sensor: self.sensor,
            },
            values,
        );
    }

    /// dy = f(t, y) for the state y = \[q, q', (θ, θ', (twist_in, twist_out))\].
    fn eval(&self, t: f64, y: &[f64], dy: &mut [f64], mut probe: Option<&mut Probe>) -> Point {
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
        let (sun, load, shafts) = match self.drive {
            Drive::ShaftSpeeds => {
                let twist = [y[2 * n + 2], y[2 * n + 3]];
                let twist_rate = [
                    inputs[0] - model.sun_speed(rate, v),
                    model.carrier_speed(rate, v) - inputs[1],
                ];
                dy[2 * n + 2..2 * n + 4].copy_from_slice(&twist_rate);
                let shafts = self.shafts.probe(inputs, twist, twist_rate);
                (shafts.torque[0], shafts.torque[1], Some(shafts))
            }
            _ => (inputs[0], inputs[1], None),
        };
        let torques = EndTorques { sun, load };
        let acc = &mut dy[n..2 * n];
        let alpha = model.accelerations_free(&sided, torques, q, v, acc, probe.as_deref_mut());
        if let Some(pr) = probe {
            pr.shafts = shafts;
        }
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

/// The step of [`Simulation::output_rates`]'s difference \[s\]: short
/// against the fastest mode (a microsecond), long against rounding (the
/// state's relative change over it is some 1e-7).
pub const RATE_STEP: f64 = 1e-9;

/// A running simulation: model, integrator state and current inputs.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub model: DynamicModel,
    pub solver: Dopri5,
    pub(super) drive: Drive,
    pub(super) shafts: Shafts,
    pub(super) segment: Segment,
    /// Free rotation: θ'' at the current state (from the last evaluation),
    /// for predicting the next event.
    pub(super) alpha: f64,
    /// Free rotation: the last mesh event crossed.
    pub(super) crossed: Option<Event>,
    /// Sun-mesh positions within a cycle where the stiffness jumps.
    pub(super) events: Vec<f64>,
    pub(super) sensor: (f64, f64),
    /// Largest displacement magnitude before the run counts as diverged \[m\].
    pub(super) divergence_limit: f64,
    /// Largest static displacement per N·m of input torque [m/(N·m)]: the
    /// limit grows with the torque actually applied.
    pub(super) compliance_per_torque: f64,
    pub(super) probe: Probe,
    pub(super) dy: Vec<f64>,
    pub(super) state: Vec<f64>,
    pub(super) values: Vec<f64>,
    /// What the start had to decide for itself (for the log).
    pub(super) notes: Vec<String>,
    /// The measurement chain, with `measurement.cutoff` set.
    chain: Option<Chain>,
    /// Where the rating reads its forces among the outputs.
    rating_slots: RatingSlots,
}

/// The displacement scale of each coordinate \[m\], on which its absolute
/// tolerance is set: its static deflection `q0`, or, where that is
/// smaller, how far a mesh's force moves the coordinate against its own
/// (mean) stiffness, F/K_ii, with F the mesh force of `torque` or, if
/// larger, the heaviest body's weight or the mesh force of 1 N·m (so that
/// a run at no load keeps a finite scale); `largest`, the largest static
/// deflection, where a coordinate has no stiffness of its own. One scale for all would control
/// the stiffly mounted ring, which moves nanometres where the planets move
/// micrometres, to a thousandth of its own motion's size: its lines with
/// relieved teeth were 6 % off at tolerance 1e-6 and the housing sensor's
/// 4 % at 1e-5 (docs/benchmarks.md, In-band accuracy).
fn coordinate_scales(model: &DynamicModel, q0: &[f64], torque: f64, largest: f64) -> Vec<f64> {
    let system = &model.system;
    let b = &system.bodies;
    let heaviest = [b.carrier.mass, b.ring.mass, b.sun.mass, b.planet.mass]
        .into_iter()
        .fold(0.0f64, f64::max);
    let g = &system.geometry;
    let force = g
        .mesh_force(torque.abs().max(1.0))
        .max(heaviest * model.params().operating_gravity);
    let k = system.stiffness_matrix();
    q0.iter()
        .enumerate()
        .map(|(i, x)| {
            let own = if k[(i, i)] > 0.0 {
                force / k[(i, i)]
            } else {
                largest
            };
            x.abs().max(own)
        })
        .collect()
}

/// The simulation's buffers for one evaluation: state, its derivative, the
/// probe and the outputs.
struct Scratch<'a> {
    state: &'a mut [f64],
    dy: &'a mut [f64],
    probe: &'a mut Probe,
    values: &'a mut Vec<f64>,
}

/// What [`Simulation::advance_reading`] reads between whole samples: the
/// output `output` at each of `times` \[s\].
pub(super) struct Reading<'a> {
    pub(super) times: &'a [f64],
    pub(super) output: usize,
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
        let kinematics = Kinematics {
            angle: 0.0,
            rate,
            acceleration: alpha,
        };
        let mut q0 =
            model.quasi_static_equilibrium(kinematics, torque, Stiffness::Instantaneous)?;
        model.remove_rigid(&mut q0);
        let scale = q0.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-9);
        // Absolute tolerances on each coordinate's own scale of
        // displacement, and of the velocity of such a displacement at the
        // mesh frequency.
        let teeth = f64::from(model.system.geometry.sun.teeth);
        let mesh_rate = (rate.abs() * teeth).max(1.0);
        let scales = coordinate_scales(&model, &q0, torque, scale);
        let mut atol: Vec<f64> = scales.iter().map(|s| p.simulation_tolerance * s).collect();
        atol.extend(
            scales
                .iter()
                .map(|s| p.simulation_tolerance * s * mesh_rate),
        );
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
        let mechanical = y.len();
        let specs = output_specs(model.system.planets.len());
        let chain = Chain::new(&p, &specs, mechanical);
        if let Some(chain) = &chain {
            // Filter states under their own error control, on the scales of
            // the static deflection, its velocity and acceleration at the mesh
            // frequency, and the force of such a deflection of a mesh.
            let tol = p.simulation_tolerance;
            let force = model.system.mesh_stiffness[0] * scale;
            let turn = scale / model.system.radius[2];
            y.extend(vec![0.0; chain.states()]);
            atol.extend(chain.tolerances(&specs, |unit| {
                tol * match unit {
                    "m" => scale,
                    "m/s" => scale * mesh_rate,
                    "m/s2" => scale * mesh_rate * mesh_rate,
                    "N" => force,
                    _ => turn,
                }
            }));
        }
        let total = y.len();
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
        // The filter states are outside the error control: the step must
        // resolve them by itself.
        let h_max = chain.as_ref().map_or(h_max, |c| h_max.min(c.max_step()));
        let mut solver = Dopri5::new(0.0, y, p.simulation_tolerance, atol, h_max);
        solver.control_apart(mechanical);
        let mut notes = start_notes(&model, &q0, rate, torque);
        notes.extend(ignored_crack(&p));
        let mut sim = Simulation {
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
            dy: vec![0.0; total],
            state: vec![0.0; total],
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
            chain,
            rating_slots: RatingSlots::new(model.system.planets.len()),
            model,
            solver,
        };
        sim.start_chain();
        Ok(sim)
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

    /// The outputs at the current time, from the integrator's state itself.
    pub fn current_outputs(&mut self) -> Vec<f64> {
        self.state.copy_from_slice(&self.solver.y);
        self.fill_outputs(self.solver.t);
        self.values.clone()
    }

    /// Evaluates the outputs of the state in `self.state` at time `t` into
    /// `self.values` (and the derivative into `self.dy`).
    fn fill_outputs(&mut self, t: f64) -> Point {
        let point = self.raw_outputs(t);
        if let Some(chain) = &self.chain {
            chain.read(&self.state, &mut self.values);
        }
        self.rating_slots
            .refresh(&self.model.rating, &mut self.values);
        point
    }

    /// [`Simulation::fill_outputs`] before the measurement chain.
    fn raw_outputs(&mut self, t: f64) -> Point {
        let (rhs, w) = self.rhs();
        let point = rhs.eval(t, w.state, w.dy, Some(w.probe));
        rhs.outputs(&point, w.state, w.dy, w.probe, w.values);
        point
    }

    /// The equations of motion at the present inputs, the mesh events'
    /// sides taken from the angle itself, and the scratch to evaluate them in.
    fn rhs(&mut self) -> (Rhs<'_>, Scratch<'_>) {
        let rhs = Rhs {
            model: &self.model,
            drive: self.drive,
            shafts: self.shafts,
            segment: self.segment,
            sides: Sides::default(),
            chain: self.chain.as_ref(),
            sensor: self.sensor,
        };
        let scratch = Scratch {
            state: &mut self.state,
            dy: &mut self.dy,
            probe: &mut self.probe,
            values: &mut self.values,
        };
        (rhs, scratch)
    }

    /// Every filter of the measurement chain in the steady state of its
    /// output's value and rate in the current state.
    fn start_chain(&mut self) {
        let Some(chain) = self.chain.clone() else {
            return;
        };
        self.state.copy_from_slice(&self.solver.y);
        self.raw_outputs(self.solver.t);
        chain.start(&self.values, &mut self.solver.y);
        self.solver.invalidate();
    }

    /// Where the ISO 6336 rating stands among the outputs.
    pub(super) fn rating_range(&self) -> std::ops::Range<usize> {
        self.rating_slots.range()
    }

    /// Sets the sensor position and window (tunable: they only shape outputs).
    pub fn set_sensor(&mut self, angle: f64, window: f64) {
        self.sensor = (angle, window);
    }

    /// Carrier angle \[rad\] for a sun angle relative to the carrier.
    pub fn carrier_angle(&self, relative_sun_angle: f64) -> f64 {
        self.model
            .carrier(&Kinematics {
                angle: relative_sun_angle,
                rate: 0.0,
                acceleration: 0.0,
            })
            .0
    }

    /// Holds the drive's inputs at `inputs` from now on, so that the next
    /// [`Simulation::advance_inputs`] ramps from them rather than from where
    /// the last advance ended: a jump of the inputs at this instant, as a
    /// master that extrapolates them with their derivatives asks. With the
    /// speed prescribed the angle stays continuous and its rate jumps.
    pub fn hold_inputs_at(&mut self, inputs: [f64; 2]) {
        let t = self.solver.t;
        if self.segment.inputs(t) == inputs && self.segment.t1 == t {
            return;
        }
        self.segment = self.held_segment(t, inputs);
        // The last stage was evaluated with the inputs before the jump.
        self.solver.invalidate();
    }

    /// The inputs held at `inputs` from `t` on, the angle continuous.
    fn held_segment(&self, t: f64, inputs: [f64; 2]) -> Segment {
        Segment {
            t0: t,
            angle0: self.path(t).at(t).angle,
            start: inputs,
            t1: t,
            end: inputs,
        }
    }

    /// The outputs' first time derivatives at the current time, in the order
    /// of [`Simulation::current_outputs`], along the motion with the inputs
    /// held at their present values: the derivative from the right, which a
    /// master extrapolating the outputs over its next step wants.
    ///
    /// Every output is a function g(t, y) of the state, so its rate is the
    /// derivative of s ↦ g(t + s, y + s y′) at s = 0, taken here by the
    /// second-order one-sided difference over [`RATE_STEP`]: exact to
    /// rounding for the filtered outputs (linear in the filter states), and
    /// within (ω · 2 [`RATE_STEP`])²/3 for a raw output's content at ω. A
    /// piecewise-constant output (a contact state, a stiffness between tooth
    /// changes) has rate 0.
    pub fn output_rates(&mut self) -> Vec<f64> {
        let t = self.solver.t;
        let y = self.solver.y.clone();
        let segment = self.segment;
        self.segment = self.held_segment(t, segment.inputs(t));
        let (rhs, w) = self.rhs();
        rhs.eval_measured(t, &y, w.dy, w.probe, w.values);
        let rate = w.dy.to_vec();
        self.state.copy_from_slice(&y);
        self.fill_outputs(t);
        let g0 = self.values.clone();
        let s = (t + RATE_STEP) - t;
        let along = |sim: &mut Simulation, k: f64| {
            for ((x, y), r) in sim.state.iter_mut().zip(&y).zip(&rate) {
                *x = y + k * s * r;
            }
            sim.fill_outputs(t + k * s);
            sim.values.clone()
        };
        let (g1, g2) = (along(self, 1.0), along(self, 2.0));
        self.segment = segment;
        self.state.copy_from_slice(&y);
        self.fill_outputs(t);
        g0.iter()
            .zip(g1)
            .zip(g2)
            .map(|((a, b), c)| (4.0 * b - 3.0 * a - c) / (2.0 * s))
            .collect()
    }

    /// [`Simulation::advance_inputs`] with the speed prescribed: the speed
    /// ramps to `input_speed` \[rad/s\] and the torque to `input_torque` \[N·m\].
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
        let every = Sampling::EVERY_COMPONENT;
        self.advance_delivering(t_end, inputs, sample_times, every, budget, |sim, t| {
            sim.emit_current(t, &mut sample)
        })
    }

    /// [`Simulation::advance_inputs`] for a reader of one output between
    /// whole samples: at each of `reading.times` (before `t_end`) `read`
    /// gets the time, the sun's angle relative to the carrier \[rad\] and
    /// the value of output `reading.output`, and at `t_end` `sample` gets the
    /// whole sample. An output the measurement chain filters is read from its
    /// filter's state alone, with no evaluation of the equations of motion:
    /// what a running analysis of the housing sensor at the resolving rate
    /// costs (some six times the steps' rate of samples at 57 kHz would
    /// otherwise cost an evaluation each).
    pub(super) fn advance_reading(
        &mut self,
        t_end: f64,
        inputs: [f64; 2],
        reading: Reading<'_>,
        budget: Option<u64>,
        mut read: impl FnMut(f64, f64, f64),
        mut sample: impl FnMut(&Sample<'_>),
    ) -> Result<(), SimulationError> {
        let output = reading.output;
        let mut times: Vec<f64> = reading
            .times
            .iter()
            .copied()
            .filter(|&t| t < t_end)
            .collect();
        times.push(t_end);
        let components = self.states_read(output);
        self.advance_delivering(t_end, inputs, &times, components, budget, |sim, t| {
            if t < t_end {
                let (angle, value) = sim.read_current(t, output);
                read(t, angle, value);
            } else {
                sim.emit_current(t, &mut sample);
            }
        })
    }

    /// The states [`Simulation::read_current`] reads output `output` from: a
    /// filtered output's filter alone when the angle is prescribed (with a
    /// free rotation the angle is a state too), every state otherwise.
    fn states_read(&self, output: usize) -> std::ops::Range<usize> {
        self.chain
            .as_ref()
            .and_then(|chain| chain.states_of(output))
            .filter(|_| self.drive == Drive::Prescribed)
            .unwrap_or(Sampling::EVERY_COMPONENT)
    }

    /// The sun's angle relative to the carrier and output `output` of the
    /// state in `self.state` at time `t`: from the output's filter if it has
    /// one, else from the whole outputs.
    fn read_current(&mut self, t: f64, output: usize) -> (f64, f64) {
        let filtered = self
            .chain
            .as_ref()
            .and_then(|chain| chain.read_one(&self.state, output));
        match filtered {
            Some(value) => {
                let angle = if self.drive == Drive::Prescribed {
                    self.path(t).at(t).angle
                } else {
                    self.state[2 * self.model.dofs()]
                };
                (angle, value)
            }
            None => {
                let point = self.fill_outputs(t);
                (point.kin.angle, self.values[output])
            }
        }
    }

    /// The advance itself: `deliver` is called at each of `sample_times`
    /// with the state at that time in `self.state`, whole at `t_end`, before
    /// it the `components` (the others NaN).
    fn advance_delivering(
        &mut self,
        t_end: f64,
        inputs: [f64; 2],
        sample_times: &[f64],
        components: std::ops::Range<usize>,
        budget: Option<u64>,
        mut deliver: impl FnMut(&mut Simulation, f64),
    ) -> Result<(), SimulationError> {
        check_inputs(self.drive, inputs)?;
        let t0 = self.solver.t;
        if t_end - t0 <= 1e-14 * t0.abs().max(1.0) {
            // Below the resolution of the time itself: nothing moves.
            self.solver.t = t_end.max(t0);
            for &ts in sample_times {
                self.state.copy_from_slice(&self.solver.y);
                deliver(self, ts);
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
                chain: self.chain.as_ref(),
                sensor: self.sensor,
            };
            let (probe, values) = (&mut self.probe, &mut self.values);
            let mut alpha = self.alpha;
            let mut f = |t: f64, y: &[f64], dy: &mut [f64]| {
                alpha = rhs.eval_measured(t, y, dy, probe, values).kin.acceleration;
            };
            let sampling = Sampling {
                from: sample_times
                    .get(next_sample)
                    .copied()
                    .unwrap_or(f64::INFINITY),
                components: components.clone(),
            };
            self.solver.step(&mut f, stop, event.is_some(), &sampling)?;
            self.alpha = alpha;
            if free && event.is_some() && self.solver.t == stop {
                self.crossed = event;
            }
            self.check_divergence()?;
            let (_, t1) = self.solver.last_step;
            while next_sample < sample_times.len() && sample_times[next_sample] <= t1 {
                let ts = sample_times[next_sample];
                self.solver.interpolate(ts, &mut self.state);
                deliver(self, ts);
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

    /// The torque the set transmits now, referred to the sun \[N·m\]: the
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
