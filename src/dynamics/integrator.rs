//! Dormand–Prince 5(4) with error control, dense output and stepping onto
//! known discontinuities.
//!
//! The mesh stiffness jumps where tooth pairs enter and leave contact. Those
//! instants are known in advance from the kinematics, so the integrator ends
//! a step exactly on the next one: every step sees a smooth right-hand side
//! and the embedded error estimate stays valid. The right-hand side is
//! evaluated just before the jump at the end of such a step and just after it
//! at the start of the next (the first-same-as-last stage is not reused
//! across a jump).
//!
//! Dense output (Hairer, Nørsett & Wanner, the 4th-order continuous
//! extension of DOPRI5) gives the state at any instant inside a step, so the
//! outputs do not depend on how often they are sampled.

use super::codec::{DecodeError, Decoder, Encoder};

/// Absolute time offset used to evaluate one-sided limits at a jump \[s\].
const ONE_SIDED: f64 = 1e-12;

const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// 5th-order weights minus 4th-order weights.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// Exponents of the PI step-size controller: α = 1/5 − 0.75 β, β = 0.04.
const PI_BETA: f64 = 0.04;
const PI_ALPHA: f64 = 0.2 - 0.75 * PI_BETA;

/// Dense-output coefficients.
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// Why integration stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrationError {
    #[error("the solution diverged at t = {time} s: {what}")]
    Diverged { time: f64, what: String },
    #[error("step size underflow at t = {time} s (h = {step} s): the problem is too stiff for tolerance {tolerance}")]
    StepUnderflow {
        time: f64,
        step: f64,
        tolerance: f64,
    },
}

/// What the next step's dense output must serve: the first instant
/// [`Dopri5::interpolate`] will be asked for inside a step, and the
/// components it will be asked for there.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampling {
    /// The next instant to be sampled \[s\] (f64::NEG_INFINITY: every step).
    pub from: f64,
    /// The components read between step ends (the others are NaN there).
    pub components: std::ops::Range<usize>,
}

impl Sampling {
    /// Every component (a range past the end stops at it).
    pub const EVERY_COMPONENT: std::ops::Range<usize> = 0..usize::MAX;

    /// Every component, from the instant `from` on.
    pub fn all_from(from: f64) -> Sampling {
        Sampling {
            from,
            components: Sampling::EVERY_COMPONENT,
        }
    }
}

/// The integrator's whole state: enough to continue bit-identically.
#[derive(Debug, Clone, PartialEq)]
pub struct Dopri5 {
    pub t: f64,
    pub y: Vec<f64>,
    /// Step size to try next \[s\].
    pub h: f64,
    pub rtol: f64,
    pub atol: Vec<f64>,
    /// Where the second group of components begins (e.g. a measurement
    /// chain's filter states): each group's error is measured apart, so that
    /// neither dilutes the other's, and the step answers to the worse.
    group: usize,
    /// Largest step allowed \[s\].
    pub h_max: f64,
    /// Stage derivatives; `k[0]` holds f(t, y) when `k1_valid`.
    k: [Vec<f64>; 7],
    k1_valid: bool,
    /// The last step ended on a jump: evaluate f just after it.
    after_jump: bool,
    /// Error norm of the last accepted step, and whether the last try was rejected.
    err_old: f64,
    rejected: bool,
    ytmp: Vec<f64>,
    ynew: Vec<f64>,
    /// Per component, the dense output's Σ_j c_j k_j or the error
    /// estimate's squared scaled error.
    sum: Vec<f64>,
    /// Dense-output polynomial of the last step, and its \[t0, t1\].
    dense: Vec<[f64; 5]>,
    pub last_step: (f64, f64),
    /// Whether `dense` is the last step's: it is built only for a step that
    /// holds an instant to be sampled, and only for the components asked
    /// for (see [`Dopri5::step`]).
    dense_built: bool,
    /// The components whose polynomial `dense` holds for the last step.
    dense_components: std::ops::Range<usize>,
    /// Steps taken and rejected, right-hand-side evaluations.
    pub stats: [u64; 3],
}

