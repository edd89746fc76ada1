//! The FMU's one variable table: every value reference, its type, causality,
//! unit and start value. The model description is generated from it and the
//! C interface reads and writes through it, so the two cannot drift apart.
//!
//! One table per [`Variant`]: the planet count and the [`Ports`], which
//! decide what the two shaft ends take in and give out.

use crate::dynamics::run::{
    output_specs, speed_ratio, CharacteristicFrequencies, Derived, Drive, RUNNING_INDICATORS,
};
use crate::params::{Kind, Params, Value, PARAMETERS};

/// What the FMU's shaft ends take in and give out (docs/model.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Ports {
    /// The original FMU: input torque and input speed in (the speed is
    /// prescribed), output torque and output speed out.
    Prescribed,
    /// `PlanetaryGearbox_TorquePorts`: input torque and load torque in, input
    /// and output speed out; the rigid rotation is integrated.
    Torque,
    /// `PlanetaryGearbox_SpeedPorts`: input and output speed in (at the far
    /// ends of torsional shafts), input and output torque out.
    Speed,
}

impl Ports {
    /// The port filter's cut-off times the communication step that keeps a
    /// drivetrain loop closed over this variant's ports stable at long steps
    /// (docs/fmu.md, "Coupling at long steps"): a controller on the torque
    /// ports' speeds wants the filter 80 dB down at the step's Nyquist
    /// frequency (0.15), the master's inertias on the speed ports' torques
    /// little delay at their couplings' mode (0.25). `None` with the speed
    /// prescribed: no loop closes through the original FMU's ports.
    pub fn loop_cutoff_per_step(self) -> Option<f64> {
        match self {
            Ports::Prescribed => None,
            Ports::Torque => Some(0.15),
            Ports::Speed => Some(0.25),
        }
    }

    /// The name fmu_build's `--ports` and the resources use.
    pub const NAMES: [(Ports, &'static str); 3] = [
        (Ports::Prescribed, "prescribed"),
        (Ports::Torque, "torque"),
        (Ports::Speed, "speed"),
    ];

    pub fn name(self) -> &'static str {
        Ports::NAMES
            .iter()
            .find(|(p, _)| *p == self)
            .expect("every ports is named")
            .1
    }

    pub fn from_name(name: &str) -> Option<Ports> {
        Ports::NAMES
            .iter()
            .find(|(_, n)| *n == name)
            .map(|(p, _)| *p)
    }

    /// The suffix of the FMU's file and model name: "", "_TorquePorts", "_SpeedPorts".
    pub fn suffix(self) -> &'static str {
        match self {
            Ports::Prescribed => "",
            Ports::Torque => "_TorquePorts",
            Ports::Speed => "_SpeedPorts",
        }
    }

    /// The simulation's drive; its two inputs are the FMU's, in order.
    pub fn drive(self) -> Drive {
        match self {
            Ports::Prescribed => Drive::Prescribed,
            Ports::Torque => Drive::Torques,
            Ports::Speed => Drive::ShaftSpeeds,
        }
    }

    /// The two inputs: name, unit, description (the drive's order).
    fn inputs(self) -> [(&'static str, &'static str, &'static str); 2] {
        const INPUT_TORQUE: (&str, &str, &str) =
            ("input_torque", "N.m", "torque on the sun (input shaft)");
        match self {
            Ports::Prescribed => [
                INPUT_TORQUE,
                (
                    "input_speed",
                    "rad/s",
                    "speed of the sun (input shaft); the ring is fixed",
                ),
            ],
            Ports::Torque => [
                INPUT_TORQUE,
                (
                    "load_torque",
                    "N.m",
                    "torque the load applies to the carrier (output shaft), positive against positive rotation",
                ),
            ],
            Ports::Speed => [
                (
                    "input_speed",
                    "rad/s",
                    "speed of the input shaft's far end (the motor's); the shaft turns the sun",
                ),
                (
                    "output_speed",
                    "rad/s",
                    "speed of the output shaft's far end (the load's); the carrier turns the shaft",
                ),
            ],
        }
    }

    /// Outputs of the output table the ports do not give out: the inputs,
    /// and with torque ports `output_torque` (it is the load torque).
    fn hidden_outputs(self) -> &'static [&'static str] {
        match self {
            Ports::Prescribed => &["input_torque", "input_speed"],
            Ports::Torque => &["input_torque", "output_torque"],
            Ports::Speed => &["input_speed", "output_speed"],
        }
    }

    /// Parameters the FMU does not expose: those an input sets, and with a
    /// free rotation the sun's and carrier's torsional supports (the shafts
    /// are the ports) and the shafts' compliance where there is none.
    fn hidden_parameters(self) -> &'static [&'static str] {
        const COMPLIANCE: [&str; 4] = [
            "input_shaft.stiffness",
            "input_shaft.damping",
            "output_shaft.stiffness",
            "output_shaft.damping",
        ];
        const PRESCRIBED: [&str; 8] = [
            "operating.input_speed",
            "operating.input_torque",
            "input_shaft.inertia",
            "output_shaft.inertia",
            COMPLIANCE[0],
            COMPLIANCE[1],
            COMPLIANCE[2],
            COMPLIANCE[3],
        ];
        const TORQUE: [&str; 7] = [
            "operating.input_torque",
            "sun.torsional_stiffness",
            "carrier.torsional_stiffness",
            COMPLIANCE[0],
            COMPLIANCE[1],
            COMPLIANCE[2],
            COMPLIANCE[3],
        ];
        const SPEED: [&str; 3] = [
            "operating.input_speed",
            "sun.torsional_stiffness",
            "carrier.torsional_stiffness",
        ];
        match self {
            Ports::Prescribed => &PRESCRIBED,
            Ports::Torque => &TORQUE,
            Ports::Speed => &SPEED,
        }
    }

    /// What an operating-point parameter means where the ports leave it a
    /// parameter: the start of the integrated rotation.
    fn parameter_description(self, name: &str) -> Option<&'static str> {
        match (self, name) {
            (Ports::Torque, "operating.input_speed") => Some(
                "Sun (input) speed at the start, either sign or 0; the rotation is then integrated from the torques",
            ),
            (Ports::Speed, "operating.input_torque") => Some(
                "Torque the shafts carry at the start (their initial twist; the carrier's is ratio times it)",
            ),
            _ => None,
        }
    }
}

