//! The measurement chain (`measurement.cutoff`): its filter integrated as the
//! simulation integrates it, against the Butterworth transfer function in
//! closed form, and the model's own top mode read through it, attenuated as
//! that transfer function says.

use std::f64::consts::PI;

use planetary_gearbox::analysis::{amplitude_spectrum, peak_near, Spectrum, Window};
use planetary_gearbox::dynamics::{
    record, AntiAlias, Dopri5, Recording, RunSpec, Sampling, ANTI_ALIAS_ORDER,
};
use planetary_gearbox::params::Params;

/// The Butterworth low-pass of order N in closed form: |H| = 1/√(1 + (f/f_c)^2N)
/// and the phase of Π (−p_k)/(jω − p_k) over its poles
/// p_k = ω_c e^{jπ(2k + N − 1)/(2N)}.
fn butterworth(fc: f64, f: f64) -> (f64, f64) {
    let n = ANTI_ALIAS_ORDER;
    let gain = 1.0 / (1.0 + (f / fc).powi(2 * n as i32)).sqrt();
    let (wc, w) = (2.0 * PI * fc, 2.0 * PI * f);
    let phase: f64 = (1..=n)
        .map(|k| {
            let a = PI * (2 * k + n - 1) as f64 / (2 * n) as f64;
            let (pr, pi) = (wc * a.cos(), wc * a.sin());
            // arg(−p) − arg(jω − p)
            (-pi).atan2(-pr) - (w - pi).atan2(-pr)
        })
        .sum();
    (gain, phase)
}

/// Gain and phase of the filter integrated by the simulation's integrator
/// with a unit sine at `f` as input, from a least-squares fit of what
/// `read` takes from its states over whole periods once the start has died
/// away.
fn integrated_response(filter: &AntiAlias, f: f64, read: impl Fn(&[f64]) -> f64) -> (f64, f64) {
    let w = 2.0 * PI * f;
    let mut f_rhs = |t: f64, y: &[f64], dy: &mut [f64]| {
        let (z, dz) = (y.as_chunks().0, dy.as_chunks_mut().0);
        filter.derivative((w * t).sin(), &z[0], &mut dz[0]);
    };
    let period = 1.0 / f;
    let settle = (40.0 / filter.cutoff_hz()).max(10.0 * period);
    let h_max = period.min(1.0 / filter.cutoff_hz()) / 20.0;
    let mut solver = Dopri5::new(
        0.0,
        vec![0.0; ANTI_ALIAS_ORDER],
        1e-10,
        vec![1e-14; ANTI_ALIAS_ORDER],
        h_max,
    );
    let (mut s, mut c) = (0.0, 0.0);
    let samples = 4000;
    let span = 20.0 * period;
    let mut state = vec![0.0; ANTI_ALIAS_ORDER];
    for i in 0..samples {
        let t = settle + span * i as f64 / samples as f64;
        while solver.t < t {
            solver
                .step(&mut f_rhs, t, false, &Sampling::all_from(t))
                .unwrap();
        }
        solver.interpolate(t, &mut state);
        let y = read(&state);
        s += y * (w * t).sin();
        c += y * (w * t).cos();
    }
    let (a, b) = (2.0 * s / samples as f64, 2.0 * c / samples as f64);
    // y = a sin ωt + b cos ωt = G sin(ωt + φ)
    (a.hypot(b), b.atan2(a))
}

fn wrap(x: f64) -> f64 {
    (x + PI).rem_euclid(2.0 * PI) - PI
}

/// Recordings of `raw` as it is and read through a chain at `cutoff`.
fn raw_and_measured(raw: &Params, cutoff: f64, run: &RunSpec) -> (Recording, Recording) {
    let measured = Params {
        measurement_cutoff: cutoff,
        ..raw.clone()
    };
    (record(raw, run).unwrap(), record(&measured, run).unwrap())
}