impl Dopri5 {
    /// A solver at (t, y) with relative tolerance `rtol`, absolute
    /// tolerances per component and the largest step `h_max` \[s\].
    pub fn new(t: f64, y: Vec<f64>, rtol: f64, atol: Vec<f64>, h_max: f64) -> Dopri5 {
        let n = y.len();
        Dopri5 {
            t,
            y,
            h: h_max,
            rtol,
            atol,
            group: n,
            h_max,
            k: std::array::from_fn(|_| vec![0.0; n]),
            k1_valid: false,
            after_jump: false,
            err_old: 1e-4,
            rejected: false,
            ytmp: vec![0.0; n],
            ynew: vec![0.0; n],
            sum: vec![0.0; n],
            dense: vec![[0.0; 5]; n],
            last_step: (t, t),
            dense_built: false,
            dense_components: 0..n,
            stats: [0; 3],
        }
    }

    /// Measures the error of the components from `m` on apart from the first
    /// `m` (the RMS of each group, the step controlled by the larger).
    pub fn control_apart(&mut self, m: usize) {
        self.group = m.min(self.y.len());
    }

    /// Forgets the stored derivative (after the state or the inputs changed).
    pub fn invalidate(&mut self) {
        self.k1_valid = false;
    }

    /// Advances one accepted step, not beyond `t_stop`; `t_stop` is a jump of
    /// the right-hand side when `jump` is true. Returns the new time.
    ///
    /// The step's dense output is built only if the step reaches
    /// `sampling.from`, the next instant [`Dopri5::interpolate`] will be
    /// asked for, and only for `sampling.components`: between two samples a
    /// master reads at its communication points lie some ten steps, and
    /// building the polynomial of every state, the measurement chain's
    /// filters' too, costs more than a tenth of an evaluation per step; a
    /// running analysis of one filtered signal between them needs its
    /// filter's eight states, not 364.
    pub fn step(
        &mut self,
        f: &mut impl FnMut(f64, &[f64], &mut [f64]),
        t_stop: f64,
        jump: bool,
        sampling: &Sampling,
    ) -> Result<f64, IntegrationError> {
        if !self.k1_valid {
            let t = if self.after_jump {
                self.t + ONE_SIDED
            } else {
                self.t
            };
            f(t, &self.y, &mut self.k[0]);
            self.stats[2] += 1;
        }
        let resolution = 1e-15 * self.t.abs().max(1.0);
        if t_stop - self.t <= resolution {
            // A stop within the resolution of the time itself (an event on a
            // communication point): step onto it without integrating, the
            // state cannot change over it.
            self.t = self.t.max(t_stop);
            self.after_jump = jump;
            self.k1_valid = self.k1_valid && !jump;
            return Ok(self.t);
        }
        loop {
            let reaching = self.t + self.h >= t_stop;
            let h = if reaching {
                t_stop - self.t
            } else {
                self.h.min(self.h_max)
            };
            if h <= resolution {
                return Err(IntegrationError::StepUnderflow {
                    time: self.t,
                    step: h,
                    tolerance: self.rtol,
                });
            }
            for s in 1..7 {
                let y = &self.y[..];
                weighted_sum(&A[s][..s], &self.k, &mut self.ytmp, 0, |i, acc| {
                    y[i] + h * acc
                });
                let mut ts = self.t + C[s] * h;
                if reaching && jump && C[s] == 1.0 {
                    ts -= ONE_SIDED;
                }
                f(ts, &self.ytmp, &mut self.k[s]);
                self.stats[2] += 1;
            }
            // The last stage is evaluated at the new solution (A[6] = b).
            std::mem::swap(&mut self.ynew, &mut self.ytmp);
            let err = self.error_norm(h);
            if !err.is_finite() {
                return Err(IntegrationError::Diverged {
                    time: self.t,
                    what: "non-finite state or error estimate".into(),
                });
            }
            if err <= 1.0 {
                let t_new = if reaching { t_stop } else { self.t + h };
                self.dense_built = t_new >= sampling.from;
                if self.dense_built {
                    let n = self.y.len();
                    let c = &sampling.components;
                    self.dense_components = c.start.min(n)..c.end.min(n);
                    self.build_dense(h);
                }
                self.last_step = (self.t, self.t + h);
                self.t = t_new;
                std::mem::swap(&mut self.y, &mut self.ynew);
                // PI step-size control (Gustafsson; the DOPRI5 constants of
                // Hairer & Wanner): damps the accept/reject oscillation at the
                // stability limit. No growth right after a rejection.
                let err = err.max(1e-10);
                let mut grow =
                    (0.9 * err.powf(-PI_ALPHA) * self.err_old.powf(PI_BETA)).clamp(0.2, 5.0);
                if self.rejected {
                    grow = grow.min(1.0);
                }
                self.err_old = err.max(1e-4);
                self.rejected = false;
                if !reaching || grow < 1.0 {
                    self.h = (h * grow).min(self.h_max);
                }
                // First same as last, except across a jump.
                self.after_jump = reaching && jump;
                self.k1_valid = !self.after_jump;
                if self.k1_valid {
                    self.k.swap(0, 6);
                }
                self.stats[0] += 1;
                return Ok(self.t);
            }
            self.stats[1] += 1;
            self.rejected = true;
            self.h = h * (0.9 * err.powf(-PI_ALPHA)).clamp(0.2, 1.0);
        }
    }

