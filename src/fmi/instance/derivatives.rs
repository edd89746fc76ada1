//! The derivatives FMI 2.0 asks of a co-simulation slave: the outputs' time
//! derivatives at a communication point (`maxOutputDerivativeOrder` 1) and
//! the partial derivatives of the unknowns with respect to the knowns
//! (`providesDirectionalDerivative`).

use super::{Instance, Phase, Role, Source, Status, VarType, Variable};
use crate::params::Value;

/// The highest output derivative order offered (`maxOutputDerivativeOrder`).
pub const MAX_OUTPUT_DERIVATIVE_ORDER: i32 = 1;

/// The knowns' relative step in the start's central differences: the square
/// root of the start's own resolution (its equilibrium converges to some
/// 1e-12), so rounding and curvature weigh alike.
const KNOWN_STEP: f64 = 1e-6;

impl Instance {
    /// fmi2GetRealOutputDerivatives: the first time derivatives of outputs
    /// at the time reached, with the inputs held from now on
    /// ([`crate::dynamics::Simulation::output_rates`]).
    pub fn get_real_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> Status {
        const NAME: &str = "fmi2GetRealOutputDerivatives";
        let mut outputs = Vec::with_capacity(vrs.len());
        for (vr, &order) in vrs.iter().zip(orders) {
            let v = match self.variable(NAME, *vr, VarType::Real) {
                Ok(v) => v,
                Err(st) => return st,
            };
            let Source::Output(k) = v.source else {
                return self.error(format!("{NAME}: `{}` is not an output", v.name));
            };
            if order != MAX_OUTPUT_DERIVATIVE_ORDER {
                return self.error(format!(
                    "{NAME}: order = {order} for `{}`: allowed {MAX_OUTPUT_DERIVATIVE_ORDER} (maxOutputDerivativeOrder)",
                    v.name
                ));
            }
            outputs.push(k);
        }
        let Some(run) = self.s.run.as_mut() else {
            return self.error(format!("{NAME}: the simulation has not been built"));
        };
        let rates = run.output_rates();
        for (slot, k) in out.iter_mut().zip(outputs) {
            *slot = rates[k];
        }
        Status::Ok
    }

    /// fmi2GetDirectionalDerivative: Σ_j ∂unknown_i/∂known_j · seed_j.
    ///
    /// In Initialization Mode the unknowns are the initial unknowns (the
    /// start's outputs and the calculated parameters) and the knowns the
    /// Real inputs and parameters; the start is built again with the knowns
    /// moved by ±δ·seed and differenced (one-sided where a known's range
    /// ends). From the first step on the unknowns are the outputs and the
    /// knowns the inputs and tunable parameters, and the derivatives are 0:
    /// the outputs at a communication point come from the step that ended
    /// there (`dependencies=""`), a value set there acts over the next step.
    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> Status {
        const NAME: &str = "fmi2GetDirectionalDerivative";
        let initializing = self.s.phase == Phase::Initialization;
        let mut u = Vec::with_capacity(unknowns.len());
        for vr in unknowns {
            match self.variable(NAME, *vr, VarType::Real) {
                Ok(v) if unknown_in(v, initializing) => u.push(v.clone()),
                Ok(v) => return self.error(not_unknown(NAME, v, initializing)),
                Err(st) => return st,
            }
        }
        let mut k = Vec::with_capacity(knowns.len());
        for (vr, &d) in knowns.iter().zip(seed) {
            match self.variable(NAME, *vr, VarType::Real) {
                Ok(v) if known_in(v, initializing) && d.is_finite() => k.push((v.clone(), d)),
                Ok(v) if known_in(v, initializing) => {
                    return self.error(format!(
                        "{NAME}: the seed for `{}` = {d} is not finite",
                        v.name
                    ))
                }
                Ok(v) => return self.error(not_known(NAME, v, initializing)),
                Err(st) => return st,
            }
        }
        out.iter_mut().for_each(|x| *x = 0.0);
        if !initializing || k.iter().all(|(_, d)| *d == 0.0) {
            return Status::Ok;
        }
        match self.start_derivative(&u, &k) {
            Ok(d) => {
                out.copy_from_slice(&d);
                Status::Ok
            }
            Err(msg) => self.error(format!("{NAME}: {msg}")),
        }
    }

    /// The initial unknowns' derivative along the knowns' seed, by central
    /// differences of the start (one-sided at a range's end).
    fn start_derivative(&self, u: &[Variable], k: &[(Variable, f64)]) -> Result<Vec<f64>, String> {
        let x0: Vec<f64> = k.iter().map(|(v, _)| self.real_value(v)).collect();
        let delta = KNOWN_STEP
            * k.iter()
                .zip(&x0)
                .filter(|((_, d), _)| *d != 0.0)
                .map(|((_, d), x)| x.abs().max(1.0) / d.abs())
                .fold(f64::INFINITY, f64::min);
        let at = |s: f64| -> Result<Vec<f64>, String> {
            let (mut params, mut inputs) = (self.s.params.clone(), self.s.inputs);
            for ((v, d), x) in k.iter().zip(&x0) {
                let x = x + s * d;
                match v.source {
                    Source::Parameter(i) => {
                        params.set(i, Value::Real(x)).map_err(|e| e.to_string())?
                    }
                    Source::Input(j) => {
                        super::input_in_range(v, x)?;
                        inputs[j] = x;
                    }
                    _ => unreachable!("knowns are parameters and inputs"),
                }
            }
            let run = self.start(&params, inputs)?;
            Ok(u.iter()
                .map(|v| self.real_value_in(v, Some(&run)))
                .collect())
        };
        let difference = |a: Vec<f64>, b: Vec<f64>, span: f64| {
            a.iter().zip(b).map(|(a, b)| (a - b) / span).collect()
        };
        Ok(match (at(delta), at(-delta)) {
            (Ok(plus), Ok(minus)) => difference(plus, minus, 2.0 * delta),
            (Ok(plus), Err(_)) => difference(plus, at(0.0)?, delta),
            (Err(_), Ok(minus)) => difference(at(0.0)?, minus, delta),
            (Err(why), Err(_)) => return Err(why),
        })
    }
}

/// Whether `v` is an unknown of fmi2GetDirectionalDerivative: an initial
/// unknown while initializing, an output after.
fn unknown_in(v: &Variable, initializing: bool) -> bool {
    v.role == Role::Output || (initializing && v.role == Role::CalculatedParameter)
}

/// Whether `v` is a known: an input or tunable parameter, and while
/// initializing any Real parameter.
fn known_in(v: &Variable, initializing: bool) -> bool {
    match v.role {
        Role::Input | Role::TunableParameter => true,
        Role::FixedParameter => initializing,
        Role::CalculatedParameter | Role::Output => false,
    }
}

fn not_unknown(function: &str, v: &Variable, initializing: bool) -> String {
    let allowed = if initializing {
        "the initial unknowns (outputs and calculated parameters)"
    } else {
        "outputs"
    };
    format!(
        "{function}: `{}` ({:?}) is not an unknown here: allowed {allowed}",
        v.name, v.role
    )
}

fn not_known(function: &str, v: &Variable, initializing: bool) -> String {
    let allowed = if initializing {
        "inputs and parameters"
    } else {
        "inputs and tunable parameters (fixed parameters only in Initialization Mode)"
    };
    format!(
        "{function}: `{}` ({:?}) is not a known here: allowed {allowed}",
        v.name, v.role
    )
}
