//! The measurement chain: the anti-alias low-pass that an accelerometer's
//! conditioning and a data-acquisition system put before the sampler.
//!
//! The model's vibration has content far above any band a master samples: the
//! mesh stiffness steps at every tooth-pair change, so the accelerations'
//! mesh harmonics fall only as 1/n. Point samples fold all of it into the
//! band. With `measurement.cutoff` set, every vibration output (the body
//! motions, the mesh and support forces, the housing sensor: the outputs whose
//! [`super::OutputSpec::is_measured`] is true) passes an analog Butterworth
//! low-pass of order [`ORDER`] whose states are integrated with the equations
//! of motion, so whatever the sampling reads is band-limited first. A body's
//! velocities and accelerations are read from its displacements' filters as
//! their first and second time derivatives ([`AntiAlias::output_derivative`]):
//! the filter commutes with d/dt, so that is the filtered velocity and
//! acceleration, and 41 filters serve 77 signals. Stiffnesses, contact
//! states and ball counts are read as they are. The port quantities (the
//! shaft ends' torques and speeds) have a filter of their own with its own
//! cut-off, `ports.cutoff`, off by default: a master couples through the
//! ports, and a filter's delay enters its loop. Mechanically coupled at fine
//! steps (a shaft against an inertia) the ports want point values; a
//! controller closed over them at a long step wants them band-limited, or
//! it feeds back the drivetrain's modes folded to near the step's Nyquist
//! frequency (docs/fmu.md, "Coupling at long steps").

use std::f64::consts::PI;

use super::outputs::Measure;

/// The filter's order: four second-order sections.
pub const ORDER: usize = 8;
const SECTIONS: usize = ORDER / 2;

/// An analog Butterworth low-pass as a cascade of second-order sections, each
/// H_k(s) = ω_c² / (s² + 2 cos θ_k ω_c s + ω_c²) with θ_k = (2k − 1)π/(2N).
///
/// ```
/// use planetary_gearbox::dynamics::AntiAlias;
///
/// let filter = AntiAlias::butterworth(2000.0);
/// // |H| = 1/√(1 + (f/f_c)^16): −3 dB at the cut-off, 1 % low at 0.784 f_c.
/// assert!((filter.gain(2000.0) - 0.5f64.sqrt()).abs() < 1e-12);
/// assert!((filter.gain(filter.passband_edge_hz()) - 0.99).abs() < 1e-9);
/// // 160 dB per decade beyond it.
/// assert!(filter.gain(20_000.0) < 1.1e-8);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AntiAlias {
    /// Cut-off (−3 dB) \[Hz\].
    cutoff_hz: f64,
    /// ω_c² \[1/s²\].
    omega2: f64,
    /// Per section, 2 cos θ_k ω_c \[1/s\].
    damping: [f64; SECTIONS],
}

impl AntiAlias {
    /// The Butterworth low-pass of [`ORDER`] with its −3 dB point at `cutoff_hz`.
    pub fn butterworth(cutoff_hz: f64) -> AntiAlias {
        let omega = 2.0 * PI * cutoff_hz;
        AntiAlias {
            cutoff_hz,
            omega2: omega * omega,
            damping: std::array::from_fn(|k| {
                let theta = (2 * k + 1) as f64 * PI / (2 * ORDER) as f64;
                2.0 * theta.cos() * omega
            }),
        }
    }

    pub fn cutoff_hz(&self) -> f64 {
        self.cutoff_hz
    }

    /// The highest frequency the passband is flat to 1 % up to \[Hz\]:
    /// |H| = 0.99 there.
    pub fn passband_edge_hz(&self) -> f64 {
        self.frequency_at_gain(0.99)
    }

    /// Where |H| = `gain` (0 < gain < 1) \[Hz\]: f_c (1/gain² − 1)^(1/2N).
    fn frequency_at_gain(&self, gain: f64) -> f64 {
        self.cutoff_hz * (1.0 / (gain * gain) - 1.0).powf(1.0 / (2 * ORDER) as f64)
    }

    /// The lowest sample rate the filter protects \[Hz\], 2.56 f_c: sampled
    /// at it or faster, whatever folds onto the passband (up to
    /// [`Self::passband_edge_hz`]) comes from where |H| ≤ 1 %, so it enters
    /// attenuated a hundredfold or more. A communication step carries the
    /// band when it is at most the inverse.
    pub fn lowest_sample_rate_hz(&self) -> f64 {
        self.passband_edge_hz() + self.frequency_at_gain(0.01)
    }

