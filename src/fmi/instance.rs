//! One FMU instance: the FMI 2.0 co-simulation state machine over the
//! simulation driver, with values read and written through the variable
//! table. Every refused call logs its cause and returns an error status.

use super::model_description::guid;
use super::variables::{
    choice_codes, variables, Role, Source, VarType, Variable, Variant, CHARACTERISTIC, RIGID_SET,
};
use crate::dynamics::run::{DecodeError, Decoder, Encoder, Run, SimulationError};
use crate::gear::overload_message;
use crate::params::{Kind, Params, Value, PARAMETERS};

mod derivatives;
pub use derivatives::MAX_OUTPUT_DERIVATIVE_ORDER;

/// fmi2Status.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// The states of the FMI 2.0 co-simulation state machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    Initialization,
    StepComplete,
    /// The last doStep returned Discard.
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl Phase {
    fn bit(self) -> u8 {
        1 << (self as u8)
    }
}

/// Sets of phases in which a function may be called.
pub mod mask {
    use super::Phase::*;
    const fn m(p: &[super::Phase]) -> u8 {
        let mut bits = 0;
        let mut i = 0;
        while i < p.len() {
            bits |= 1 << (p[i] as u8);
            i += 1;
        }
        bits
    }
    pub const SETUP: u8 = m(&[Instantiated]);
    pub const ENTER_INIT: u8 = m(&[Instantiated]);
    pub const EXIT_INIT: u8 = m(&[Initialization]);
    pub const SET_FIXED: u8 = m(&[Instantiated, Initialization]);
    pub const SET_TUNABLE: u8 = m(&[Instantiated, Initialization, StepComplete]);
    pub const GET: u8 = m(&[Initialization, StepComplete, StepFailed, Terminated]);
    pub const DO_STEP: u8 = m(&[StepComplete]);
    pub const INPUT_DERIVATIVES: u8 = m(&[Initialization, StepComplete]);
    pub const OUTPUT_DERIVATIVES: u8 = m(&[StepComplete, StepFailed, Terminated]);
    pub const DIRECTIONAL_DERIVATIVE: u8 = GET;
    pub const STATUS: u8 = m(&[StepComplete, StepFailed, Terminated]);
    pub const TERMINATE: u8 = m(&[StepComplete, StepFailed, Error]);
    /// Everything but fmi2Fatal (after which only fmi2FreeInstance remains).
    const NOT_FATAL: u8 = m(&[
        Instantiated,
        Initialization,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ]);
    pub const RESET: u8 = NOT_FATAL;
    pub const STATE: u8 = NOT_FATAL;
    pub const DEBUG: u8 = NOT_FATAL;
}

/// Where messages go: status, category, text.
pub type Logger = Box<dyn Fn(Status, &str, &str) + Send>;

/// The longest communication step one fmi2DoStep call advances \[s\]: the
/// model runs at about real time, so a longer call would block the master
/// for minutes (and its indicator samples would not fit in memory).
const MAX_STEP: f64 = 10.0;

/// The work one fmi2DoStep call may do, in evaluations of the equations of
/// motion (about 2 s on one core with the contacts evaluated ball by ball
/// and flank by flank; some 0.7 simulated seconds of the paper case). The cost of a simulated second grows with the speed and a tighter
/// tolerance, so only a work budget bounds how long a call blocks the
/// master; a step that needs more ends in fmi2Discard at the time reached.
const STEP_BUDGET: u64 = 1_000_000;

/// The part of an instance that an FMU state captures.
#[derive(Debug, Clone)]
pub struct Snapshot {
    phase: Phase,
    params: Params,
    inputs: [f64; 2],
    start_time: f64,
    stop_time: Option<f64>,
    tolerance: Option<f64>,
    /// The run, once built from the parameters and inputs.
    run: Option<Run>,
    last_successful_time: f64,
}