    /// The error norm of the step just tried: the RMS of the scaled error
    /// estimate h Σ_j E_j k_j over each group of components, the larger.
    fn error_norm(&mut self, h: f64) -> f64 {
        let (y, ynew, atol, rtol) = (&self.y[..], &self.ynew[..], &self.atol[..], self.rtol);
        // Each component's squared scaled error, in the same pass as its sum.
        weighted_sum(&E, &self.k, &mut self.sum, 0, |i, e| {
            let scale = atol[i] + rtol * y[i].abs().max(ynew[i].abs());
            (h * e / scale).powi(2)
        });
        let rms = |squares: &[f64]| {
            if squares.is_empty() {
                return 0.0;
            }
            (squares.iter().sum::<f64>() / squares.len() as f64).sqrt()
        };
        let (first, second) = self.sum.split_at(self.group);
        rms(first).max(rms(second))
    }

    fn build_dense(&mut self, h: f64) {
        let c = self.dense_components.clone();
        weighted_sum(&D, &self.k, &mut self.sum[c.clone()], c.start, |_, acc| acc);
        for i in c {
            let y0 = self.y[i];
            let dy = self.ynew[i] - y0;
            let bspl = h * self.k[0][i] - dy;
            let end_slope = dy - h * self.k[6][i] - bspl;
            self.dense[i] = [y0, dy, bspl, end_slope, h * self.sum[i]];
        }
    }

    /// The state at `t` in the last step: its end state from its end on,
    /// inside it the dense output of the components it was built for
    /// (NaN for the others, which were not asked for). A step built
    /// without its dense output (one that ended before the `sampling.from`
    /// it was taken with) is asked only for its end.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        if t >= self.t || !self.dense_built {
            debug_assert!(
                t >= self.t,
                "dense output of a step without one, at t = {t}"
            );
            out.copy_from_slice(&self.y);
            return;
        }
        let (t0, t1) = self.last_step;
        let s = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
        let s1 = 1.0 - s;
        let c = self.dense_components.clone();
        out[..c.start].fill(f64::NAN);
        out[c.end..].fill(f64::NAN);
        for (o, r) in out[c.clone()].iter_mut().zip(&self.dense[c]) {
            *o = r[0] + s * (r[1] + s1 * (r[2] + s * (r[3] + s1 * r[4])));
        }
    }
}

/// `out[i]` = `finish(from + i, Σ_j c_j k_j[from + i])` over the
/// coefficients `c` (one to seven), summed in the order of j. One pass over
/// the components with the stages' sum held in a register: the sum is the
/// same, bit for bit, as a pass per stage, at a third of the loads and
/// stores.
fn weighted_sum(
    c: &[f64],
    k: &[Vec<f64>; 7],
    out: &mut [f64],
    from: usize,
    finish: impl Fn(usize, f64) -> f64,
) {
    match c.len() {
        1 => combine::<1>(c, k, out, from, finish),
        2 => combine::<2>(c, k, out, from, finish),
        3 => combine::<3>(c, k, out, from, finish),
        4 => combine::<4>(c, k, out, from, finish),
        5 => combine::<5>(c, k, out, from, finish),
        6 => combine::<6>(c, k, out, from, finish),
        _ => combine::<7>(c, k, out, from, finish),
    }
}

/// [`weighted_sum`] over the first `N` stages, `N` known to the compiler so
/// that it unrolls the stages and vectorises over the components.
fn combine<const N: usize>(
    c: &[f64],
    k: &[Vec<f64>; 7],
    out: &mut [f64],
    from: usize,
    finish: impl Fn(usize, f64) -> f64,
) {
    let n = out.len();
    let c: [f64; N] = std::array::from_fn(|j| c[j]);
    let k: [&[f64]; N] = std::array::from_fn(|j| &k[j][from..from + n]);
    for (i, o) in out.iter_mut().enumerate() {
        let mut acc = c[0] * k[0][i];
        for j in 1..N {
            acc += c[j] * k[j][i];
        }
        *o = finish(from + i, acc);
    }
}

