//! `documentation/index.html`: the variables, units and start values, from
//! the same table as the model description.

use planetary_gearbox::fmi::{variables, Ports, Role, Variant};
use planetary_gearbox::params::Value;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

pub fn index_html(variant: Variant) -> String {
    let planets = variant.planets;
    let ports = match variant.ports {
        Ports::Prescribed => "<p>Inputs: <code>input_torque</code> [N·m] on the sun and <code>input_speed</code> [rad/s] of the sun \
(the speed is prescribed: motor and load hold it); outputs <code>output_torque</code> and <code>output_speed</code>.",
        Ports::Torque => "<p>Torque ports: inputs <code>input_torque</code> [N·m] on the sun (driving) and <code>load_torque</code> [N·m], \
what the load applies to the carrier against positive rotation; outputs <code>input_speed</code> and <code>output_speed</code> [rad/s]. \
The rigid rotation is integrated with the set's inertia plus <code>input_shaft.inertia</code> and <code>output_shaft.inertia</code>, \
from <code>operating.input_speed</code>; <code>ratio</code> and <code>inertia.input_equivalent</code> are calculated parameters.",
        Ports::Speed => "<p>Speed ports: inputs <code>input_speed</code> and <code>output_speed</code> [rad/s], the speeds of the far ends \
of the input and output shafts (torsional springs and dampers <code>input_shaft.*</code>, <code>output_shaft.*</code> to sun and carrier); \
outputs <code>input_torque</code> (what the input shaft delivers into the gearbox) and <code>output_torque</code> (what the gearbox \
delivers to the output shaft) [N·m]; <code>ratio</code> and <code>inertia.input_equivalent</code> are calculated parameters.",
    };
    let mut rows = String::new();
    for v in variables(variant) {
        let start = match v.start {
            Some(Value::Real(x)) => format!("{x}"),
            Some(Value::Integer(i)) => i.to_string(),
            Some(Value::Choice(k)) => format!("code {}", k + 1),
            None => String::new(),
        };
        let range = match (v.min, v.max) {
            (Some(a), Some(b)) => format!("{a} … {b}"),
            _ => String::new(),
        };
        let role = match v.role {
            Role::FixedParameter => "parameter (fixed)",
            Role::TunableParameter => "parameter (tunable)",
            Role::CalculatedParameter => "calculated parameter",
            Role::Input => "input",
            Role::Output => "output",
        };
        rows.push_str(&format!(
            "<tr><td>{}</td><td><code>{}</code></td><td>{role}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.value_reference,
            escape(&v.name),
            escape(v.unit),
            escape(&start),
            escape(&range),
            escape(&v.description)
        ));
    }
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>PlanetaryGearbox FMU</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 6px;font-size:90%}}</style></head>
<body>
<h1>PlanetaryGearbox — FMI 2.0 co-simulation FMU ({planets} planets)</h1>
<p>Vibration of a single-stage planetary gearbox (sun input, ring fixed, carrier output):
a translational–torsional lumped model in the carrier frame with time-varying potential-energy
mesh stiffness, an optional tooth-root crack, Hertzian ball bearings with ball centrifugal
force, transmission error, and a housing sensor with the planet-pass transmission path.</p>
{ports}
Between communication points both inputs ramp linearly from their previous to their new values.
The internal solver (Dormand–Prince 5(4), stepping onto every tooth-pair transition) uses the
tolerance given to <code>fmi2SetupExperiment</code>, else <code>simulation.tolerance</code>.
Outputs are never NaN; a diverging step returns <code>fmi2Discard</code> with a message.</p>
<p><img src="result.png" alt="result plot: healthy vs cracked sun, paper case" style="max-width:100%"></p>
<h2>Variables</h2>
<table><tr><th>vr</th><th>name</th><th>kind</th><th>unit</th><th>start</th><th>range</th><th>description</th></tr>
{rows}</table>
</body></html>
"#
    )
}