    /// The filter with the widest band that `sample_rate_hz` protects: its
    /// [`Self::lowest_sample_rate_hz`] is `sample_rate_hz`.
    pub fn carried_by(sample_rate_hz: f64) -> AntiAlias {
        let per_cutoff = AntiAlias::butterworth(1.0).lowest_sample_rate_hz();
        AntiAlias::butterworth(sample_rate_hz / per_cutoff)
    }

    /// The complex response H(j 2π f), as (real, imaginary).
    pub fn response(&self, f_hz: f64) -> (f64, f64) {
        let w = 2.0 * PI * f_hz;
        let mut h = (1.0, 0.0);
        for d in self.damping {
            // ω_c² / (ω_c² − ω² + j d ω)
            let (re, im) = (self.omega2 - w * w, d * w);
            let norm = re * re + im * im;
            let section = (self.omega2 * re / norm, -self.omega2 * im / norm);
            h = (
                h.0 * section.0 - h.1 * section.1,
                h.0 * section.1 + h.1 * section.0,
            );
        }
        h
    }

    /// |H(j 2π f)|.
    pub fn gain(&self, f_hz: f64) -> f64 {
        let (re, im) = self.response(f_hz);
        re.hypot(im)
    }

    /// The group delay at low frequencies \[s\]: Σ 2 cos θ_k / ω_c, the delay
    /// of everything well inside the passband.
    pub fn group_delay_s(&self) -> f64 {
        self.damping.iter().sum::<f64>() / self.omega2
    }

    /// Filter states in the steady state of the ramp u + u̇ t at t = 0:
    /// section k's output lags the input by its delay τ_k = 2 cos θ_k / ω_c
    /// and every section moves at the rate u̇ (u̇ = 0: at rest at `u`). The
    /// filtered signal and its rate then start at the ramp's, delayed.
    pub fn steady(&self, u: f64, rate: f64, z: &mut [f64]) {
        let mut lag = 0.0;
        for (pair, d) in z.chunks_exact_mut(2).zip(self.damping) {
            lag += d / self.omega2;
            pair[0] = u - rate * lag;
            pair[1] = rate;
        }
    }

    /// dz/dt of one signal's states `z` (per section: output and its rate) for
    /// the input `u`.
    pub fn derivative(&self, u: f64, z: &[f64; ORDER], dz: &mut [f64; ORDER]) {
        let mut input = u;
        let (z, dz) = (z.as_chunks::<2>().0, dz.as_chunks_mut::<2>().0);
        for ((&[x, v], rate), d) in z.iter().zip(dz).zip(self.damping) {
            *rate = [v, self.omega2 * (input - x) - d * v];
            input = x;
        }
    }

    /// The filtered signal: the last section's output.
    pub fn output(z: &[f64]) -> f64 {
        z[ORDER - 2]
    }

