//! The sample rate at which a signal's content is resolved in time.
//!
//! A lumped model's outputs carry every natural frequency the stiffness jumps of
//! the meshes excite, up to its highest mode. Samples taken at less than twice that
//! frequency fold the mode's content onto lower lines (aliasing): a peak, a
//! spectrum or an indicator from them describes the sampling, not the vibration.

use super::error::AnalysisError;
use super::validate::positive;

/// Samples per period of the highest frequency resolved: above Nyquist's 2 by a
/// margin, so that the top mode's line (widened by damping and by the window)
/// lies inside the band the samples represent, at 0.4 of the sample rate.
pub const SAMPLES_PER_PERIOD: f64 = 2.5;

/// The sample rate [Hz] that resolves content up to `highest_hz` [Hz]:
/// [`SAMPLES_PER_PERIOD`] times it, rounded up to a whole kHz so that the rates of
/// nearby parameter sets (and of the CLI and the FMU for one set) coincide.
///
/// ```
/// use planetary_gearbox::analysis::resolving_sample_rate;
/// // a model whose highest mode is 22.65 kHz: 56.62 kHz, rounded up
/// assert_eq!(resolving_sample_rate(22_648.5)?, 57_000.0);
/// # Ok::<(), planetary_gearbox::analysis::AnalysisError>(())
/// ```
pub fn resolving_sample_rate(highest_hz: f64) -> Result<f64, AnalysisError> {
    positive("highest_hz", highest_hz, "Hz")?;
    Ok((SAMPLES_PER_PERIOD * highest_hz / 1000.0).ceil() * 1000.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::{amplitude_spectrum, peak_near, Window};
    use std::f64::consts::TAU;

    /// A tone at the highest frequency appears at its own frequency in the
    /// resolving samples, and at the folded one, |f − fs|, in 20 kHz samples.
    #[test]
    fn the_top_mode_is_seen_where_it_is_and_folded_below_nyquist() {
        let f = 22_648.5;
        let tone = |fs: f64| -> Vec<f64> {
            // 2 s: the tone falls on a bin of both spectra
            (0..(2 * fs as usize))
                .map(|i| (TAU * f * i as f64 / fs).sin())
                .collect()
        };
        let fs = resolving_sample_rate(f).unwrap();
        assert!(fs > 2.0 * f);
        let resolved = amplitude_spectrum(&tone(fs), fs, Window::Hann).unwrap();
        let (at, amplitude) = peak_near(&resolved, f, 5.0).unwrap();
        assert!(
            (at - f).abs() < 1.0 && (amplitude - 1.0).abs() < 0.02,
            "{at} {amplitude}"
        );
        let folded = amplitude_spectrum(&tone(20_000.0), 20_000.0, Window::Hann).unwrap();
        let (at, _) = peak_near(&folded, (f - 20_000.0).abs(), 5.0).unwrap();
        assert!((at - 2_648.5).abs() < 1.0, "{at}");
    }

    #[test]
    fn bad_frequencies_name_the_argument() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = resolving_sample_rate(bad).unwrap_err().to_string();
            assert!(e.contains("highest_hz"), "{e}");
        }
    }
}