/// One FMU instance.
pub struct Instance {
    pub name: String,
    variant: Variant,
    vars: Vec<Variable>,
    logger: Logger,
    /// Enabled log categories, as in [`super::LOG_CATEGORIES`]; all when debug logging is on with none named.
    categories: [bool; 5],
    debug_logging: bool,
    /// Whether a communication step too long for the measurement chain has
    /// been reported (once per instance, and again after fmi2Reset).
    warned_long_step: bool,
    /// Whether the load was beyond the set's ISO 6336 rating at the last
    /// step (its warning is given when it gets there).
    overloaded: bool,
    /// First time derivatives of the inputs for the next communication step
    /// (fmi2SetRealInputDerivatives), if the master gave any: that step then
    /// extrapolates u + u' (t - t_k) instead of ramping from the previous
    /// value. Not part of the FMU state: a master gives them before each step.
    input_rates: Option<[f64; 2]>,
    s: Snapshot,
}

/// Magic and version of the serialised FMU state.
const STATE_MAGIC: &[u8; 8] = b"PGBXSTAT";
const STATE_VERSION: u64 = 4;

impl Instance {
    /// A new instance of the FMU `variant` (a planet count alone: the
    /// original ports), or the reason it cannot be made.
    pub fn new(
        name: &str,
        guid_given: &str,
        variant: impl Into<Variant>,
        logger: Logger,
    ) -> Result<Instance, String> {
        let variant = variant.into();
        let planets = variant.planets;
        if name.is_empty() {
            return Err("fmi2Instantiate: instanceName is empty".into());
        }
        let expected = guid(variant);
        if guid_given != expected {
            return Err(format!(
                "fmi2Instantiate: GUID {guid_given} does not match this binary's {expected} (a model description from another build or planet count?)"
            ));
        }
        let params = Params {
            planet_count: planets as u32,
            ..Params::default()
        };
        let vars = variables(variant);
        let start = |k: usize| match vars.iter().find(|v| v.source == Source::Input(k)) {
            Some(Variable {
                start: Some(Value::Real(x)),
                ..
            }) => *x,
            _ => unreachable!("both inputs are Real variables with a start"),
        };
        let inputs = [start(0), start(1)];
        Ok(Instance {
            name: name.to_string(),
            variant,
            vars,
            logger,
            categories: [true, true, true, true, false],
            debug_logging: false,
            warned_long_step: false,
            overloaded: false,
            input_rates: None,
            s: Snapshot {
                phase: Phase::Instantiated,
                inputs,
                params,
                start_time: 0.0,
                stop_time: None,
                tolerance: None,
                run: None,
                last_successful_time: 0.0,
            },
        })
    }

    pub fn phase(&self) -> Phase {
        self.s.phase
    }

    /// Logs through the master's logger if the message's category is enabled.
    pub fn log(&self, status: Status, message: &str) {
        let (category, k) = match status {
            Status::Ok => ("logAll", 4),
            Status::Warning => ("logStatusWarning", 0),
            Status::Discard => ("logStatusDiscard", 1),
            Status::Error => ("logStatusError", 2),
            Status::Fatal => ("logStatusFatal", 3),
        };
        if self.categories[k] || (k == 4 && self.debug_logging) {
            (self.logger)(status, category, message);
        }
    }

    /// Refuses with Error and a message, or goes on.
    fn error(&self, message: String) -> Status {
        self.log(Status::Error, &message);
        Status::Error
    }

    /// Checks the state mask of a function.
    pub fn allowed(&self, function: &str, mask: u8) -> Result<(), Status> {
        if mask & self.s.phase.bit() != 0 {
            Ok(())
        } else {
            Err(self.error(format!(
                "{function}: not allowed in state {:?}",
                self.s.phase
            )))
        }
    }

    /// Marks the instance as failed after a refused call that the standard
    /// treats as an error of the master.
    pub fn enter_error(&mut self) {
        if self.s.phase != Phase::Fatal {
            self.s.phase = Phase::Error;
        }
    }

