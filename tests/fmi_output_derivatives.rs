//! The derivatives an FMI 2.0 slave gives a master, each against an
//! independent computation:
//! - fmi2GetRealOutputDerivatives against the central difference of the
//!   outputs the integrator reaches just before and after the point, and the
//!   stored energy's rate against the energy balance in closed form,
//!   dE/dt = P_in − P_out − P_loss, in every port variant;
//! - fmi2GetDirectionalDerivative in Initialization Mode against the sun's
//!   and the ring's torque balances at the static start (Σ F r_b equal to
//!   the input torque and to z_r/z_s of it), and 0 after it, where setting
//!   an input leaves the outputs as they are until the next step.

mod support {
    pub mod instance;
}

use planetary_gearbox::fmi::{variables, Instance, Ports, Status, Variant};
use support::instance::{self as fmu, Log};

fn variant(ports: Ports) -> Variant {
    Variant { planets: 3, ports }
}

fn instance(ports: Ports) -> (Instance, Log) {
    fmu::instance("derivatives", variant(ports))
}

fn vr(ports: Ports, name: &str) -> u32 {
    fmu::vr(variant(ports), name)
}

fn get(inst: &mut Instance, ports: Ports, names: &[&str]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| vr(ports, n)).collect();
    let mut out = vec![0.0; names.len()];
    assert_eq!(inst.get_real(&vrs, &mut out), Status::Ok);
    out
}

fn rates(inst: &mut Instance, ports: Ports, names: &[&str]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| vr(ports, n)).collect();
    let mut out = vec![0.0; names.len()];
    let status = inst.get_real_output_derivatives(&vrs, &vec![1; names.len()], &mut out);
    assert_eq!(status, Status::Ok);
    out
}

fn set(inst: &mut Instance, ports: Ports, name: &str, x: f64) {
    fmu::set(inst, variant(ports), name, x)
}

/// An instance at the paper's point (30 N·m, 1000 rpm), the torque ports'
/// load balancing the input, initialised at `tolerance` with the
/// measurement chain at `cutoff` \[Hz\] (0: raw outputs).
fn started(ports: Ports, tolerance: f64, cutoff: f64) -> (Instance, Log) {
    let (mut inst, log) = instance(ports);
    inst.setup_experiment(Some(tolerance), 0.0, None);
    set(&mut inst, ports, "measurement.cutoff", cutoff);
    assert_eq!(inst.enter_initialization(), Status::Ok);
    match ports {
        Ports::Prescribed => {
            set(&mut inst, ports, "input_torque", 30.0);
            set(
                &mut inst,
                ports,
                "input_speed",
                1000.0 * std::f64::consts::PI / 30.0,
            );
        }
        Ports::Torque => {
            let ratio = get(&mut inst, ports, &["ratio"])[0];
            set(&mut inst, ports, "input_torque", 30.0);
            set(&mut inst, ports, "load_torque", 30.0 * ratio);
        }
        Ports::Speed => {}
    }
    assert_eq!(
        inst.exit_initialization(),
        Status::Ok,
        "{:?}",
        log.lock().unwrap()
    );
    (inst, log)
}

