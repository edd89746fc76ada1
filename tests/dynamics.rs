//! The time response against independent solutions: energy conservation,
//! the modal solution of a harmonically forced undamped system, tolerance
//! convergence, and the kinematic frequencies in the spectra.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use planetary_gearbox::analysis::{amplitude_spectrum, peak_near, Window};
use planetary_gearbox::dynamics::{record, resolving_sample_rate, RunSpec, Simulation, Stiffness};
use planetary_gearbox::params::{parse_config, CrackedGear, Params};
use planetary_gearbox::system::{planet_offset, Central};

/// Constant stiffness, no damping, no excitation (no weight either: turning
/// with the housing, it would be a time-varying force in the carrier frame); the carrier held by a
/// torsional spring so the set has no rigid-body mode. The meshes only push:
/// the runs keep a static torque large against their vibration (`PRELOAD`),
/// so the drive flanks never leave contact and the system is linear.
/// Tolerance 1e-10: the integration error, not the physics, sets the drift
/// the energy test measures (1.3e-7 here, 1.3e-6 at 1e-9).
const CONSERVATIVE: &str = "mesh.model = \"constant\"\nbearing.model = \"constant\"\nmesh.damping_ratio = 0\nbearing.damping_ratio = 0\nmesh.transmission_error = 0\ncarrier.torsional_stiffness = 1e6\nsimulation.tolerance = 1e-10\noperating.gravity = 0\n";

/// Static input torque of the linear checks [N·m]: 6 µm of mesh deflection,
/// against at most a third of that of vibration.
const PRELOAD: f64 = 300.0;

/// Kinetic plus strain energy about the equilibrium `q_eq`.
fn energy(sim: &Simulation, k: &DMatrix<f64>, q_eq: &DVector<f64>) -> f64 {
    let n = sim.model.dofs();
    let m = sim.model.system.mass_diagonal();
    let y = &sim.solver.y;
    let q = DVector::from_column_slice(&y[..n]) - q_eq;
    let v = DVector::from_column_slice(&y[n..2 * n]);
    0.5 * v.dot(&m.component_mul(&v)) + 0.5 * q.dot(&(k * &q))
}

#[test]
fn undamped_constant_stiffness_system_conserves_energy() {
    // At speed: gyroscopic forces do no work, the centripetal term is a
    // (negative) stiffness: E = ½ vᵀMv + ½ qᵀ(K − Ω²K_Ω)q is conserved.
    let p = parse_config(&format!(
        "{CONSERVATIVE}operating.input_torque = {PRELOAD}\n"
    ))
    .unwrap();
    let mut sim = Simulation::new(&p).unwrap();
    let sys = &sim.model.system;
    let omega = sys.carrier_speed;
    let k = sys.stiffness_matrix()
        - DMatrix::from_diagonal(&(sys.centripetal_diagonal() * omega * omega));
    // Drop the torque to two thirds almost at once, then let the set ring
    // freely about that torque's equilibrium (the planets' centrifugal force
    // stays), the drive flanks in contact.
    const HELD: f64 = PRELOAD * 2.0 / 3.0;
    let speed = p.operating_input_speed;
    let rate = sim.model.relative_rate(speed);
    let q_eq = DVector::from_vec(
        sim.model
            .static_equilibrium(rate, HELD, Stiffness::Mean)
            .unwrap(),
    );
    sim.advance(1e-6, speed, HELD, &[], None, |_| {}).unwrap();
    let e0 = energy(&sim, &k, &q_eq);
    assert!(e0 > 0.0);
    let mut worst: f64 = 0.0;
    for i in 1..=20 {
        sim.advance(1e-6 + 2.5e-3 * i as f64, speed, HELD, &[], None, |_| {})
            .unwrap();
        worst = worst.max((energy(&sim, &k, &q_eq) / e0 - 1.0).abs());
    }
    assert!(worst < 1e-6, "relative energy drift {worst:e}");
}