    pub fn enter_fatal(&mut self) {
        self.s.phase = Phase::Fatal;
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        self.debug_logging = on;
        if categories.is_empty() {
            self.categories = [on, on, on, on, on];
            // Errors are always worth reporting.
            self.categories[2] = true;
            self.categories[3] = true;
            return Status::Ok;
        }
        for c in categories {
            match super::LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(k) => self.categories[k] = on,
                None => {
                    return self.error(format!("fmi2SetDebugLogging: unknown log category `{c}`"))
                }
            }
        }
        Status::Ok
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        if !start.is_finite() {
            return self.error(format!(
                "fmi2SetupExperiment: startTime = {start} is not finite"
            ));
        }
        if let Some(tol) = tolerance {
            let spec = &PARAMETERS[Params::index_of("simulation.tolerance").expect("row")];
            if !(tol.is_finite() && tol >= spec.min && tol <= spec.max) {
                return self.error(format!(
                    "fmi2SetupExperiment: tolerance = {tol} is out of range: allowed {} to {}",
                    spec.min, spec.max
                ));
            }
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return self.error(format!("fmi2SetupExperiment: stopTime = {stop} must be finite and not below startTime = {start}"));
            }
        }
        self.s.tolerance = tolerance;
        self.s.start_time = start;
        self.s.stop_time = stop;
        Status::Ok
    }

    pub fn enter_initialization(&mut self) -> Status {
        self.s.phase = Phase::Initialization;
        Status::Ok
    }

    pub fn exit_initialization(&mut self) -> Status {
        match self.ensure_built() {
            Ok(()) => {
                self.s.phase = Phase::StepComplete;
                self.s.last_successful_time = self.s.start_time;
                Status::Ok
            }
            Err(msg) => {
                let st = self.error(format!("fmi2ExitInitializationMode: {msg}"));
                self.s.phase = Phase::Error;
                st
            }
        }
    }

    /// Builds the simulation at the parameters and inputs, if not yet built.
    fn ensure_built(&mut self) -> Result<(), String> {
        if self.s.run.is_some() {
            return Ok(());
        }
        let (_, note) = effective_tolerance(self.s.tolerance, self.s.params.simulation_tolerance);
        if let Some((status, note)) = note {
            self.log(status, &note);
        }
        let run = self.start(&self.s.params, self.s.inputs)?;
        for w in run.notes() {
            self.log(Status::Warning, w);
        }
        self.s.run = Some(run);
        Ok(())
    }

    /// The run these parameters and inputs start, at the master's tolerance.
    fn start(&self, params: &Params, inputs: [f64; 2]) -> Result<Run, String> {
        let mut p = params.clone();
        p.simulation_tolerance = effective_tolerance(self.s.tolerance, p.simulation_tolerance).0;
        Run::start(&p, self.variant.ports.drive(), inputs).map_err(|e| e.to_string())
    }

    pub fn terminate(&mut self) -> Status {
        self.s.phase = Phase::Terminated;
        Status::Ok
    }

    /// Back to the instantiated state with every start value.
    pub fn reset(&mut self) -> Status {
        let fresh = Instance::new(
            &self.name,
            &guid(self.variant),
            self.variant,
            Box::new(|_, _, _| {}),
        )
        .expect("a fresh instance of the same model");
        self.s = fresh.s;
        self.warned_long_step = false;
        self.overloaded = false;
        self.input_rates = None;
        Status::Ok
    }

    fn variable(&self, function: &str, vr: u32, want: VarType) -> Result<&Variable, Status> {
        let v = self.vars.get(vr as usize).ok_or_else(|| {
            self.error(format!(
                "{function}: unknown value reference {vr} (this FMU has 0 to {})",
                self.vars.len() - 1
            ))
        })?;
        if v.var_type != want {
            return Err(self.error(format!(
                "{function}: value reference {vr} (`{}`) is of type {:?}, not {want:?}",
                v.name, v.var_type
            )));
        }
        Ok(v)
    }

    /// Values of Real variables.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        if self.s.phase == Phase::Initialization {
            if let Err(msg) = self.ensure_built() {
                return self.error(format!("fmi2GetReal: {msg}"));
            }
        }
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let v = match self.variable("fmi2GetReal", *vr, VarType::Real) {
                Ok(v) => v.clone(),
                Err(st) => return st,
            };
            let x = self.real_value(&v);
            if !x.is_finite() {
                return self.error(format!("fmi2GetReal: `{}` is not finite ({x})", v.name));
            }
            *slot = x;
        }
        Status::Ok
    }

    fn real_value(&self, v: &Variable) -> f64 {
        self.real_value_in(v, self.s.run.as_ref())
    }

    /// A Real variable's value with `run` as the simulation.
    fn real_value_in(&self, v: &Variable, run: Option<&Run>) -> f64 {
        let derived = run.map(Run::derived);
        match v.source {
            Source::Parameter(i) => match self.s.params.get(i) {
                Some(Value::Real(x)) => x,
                _ => f64::NAN,
            },
            Source::Input(k) => self.s.inputs[k],
            Source::Output(k) => run.and_then(|r| r.outputs().get(k).copied()).unwrap_or(0.0),
            Source::ModalFrequency(k) => {
                derived.and_then(|d| d.modal.get(k).copied()).unwrap_or(0.0)
            }
            Source::Characteristic(k) => {
                derived.map_or(0.0, |d| (CHARACTERISTIC[k].value)(&d.characteristic))
            }
            Source::RigidSet(k) => derived.map_or(0.0, RIGID_SET[k].0.value),
            Source::SampleRate => derived.map_or(0.0, |d| d.sample_rate),
        }
    }

    /// Values of Integer variables (counts, indices and choice codes).
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        for (vr, slot) in vrs.iter().zip(out.iter_mut()) {
            let v = match self.variable("fmi2GetInteger", *vr, VarType::Integer) {
                Ok(v) => v,
                Err(st) => return st,
            };
            let Source::Parameter(i) = v.source else {
                return self.error(format!("fmi2GetInteger: `{}` is not an integer", v.name));
            };
            *slot = match self.s.params.get(i) {
                Some(Value::Integer(n)) => n as i32,
                Some(Value::Choice(k)) => k as i32 + 1,
                _ => {
                    return self.error(format!("fmi2GetInteger: `{}` has no integer value", v.name))
                }
            };
        }
        Status::Ok
    }

    /// Sets Real variables (parameters and inputs), checking states and ranges.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        for (vr, &x) in vrs.iter().zip(values) {
            let v = match self.variable("fmi2SetReal", *vr, VarType::Real) {
                Ok(v) => v.clone(),
                Err(st) => return st,
            };
            if let Err(st) = self.settable("fmi2SetReal", &v) {
                return st;
            }
            if !x.is_finite() {
                return self.error(format!("fmi2SetReal: `{}` = {x} is not finite", v.name));
            }
            let result = match v.source {
                Source::Parameter(i) => self
                    .s
                    .params
                    .set(i, Value::Real(x))
                    .map_err(|e| e.to_string()),
                Source::Input(k) => self.set_input(k, x, &v),
                _ => Err(format!("`{}` cannot be set", v.name)),
            };
            if let Err(msg) = result {
                return self.error(format!("fmi2SetReal: {msg}"));
            }
            self.after_parameter_change(&v);
        }
        Status::Ok
    }

    fn set_input(&mut self, k: usize, x: f64, v: &Variable) -> Result<(), String> {
        input_in_range(v, x)?;
        self.s.inputs[k] = x;
        Ok(())
    }

    /// fmi2SetRealInputDerivatives: the first derivatives of inputs, used by
    /// the next fmi2DoStep; higher orders are not used (the extrapolation is
    /// linear), which a fmi2Warning says.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Status {
        const NAME: &str = "fmi2SetRealInputDerivatives";
        let mut rates = self.input_rates.unwrap_or([0.0; 2]);
        let mut status = Status::Ok;
        for ((vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let v = match self.variable(NAME, *vr, VarType::Real) {
                Ok(v) => v.clone(),
                Err(st) => return st,
            };
            let Source::Input(k) = v.source else {
                return self.error(format!("{NAME}: `{}` is not an input", v.name));
            };
            if order < 1 {
                return self.error(format!(
                    "{NAME}: order = {order} for `{}`: allowed 1 and above",
                    v.name
                ));
            }
            if !x.is_finite() {
                return self.error(format!(
                    "{NAME}: the derivative of `{}` = {x} is not finite",
                    v.name
                ));
            }
            if order == 1 {
                rates[k] = x;
            } else {
                self.log(
                    Status::Warning,
                    &format!("{NAME}: the order-{order} derivative of `{}` is not used: the inputs are extrapolated linearly", v.name),
                );
                status = Status::Warning;
            }
        }
        self.input_rates = Some(rates);
        status
    }

    /// A parameter changed: rebuild what depends on it.
    fn after_parameter_change(&mut self, v: &Variable) {
        match (v.role, self.s.phase) {
            (Role::Input, _) => {
                if self.s.phase == Phase::Initialization {
                    self.s.run = None;
                }
            }
            (Role::TunableParameter, Phase::StepComplete) => {
                let p = &self.s.params;
                if let Some(run) = self.s.run.as_mut() {
                    run.set_sensor(p.sensor_angle, p.sensor_window);
                }
            }
            _ => self.s.run = None,
        }
    }

    fn settable(&self, function: &str, v: &Variable) -> Result<(), Status> {
        let mask = match v.role {
            Role::FixedParameter => mask::SET_FIXED,
            Role::TunableParameter | Role::Input => mask::SET_TUNABLE,
            Role::CalculatedParameter | Role::Output => {
                let kind = if v.role == Role::Output {
                    "an output"
                } else {
                    "a calculated parameter"
                };
                return Err(self.error(format!(
                    "{function}: `{}` is {kind} and cannot be set",
                    v.name
                )));
            }
        };
        if mask & self.s.phase.bit() == 0 {
            return Err(self.error(format!(
                "{function}: `{}` ({:?}) cannot be set in state {:?}",
                v.name, v.role, self.s.phase
            )));
        }
        Ok(())
    }

    /// Sets Integer parameters (counts, indices and choice codes).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        for (vr, &n) in vrs.iter().zip(values) {
            let v = match self.variable("fmi2SetInteger", *vr, VarType::Integer) {
                Ok(v) => v.clone(),
                Err(st) => return st,
            };
            if let Err(st) = self.settable("fmi2SetInteger", &v) {
                return st;
            }
            let Source::Parameter(i) = v.source else {
                return self.error(format!("fmi2SetInteger: `{}` cannot be set", v.name));
            };
            let value = match PARAMETERS[i].kind {
                Kind::Choice(options) => {
                    if n < 1 || n as usize > options.len() {
                        return self.error(format!(
                            "fmi2SetInteger: `{}` = {n} is not a code: allowed 1 to {} ({})",
                            v.name,
                            options.len(),
                            choice_codes(options)
                        ));
                    }
                    Value::Choice(n as usize - 1)
                }
                _ => Value::Integer(i64::from(n)),
            };
            if let (Some(lo), Some(hi)) = (v.min, v.max) {
                if matches!(value, Value::Integer(_)) && !(lo..=hi).contains(&f64::from(n)) {
                    return self.error(format!(
                        "fmi2SetInteger: `{}` = {n} is out of range: allowed {lo} to {hi}",
                        v.name
                    ));
                }
            }
            if let Err(e) = self.s.params.set(i, value) {
                return self.error(format!("fmi2SetInteger: {e}"));
            }
            self.after_parameter_change(&v);
        }
        Status::Ok
    }

    /// Advances one communication step.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        let now = self.s.last_successful_time;
        if !(t.is_finite() && (t - now).abs() <= 1e-9 * now.abs().max(1.0)) {
            return self.error(format!(
                "fmi2DoStep: currentCommunicationPoint = {t} does not match the FMU's time {now}"
            ));
        }
        if !(h.is_finite() && h > 0.0) {
            return self.error(format!(
                "fmi2DoStep: communicationStepSize = {h} must be positive and finite"
            ));
        }
        if h > MAX_STEP {
            return self.error(format!(
                "fmi2DoStep: communicationStepSize = {h} s is above the {MAX_STEP} s this FMU advances in one call; use smaller communication steps"
            ));
        }
        if let Some(stop) = self.s.stop_time {
            if now + h > stop + 1e-9 * stop.abs().max(1.0) {
                return self.error(format!(
                    "fmi2DoStep: step to {} goes beyond stopTime = {stop}",
                    now + h
                ));
            }
        }
        let start = self.s.start_time;
        // With input derivatives given: from the inputs set now, extrapolated
        // with them; else ramping from the last step's inputs to them.
        let rates = self.input_rates.take();
        let inputs = self.s.inputs;
        let end = rates.map_or(inputs, |r| [0, 1].map(|k| inputs[k] + r[k] * h));
        if let Some(msg) = self.outside_input_ranges(end, h) {
            return self.error(msg);
        }
        let Some(run) = self.s.run.as_mut() else {
            return self.error(
                "fmi2DoStep: no simulation has been built (the FMU left initialisation without one)"
                    .into(),
            );
        };
        if rates.is_some() {
            run.hold_inputs_at(inputs);
        }
        match run.advance(now + h - start, end, Some(STEP_BUDGET)) {
            Ok(()) => {
                self.s.last_successful_time = now + h;
                let rating = self.check_rating(now + h);
                let step = self.check_protected_step(h);
                rating.max(step)
            }
            Err(SimulationError::Budget { reached, budget }) => {
                self.s.last_successful_time = start + reached;
                self.s.phase = Phase::StepFailed;
                self.log(
                    Status::Discard,
                    &format!(
                        "fmi2DoStep: the step from t = {now} s over {h} s needs more than the {budget} evaluations of the equations of motion one call may do; it stopped at t = {} s (fmi2LastSuccessfulTime, outputs at that time): restore a state saved before the step and use shorter communication steps",
                        start + reached
                    ),
                );
                Status::Discard
            }
            Err(e) => {
                self.log(
                    Status::Discard,
                    &format!("fmi2DoStep: step from t = {now} s over {h} s failed: {e}"),
                );
                self.s.phase = Phase::StepFailed;
                Status::Discard
            }
        }
    }

    /// fmi2Warning when the load goes beyond the set's ISO 6336 rating at
    /// time `t` (once each time it does, not at every step it stays there).
    fn check_rating(&mut self, t: f64) -> Status {
        let message = self
            .s
            .run
            .as_ref()
            .and_then(|r| overload_message(&r.rating()));
        let was = std::mem::replace(&mut self.overloaded, message.is_some());
        match message {
            Some(m) if !was => {
                self.log(Status::Warning, &format!("fmi2DoStep: at t = {t} s {m}"));
                Status::Warning
            }
            _ => Status::Ok,
        }
    }

    /// The message for inputs extrapolated over a step of `h` to `end` beyond
    /// their ranges, if they are.
    fn outside_input_ranges(&self, end: [f64; 2], h: f64) -> Option<String> {
        self.vars.iter().find_map(|v| match v.source {
            Source::Input(k) => input_in_range(v, end[k]).err().map(|range| {
                format!(
                    "fmi2DoStep: `{}` = {} extrapolated with its derivative over the {h} s step: {range}",
                    v.name, self.s.inputs[k]
                )
            }),
            _ => None,
        })
    }

    /// fmi2Warning, once, for a communication step longer than the
    /// measurement chain protects: its samples fold content into the band.
    fn check_protected_step(&mut self, h: f64) -> Status {
        if self.warned_long_step {
            return Status::Ok;
        }
        let longest = self.s.run.as_ref().and_then(Run::longest_protected_step);
        let Some(longest) = longest.filter(|&l| h > l * (1.0 + 1e-9)) else {
            return Status::Ok;
        };
        self.warned_long_step = true;
        let p = &self.s.params;
        let (vibration, ports) = (p.measurement_cutoff, p.ports_cutoff);
        self.log(
            Status::Warning,
            &format!(
                "fmi2DoStep: communicationStepSize = {h} s is longer than the {longest:.4e} s \
                 the anti-alias filters protect (measurement.cutoff = {vibration} Hz, \
                 ports.cutoff = {ports} Hz): samples this far apart fold content from above \
                 the band into it attenuated less than a hundredfold; for this step set each \
                 cut-off that is not 0 to at most {:.1} Hz{}",
                vibration.max(ports) * longest / h,
                self.variant
                    .ports
                    .loop_cutoff_per_step()
                    .map_or(String::new(), |c| format!(
                    "; a loop closed over the ports wants ports.cutoff = {:.1} Hz (docs/fmu.md, \
                     Coupling at long steps)",
                    c / h
                ))
            ),
        );
        Status::Warning
    }

    pub fn last_successful_time(&self) -> f64 {
        self.s.last_successful_time
    }

    pub fn terminated(&self) -> bool {
        self.s.phase == Phase::Terminated
    }

    /// A copy of the evolving state (fmi2GetFMUstate).
    pub fn snapshot(&self) -> Snapshot {
        self.s.clone()
    }

    /// Restores a copy (fmi2SetFMUstate).
    pub fn restore(&mut self, s: &Snapshot) {
        self.s = s.clone();
    }

    /// The versioned byte form of a snapshot (fmi2SerializeFMUstate).
    pub fn serialize(&self, s: &Snapshot) -> Vec<u8> {
        let mut e = Encoder::default();
        e.u64(s.phase as u64);
        for (i, _) in PARAMETERS.iter().enumerate() {
            put_value(&mut e, s.params.get(i).expect("row"));
        }
        e.f64s(&s.inputs);
        e.f64(s.start_time);
        put_option(&mut e, s.stop_time);
        put_option(&mut e, s.tolerance);
        e.f64(s.last_successful_time);
        e.bool(s.run.is_some());
        if let Some(run) = &s.run {
            run.save(&mut e);
        }
        let payload = e.bytes;
        let mut out = Vec::with_capacity(payload.len() + 64);
        out.extend_from_slice(STATE_MAGIC);
        out.extend_from_slice(&STATE_VERSION.to_le_bytes());
        let g = guid(self.variant);
        out.extend_from_slice(&(g.len() as u64).to_le_bytes());
        out.extend_from_slice(g.as_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&checksum(&payload).to_le_bytes());
        out.extend_from_slice(&payload);
        out
    }

    /// Reads a serialised state, checking magic, version, GUID, length and checksum.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot, String> {
        let mut d = Decoder::new(bytes);
        let magic = take(&mut d, 8)?;
        if magic != STATE_MAGIC {
            return Err("not a PlanetaryGearbox FMU state (wrong magic bytes)".into());
        }
        let version = d.u64().map_err(|e| e.to_string())?;
        if version != STATE_VERSION {
            return Err(format!(
                "state format version {version}; this FMU reads version {STATE_VERSION}"
            ));
        }
        let glen = d.u64().map_err(|e| e.to_string())? as usize;
        if glen > 64 {
            return Err(format!("implausible GUID length {glen}"));
        }
        let g = take(&mut d, glen)?;
        let mine = guid(self.variant);
        if g != mine.as_bytes() {
            return Err(format!(
                "state of another FMU (GUID {}), this is {mine}",
                String::from_utf8_lossy(g)
            ));
        }
        let len = d.u64().map_err(|e| e.to_string())?;
        let sum = d.u64().map_err(|e| e.to_string())?;
        if len != d.bytes.len() as u64 {
            return Err(format!(
                "state length {len} bytes but {} present (truncated or padded)",
                d.bytes.len()
            ));
        }
        if checksum(d.bytes) != sum {
            return Err("state checksum mismatch (corrupted bytes)".into());
        }
        self.decode_payload(&mut d).map_err(|e| e.to_string())
    }

    fn decode_payload(&self, d: &mut Decoder<'_>) -> Result<Snapshot, DecodeError> {
        let phase = match d.u64()? {
            0 => Phase::Instantiated,
            1 => Phase::Initialization,
            2 => Phase::StepComplete,
            3 => Phase::StepFailed,
            4 => Phase::Terminated,
            5 => Phase::Error,
            k => return Err(DecodeError(format!("state machine phase {k}"))),
        };
        let mut params = Params::default();
        for i in 0..PARAMETERS.len() {
            let v = get_value(d)?;
            params.set(i, v).map_err(|e| DecodeError(e.to_string()))?;
        }
        if params.planet_count as usize != self.variant.planets {
            return Err(DecodeError("planet count differs".into()));
        }
        let inputs = d.f64s(2)?;
        let start_time = d.f64()?;
        let stop_time = get_option(d)?;
        let tolerance = get_option(d)?;
        let last_successful_time = d.f64()?;
        let times_finite = [start_time, last_successful_time]
            .iter()
            .chain(stop_time.iter())
            .chain(tolerance.iter())
            .all(|x| x.is_finite());
        if !times_finite || !inputs.iter().all(|x| x.is_finite()) {
            return Err(DecodeError("non-finite input, time or tolerance".into()));
        }
        self.check_input_ranges(&inputs)?;
        let mut s = Snapshot {
            phase,
            params,
            inputs: [inputs[0], inputs[1]],
            start_time,
            stop_time,
            tolerance,
            run: None,
            last_successful_time,
        };
        if d.bool()? {
            let drive = self.variant.ports.drive();
            let check = |inputs: &[f64]| self.check_input_ranges(inputs);
            s.run = Some(Run::load(&s.params, drive, d, check)?);
        } else if matches!(s.phase, Phase::StepComplete | Phase::StepFailed) {
            // Terminated may have none: an error before initialisation, then
            // fmi2Terminate (which the error state allows).
            return Err(DecodeError(format!(
                "a state in phase {:?} without its simulation",
                s.phase
            )));
        }
        d.finished()?;
        Ok(s)
    }

    /// Inputs within their variables' ranges.
    fn check_input_ranges(&self, inputs: &[f64]) -> Result<(), DecodeError> {
        for (k, &x) in inputs.iter().enumerate() {
            let v = self
                .vars
                .iter()
                .find(|v| v.source == Source::Input(k))
                .expect("both inputs are variables");
            if !(v.min.unwrap_or(f64::MIN)..=v.max.unwrap_or(f64::MAX)).contains(&x) {
                return Err(DecodeError(format!("{} = {x} is out of range", v.name)));
            }
        }
        Ok(())
    }

    /// The variable table (for the C layer's size checks).
    pub fn variable_count(&self) -> usize {
        self.vars.len()
    }
}