/// One FMU: the planet count and the ports. A planet count alone is the
/// original ports' FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Variant {
    pub planets: usize,
    pub ports: Ports,
}

impl From<usize> for Variant {
    fn from(planets: usize) -> Variant {
        Variant {
            planets,
            ports: Ports::Prescribed,
        }
    }
}

/// FMI base type of a variable.
///
/// Choice parameters are Integer codes 1, 2, ... for option indices 0, 1,
/// ..., listed in their description, not FMI Enumerations: libcosim ignores
/// Enumeration variables ("will be ignored"), so a cracked gearbox could not
/// be configured there, while every master sets Integers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
}

/// Causality and variability, the combinations this FMU uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Fixed parameter: set before initialisation only.
    FixedParameter,
    /// Tunable parameter: also between steps.
    TunableParameter,
    /// Derived from parameters at initialisation.
    CalculatedParameter,
    /// Continuous input, set between steps.
    Input,
    /// Continuous output.
    Output,
}

/// What a variable reads or writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// Row of [`PARAMETERS`].
    Parameter(usize),
    /// Input k of the ports ([`Ports::drive`]'s order).
    Input(usize),
    /// Index into [`output_specs`], then the running indicators after them.
    Output(usize),
    /// Natural frequency k (from 0), ascending.
    ModalFrequency(usize),
    /// Characteristic frequency k of [`CHARACTERISTIC`].
    Characteristic(usize),
    /// Rigid-set quantity k of [`RIGID_SET`].
    RigidSet(usize),
    /// [`SAMPLE_RATE`].
    SampleRate,
}

/// One scalar variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub var_type: VarType,
    pub role: Role,
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    pub description: String,
    /// Start value for parameters and inputs.
    pub start: Option<Value>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub source: Source,
}

/// Running condition indicators of the sensor signal, over the last whole
/// carrier revolution (0 until one has completed).
pub const INDICATORS: [(&str, &str, &str); RUNNING_INDICATORS] = [
    (
        "indicator.rms",
        "m/s2",
        "RMS of sensor.acceleration over the last carrier revolution",
    ),
    (
        "indicator.peak",
        "m/s2",
        "peak |sensor.acceleration| over the last carrier revolution",
    ),
    (
        "indicator.crest_factor",
        "1",
        "crest factor of sensor.acceleration over the last carrier revolution",
    ),
    (
        "indicator.kurtosis",
        "1",
        "kurtosis of sensor.acceleration over the last carrier revolution (3 for Gaussian noise)",
    ),
];

/// A calculated parameter of the run: its name, description and where its
/// value comes from.
pub struct Calculated<T: 'static> {
    pub name: &'static str,
    pub description: &'static str,
    pub value: fn(&T) -> f64,
}

