//! Hertzian point contact of a ball with its races, and the load of one ball squeezed
//! between them while its centrifugal force presses it on the outer race.

use std::f64::consts::PI;

use super::BallBearing;

/// Newton iterations allowed for the inner-race deflection of one ball; it converges
/// monotonically in a handful.
const MAX_BALL_ITERATIONS: usize = 60;

/// Newton steps of the polynomial form tried before the bracketed iteration.
const POLYNOMIAL_ITERATIONS: usize = 6;

/// Relative Newton step [1] below which the inner-race deflection counts as converged:
/// the convergence is quadratic, so the corrected value is then accurate to ~1e-16.
const BALL_TOLERANCE: f64 = 1e-8;

/// One of the two races a ball touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Race {
    Inner,
    Outer,
}

/// Principal radii of relative curvature [m] of a ball–race contact: `rx` in the rolling
/// direction (ball against the race's circumference), `ry` across the groove (ball
/// against the conforming groove, so `ry` is large).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Curvature {
    pub rx: f64,
    pub ry: f64,
}

impl Curvature {
    /// Load–deflection constant `K` [N/m^1.5] of the contact, `Q = K delta^1.5`, for the
    /// effective modulus `e_eff = E/(1 - nu^2)` [Pa].
    ///
    /// Hamrock–Brewe (1983): ellipticity `k = 1.0339 (Ry/Rx)^0.636`, complete elliptic
    /// integrals `E = 1.0003 + 0.5968 Rx/Ry` and `F = 1.5277 + 0.6023 ln(Ry/Rx)`, and
    /// `delta = F [ (9 / (2 E R)) (Q / (pi k E'))^2 ]^(1/3)` with `1/R = 1/Rx + 1/Ry`.
    /// Their `E' = 2 / ((1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b)` is `E/(1 - nu^2)` for one
    /// material (twice Johnson's `E*`). Solving for `Q` gives
    /// `K = pi k E' sqrt(2 E R / 9) / F^1.5`.
    fn load_constant(&self, e_eff: f64) -> f64 {
        let ratio = self.ry / self.rx;
        let ellipticity = 1.0339 * ratio.powf(0.636);
        let second_kind = 1.0003 + 0.5968 / ratio;
        let first_kind = 1.5277 + 0.6023 * ratio.ln();
        let radius = 1.0 / (1.0 / self.rx + 1.0 / self.ry);
        PI * ellipticity * e_eff * (2.0 * second_kind * radius / 9.0).sqrt() / first_kind.powf(1.5)
    }
}

impl BallBearing {
    /// Curvature radii of the ball's contact with `race`. Rolling direction: the ball
    /// (radius `D/2`) against the race of radius `(d_m -+ D cos b)/(2 cos b)` (convex inner,
    /// concave outer), `Rx = D (d_m -+ D cos b) / (2 d_m)`. Across: the ball against the
    /// groove of radius `f D`, `Ry = f D / (2 f - 1)`.
    pub(super) fn curvature(&self, race: Race) -> Curvature {
        let d = self.ball_diameter;
        let projected = d * self.contact_angle.cos();
        let (race_diameter, conformity) = match race {
            Race::Inner => (self.pitch_diameter - projected, self.inner_conformity),
            Race::Outer => (self.pitch_diameter + projected, self.outer_conformity),
        };
        Curvature {
            rx: d * race_diameter / (2.0 * self.pitch_diameter),
            ry: conformity * d / (2.0 * conformity - 1.0),
        }
    }
}

/// Hertz load–deflection constants of a bearing, `Q = K delta^1.5` [N/m^1.5].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzContact {
    /// Ball–inner race, `K_i` [N/m^1.5].
    pub inner: f64,
    /// Ball–outer race, `K_o` [N/m^1.5].
    pub outer: f64,
    /// Both contacts in series with equal loads (no centrifugal force),
    /// `K_n = (K_i^(-2/3) + K_o^(-2/3))^(-3/2)` [N/m^1.5].
    pub combined: f64,
    /// Share of the approach the inner contact takes without centrifugal force,
    /// `K_i^(-2/3) / (K_i^(-2/3) + K_o^(-2/3))` [1] (kept: the hot path needs it).
    pub split: f64,
}