#[test]
fn harmonic_torque_response_matches_the_modal_solution() {
    // At rest (no gyroscopic terms), undamped, sinusoidal sun torque about
    // the static preload from its equilibrium q0:
    // q(t) − q0 = Σ_j φ_j f_j/(ω_j² − Ω²) (sin Ωt − Ω/ω_j sin ω_j t).
    let cfg =
        format!("{CONSERVATIVE}operating.input_speed = 0\noperating.input_torque = {PRELOAD}\n");
    let p = parse_config(&cfg).unwrap();
    let mut sim = Simulation::new(&p).unwrap();
    let sys = sim.model.system.clone();
    let n = sys.dofs();
    let q0 = sim.solver.y[..n].to_vec();
    let m = sys.mass_diagonal();
    let k = sys.stiffness_matrix();
    let inv_sqrt = m.map(|x| 1.0 / x.sqrt());
    let a = DMatrix::from_fn(n, n, |i, j| inv_sqrt[i] * k[(i, j)] * inv_sqrt[j]);
    let eig = SymmetricEigen::new(a);
    let (amp, f_drive) = (10.0, 1400.0); // between the modes at 944 and 1871 Hz
    let w = 2.0 * PI * f_drive;
    let us = Central::Sun.offset() + 2;
    let force = |t: f64| amp * (w * t).sin() / sys.radius[2];
    // The torque ramps linearly between advances: 400 segments per period.
    let segments = 400.0 * f_drive * 0.01;
    for i in 1..=segments as usize {
        let t = 0.01 * i as f64 / segments;
        sim.advance(
            t,
            0.0,
            PRELOAD + force(t) * sys.radius[2],
            &[],
            None,
            |_| {},
        )
        .unwrap();
    }
    let t = 0.01;
    let mut exact = DVector::<f64>::zeros(n);
    for j in 0..n {
        let wj = eig.eigenvalues[j].sqrt();
        let phi = eig.eigenvectors.column(j).component_mul(&inv_sqrt);
        let fj = phi[us] * amp / sys.radius[2];
        let eta = fj / (wj * wj - w * w) * ((w * t).sin() - w / wj * (wj * t).sin());
        exact += phi * eta;
    }
    let got: Vec<f64> = sim.solver.y[..n]
        .iter()
        .zip(&q0)
        .map(|(a, b)| a - b)
        .collect();
    let scale = exact.amax();
    for i in [us, planet_offset(0) + 2, Central::Ring.offset() + 1] {
        assert!(
            (got[i] - exact[i]).abs() < 2e-3 * scale,
            "coordinate {i}: {} vs {}",
            got[i],
            exact[i]
        );
    }
}

fn paper_run(p: &Params, duration: f64) -> planetary_gearbox::dynamics::Recording {
    record(
        p,
        &RunSpec {
            settle: 0.2,
            duration,
            // The rate resolving every mode (the top one folds onto the mesh
            // harmonics' neighbourhood in 20 kHz samples).
            sample_rate: resolving_sample_rate(p).unwrap(),
            final_speed: p.operating_input_speed,
        },
    )
    .unwrap()
}

