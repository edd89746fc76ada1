//! The in-band accuracy measure: what an accelerometer and an analysis see of the
//! outputs, against a reference run at tolerance 1e-9.
//!
//! In band means below `BAND_HZ` (10 kHz, a bench accelerometer's range): every
//! mesh-harmonic line n f_m below it with at least 1 % of the strongest such line
//! of its signal (amplitude spectrum, Hann window), and the peak of the signal
//! low-passed at it (an ideal filter: the spectrum above the band set to zero).
//! The statistics of content above the band (the top modes' ringing at every
//! tooth-pair change) are not in it: they follow the tolerance far more, and no
//! bench sensor passes them.

use planetary_gearbox::analysis::{amplitude_spectrum, peak_near, Window};
use planetary_gearbox::dynamics::{record, resolving_sample_rate, Recording, RunSpec};
use planetary_gearbox::params::Params;
use rustfft::{num_complex::Complex, FftPlanner};

const BAND_HZ: f64 = 10_000.0;

/// The outputs compared: the paper's velocities, the housing sensor, a mesh force.
const OUTPUTS: [&str; 5] = [
    "sun.rotating.vy",
    "planet[1].vy",
    "ring.rotating.vy",
    "sensor.acceleration",
    "mesh.sun_planet[1].force",
];

fn run(p: &Params) -> (Recording, f64) {
    let rate = resolving_sample_rate(p).unwrap();
    let spec = RunSpec {
        settle: 0.2,
        duration: 0.5,
        sample_rate: rate,
        final_speed: p.operating_input_speed,
    };
    (record(p, &spec).unwrap(), rate)
}

/// Amplitudes of the mesh harmonics below the band.
fn mesh_lines(x: &[f64], rate: f64, mesh_hz: f64) -> Vec<f64> {
    let spectrum = amplitude_spectrum(x, rate, Window::Hann).unwrap();
    (1..)
        .map(|n| f64::from(n) * mesh_hz)
        .take_while(|&f| f < BAND_HZ)
        .map(|f| peak_near(&spectrum, f, 2.0).map_or(0.0, |(_, a)| a))
        .collect()
}

/// Peak of `x` after an ideal low-pass at the band edge.
fn band_limited_peak(x: &[f64], rate: f64) -> f64 {
    let n = x.len();
    let mut planner = FftPlanner::new();
    let mut buf: Vec<Complex<f64>> = x.iter().map(|&v| Complex::new(v, 0.0)).collect();
    planner.plan_fft_forward(n).process(&mut buf);
    for (k, c) in buf.iter_mut().enumerate() {
        let f = k.min(n - k) as f64 * rate / n as f64;
        if f > BAND_HZ {
            *c = Complex::new(0.0, 0.0);
        }
    }
    planner.plan_fft_inverse(n).process(&mut buf);
    buf.iter().fold(0.0, |m, c| m.max(c.re.abs() / n as f64))
}

/// The worst relative error of the in-band lines and of the band-limited peak of
/// each output, `run` against `reference`.
fn in_band_errors(
    reference: &(Recording, f64),
    run: &(Recording, f64),
    mesh_hz: f64,
) -> Vec<(String, f64, f64)> {
    OUTPUTS
        .iter()
        .map(|&name| {
            let (x_ref, x) = (
                reference.0.series(name).unwrap(),
                run.0.series(name).unwrap(),
            );
            let (l_ref, l) = (
                mesh_lines(x_ref, reference.1, mesh_hz),
                mesh_lines(x, run.1, mesh_hz),
            );
            let strongest = l_ref.iter().fold(0.0f64, |m, &a| m.max(a));
            let line_error = l_ref
                .iter()
                .zip(&l)
                .filter(|(a, _)| **a >= 0.01 * strongest)
                .fold(0.0f64, |m, (a, b)| m.max((b / a - 1.0).abs()));
            let peak_error =
                (band_limited_peak(x, run.1) / band_limited_peak(x_ref, reference.1) - 1.0).abs();
            (name.to_string(), line_error, peak_error)
        })
        .collect()
}

#[test]
fn at_the_default_tolerance_the_in_band_lines_and_peaks_are_within_one_percent_of_the_reference() {
    let p = Params::default();
    let reference = run(&Params {
        simulation_tolerance: 1e-9,
        ..p.clone()
    });
    let default = run(&p);
    assert_eq!(reference.1, default.1, "one sample rate for both");
    // f_m = z_s z_r/(z_s + z_r) f_s, written out: 28·71/99 · 1000/60.
    let mesh_hz = 28.0 * 71.0 / 99.0 * 1000.0 / 60.0;
    for (name, line, peak) in in_band_errors(&reference, &default, mesh_hz) {
        println!(
            "tolerance {:e}: {name:<26} worst in-band line {:.3} %, band-limited peak {:.4} %",
            p.simulation_tolerance,
            100.0 * line,
            100.0 * peak
        );
        assert!(
            line < 0.01,
            "{name}: an in-band line is {:.2} % off",
            100.0 * line
        );
        assert!(
            peak < 0.01,
            "{name}: the band-limited peak is {:.2} % off",
            100.0 * peak
        );
    }
}

/// The ideal low-pass keeps a tone below the band and removes one above it.
#[test]
fn the_band_limit_keeps_what_is_below_the_band_and_removes_what_is_above() {
    let rate = 57_000.0;
    let x: Vec<f64> = (0..57_000)
        .map(|i| {
            let t = f64::from(i) / rate;
            0.5 * (std::f64::consts::TAU * 1_000.0 * t).sin()
                + 2.0 * (std::f64::consts::TAU * 22_000.0 * t).sin()
        })
        .collect();
    let peak = band_limited_peak(&x, rate);
    assert!((peak - 0.5).abs() < 1e-3, "{peak}");
}