impl Dopri5 {
    /// Writes the whole integrator state (continuation is bit-identical).
    pub fn save(&self, e: &mut Encoder) {
        let n = self.y.len();
        e.u64(n as u64);
        e.f64(self.t);
        e.f64s(&self.y);
        e.f64(self.h);
        e.f64(self.rtol);
        e.f64s(&self.atol);
        e.f64(self.h_max);
        for k in &self.k {
            e.f64s(k);
        }
        e.bool(self.k1_valid);
        e.bool(self.after_jump);
        e.f64(self.err_old);
        e.bool(self.rejected);
        let dense: Vec<f64> = self.dense.iter().flatten().copied().collect();
        e.f64s(&dense);
        e.f64(self.last_step.0);
        e.f64(self.last_step.1);
        e.bool(self.dense_built);
        e.u64(self.dense_components.start as u64);
        e.u64(self.dense_components.end as u64);
        for s in self.stats {
            e.u64(s);
        }
    }

    /// Restores a state written by [`Dopri5::save`] for a system of the same size.
    pub fn load(&mut self, d: &mut Decoder<'_>) -> Result<(), DecodeError> {
        let n = self.y.len();
        let stored = d.u64()?;
        if stored != n as u64 {
            return Err(DecodeError(format!(
                "integrator of {stored} states, the model has {n}"
            )));
        }
        self.t = d.f64()?;
        self.y = d.f64s(n)?;
        self.h = d.f64()?;
        self.rtol = d.f64()?;
        self.atol = d.f64s(n)?;
        self.h_max = d.f64()?;
        for k in self.k.iter_mut() {
            *k = d.f64s(n)?;
        }
        self.k1_valid = d.bool()?;
        self.after_jump = d.bool()?;
        self.err_old = d.f64()?;
        self.rejected = d.bool()?;
        let dense = d.f64s(5 * n)?;
        for (slot, chunk) in self.dense.iter_mut().zip(dense.chunks(5)) {
            slot.copy_from_slice(chunk);
        }
        self.last_step = (d.f64()?, d.f64()?);
        self.dense_built = d.bool()?;
        let (start, end) = (d.u64()?, d.u64()?);
        if start > end || end > n as u64 {
            return Err(DecodeError(format!(
                "dense output of components {start}..{end}, the model has {n}"
            )));
        }
        self.dense_components = start as usize..end as usize;
        for s in self.stats.iter_mut() {
            *s = d.u64()?;
        }
        let finite = self
            .y
            .iter()
            .chain(self.k.iter().flatten())
            .chain(self.dense.iter().flatten())
            .chain([&self.t, &self.err_old, &self.last_step.0, &self.last_step.1])
            .all(|x| x.is_finite());
        if !finite {
            return Err(DecodeError("non-finite integrator state".into()));
        }
        // The step controls must be usable: positive step sizes and
        // tolerances, a non-negative previous error norm.
        let positive = [self.h, self.h_max, self.rtol]
            .iter()
            .chain(&self.atol)
            .all(|x| x.is_finite() && *x > 0.0);
        if !positive || self.err_old < 0.0 {
            return Err(DecodeError(
                "integrator step size, tolerance or error norm not positive and finite".into(),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y'' = −ω² y as a first-order system.
    fn oscillator(w: f64) -> impl FnMut(f64, &[f64], &mut [f64]) {
        move |_t, y, d| {
            d[0] = y[1];
            d[1] = -w * w * y[0];
        }
    }

    #[test]
    fn oscillator_meets_its_tolerance_and_dense_output_is_accurate() {
        let w = 2.0 * std::f64::consts::PI * 50.0;
        let mut s = Dopri5::new(0.0, vec![1.0, 0.0], 1e-9, vec![1e-12, 1e-9], 1e-3);
        let mut f = oscillator(w);
        let mut worst_dense: f64 = 0.0;
        while s.t < 0.1 {
            s.step(&mut f, 0.1, false, &Sampling::all_from(f64::NEG_INFINITY))
                .unwrap();
            let (t0, t1) = s.last_step;
            let mut y = [0.0; 2];
            for k in 1..4 {
                let t = t0 + (t1 - t0) * k as f64 / 4.0;
                s.interpolate(t, &mut y);
                worst_dense = worst_dense.max((y[0] - (w * t).cos()).abs());
            }
        }
        assert!((s.y[0] - (w * 0.1).cos()).abs() < 1e-7, "{}", s.y[0]);
        // The 4th-order continuous extension stays close to the step accuracy.
        assert!(worst_dense < 1e-7, "dense output error {worst_dense}");
    }

    /// Building the dense output only for the steps that hold a sample
    /// changes nothing else: the same steps, the same samples to the bit,
    /// against building it for every step.
    #[test]
    fn samples_are_the_same_with_the_dense_output_built_only_where_they_fall() {
        let w = 2.0 * std::f64::consts::PI * 50.0;
        let samples: Vec<f64> = (1..=40).map(|i| 0.0025 * f64::from(i)).collect();
        let run = |lazy: bool| {
            let mut s = Dopri5::new(0.0, vec![1.0, 0.0], 1e-9, vec![1e-12, 1e-9], 1e-4);
            let mut f = oscillator(w);
            let mut out = Vec::new();
            for &ts in &samples {
                while s.t < ts {
                    let from = if lazy { ts } else { f64::NEG_INFINITY };
                    s.step(&mut f, 0.1, false, &Sampling::all_from(from))
                        .unwrap();
                }
                let mut y = [0.0; 2];
                s.interpolate(ts, &mut y);
                out.push(y);
            }
            (out, s.stats)
        };
        let (eager, lazy) = (run(false), run(true));
        assert_eq!(eager.0, lazy.0);
        assert_eq!(eager.1, lazy.1);
        // Several steps per sample, so most steps built none.
        assert!(eager.1[0] > 4 * samples.len() as u64, "{:?}", eager.1);
        assert!((lazy.0[39][0] - (w * 0.1).cos()).abs() < 1e-7);
    }

    /// A dense output built for some components only interpolates those
    /// as the whole one does, to the bit, leaves the others NaN inside the
    /// step, and gives the whole end state at the step's end.
    #[test]
    fn a_dense_output_of_some_components_is_the_whole_ones_part() {
        let w = 2.0 * std::f64::consts::PI * 50.0;
        // Two uncoupled oscillators, the second at twice the frequency.
        let mut f = |_t: f64, y: &[f64], d: &mut [f64]| {
            d[0] = y[1];
            d[1] = -w * w * y[0];
            d[2] = y[3];
            d[3] = -4.0 * w * w * y[2];
        };
        let sampling = |components| Sampling {
            from: f64::NEG_INFINITY,
            components,
        };
        let new = || Dopri5::new(0.0, vec![1.0, 0.0, 1.0, 0.0], 1e-9, vec![1e-12; 4], 1e-3);
        let (mut whole, mut part) = (new(), new());
        while whole.t < 0.05 {
            whole.step(&mut f, 0.05, false, &sampling(0..4)).unwrap();
            part.step(&mut f, 0.05, false, &sampling(2..4)).unwrap();
            assert_eq!(whole.y, part.y);
            let (t0, t1) = whole.last_step;
            let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
            let inside = t0 + 0.3 * (t1 - t0);
            whole.interpolate(inside, &mut a);
            part.interpolate(inside, &mut b);
            assert!(b[0].is_nan() && b[1].is_nan(), "{b:?}");
            assert_eq!(a[2..], b[2..]);
            assert!((a[2] - (2.0 * w * inside).cos()).abs() < 1e-7);
            part.interpolate(whole.t, &mut b);
            assert_eq!(b.to_vec(), part.y);
        }
    }

    #[test]
    fn stepping_onto_a_jump_keeps_the_solution_exact() {
        // y' = 1 before t = 0.3, 3 after: y(1) = 0.3 + 2.1 = 2.4.
        let mut f = |t: f64, _y: &[f64], d: &mut [f64]| d[0] = if t < 0.3 { 1.0 } else { 3.0 };
        let mut s = Dopri5::new(0.0, vec![0.0], 1e-8, vec![1e-10], 0.05);
        while s.t < 0.3 {
            s.step(&mut f, 0.3, true, &Sampling::all_from(f64::NEG_INFINITY))
                .unwrap();
        }
        while s.t < 1.0 {
            s.step(&mut f, 1.0, false, &Sampling::all_from(f64::NEG_INFINITY))
                .unwrap();
        }
        assert!((s.y[0] - 2.4).abs() < 1e-10, "{}", s.y[0]);
    }
}