/// The default set without a chain, and 60 ms of its steady running after
/// 30 ms of settling, sampled at `sample_rate` \[Hz\].
fn steady_raw_run(sample_rate: f64) -> (Params, RunSpec) {
    let raw = Params {
        measurement_cutoff: 0.0,
        ..Params::default()
    };
    let run = RunSpec {
        settle: 0.03,
        duration: 0.06,
        sample_rate,
        final_speed: raw.operating_input_speed,
    };
    (raw, run)
}

/// The amplitude spectrum of the output `name` of a recording at `rate`.
fn spectrum(rec: &Recording, name: &str, rate: f64) -> Spectrum {
    amplitude_spectrum(rec.series(name).unwrap(), rate, Window::Hann).unwrap()
}

/// The default set's mesh frequency at the speed of `p` [Hz]: 28 and 71 teeth.
fn mesh_frequency(p: &Params) -> f64 {
    28.0 * 71.0 / 99.0 * p.operating_input_speed / (2.0 * PI)
}

#[test]
fn the_integrated_filter_has_the_butterworth_gain_and_phase() {
    let fc = 2000.0;
    let filter = AntiAlias::butterworth(fc);
    for f in [200.0, 1000.0, 1570.0, 2000.0, 3000.0, 5000.0] {
        let (gain, phase) = integrated_response(&filter, f, AntiAlias::output);
        let (g, p) = butterworth(fc, f);
        assert!(
            (gain / g - 1.0).abs() < 1e-5,
            "{f} Hz: gain {gain} against {g}"
        );
        assert!(
            wrap(phase - p).abs() < 1e-5,
            "{f} Hz: phase {phase} against {p}"
        );
    }
    // Flat to 1 % up to the declared edge; −3 dB at the cut-off.
    assert!((butterworth(fc, filter.passband_edge_hz()).0 - 0.99).abs() < 1e-9);
    // The delay of the passband: the phase slope at low frequency.
    let (_, p) = butterworth(fc, 10.0);
    assert!((-p / (2.0 * PI * 10.0) / filter.group_delay_s() - 1.0).abs() < 1e-4);
}

/// A velocity and an acceleration read from their displacement's filter
/// (`AntiAlias::output_derivative`) are the filtered velocity and
/// acceleration: for the input sin ωt, the gain ω|H| and ω²|H| and the phase
/// of H advanced by π/2 and π.
#[test]
fn derivatives_read_from_the_filter_are_the_filtered_derivatives() {
    let fc = 2000.0;
    let filter = AntiAlias::butterworth(fc);
    for f in [200.0, 1570.0, 3000.0] {
        let w = 2.0 * PI * f;
        let (g, p) = butterworth(fc, f);
        for (order, scale, advance) in [(1, w, PI / 2.0), (2, w * w, PI)] {
            let read = |z: &[f64]| filter.output_derivative(z, order);
            let (gain, phase) = integrated_response(&filter, f, read);
            assert!(
                (gain / (scale * g) - 1.0).abs() < 1e-5,
                "{f} Hz, derivative {order}: gain {gain} against {}",
                scale * g
            );
            assert!(
                wrap(phase - p - advance).abs() < 1e-5,
                "{f} Hz, derivative {order}: phase {phase} against {}",
                p + advance
            );
        }
    }
}