fn peak(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

#[test]
fn halving_the_tolerance_changes_the_peaks_by_less_than_a_thousandth() {
    let p = Params::default();
    let half = Params {
        simulation_tolerance: p.simulation_tolerance / 2.0,
        ..p.clone()
    };
    let (a, b) = (paper_run(&p, 0.2), paper_run(&half, 0.2));
    for name in [
        "sun.rotating.vy",
        "planet[1].vy",
        "ring.rotating.vy",
        "sensor.acceleration",
    ] {
        let (pa, pb) = (peak(a.series(name).unwrap()), peak(b.series(name).unwrap()));
        assert!((pa / pb - 1.0).abs() < 1e-3, "{name}: {pa} vs {pb}");
    }
}

#[test]
fn spectrum_peaks_at_the_mesh_frequency_of_the_kinematics() {
    let p = Params::default();
    let rec = paper_run(&p, 1.0);
    let x = rec.series("sun.rotating.vy").unwrap();
    let spec = amplitude_spectrum(x, resolving_sample_rate(&p).unwrap(), Window::Hann).unwrap();
    // f_m = z_s z_r/(z_s + z_r) f_s, written out: 28·71/99 · 1000/60.
    let fm = 28.0 * 71.0 / 99.0 * 1000.0 / 60.0;
    let (f, a) = peak_near(&spec, fm, 5.0).unwrap();
    assert!((f - fm).abs() < 0.2, "{f} vs {fm}");
    // The mesh line is the largest within ±100 Hz (its side bands are smaller).
    let neighbours = spec
        .frequency_hz
        .iter()
        .zip(&spec.amplitude)
        .filter(|(fr, _)| (**fr - fm).abs() > 3.0 && (**fr - fm).abs() < 100.0)
        .fold(0.0f64, |m, (_, &v)| m.max(v));
    assert!(a > neighbours, "mesh {a} vs neighbours {neighbours}");
}

#[test]
fn sun_crack_adds_side_bands_spaced_at_the_planet_count_times_the_relative_sun_frequency() {
    // Difference of the cracked and healthy output torque: only the crack's
    // effect, periodic at N (f_s − f_c) when the cracked tooth meets the three
    // sequentially phased planets at equal intervals.
    let p = Params::default();
    let cracked = Params {
        crack_gear: CrackedGear::Sun,
        ..p.clone()
    };
    let (h, c) = (paper_run(&p, 1.0), paper_run(&cracked, 1.0));
    let diff: Vec<f64> = h
        .series("output_torque")
        .unwrap()
        .iter()
        .zip(c.series("output_torque").unwrap())
        .map(|(a, b)| b - a)
        .collect();
    let spec = amplitude_spectrum(&diff, resolving_sample_rate(&p).unwrap(), Window::Hann).unwrap();
    let fs = 1000.0 / 60.0;
    let fc = fs * 28.0 / 99.0;
    let spacing = 3.0 * (fs - fc);
    // The strongest spectral lines (local maxima, frequency interpolated
    // between bins) of the difference lie on multiples of N (f_s − f_c).
    let a = &spec.amplitude;
    let mut lines: Vec<usize> = (1..a.len() - 1)
        .filter(|&i| a[i] > a[i - 1] && a[i] >= a[i + 1])
        .collect();
    lines.sort_by(|&i, &j| a[j].total_cmp(&a[i]));
    for &i in lines.iter().take(8) {
        let (f, _) = peak_near(&spec, spec.frequency_hz[i], 0.5).unwrap();
        let k = (f / spacing).round();
        assert!(
            (f - k * spacing).abs() < 0.3,
            "line at {f} Hz is not a multiple of {spacing} Hz"
        );
    }
}

#[test]
fn outputs_do_not_depend_on_the_sample_rate() {
    // The step sequence never depends on the samples (dense output), so the
    // samples common to a 5 kHz and a 20 kHz recording are identical.
    let p = Params::default();
    let run = |rate: f64| {
        record(
            &p,
            &RunSpec {
                settle: 0.05,
                duration: 0.05,
                sample_rate: rate,
                final_speed: p.operating_input_speed,
            },
        )
        .unwrap()
    };
    let (coarse, fine) = (run(5_000.0), run(20_000.0));
    for name in [
        "sun.rotating.vy",
        "sensor.acceleration",
        "mesh.ring_planet[2].force",
    ] {
        let (c, f) = (coarse.series(name).unwrap(), fine.series(name).unwrap());
        for (i, x) in c.iter().enumerate() {
            assert_eq!(*x, f[4 * i + 3], "{name} at sample {i}");
        }
    }
}

/// Range (max − min) of output `name` over the 0.05 s after advancing to
/// `t_hold` with the input speed ramping from the parameters' to `speed`.
fn range_after(p: &Params, speed: f64, t_hold: f64, name: &str) -> f64 {
    let specs = planetary_gearbox::dynamics::output_specs(p.planet_count as usize);
    let k = specs.iter().position(|s| s.name == name).unwrap();
    let mut sim = Simulation::new(p).unwrap();
    let torque = p.operating_input_torque;
    sim.advance(t_hold, speed, torque, &[], None, |_| {})
        .unwrap();
    let times: Vec<f64> = (1..=1000)
        .map(|i| t_hold + 0.05 * i as f64 / 1000.0)
        .collect();
    let (mut lo, mut hi) = (f64::MAX, f64::MIN);
    sim.advance(t_hold + 0.05, speed, torque, &times, None, |s| {
        lo = lo.min(s.outputs[k]);
        hi = hi.max(s.outputs[k]);
    })
    .unwrap();
    hi - lo
}

/// The cage turns with the speed in a run from standstill too: the ball
/// passes vary the bearing stiffness as much as in a run that started at
/// the final speed (the cage-angle ratio is kinematic; it was 0 when the
/// initial speed was 0, which froze the cages).
#[test]
fn ball_passes_vary_the_bearing_stiffness_in_a_run_from_standstill() {
    let moving = Params::default();
    let standstill = Params {
        operating_input_speed: 0.0,
        ..moving.clone()
    };
    let speed = moving.operating_input_speed;
    for name in ["bearing.planet.stiffness", "bearing.sun.stiffness"] {
        let from_rest = range_after(&standstill, speed, 0.1, name);
        let steady = range_after(&moving, speed, 0.0, name);
        assert!(
            from_rest > 0.5 * steady && from_rest < 2.0 * steady,
            "{name}: range {from_rest:e} after a run-up from standstill, {steady:e} at speed"
        );
    }
}

#[test]
fn a_crack_the_constant_mesh_model_cannot_represent_is_named_in_a_note() {
    let constant = parse_config("mesh.model = \"constant\"").unwrap();
    let with = |gear: CrackedGear, depth: f64, p: &Params| Params {
        crack_gear: gear,
        crack_depth: depth,
        ..p.clone()
    };
    for (gear, name) in [
        (CrackedGear::Sun, "sun"),
        (CrackedGear::Planet, "planet"),
        (CrackedGear::Ring, "ring"),
    ] {
        let sim = Simulation::new(&with(gear, 1.8e-3, &constant)).unwrap();
        assert_eq!(sim.notes().len(), 1, "{:?}", sim.notes());
        let note = &sim.notes()[0];
        for words in [
            format!("crack.gear = {name}"),
            "crack.depth = 0.0018 m".to_string(),
            "mesh.model = constant".to_string(),
            "mesh.sun_planet_stiffness = 400000000 N/m".to_string(),
            "mesh.ring_planet_stiffness = 600000000 N/m".to_string(),
            "no tooth-by-tooth variation".to_string(),
        ] {
            assert!(note.contains(&words), "{note:?} does not say {words:?}");
        }
    }
    // Nothing to say without a crack, with a crack of no depth, or with the
    // mesh model that represents the crack.
    for p in [
        with(CrackedGear::None, 1.8e-3, &constant),
        with(CrackedGear::Sun, 0.0, &constant),
        with(CrackedGear::Sun, 1.8e-3, &Params::default()),
    ] {
        assert!(Simulation::new(&p).unwrap().notes().is_empty());
    }
    // What the note says holds: under the constant mesh model the cracked
    // run is the healthy one, sample for sample.
    let run = |p: &Params| {
        record(
            p,
            &RunSpec {
                settle: 0.0,
                duration: 0.02,
                sample_rate: 20_000.0,
                final_speed: p.operating_input_speed,
            },
        )
        .unwrap()
    };
    let healthy = run(&constant);
    let cracked = run(&with(CrackedGear::Sun, 1.8e-3, &constant));
    assert_eq!(healthy.series, cracked.series);
}

/// Communication points with held inputs keep the solver's first-same-as-last
/// stage (the right-hand side there is the one the last step ended with):
/// the run in 1e-4 s pieces agrees with the same pieces restarting the stage
/// (`invalidate`) to round-off, with one evaluation less per piece. When the
/// torque changes at each point the stage is recomputed, so both runs are one
/// and the same, evaluation for evaluation; a stage kept across that change
/// would be the old torque's and would move the state far beyond round-off.
#[test]
fn held_inputs_keep_the_first_stage_across_communication_points() {
    let p = Params::default();
    let pieces = 50;
    let run = |restart: bool, torque: &dyn Fn(usize) -> f64| {
        let mut sim = Simulation::new(&p).unwrap();
        for k in 0..pieces {
            if restart {
                sim.solver.invalidate();
            }
            let t = (k + 1) as f64 * 1e-4;
            sim.advance(t, p.operating_input_speed, torque(k), &[], None, |_| {})
                .unwrap();
        }
        (sim.solver.y.clone(), sim.solver.stats[2])
    };
    let scale = |y: &[f64]| y.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let held = |_: usize| p.operating_input_torque;
    let ((kept, kept_evals), (restarted, restarted_evals)) = (run(false, &held), run(true, &held));
    let gap = kept
        .iter()
        .zip(&restarted)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(gap <= 1e-9 * scale(&restarted), "{gap:e}");
    assert_eq!(kept_evals + pieces as u64 - 1, restarted_evals);
    let stepped = |k: usize| p.operating_input_torque + (k % 2) as f64;
    let (a, b) = (run(false, &stepped), run(true, &stepped));
    assert_eq!(a, b, "a changed input must restart the stage");
}