/// The state of one ball between the races.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallLoad {
    /// Inner-race contact load `Q_i` [N]: what the ball transmits between the rings.
    pub inner: f64,
    /// Outer-race contact load `Q_o = Q_i + F_c` [N].
    pub outer: f64,
    /// Radial stiffness of the ball `dQ_i/d(approach)` [N/m]: the two contacts in series,
    /// `1/k = (2/3) K_i^(-2/3) Q_i^(-1/3) + (2/3) K_o^(-2/3) Q_o^(-1/3)`.
    pub stiffness: f64,
    /// Potential energy [J] of the ball relative to the unloaded ball (pressed on the outer
    /// race by `F_c` alone): elastic energy of both contacts minus the work of the
    /// centrifugal force on the ball's outward motion. Its derivative with respect to the
    /// approach is `Q_i`, so summed over the balls it is the bearing's strain potential.
    pub energy: f64,
}

impl HertzContact {
    /// Constants of `bearing` from its curvatures and `E' = E/(1 - nu^2)`.
    pub(super) fn of(bearing: &BallBearing) -> Self {
        let nu = bearing.poisson_ratio;
        let e_eff = bearing.youngs_modulus / (1.0 - nu * nu);
        let inner = bearing.curvature(Race::Inner).load_constant(e_eff);
        let outer = bearing.curvature(Race::Outer).load_constant(e_eff);
        let (ci, co) = (inner.powf(-2.0 / 3.0), outer.powf(-2.0 / 3.0));
        Self {
            inner,
            outer,
            combined: (ci + co).powf(-1.5),
            split: ci / (ci + co),
        }
    }

    /// Race-to-race approach [m] at which the ball carries the inner-race load
    /// `inner_load` [N] with centrifugal force `centrifugal` [N]: the two Hertz deflections
    /// `(Q_i/K_i)^(2/3) + ((Q_i + F_c)/K_o)^(2/3)`. The inverse of [`Self::ball_load`].
    pub fn approach(&self, inner_load: f64, centrifugal: f64) -> f64 {
        deflection(inner_load, self.inner) + deflection(inner_load + centrifugal, self.outer)
    }

    /// Load and stiffness of one ball at the race-to-race approach `approach` [m] along its
    /// contact normal (clearance already subtracted), with centrifugal force
    /// `centrifugal` [N] (>= 0; a negative or non-finite input gives NaN, never a panic).
    ///
    /// The centrifugal force alone indents the outer race by `(F_c/K_o)^(2/3)`; the inner
    /// race is touched only beyond that approach. Then `Q_o = Q_i + F_c` and
    /// `approach = (Q_i/K_i)^(2/3) + (Q_o/K_o)^(2/3)`, solved for `Q_i`.
    pub fn ball_load(&self, approach: f64, centrifugal: f64) -> BallLoad {
        self.law(centrifugal).load(approach)
    }

    /// The load law of a ball at centrifugal force `centrifugal` [N], prepared once for
    /// the many balls and approaches of one evaluation.
    pub(super) fn law(&self, centrifugal: f64) -> BallLaw {
        BallLaw {
            inner: self.inner,
            outer: self.outer,
            centrifugal,
            free: if centrifugal == 0.0 {
                0.0
            } else {
                deflection(centrifugal, self.outer)
            },
            split: self.split,
        }
    }
}

/// Contact constants of a ball at one centrifugal force.
#[derive(Debug, Clone, Copy)]
pub(super) struct BallLaw {
    /// `K_i`, `K_o` [N/m^1.5].
    inner: f64,
    outer: f64,
    /// `F_c` [N].
    centrifugal: f64,
    /// Outer-race indentation by `F_c` alone, `(F_c/K_o)^(2/3)` [m].
    free: f64,
    /// Share of the approach taken by the inner contact without centrifugal force,
    /// `1/(1 + (K_i/K_o)^(2/3))` [1].
    split: f64,
}