    /// The filtered signal's first (`order` 1) or second (2) time
    /// derivative, from the last section's states: the filter's relative
    /// degree is [`ORDER`], so both are free of the input and equal the
    /// filtered derivatives of the input.
    pub fn output_derivative(&self, z: &[f64], order: usize) -> f64 {
        let (before, x, v) = (z[ORDER - 4], z[ORDER - 2], z[ORDER - 1]);
        match order {
            1 => v,
            _ => self.omega2 * (before - x) - self.damping[SECTIONS - 1] * v,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Butterworth response from its poles p_k = ω_c e^{jπ(2k + N − 1)/(2N)},
    /// H = Π (−p_k)/(jω − p_k): a second form of the same transfer function.
    fn from_poles(fc: f64, f: f64) -> (f64, f64) {
        let (wc, w) = (2.0 * PI * fc, 2.0 * PI * f);
        let mut h = (1.0, 0.0);
        for k in 1..=ORDER {
            let a = PI * (2 * k + ORDER - 1) as f64 / (2 * ORDER) as f64;
            let p = (wc * a.cos(), wc * a.sin());
            let num = (-p.0, -p.1);
            let den = (-p.0, w - p.1);
            let norm = den.0 * den.0 + den.1 * den.1;
            let q = (
                (num.0 * den.0 + num.1 * den.1) / norm,
                (num.1 * den.0 - num.0 * den.1) / norm,
            );
            h = (h.0 * q.0 - h.1 * q.1, h.0 * q.1 + h.1 * q.0);
        }
        h
    }

    #[test]
    fn sections_agree_with_the_poles_and_the_butterworth_magnitude() {
        let filter = AntiAlias::butterworth(2000.0);
        for f in [0.0, 100.0, 1000.0, 1570.0, 2000.0, 2500.0, 5000.0, 22_600.0] {
            let (re, im) = filter.response(f);
            let (pr, pi) = from_poles(2000.0, f);
            let scale = pr.hypot(pi);
            assert!((re - pr).abs() <= 1e-9 * scale && (im - pi).abs() <= 1e-9 * scale);
            let butterworth = 1.0 / (1.0 + (f / 2000.0f64).powi(2 * ORDER as i32)).sqrt();
            assert!((filter.gain(f) / butterworth - 1.0).abs() < 1e-9, "{f} Hz");
        }
    }

    /// Started in the steady state of a ramp, every section moves with the
    /// ramp and none accelerates: dz/dt = (u̇, 0) per section, so the filter
    /// stays on u + u̇ (t − τ) with τ the group delay.
    #[test]
    fn the_steady_start_rides_the_ramp_delayed_by_the_group_delay() {
        let filter = AntiAlias::butterworth(2000.0);
        let (u, rate) = (3.0e-6, 2.0e-3);
        let mut z = [0.0; ORDER];
        filter.steady(u, rate, &mut z);
        let mut dz = [0.0; ORDER];
        filter.derivative(u, &z, &mut dz);
        for pair in dz.chunks_exact(2) {
            assert!((pair[0] - rate).abs() < 1e-18 && pair[1].abs() < 1e-9 * rate);
        }
        let delayed = u - rate * filter.group_delay_s();
        assert!((AntiAlias::output(&z) - delayed).abs() < 1e-15);
        assert_eq!(filter.output_derivative(&z, 1), rate);
        assert!(filter.output_derivative(&z, 2).abs() < 1e-9 * rate);
    }

    /// Sampled at the lowest protected rate, the frequency folding onto the
    /// passband edge is attenuated to 1 %, from the Butterworth magnitude.
    #[test]
    fn the_lowest_protected_rate_folds_one_percent_onto_the_band_edge() {
        let filter = AntiAlias::butterworth(2000.0);
        let fs = filter.lowest_sample_rate_hz();
        let folded = fs - filter.passband_edge_hz();
        let butterworth = 1.0 / (1.0 + (folded / 2000.0f64).powi(2 * ORDER as i32)).sqrt();
        assert!((butterworth - 0.01).abs() < 1e-12);
        assert!((fs / 2000.0 - 2.5621).abs() < 1e-4, "{fs}");
        let carried = AntiAlias::carried_by(fs);
        assert!((carried.cutoff_hz() - 2000.0).abs() < 1e-9);
    }

    #[test]
    fn group_delay_is_the_phase_slope_at_low_frequency() {
        let filter = AntiAlias::butterworth(2000.0);
        let df = 1.0;
        let phase = |f: f64| {
            let (re, im) = filter.response(f);
            im.atan2(re)
        };
        let slope = -(phase(df) - phase(0.0)) / (2.0 * PI * df);
        assert!((slope / filter.group_delay_s() - 1.0).abs() < 1e-6);
    }
}

/// The measurement chain of a run: one filter per filtered output, its
/// states in the integrator's state after the mechanical ones, and the
/// outputs read as derivatives of a filtered one.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Chain {
    signals: Vec<Signal>,
    /// Outputs read as a derivative: (output, signal, order).
    derivatives: Vec<(usize, usize, usize)>,
    /// Where the filter states start in the integrator's state.
    offset: usize,
}

/// One filtered output.
#[derive(Debug, Clone, PartialEq)]
struct Signal {
    /// Its index in the output table.
    output: usize,
    /// The output that is its first derivative (which starts its filter
    /// moving), if there is one.
    rate: Option<usize>,
    filter: AntiAlias,
}

impl Chain {
    /// The chain `p` asks for, its states from `offset` on, for the outputs
    /// of `specs`: the vibration signals through `measurement.cutoff`'s
    /// filter, the ports through `ports.cutoff`'s (a cut-off of 0: no filter;
    /// none at all: no chain).
    pub(super) fn new(
        p: &crate::params::Params,
        specs: &[super::OutputSpec],
        offset: usize,
    ) -> Option<Chain> {
        let filter_of = |measure: Measure| {
            let cutoff = match measure {
                Measure::Filtered => p.measurement_cutoff,
                Measure::Port => p.ports_cutoff,
                _ => 0.0,
            };
            (cutoff > 0.0).then(|| AntiAlias::butterworth(cutoff))
        };
        let filtered: Vec<(usize, AntiAlias)> = (0..specs.len())
            .filter_map(|i| Some((i, filter_of(specs[i].measure)?)))
            .collect();
        if filtered.is_empty() {
            return None;
        }
        let signal = |base: usize| filtered.iter().position(|&(j, _)| j == base);
        let derivatives: Vec<(usize, usize, usize)> = (0..specs.len())
            .filter_map(|i| match specs[i].measure {
                Measure::Derivative { base, order } => Some((i, signal(base)?, order)),
                _ => None,
            })
            .collect();
        let rate = |k: usize| {
            derivatives
                .iter()
                .find(|&&(_, s, order)| s == k && order == 1)
                .map(|&(i, _, _)| i)
        };
        Some(Chain {
            signals: filtered
                .iter()
                .enumerate()
                .map(|(k, &(output, filter))| Signal {
                    output,
                    rate: rate(k),
                    filter,
                })
                .collect(),
            derivatives,
            offset,
        })
    }