/// The ring's acceleration is dominated by its mount mode near 22.6 kHz,
/// forced by the mesh harmonics about it. Read through a 10 kHz chain, the
/// strongest of those lines is attenuated as |H| says at its frequency, and
/// the lines in the passband are kept.
#[test]
fn the_top_mode_is_attenuated_as_the_transfer_function_says() {
    let cutoff = 10_000.0;
    let (raw, run) = steady_raw_run(200_000.0);
    let (raw_rec, measured_rec) = raw_and_measured(&raw, cutoff, &run);
    let rate = run.sample_rate;
    let (before, after) = (
        spectrum(&raw_rec, "ring.ay", rate),
        spectrum(&measured_rec, "ring.ay", rate),
    );
    let filter = AntiAlias::butterworth(cutoff);
    let mesh = mesh_frequency(&raw);
    // The strongest mesh harmonic between 20 and 25 kHz in the raw signal.
    let (n, f, a_raw) = (60..=75)
        .filter_map(|n| {
            let f = n as f64 * mesh;
            peak_near(&before, f, 20.0).map(|(fr, a)| (n, fr, a))
        })
        .fold((0, 0.0, 0.0), |m, x| if x.2 > m.2 { x } else { m });
    assert!(f > 20_000.0 && f < 25_000.0, "{n} f_m at {f} Hz");
    let (_, a_measured) = peak_near(&after, f, 20.0).unwrap();
    let expected = filter.gain(f);
    assert!(
        (a_measured / a_raw / expected - 1.0).abs() < 0.05,
        "{n} f_m = {f} Hz: {a_measured} / {a_raw} = {} against |H| = {expected}",
        a_measured / a_raw
    );
    // In the passband the lines pass unchanged (|H| = 1 − 1e-13 at f_m): the
    // sun's velocity, whose harmonics fall fast enough that the raw 200 kHz
    // samples fold nothing onto its mesh line (the ring's in-band
    // acceleration is too weak for that: its raw samples carry more folded
    // content there than signal).
    let sun = |rec| spectrum(rec, "sun.rotating.vy", rate);
    let (_, m_raw) = peak_near(&sun(&raw_rec), mesh, 20.0).unwrap();
    let (_, m_measured) = peak_near(&sun(&measured_rec), mesh, 20.0).unwrap();
    assert!(
        (m_measured / m_raw - 1.0).abs() < 0.01,
        "f_m: {m_measured} against {m_raw}"
    );
}

/// The filter states are part of the run's state: a run saved and restored
/// goes on bit-identically.
#[test]
fn a_saved_run_with_the_chain_goes_on_bit_identically() {
    use planetary_gearbox::dynamics::run::{Decoder, Encoder};
    use planetary_gearbox::dynamics::{Drive, Run};
    let p = Params {
        measurement_cutoff: 2000.0,
        ..Params::default()
    };
    let inputs = [p.operating_input_torque, p.operating_input_speed];
    let mut run = Run::start(&p, Drive::Prescribed, inputs).unwrap();
    run.advance(2e-3, inputs, None).unwrap();
    let mut e = Encoder::default();
    run.save(&mut e);
    let mut restored = Run::load(&p, Drive::Prescribed, &mut Decoder::new(&e.bytes), |_| {
        Ok(())
    })
    .unwrap();
    for k in 1..=5 {
        let t = 2e-3 + f64::from(k) * 1e-4;
        run.advance(t, inputs, None).unwrap();
        restored.advance(t, inputs, None).unwrap();
        assert_eq!(run.outputs(), restored.outputs());
    }
    // And the chain is in them: the sensor read through it differs from the raw one.
    let point_samples = Params {
        measurement_cutoff: 0.0,
        ..Params::default()
    };
    let mut raw = Run::start(&point_samples, Drive::Prescribed, inputs).unwrap();
    raw.advance(2.5e-3, inputs, None).unwrap();
    assert_ne!(raw.outputs(), run.outputs());
}

/// The step bounds itself to keep the filters stable (their own error
/// control sees to accuracy). A linear model (constant meshes and bearings)
/// steps long, and a 100 kHz chain on it stays finite and passes the band
/// unchanged.
#[test]
fn a_fast_chain_on_a_smooth_model_stays_resolved() {
    use planetary_gearbox::params::{BearingModel, MeshModel};
    let raw = Params {
        mesh_model: MeshModel::Constant,
        bearing_model: BearingModel::Constant,
        measurement_cutoff: 0.0,
        ..Params::default()
    };
    let run = RunSpec {
        settle: 0.02,
        duration: 0.03,
        sample_rate: 50_000.0,
        final_speed: raw.operating_input_speed,
    };
    let (a, b) = raw_and_measured(&raw, 1e5, &run);
    for (name, series) in b.names.iter().zip(&b.series) {
        assert!(series.iter().all(|x| x.is_finite()), "{name}");
    }
    // The chain's steps: at most 1/ω_c each.
    let span = run.settle + run.duration;
    assert!(b.stats[0] as f64 >= span * 2.0 * PI * 1e5);
    // In band (1 kHz, |H| = 1 − 1e-32) the sun's velocity is the raw one.
    let sun = |rec| spectrum(rec, "sun.rotating.vy", run.sample_rate);
    let mesh = mesh_frequency(&raw);
    let (_, x) = peak_near(&sun(&a), mesh, 40.0).unwrap();
    let (_, y) = peak_near(&sun(&b), mesh, 40.0).unwrap();
    assert!((y / x - 1.0).abs() < 1e-3, "{y} against {x}");
}