impl BallLaw {
    /// See [`HertzContact::ball_load`].
    pub(super) fn load(&self, approach: f64) -> BallLoad {
        let (fc, free) = (self.centrifugal, self.free);
        if approach <= free {
            return BallLoad {
                inner: 0.0,
                outer: fc,
                stiffness: 0.0,
                energy: 0.0,
            };
        }
        let (root_i, root_o) = self.deflection_roots(approach);
        let (s_i, s_o) = (root_i * root_i, root_o * root_o);
        let inner = self.inner * s_i * root_i;
        let outer = inner + fc;
        BallLoad {
            inner,
            outer,
            // (2/3) K^(-2/3) Q^(-1/3) = (2/3) / (K sqrt(delta)) for each contact.
            stiffness: 1.5 / (1.0 / (self.inner * root_i) + 1.0 / (self.outer * root_o)),
            // Integral of Q_i over the approach: (2/5) Q delta per contact, less the work
            // F_c (s_o - free) of the centrifugal force, relative to the state at `free`.
            energy: 0.4 * (inner * s_i + outer * s_o) + fc * (0.6 * free - s_o),
        }
    }

    /// Square roots (t, w) of the inner- and outer-race deflections at
    /// `approach` > `free`: t² + w² = approach and K_o w³ = K_i t³ + F_c, a
    /// polynomial system that Newton solves in a few steps from the solution
    /// without centrifugal force (the hot path: no roots of fractional order).
    /// Where it does not settle at once (near first touch, or a centrifugal
    /// force comparable to the load) the bracketed scalar iteration
    /// [`Self::inner_deflection`] decides.
    fn deflection_roots(&self, approach: f64) -> (f64, f64) {
        let (ki, ko, fc) = (self.inner, self.outer, self.centrifugal);
        if !(fc >= 0.0) {
            // A negative or NaN centrifugal force has no physical root.
            return (f64::NAN, f64::NAN);
        }
        let s0 = self.split * approach;
        if fc == 0.0 {
            return (s0.sqrt(), (approach - s0).sqrt());
        }
        let (mut t, mut w) = (s0.sqrt(), (approach - s0).sqrt());
        for _ in 0..POLYNOMIAL_ITERATIONS {
            let f1 = t * t + w * w - approach;
            let f2 = ko * w * w * w - ki * t * t * t - fc;
            // J = [[2t, 2w], [−3K_i t², 3K_o w²]].
            let (a, b, c, d) = (2.0 * t, 2.0 * w, -3.0 * ki * t * t, 3.0 * ko * w * w);
            let det = a * d - b * c;
            let dt = (f1 * d - b * f2) / det;
            let dw = (a * f2 - c * f1) / det;
            t -= dt;
            w -= dw;
            if dt.abs() <= BALL_TOLERANCE * t && dw.abs() <= BALL_TOLERANCE * w && t > 0.0 {
                return (t, w);
            }
        }
        let s = self.inner_deflection(approach);
        (s.sqrt(), (approach - s).sqrt())
    }

    /// Inner-race deflection `s` [m] of a ball at `approach` > `free`: the root of
    /// `h(s) = s + s_o(s) - approach`, `s_o(s) = ((K_i s^1.5 + F_c)/K_o)^(2/3)`.
    /// `h` increases and is convex, so Newton descends monotonically onto the root from an
    /// upper bound: `approach - free` (as `s_o >= free`) or `split * approach` (as
    /// `s_o >= (K_i/K_o)^(2/3) s`), whichever is smaller; the bracket only guards against
    /// round-off. Without centrifugal force the second bound is the root.
    fn inner_deflection(&self, approach: f64) -> f64 {
        // Not f64::min, which would drop a NaN `free` from a bad centrifugal force.
        let (beyond, share) = (approach - self.free, self.split * approach);
        let (mut lo, mut hi) = (0.0, if share < beyond { share } else { beyond });
        let mut s = hi;
        for _ in 0..MAX_BALL_ITERATIONS {
            let root = s.sqrt();
            let s_o = deflection(self.inner * s * root + self.centrifugal, self.outer);
            let h = s + s_o - approach;
            if h > 0.0 {
                hi = s;
            } else {
                lo = s;
            }
            // h'(s) = 1 + ds_o/ds = 1 + K_i sqrt(s) / (K_o sqrt(s_o)).
            let step = h / (1.0 + self.inner * root / (self.outer * s_o.sqrt()));
            let next = s - step;
            if step.abs() <= BALL_TOLERANCE * s {
                return next;
            }
            s = if next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
        }
        s
    }
}

