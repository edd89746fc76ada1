//! A mesh unloaded in its backlash: the drivetrain braked through zero mesh
//! load (the input torque reversing while the load still turns the set) must
//! cost the solver about what steady running costs. With a flank's damper
//! switched fully on at first touch the push jumps to c δ̇ there, and a
//! lightly pressed flank hops off in ever shorter bounces: 15 000 accepted
//! and 18 000 rejected steps in one 0.1 ms communication step of a braking
//! drivetrain, 0.2 million evaluations, and 16.6 times the hold's
//! evaluations in the braking below (docs/model.md §6, "Damping onset").

use planetary_gearbox::dynamics::{Drive, Simulation};
use planetary_gearbox::params::Params;

mod support;
use support::{index, mean, ratio};

/// A motor rotor and a fan on the torque ports, turning at 93 rad/s.
fn drivetrain() -> Params {
    Params {
        input_shaft_inertia: 0.006,
        output_shaft_inertia: 0.5,
        operating_input_speed: 93.0,
        ..Params::default()
    }
}

/// Right-hand-side evaluations to advance `span` \[s\] in 0.1 ms steps with
/// the input torque ramping from `from` to `to` \[N·m\] against `load`
/// \[N·m\], and the sun–planet mesh force of planet 1 at every step \[N\].
fn cost(
    sim: &mut Simulation,
    p: &Params,
    span: f64,
    from: f64,
    to: f64,
    load: f64,
) -> (u64, Vec<f64>) {
    let force = index(p, "mesh.sun_planet[1].force");
    let steps = (span / 1e-4).round() as usize;
    let (t0, evaluations0) = (sim.time(), sim.solver.stats[2]);
    let mut forces = Vec::with_capacity(steps);
    for k in 1..=steps {
        let torque = from + (to - from) * k as f64 / steps as f64;
        sim.advance_inputs(t0 + k as f64 * 1e-4, [torque, load], &[], None, |_| {})
            .unwrap_or_else(|e| panic!("advance at {torque} N.m failed: {e}"));
        forces.push(sim.current_outputs()[force]);
    }
    (sim.solver.stats[2] - evaluations0, forces)
}

#[test]
fn braking_through_zero_mesh_load_costs_about_what_steady_running_costs() {
    let p = drivetrain();
    let load = 126.0;
    let balanced = load / ratio(&p);
    let mut steady = Simulation::with_drive(&p, Drive::Torques, [balanced, load]).unwrap();
    let (hold, held) = cost(&mut steady, &p, 0.01, balanced, balanced, load);
    // Decelerating at 760 .. 870 rad/s², the sun's rotor takes 4.6 .. 5.2 N.m
    // of inertia torque: the sun's meshes carry about nothing from -4 N.m on.
    let mut braked_set = Simulation::with_drive(&p, Drive::Torques, [-4.0, load]).unwrap();
    let (braking, braked) = cost(&mut braked_set, &p, 0.01, -4.0, -9.0, load);
    let unloaded = braked.iter().filter(|f| f.abs() < 1.0).count();
    println!(
        "evaluations per 10 ms: hold {hold}, braking through zero mesh load {braking} ({:.2}x); mesh force {:.1} N in the hold, {:.1} .. {:.1} N braking, {unloaded} steps below 1 N",
        braking as f64 / hold as f64,
        mean(&held),
        braked.iter().cloned().fold(f64::INFINITY, f64::min),
        braked.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
    );
    assert!(
        braked.first().unwrap() > &0.0 && braked.iter().any(|&f| f <= 0.0),
        "the braking must take the sun-planet mesh through zero load"
    );
    assert!(
        braking <= 3 * hold,
        "braking through zero mesh load took {braking} evaluations against {hold} in the hold"
    );
}
