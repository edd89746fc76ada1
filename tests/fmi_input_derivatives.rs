//! Input derivatives (`canInterpolateInputs`, fmi2SetRealInputDerivatives):
//! a master that gives the inputs' first derivatives has them extrapolated
//! over the step from the values it sets. A torque ramp T0 + a t given so
//! drives the rigid set of the torque ports exactly: ω(t) = ω0 + a t²/(2J)
//! with J the set's inertia at the sun, in closed form; without the
//! derivatives the FMU ramps from the last step's value and the speed lags
//! by a h t/J.

mod support {
    pub mod instance;
}

use planetary_gearbox::fmi::{Instance, Ports, Status, Variant};
use support::instance::{self as fmu, Log};

const TORQUE: Variant = Variant {
    planets: 3,
    ports: Ports::Torque,
};

/// An instance of the torque ports with its log.
fn instance() -> (Instance, Log) {
    fmu::instance("derivatives", TORQUE)
}

fn vr(name: &str) -> u32 {
    fmu::vr(TORQUE, name)
}

fn get(inst: &mut Instance, name: &str) -> f64 {
    fmu::get(inst, TORQUE, name)
}

/// The input speed after `steps` steps of `h` of the torque ramp
/// T0 + a t against a balanced constant load, with or without the ramp's
/// derivative given, and the set's inertia at the sun.
fn ramp(h: f64, steps: usize, with_derivatives: bool) -> (f64, f64, f64) {
    let (t0_torque, a, w0) = (10.0, 1000.0, 100.0);
    let (mut inst, log) = instance();
    inst.setup_experiment(Some(1e-6), 0.0, None);
    let set = |inst: &mut Instance, name: &str, x: f64| fmu::set(inst, TORQUE, name, x);
    set(&mut inst, "input_shaft.inertia", 0.01);
    set(&mut inst, "operating.input_speed", w0);
    set(&mut inst, "measurement.cutoff", 0.0);
    assert_eq!(inst.enter_initialization(), Status::Ok);
    let ratio = get(&mut inst, "ratio");
    set(&mut inst, "input_torque", t0_torque);
    set(&mut inst, "load_torque", t0_torque * ratio);
    assert_eq!(inst.exit_initialization(), Status::Ok);
    let j = get(&mut inst, "inertia.input_equivalent");
    for k in 0..steps {
        let t = k as f64 * h;
        set(&mut inst, "input_torque", t0_torque + a * t);
        if with_derivatives {
            let status = inst.set_real_input_derivatives(&[vr("input_torque")], &[1], &[a]);
            assert_eq!(status, Status::Ok);
        }
        assert_eq!(inst.do_step(t, h), Status::Ok, "{:?}", log.lock().unwrap());
    }
    let t = steps as f64 * h;
    let expected = w0 + a * t * t / (2.0 * j);
    (get(&mut inst, "input_speed"), expected, a * h * t / j)
}

#[test]
fn derivatives_given_extrapolate_the_inputs_over_the_step() {
    let (h, steps) = (1e-3, 50);
    let (with, expected, lag) = ramp(h, steps, true);
    let (without, _, _) = ramp(h, steps, false);
    println!(
        "input speed after the ramp: {with:.5} rad/s with derivatives, {without:.5} without, closed form {expected:.5} (lag a h t/J = {lag:.4})"
    );
    assert!(
        (with - expected).abs() < 1e-3 * lag,
        "{with} against {expected}"
    );
    assert!(
        (expected - without - lag).abs() < 0.05 * lag,
        "{without}: lag {lag}"
    );
}

#[test]
fn input_derivatives_name_what_they_cannot_take() {
    let (mut inst, log) = instance();
    inst.setup_experiment(None, 0.0, None);
    assert_eq!(inst.enter_initialization(), Status::Ok);
    let message = |log: &Log| log.lock().unwrap().last().cloned().unwrap().1;
    // A second derivative is not used: the extrapolation is linear.
    let status = inst.set_real_input_derivatives(&[vr("input_torque")], &[2], &[5.0]);
    assert_eq!(status, Status::Warning);
    assert!(message(&log).contains("order-2 derivative of `input_torque` is not used"));
    // Not an input.
    let status = inst.set_real_input_derivatives(&[vr("mesh.damping_ratio")], &[1], &[1.0]);
    assert_eq!(status, Status::Error);
    assert!(
        message(&log).contains("`mesh.damping_ratio` is not an input"),
        "{}",
        message(&log)
    );
}

#[test]
fn an_extrapolation_beyond_an_input_range_is_refused_naming_it() {
    let (mut inst, log) = instance();
    inst.setup_experiment(None, 0.0, None);
    assert_eq!(inst.enter_initialization(), Status::Ok);
    assert_eq!(inst.exit_initialization(), Status::Ok);
    let huge = 1e12;
    assert_eq!(
        inst.set_real_input_derivatives(&[vr("input_torque")], &[1], &[huge]),
        Status::Ok
    );
    assert_eq!(inst.do_step(0.0, 1e-3), Status::Error);
    let text = log.lock().unwrap().last().cloned().unwrap().1;
    assert!(
        text.contains("`input_torque`")
            && text.contains("extrapolated")
            && text.contains("out of range"),
        "{text}"
    );
}