fn take<'a>(d: &mut Decoder<'a>, n: usize) -> Result<&'a [u8], String> {
    if d.bytes.len() < n {
        return Err(format!(
            "truncated state: {n} bytes needed, {} left",
            d.bytes.len()
        ));
    }
    let (head, tail) = d.bytes.split_at(n);
    d.bytes = tail;
    Ok(head)
}

fn checksum(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    })
}

fn put_value(e: &mut Encoder, v: Value) {
    match v {
        Value::Real(x) => {
            e.u64(0);
            e.f64(x);
        }
        Value::Integer(i) => {
            e.u64(1);
            e.u64(i as u64);
        }
        Value::Choice(k) => {
            e.u64(2);
            e.u64(k as u64);
        }
    }
}

fn get_value(d: &mut Decoder<'_>) -> Result<Value, DecodeError> {
    Ok(match d.u64()? {
        0 => Value::Real(d.f64()?),
        1 => Value::Integer(d.u64()? as i64),
        2 => Value::Choice(d.u64()? as usize),
        k => return Err(DecodeError(format!("value tag {k}"))),
    })
}

fn put_option(e: &mut Encoder, x: Option<f64>) {
    e.bool(x.is_some());
    e.f64(x.unwrap_or(0.0));
}

fn get_option(d: &mut Decoder<'_>) -> Result<Option<f64>, DecodeError> {
    let some = d.bool()?;
    let x = d.f64()?;
    Ok(some.then_some(x))
}