/// Hertz deflection `(Q/K)^(2/3)` [m] of a contact with constant `k` [N/m^1.5] under the
/// load `load` [N].
fn deflection(load: f64, k: f64) -> f64 {
    // cbrt² rather than powf(2/3): several times cheaper in the hot path;
    // a negative load stays NaN, as powf gives it.
    if load < 0.0 {
        return f64::NAN;
    }
    let root = (load / k).cbrt();
    root * root
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact() -> HertzContact {
        let (ci, co) = (2.6e10_f64.powf(-2.0 / 3.0), 2.7e10_f64.powf(-2.0 / 3.0));
        HertzContact {
            inner: 2.6e10,
            outer: 2.7e10,
            combined: (ci + co).powf(-1.5),
            split: ci / (ci + co),
        }
    }

    #[test]
    fn without_centrifugal_force_the_ball_follows_the_combined_constant() {
        let c = contact();
        let approach = 12e-6;
        let ball = c.ball_load(approach, 0.0);
        let expected = c.combined * approach.powf(1.5);
        assert!((ball.inner - expected).abs() < 1e-12 * expected);
        assert_eq!(ball.outer, ball.inner);
        // Q = K_n d^1.5 -> dQ/dd = 1.5 K_n d^0.5, energy (2/5) Q d.
        let k = 1.5 * c.combined * approach.sqrt();
        assert!((ball.stiffness - k).abs() < 1e-12 * k);
        assert!((ball.energy - 0.4 * expected * approach).abs() < 1e-12 * ball.energy);
    }

    #[test]
    fn ball_load_inverts_the_approach_with_centrifugal_force() {
        let c = contact();
        for (q, fc) in [(1e-3, 50.0), (0.5, 50.0), (300.0, 50.0), (2000.0, 5.0)] {
            let ball = c.ball_load(c.approach(q, fc), fc);
            assert!(
                (ball.inner - q).abs() < 1e-11 * q,
                "q {q}, fc {fc}: {ball:?}"
            );
            assert_eq!(ball.outer - ball.inner, fc);
        }
    }

    #[test]
    fn stiffness_and_energy_are_derivatives_of_load_and_energy() {
        let c = contact();
        let fc = 80.0;
        let free = deflection(fc, c.outer);
        for approach in [1.01 * free, 1.5 * free, 10.0 * free] {
            let h = approach * 1e-5;
            let (lo, hi) = (c.ball_load(approach - h, fc), c.ball_load(approach + h, fc));
            let ball = c.ball_load(approach, fc);
            let k_fd = (hi.inner - lo.inner) / (2.0 * h);
            let q_fd = (hi.energy - lo.energy) / (2.0 * h);
            assert!(
                (ball.stiffness - k_fd).abs() < 1e-6 * ball.stiffness,
                "{approach}"
            );
            assert!((ball.inner - q_fd).abs() < 1e-6 * ball.inner, "{approach}");
        }
    }

    #[test]
    fn below_the_centrifugal_indentation_the_ball_is_unloaded() {
        let c = contact();
        let fc = 80.0;
        let free = deflection(fc, c.outer);
        let ball = c.ball_load(0.999 * free, fc);
        assert_eq!((ball.inner, ball.outer, ball.stiffness), (0.0, fc, 0.0));
        let just = c.ball_load(free * (1.0 + 1e-9), fc);
        assert!(just.inner > 0.0 && just.inner < 1e-6 * fc && just.stiffness > 0.0);
    }

    #[test]
    fn nan_input_gives_nan_not_a_panic() {
        assert!(contact().ball_load(f64::NAN, 1.0).inner.is_nan());
        assert!(contact().ball_load(1e-5, -1.0).inner.is_nan());
    }
}