/// The stored energy's rate is the power balance at every communication
/// point once nothing varies the stiffness with the rotation: a constant
/// mesh stiffness without transmission error and constant bearings. (A
/// stiffness varying with the angle θ pumps ½ k′(θ) θ̇ δ² into the springs,
/// which no port supplies: the lumped parametric model's own exchange, zero
/// on average; at the paper's point 1.3e-4 of the input power from the mesh
/// stiffness, 1.4e-5 from the transmission error, 7e-6 from the bearings'
/// ball positions, each of which fails this test.) The bound is the difference's truncation. With the
/// rotation integrated the shaft torques are the only external ones; with
/// the speed prescribed (the original ports) the carrier's torsional
/// vibration is left to the load (docs/model.md §6), so those books close
/// over time, not at each instant.
#[test]
fn stored_energy_rate_is_the_power_balance() {
    for ports in [Ports::Torque, Ports::Speed] {
        let (mut inst, log) = instance(ports);
        inst.setup_experiment(Some(1e-8), 0.0, None);
        set(&mut inst, ports, "mesh.transmission_error", 0.0);
        let constant = [("mesh.model", 2), ("bearing.model", 2)]; // "constant"
        for (name, code) in constant {
            let status = inst.set_integer(&[vr(ports, name)], &[code]);
            assert_eq!(status, Status::Ok, "{name}");
        }
        assert_eq!(inst.enter_initialization(), Status::Ok);
        if ports == Ports::Torque {
            let ratio = get(&mut inst, ports, &["ratio"])[0];
            set(&mut inst, ports, "input_torque", 30.0);
            set(&mut inst, ports, "load_torque", 40.0 * ratio);
        }
        let status = inst.exit_initialization();
        assert_eq!(status, Status::Ok, "{:?}", log.lock().unwrap());
        let mut worst: f64 = 0.0;
        for k in 0..20 {
            let h = 1e-4;
            let status = inst.do_step(k as f64 * h, h);
            assert_eq!(status, Status::Ok, "{:?}", log.lock().unwrap());
            let p = get(
                &mut inst,
                ports,
                &["power.input", "power.output", "power.loss"],
            );
            let rate = rates(&mut inst, ports, &["energy.stored"])[0];
            worst = worst.max((rate - (p[0] - p[1] - p[2])).abs() / p[0].abs());
        }
        println!("{ports:?}: |dE/dt − (P_in − P_out − P_loss)| ≤ {worst:.2e} P_in");
        assert!(worst < 5e-6, "{ports:?}: {worst:e}");
    }
}

/// The rates at t against (y(t + δ) − y(t − δ))/(2δ) of the integrated
/// motion, inputs held: δ short against the highest modes, which the raw
/// outputs carry (the difference's error (ωδ)²/6 is 1e-5 at 400 kHz), the
/// tolerance tight so the integrator's error is smooth over 2δ.
#[test]
fn rates_match_the_integrated_motion() {
    let names = [
        "input_speed",
        "sun.vx",
        "planet[1].ax",
        "sensor.acceleration",
        "mesh.sun_planet[1].force",
        "bearing.planet[1].fx",
        "output_speed",
        "energy.stored",
    ];
    let ports = Ports::Torque;
    let delta = 2e-8;
    for cutoff in [2000.0, 0.0] {
        let (mut inst, log) = started(ports, 1e-10, cutoff);
        let h = 1e-4;
        for k in 0..29 {
            assert_eq!(inst.do_step(k as f64 * h, h), Status::Ok);
        }
        let t = 30.0 * h - delta;
        assert_eq!(inst.do_step(29.0 * h, h - delta), Status::Ok);
        let before = get(&mut inst, ports, &names);
        assert_eq!(inst.do_step(t, delta), Status::Ok);
        let d = rates(&mut inst, ports, &names);
        assert_eq!(
            inst.do_step(t + delta, delta),
            Status::Ok,
            "{:?}",
            log.lock().unwrap()
        );
        let after = get(&mut inst, ports, &names);
        for (i, name) in names.iter().enumerate() {
            let difference = (after[i] - before[i]) / (2.0 * delta);
            let error = (d[i] - difference).abs() / difference.abs();
            println!(
                "cut-off {cutoff} Hz, {name}: {:.6e} against {difference:.6e} ({error:.1e})",
                d[i]
            );
            assert!(
                error < 1e-4,
                "{cutoff} {name}: {} vs {difference} ({error:e})",
                d[i]
            );
        }
    }
}

#[test]
fn refused_output_derivatives_name_the_cause() {
    let ports = Ports::Torque;
    let (mut inst, log) = started(ports, 1e-6, 2000.0);
    assert_eq!(inst.do_step(0.0, 1e-4), Status::Ok);
    let mut out = [0.0];
    let speed = vr(ports, "input_speed");
    assert_eq!(
        inst.get_real_output_derivatives(&[speed], &[2], &mut out),
        Status::Error
    );
    let torque = vr(ports, "input_torque");
    assert_eq!(
        inst.get_real_output_derivatives(&[torque], &[1], &mut out),
        Status::Error
    );
    let messages: Vec<String> = log.lock().unwrap().iter().map(|(_, m)| m.clone()).collect();
    assert!(
        messages.iter().any(|m| m.contains("order = 2")
            && m.contains("input_speed")
            && m.contains("allowed 1")),
        "{messages:?}"
    );
    assert!(
        messages
            .iter()
            .any(|m| m.contains("`input_torque` is not an output")),
        "{messages:?}"
    );
}