/// The integrator's relative tolerance from the master's
/// `fmi2SetupExperiment` tolerance and the parameter `simulation.tolerance`:
/// the tighter of the two, so that a master's ordinary default (OMSimulator
/// always passes 1e-4) can never make the FMU less accurate than the
/// parameter asks; a tighter master tolerance is honoured. Whenever the two
/// differ the message says which one is used: a warning when the master's is
/// ignored, information when it tightens the parameter.
fn effective_tolerance(master: Option<f64>, parameter: f64) -> (f64, Option<(Status, String)>) {
    match master {
        Some(m) if m > parameter => (
            parameter,
            Some((
                Status::Warning,
                format!(
                    "fmi2SetupExperiment: the master's tolerance {m:e} is looser than \
                     simulation.tolerance = {parameter:e}; the tighter one, {parameter:e}, is used"
                ),
            )),
        ),
        Some(m) if m < parameter => (
            m,
            Some((
                Status::Ok,
                format!(
                    "fmi2SetupExperiment: the master's tolerance {m:e} is tighter than \
                     simulation.tolerance = {parameter:e} and is used"
                ),
            )),
        ),
        _ => (parameter, None),
    }
}

/// `Ok` if `x` lies in the input `v`'s range, else the message naming it.
fn input_in_range(v: &Variable, x: f64) -> Result<(), String> {
    let (lo, hi) = (v.min.unwrap_or(f64::MIN), v.max.unwrap_or(f64::MAX));
    if (lo..=hi).contains(&x) {
        Ok(())
    } else {
        Err(crate::params::out_of_range(&v.name, x, v.unit, lo, hi))
    }
}
