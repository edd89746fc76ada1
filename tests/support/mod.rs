//! Helpers shared by the integration tests that read recorded outputs
//! (included with `mod support;`).

use planetary_gearbox::dynamics::output_specs;
use planetary_gearbox::params::Params;

/// Position of the output `name` in a sample of the outputs of `p`'s model.
pub fn index(p: &Params, name: &str) -> usize {
    output_specs(p.planet_count as usize)
        .iter()
        .position(|s| s.name == name)
        .unwrap_or_else(|| panic!("no output {name}"))
}

/// Arithmetic mean.
pub fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}