/// The ports' filter (`ports.cutoff`) takes the port outputs alone: the
/// strongest mesh harmonic of each (3 f_m for the sun's speed, the three
/// planets' sum) is attenuated as the Butterworth magnitude in closed form
/// says at it, while a vibration output stays the point value; and
/// `measurement.cutoff` alone leaves the ports as they are.
#[test]
fn the_ports_filter_takes_the_port_outputs_alone() {
    let cutoff = 800.0;
    let (raw, run) = steady_raw_run(50_000.0);
    let ports = Params {
        ports_cutoff: cutoff,
        ..raw.clone()
    };
    let vibration = Params {
        measurement_cutoff: cutoff,
        ..raw.clone()
    };
    let [raw_rec, ports_rec, vibration_rec] =
        [&raw, &ports, &vibration].map(|p| record(p, &run).unwrap());
    let rate = run.sample_rate;
    let mesh = mesh_frequency(&raw);
    // The spectrum about the mean (a speed's mean would leak over the lines).
    let about_mean = |rec: &Recording, name: &str| {
        let x = rec.series(name).unwrap();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let about: Vec<f64> = x.iter().map(|v| v - mean).collect();
        amplitude_spectrum(&about, rate, Window::Hann).unwrap()
    };
    for name in ["input_speed", "output_torque"] {
        let before = about_mean(&raw_rec, name);
        let (f, a_raw) = (1..=8)
            .filter_map(|n| peak_near(&before, n as f64 * mesh, 20.0))
            .fold((0.0, 0.0), |m, x| if x.1 > m.1 { x } else { m });
        let (_, a_ports) = peak_near(&about_mean(&ports_rec, name), f, 20.0).unwrap();
        let (_, a_vibration) = peak_near(&about_mean(&vibration_rec, name), f, 20.0).unwrap();
        let (gain, _) = butterworth(cutoff, f);
        println!(
            "{name} at {f:.1} Hz: through the ports filter {:.4} of the point value (|H| = {gain:.4}), through the vibration filter {:.6}",
            a_ports / a_raw,
            a_vibration / a_raw
        );
        assert!(
            (a_ports / a_raw / gain - 1.0).abs() < 0.03,
            "{name}: {a_ports} / {a_raw} against |H| = {gain}"
        );
        assert!(
            (a_vibration / a_raw - 1.0).abs() < 1e-9,
            "{name}: {a_vibration} against {a_raw}"
        );
    }
    // A vibration output differs from the point value by the integration's
    // error alone with the ports filtered, and by its filtering with the
    // vibration filtered.
    let from_raw = |rec: &Recording| {
        let (a, b) = (
            raw_rec.series("sun.vy").unwrap(),
            rec.series("sun.vy").unwrap(),
        );
        let norm = |x: &mut dyn Iterator<Item = f64>| x.map(|v| v * v).sum::<f64>().sqrt();
        norm(&mut a.iter().zip(b).map(|(x, y)| x - y)) / norm(&mut a.iter().copied())
    };
    let (ports_change, vibration_change) = (from_raw(&ports_rec), from_raw(&vibration_rec));
    println!("sun.vy off the point value: {ports_change:.2e} with the ports filtered, {vibration_change:.2e} with the vibration filtered");
    assert!(
        ports_change < 1e-2 && vibration_change > 0.1,
        "{ports_change} {vibration_change}"
    );
}
