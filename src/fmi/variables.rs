//! The FMU's one variable table: every value reference, its type, causality,
//! unit and start value. The model description is generated from it and the
//! C interface reads and writes through it, so the two cannot drift apart.

use crate::dynamics::output_specs;
use crate::params::{Kind, Params, Value, PARAMETERS};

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
    /// 0: input torque, 1: input speed.
    Input(usize),
    /// Index into [`output_specs`], then the running indicators after them.
    Output(usize),
    /// Natural frequency k (from 0), ascending.
    ModalFrequency(usize),
    /// Characteristic frequency k of [`CHARACTERISTIC`].
    Characteristic(usize),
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

/// The input variables: name, unit, display unit, description.
pub const INPUTS: [(&str, &str, Option<&str>, &str); 2] = [
    (
        "input_torque",
        "N.m",
        None,
        "torque on the sun (input shaft)",
    ),
    (
        "input_speed",
        "rad/s",
        Some("rpm"),
        "speed of the sun (input shaft); the ring is fixed",
    ),
];

/// Running condition indicators of the sensor signal, over the last whole
/// carrier revolution (0 until one has completed).
pub const INDICATORS: [(&str, &str, &str); 4] = [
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

/// Characteristic frequencies at the initial input speed.
pub const CHARACTERISTIC: [(&str, &str); 5] = [
    ("frequency.mesh", "mesh frequency z_s z_r/(z_s + z_r) f_s"),
    ("frequency.carrier", "carrier rotation frequency"),
    (
        "frequency.sun_fault",
        "sun fault frequency N (f_s - f_c): a sun tooth meeting the planets",
    ),
    ("frequency.planet_pass", "planet-pass frequency N f_c"),
    (
        "frequency.planet_bearing",
        "planet bearing ball-pass frequency over its loaded inner ring",
    ),
];

/// Parameters the FMU does not expose: the operating point is the inputs'.
const NOT_EXPOSED: [&str; 2] = ["operating.input_speed", "operating.input_torque"];

/// Parameters that only affect outputs, so they may change between steps.
const TUNABLE: [&str; 2] = ["sensor.angle", "sensor.window"];

/// The variable table of the FMU for `planets` planets.
pub fn variables(planets: usize) -> Vec<Variable> {
    let mut vars = Vec::new();
    let defaults = Params::default();
    for (i, spec) in PARAMETERS.iter().enumerate() {
        if NOT_EXPOSED.contains(&spec.name) || planet_row_beyond(spec.name, planets) {
            continue;
        }
        let (var_type, min, max, description) = match spec.kind {
            Kind::Real => (
                VarType::Real,
                Some(spec.min),
                Some(spec.max),
                spec.description.to_string(),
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
    for (k, (name, unit, display, description)) in INPUTS.iter().enumerate() {
        let start = if k == 0 {
            defaults.operating_input_torque
        } else {
            defaults.operating_input_speed
        };
        let idx = Params::index_of(NOT_EXPOSED[1 - k]).expect("operating row");
        vars.push(Variable {
            name: name.to_string(),
            value_reference: 0,
            var_type: VarType::Real,
            role: Role::Input,
            unit,
            display_unit: *display,
            description: description.to_string(),
            start: Some(Value::Real(start)),
            min: Some(PARAMETERS[idx].min),
            max: Some(PARAMETERS[idx].max),
            source: Source::Input(k),
        });
    }
    let outputs = output_specs(planets);
    let count = outputs.len();
    for (k, o) in outputs.into_iter().enumerate() {
        vars.push(output(o.name, o.unit, o.description, k));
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
            format!("natural frequency {} at rest, ascending", k + 1),
            Source::ModalFrequency(k),
        ));
    }
    for (k, (name, description)) in CHARACTERISTIC.iter().enumerate() {
        vars.push(calculated(
            name.to_string(),
            format!("{description}, at the initial input speed"),
            Source::Characteristic(k),
        ));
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

fn calculated(name: String, description: String, source: Source) -> Variable {
    Variable {
        name,
        value_reference: 0,
        var_type: VarType::Real,
        role: Role::CalculatedParameter,
        unit: "Hz",
        display_unit: None,
        description,
        start: None,
        min: None,
        max: None,
        source,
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