/// Base radius r_b = m z cos α / 2 of a gear with `teeth` \[m\].
fn base_radius(inst: &mut Instance, ports: Ports, teeth: &str) -> f64 {
    let m = get(inst, ports, &["gear.module", "gear.pressure_angle"]);
    let mut z = [0];
    assert_eq!(inst.get_integer(&[vr(ports, teeth)], &mut z), Status::Ok);
    m[0] * z[0] as f64 * m[1].cos() / 2.0
}

/// At the static start the sun's torque balance is T = r_b,s Σ F_sp and
/// the ring's z_r/z_s T = r_b,r Σ F_rp, so their derivatives along the
/// input torque are 1/r_b,s and (z_r/z_s)/r_b,r per N·m, and a seed scales
/// them.
#[test]
fn start_derivatives_follow_the_torque_balances() {
    let ports = Ports::Prescribed;
    let (mut inst, log) = instance(ports);
    inst.setup_experiment(Some(1e-8), 0.0, None);
    assert_eq!(inst.enter_initialization(), Status::Ok);
    set(&mut inst, ports, "input_torque", 30.0);
    let (rs, rr) = (
        base_radius(&mut inst, ports, "sun.teeth"),
        base_radius(&mut inst, ports, "ring.teeth"),
    );
    let forces: Vec<u32> = ["sun_planet", "ring_planet"]
        .iter()
        .flat_map(|m| (1..=3).map(move |k| format!("mesh.{m}[{k}].force")))
        .map(|n| vr(ports, &n))
        .collect();
    for seed in [1.0, 3.0] {
        let mut d = [0.0; 6];
        let knowns = [vr(ports, "input_torque"), vr(ports, "input_speed")];
        let status = inst.get_directional_derivative(&forces, &knowns, &[seed, 0.0], &mut d);
        assert_eq!(status, Status::Ok, "{:?}", log.lock().unwrap());
        let sun: f64 = d[..3].iter().sum::<f64>() * rs / seed;
        let ring: f64 = d[3..].iter().sum::<f64>() * rr / seed;
        println!(
            "seed {seed}: r_b,s ΣdF_sp/dT = {sun:.9}, r_b,r ΣdF_rp/dT = {ring:.9} (z_r/z_s = {})",
            71.0 / 28.0
        );
        assert!((sun - 1.0).abs() < 1e-5, "{sun}");
        assert!((ring - 71.0 / 28.0).abs() < 1e-5 * 71.0 / 28.0, "{ring}");
    }
    assert_eq!(inst.exit_initialization(), Status::Ok);
}

/// After the start the outputs do not depend on the inputs set at a
/// communication point: the derivative is 0, and setting an input leaves
/// every output as it was until the next step.
#[test]
fn step_mode_derivatives_are_those_of_no_feedthrough() {
    for ports in [Ports::Torque, Ports::Speed] {
        let (mut inst, _log) = started(ports, 1e-6, 2000.0);
        assert_eq!(inst.do_step(0.0, 1e-4), Status::Ok);
        let outputs: Vec<&str> = vec![
            "input_speed",
            "output_torque",
            "power.input",
            "sensor.acceleration",
        ];
        let outputs: Vec<&str> = outputs
            .into_iter()
            .filter(|n| {
                variables(variant(ports))
                    .iter()
                    .any(|v| v.name == *n && v.role == planetary_gearbox::fmi::Role::Output)
            })
            .collect();
        let vrs: Vec<u32> = outputs.iter().map(|n| vr(ports, n)).collect();
        let inputs: Vec<String> = variables(variant(ports))
            .iter()
            .filter(|v| v.role == planetary_gearbox::fmi::Role::Input)
            .map(|v| v.name.clone())
            .collect();
        let knowns: Vec<u32> = inputs.iter().map(|n| vr(ports, n)).collect();
        let mut d = vec![f64::NAN; vrs.len()];
        assert_eq!(
            inst.get_directional_derivative(&vrs, &knowns, &[1.0, 1.0], &mut d),
            Status::Ok,
            "{:?}",
            _log.lock().unwrap()
        );
        assert!(d.iter().all(|x| *x == 0.0), "{d:?}");
        let before = get(&mut inst, ports, &outputs);
        for name in &inputs {
            let x = get(&mut inst, ports, &[name])[0];
            set(&mut inst, ports, name, x * 1.1 + 1.0);
        }
        assert_eq!(get(&mut inst, ports, &outputs), before, "{ports:?}");
    }
}