/// Characteristic frequencies at the initial input speed.
pub const CHARACTERISTIC: [Calculated<CharacteristicFrequencies>; 5] = [
    Calculated {
        name: "frequency.mesh",
        description: "mesh frequency z_s z_r/(z_s + z_r) f_s",
        value: |f| f.mesh,
    },
    Calculated {
        name: "frequency.carrier",
        description: "carrier rotation frequency",
        value: |f| f.carrier,
    },
    Calculated {
        name: "frequency.sun_fault",
        description: "sun fault frequency N (f_s - f_c): a sun tooth meeting the planets",
        value: |f| f.sun_fault,
    },
    Calculated {
        name: "frequency.planet_pass",
        description: "planet-pass frequency N f_c",
        value: |f| f.planet_pass,
    },
    Calculated {
        name: "frequency.planet_bearing",
        description: "planet bearing ball-pass frequency over its loaded inner ring",
        value: |f| f.planet_bearing,
    },
];

/// The sample rate that resolves every mode: name and description.
pub const SAMPLE_RATE: (&str, &str) = (
    "analysis.sample_rate",
    "sample rate resolving every mode (2.5 times the highest natural frequency, rounded up to a whole kHz): the running indicators sample sensor.acceleration at it, and communication steps of its inverse or shorter resolve the outputs in time (longer ones fold the top modes onto lower frequencies)",
);

/// Calculated parameters of the rigid set, with their units.
pub const RIGID_SET: [(Calculated<Derived>, &str); 2] = [
    (
        Calculated {
            name: "ratio",
            description: "speed ratio input/output speed = output/input torque of the rigid set, 1 + z_r/z_s (ring fixed)",
            value: |d| d.ratio,
        },
        "1",
    ),
    (
        Calculated {
            name: "inertia.input_equivalent",
            description: "inertia of the whole rigid set (gears, planets carried round, shaft inertias) referred to the input shaft: kinetic energy 1/2 J input_speed^2",
            value: |d| d.input_equivalent_inertia,
        },
        "kg.m2",
    ),
];

/// Parameters that only affect outputs, so they may change between steps.
const TUNABLE: [&str; 2] = ["sensor.angle", "sensor.window"];

/// The variable table of the FMU `variant` (a planet count alone: the
/// original ports).
pub fn variables(variant: impl Into<Variant>) -> Vec<Variable> {
    let Variant { planets, ports } = variant.into();
    let mut vars = Vec::new();
    let defaults = Params::default();
    for (i, spec) in PARAMETERS.iter().enumerate() {
        if ports.hidden_parameters().contains(&spec.name) || planet_row_beyond(spec.name, planets) {
            continue;
        }
        let (var_type, min, max, description) = match spec.kind {
            Kind::Real => (
                VarType::Real,
                Some(spec.min),
                Some(spec.max),
                ports
                    .parameter_description(spec.name)
                    .unwrap_or(spec.description)
                    .to_string(),
            ),
            Kind::Integer => (
                VarType::Integer,
                Some(spec.min),
                Some(spec.max),
                spec.description.to_string(),
            ),
            Kind::Choice(options) => (
                VarType::Integer,
                Some(1.0),
                Some(options.len() as f64),
                format!("{} (codes: {})", spec.description, choice_codes(options)),
            ),
        };
        let (start, min, max) = if spec.name == "planet.count" {
            // Each planet count is its own FMU.
            let n = planets as f64;
            (Value::Integer(planets as i64), Some(n), Some(n))
        } else {
            (defaults.get(i).expect("row of the table"), min, max)
        };
        vars.push(Variable {
            name: spec.name.to_string(),
            value_reference: 0,
            var_type,
            role: if TUNABLE.contains(&spec.name) {
                Role::TunableParameter
            } else {
                Role::FixedParameter
            },
            unit: spec.unit,
            display_unit: display_unit(spec.unit),
            description,
            start: Some(start),
            min,
            max,
            source: Source::Parameter(i),
        });
    }
    for (k, (name, unit, description)) in ports.inputs().into_iter().enumerate() {
        let (start, min, max) = input_start_and_range(name);
        vars.push(Variable {
            name: name.to_string(),
            value_reference: 0,
            var_type: VarType::Real,
            role: Role::Input,
            unit,
            display_unit: display_unit(unit),
            description: description.to_string(),
            start: Some(Value::Real(start)),
            min: Some(min),
            max: Some(max),
            source: Source::Input(k),
        });
    }
    let outputs = output_specs(planets);
    let count = outputs.len();
    for (k, o) in outputs.into_iter().enumerate() {
        if !ports.hidden_outputs().contains(&o.name.as_str()) {
            vars.push(output(o.name, o.unit, o.description, k));
        }
    }
    for (k, (name, unit, description)) in INDICATORS.iter().enumerate() {
        vars.push(output(
            name.to_string(),
            unit,
            description.to_string(),
            count + k,
        ));
    }
    for k in 0..3 * (planets + 3) {
        vars.push(calculated(
            format!("modal.frequency[{}]", k + 1),
            "Hz",
            format!("natural frequency {} at rest, ascending", k + 1),
            Source::ModalFrequency(k),
        ));
    }
    for (k, c) in CHARACTERISTIC.iter().enumerate() {
        vars.push(calculated(
            c.name.to_string(),
            "Hz",
            format!("{}, at the initial input speed", c.description),
            Source::Characteristic(k),
        ));
    }
    vars.push(calculated(
        SAMPLE_RATE.0.to_string(),
        "Hz",
        SAMPLE_RATE.1.to_string(),
        Source::SampleRate,
    ));
    if ports != Ports::Prescribed {
        for (k, (c, unit)) in RIGID_SET.iter().enumerate() {
            vars.push(calculated(
                c.name.to_string(),
                unit,
                c.description.to_string(),
                Source::RigidSet(k),
            ));
        }
    }
    for (vr, v) in vars.iter_mut().enumerate() {
        v.value_reference = vr as u32;
    }
    vars
}