    /// The longest step that integrates the filters stably \[s\]: 1/ω_c of
    /// the highest cut-off, well inside the explicit Runge–Kutta stages'
    /// stability region for every pole of the filter (it ends near
    /// h ω_c = 3); the error control of the filter states sees to their
    /// accuracy.
    pub(super) fn max_step(&self) -> f64 {
        let top = self
            .signals
            .iter()
            .fold(0.0, |m: f64, s| m.max(s.filter.cutoff_hz()));
        1.0 / (2.0 * PI * top)
    }

    /// Absolute tolerances of the filter states: per section, its output on
    /// the scale `scale(unit)` of its signal's unit and its rate on that
    /// times its ω_c (the scale of the band's content).
    pub(super) fn tolerances(
        &self,
        specs: &[super::OutputSpec],
        scale: impl Fn(&str) -> f64,
    ) -> Vec<f64> {
        self.signals
            .iter()
            .flat_map(|signal| {
                let s = scale(specs[signal.output].unit);
                let omega = 2.0 * PI * signal.filter.cutoff_hz();
                (0..SECTIONS).flat_map(move |_| [s, s * omega])
            })
            .collect()
    }

    /// How many states the chain adds.
    pub(super) fn states(&self) -> usize {
        self.signals.len() * ORDER
    }

    fn span(&self, k: usize) -> std::ops::Range<usize> {
        let start = self.offset + k * ORDER;
        start..start + ORDER
    }

    /// The filter states' derivatives in `dy` for the raw `outputs` at the
    /// state `y`.
    pub(super) fn derivative(&self, outputs: &[f64], y: &[f64], dy: &mut [f64]) {
        let states = self.offset..self.offset + self.states();
        let z = y[states.clone()].as_chunks::<ORDER>().0;
        let dz = dy[states].as_chunks_mut::<ORDER>().0;
        for ((signal, z), dz) in self.signals.iter().zip(z).zip(dz) {
            signal.filter.derivative(outputs[signal.output], z, dz);
        }
    }

    /// The measured outputs read through their filters (states in `y`).
    pub(super) fn read(&self, y: &[f64], outputs: &mut [f64]) {
        for (k, signal) in self.signals.iter().enumerate() {
            outputs[signal.output] = AntiAlias::output(&y[self.span(k)]);
        }
        for &(i, k, order) in &self.derivatives {
            let filter = &self.signals[k].filter;
            outputs[i] = filter.output_derivative(&y[self.span(k)], order);
        }
    }

    /// The filtered value of output `i` at the state `y`, as [`Chain::read`]
    /// gives it, if the chain filters it (`None` for an output read as it is).
    pub(super) fn read_one(&self, y: &[f64], i: usize) -> Option<f64> {
        let (k, order) = self.source(i)?;
        let z = &y[self.span(k)];
        Some(match order {
            0 => AntiAlias::output(z),
            _ => self.signals[k].filter.output_derivative(z, order),
        })
    }

    /// The filter states [`Chain::read_one`] reads output `i` from, if the
    /// chain filters it.
    pub(super) fn states_of(&self, i: usize) -> Option<std::ops::Range<usize>> {
        self.source(i).map(|(k, _)| self.span(k))
    }

    /// The signal output `i` is read from and the derivative it is of that
    /// signal (0: the signal itself).
    fn source(&self, i: usize) -> Option<(usize, usize)> {
        if let Some(k) = self.signals.iter().position(|s| s.output == i) {
            return Some((k, 0));
        }
        let &(_, k, order) = self.derivatives.iter().find(|d| d.0 == i)?;
        Some((k, order))
    }

    /// Every filter in the steady state of its output's value and rate in
    /// `outputs` (a signal without a rate output: at rest at its value).
    pub(super) fn start(&self, outputs: &[f64], y: &mut [f64]) {
        for (k, signal) in self.signals.iter().enumerate() {
            let rate = signal.rate.map_or(0.0, |r| outputs[r]);
            signal
                .filter
                .steady(outputs[signal.output], rate, &mut y[self.span(k)]);
        }
    }
}