fn output(name: String, unit: &'static str, description: String, k: usize) -> Variable {
    Variable {
        name,
        value_reference: 0,
        var_type: VarType::Real,
        role: Role::Output,
        unit,
        display_unit: display_unit(unit),
        description,
        start: None,
        min: None,
        max: None,
        source: Source::Output(k),
    }
}

fn calculated(name: String, unit: &'static str, description: String, source: Source) -> Variable {
    Variable {
        name,
        value_reference: 0,
        var_type: VarType::Real,
        role: Role::CalculatedParameter,
        unit,
        display_unit: None,
        description,
        start: None,
        min: None,
        max: None,
        source,
    }
}

/// An input's start value and range, from the operating point's rows of the
/// parameter table: a torque the input torque's, a load torque the input
/// torque's times the largest ratio the teeth ranges allow (and the default
/// set's ratio times its start, the steady load); a speed the input speed's,
/// the output speed starting at the default set's carrier speed.
fn input_start_and_range(name: &str) -> (f64, f64, f64) {
    let row = |n: &str| &PARAMETERS[Params::index_of(n).expect("an operating row")];
    let (torque, speed) = (row("operating.input_torque"), row("operating.input_speed"));
    let d = Params::default();
    let ratio = speed_ratio(d.sun_teeth, d.ring_teeth);
    match name {
        "input_torque" => (d.operating_input_torque, torque.min, torque.max),
        "load_torque" => {
            let (zs, zr) = (row("sun.teeth"), row("ring.teeth"));
            let most = speed_ratio(zs.min as u32, zr.max as u32);
            (
                ratio * d.operating_input_torque,
                most * torque.min,
                most * torque.max,
            )
        }
        "input_speed" => (d.operating_input_speed, speed.min, speed.max),
        "output_speed" => (d.operating_input_speed / ratio, speed.min, speed.max),
        _ => unreachable!("the ports' inputs are these four"),
    }
}

/// `planet[n].angle` rows for planets this FMU does not have.
fn planet_row_beyond(name: &str, planets: usize) -> bool {
    name.strip_prefix("planet[")
        .and_then(|rest| rest.split(']').next())
        .and_then(|n| n.parse::<usize>().ok())
        .is_some_and(|n| n > planets)
}

/// Display units people expect for a unit.
fn display_unit(unit: &str) -> Option<&'static str> {
    match unit {
        "rad" => Some("deg"),
        "rad/s" => Some("rpm"),
        "m/s" => Some("mm/s"),
        _ => None,
    }
}

/// "1 none, 2 sun, ...": the Integer code of each option of a choice.
pub(super) fn choice_codes(options: &[&str]) -> String {
    options
        .iter()
        .enumerate()
        .map(|(k, o)| format!("{} {o}", k + 1))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_are_dense_and_names_unique() {
        let vars = variables(3);
        for (i, v) in vars.iter().enumerate() {
            assert_eq!(v.value_reference as usize, i);
            assert_eq!(
                vars.iter().filter(|w| w.name == v.name).count(),
                1,
                "{}",
                v.name
            );
        }
        assert_eq!(
            vars.iter()
                .filter(|v| matches!(v.source, Source::ModalFrequency(_)))
                .count(),
            18
        );
        assert!(vars.iter().any(|v| v.name == "planet[3].angle"));
        assert!(!vars.iter().any(|v| v.name == "planet[4].angle"));
    }
}
