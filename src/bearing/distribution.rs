//! The ball set: the bearing's force and tangent stiffness at a displacement, the static
//! displacement under a radial load, and the stiffness over one ball passage.

use std::f64::consts::{PI, TAU};

use nalgebra::{Matrix2, Vector2};

use super::hertz::{BallLaw, TabulatedLaw};
use super::{BallBearing, BallLoad, BearingError, HertzContact};

/// Catalogue ratio `Q_max Nb cos(beta) / F_r` of a zero-clearance bearing with many balls
/// (Stribeck); only used for the initial guess and the scales of the static solution.
const STRIBECK: f64 = 4.37;

/// Newton iterations allowed for the static displacement.
const MAX_NEWTON: usize = 100;

/// Step halvings allowed in one line search.
const MAX_HALVINGS: usize = 60;

/// Force residual \[1\], relative to the load carried by the balls, that counts as balance.
const FORCE_TOLERANCE: f64 = 1e-13;

/// Sufficient-decrease factor of the line search (Armijo).
const ARMIJO: f64 = 1e-4;

/// Balls whose approaches are collected in one go before the loaded ones' laws are
/// evaluated (see [`BallBearing::ball_set`]); more balls take several batches.
const BATCH: usize = 16;

/// Loaded balls whose laws are evaluated together, step by step (see
/// [`super::hertz::BallLaw::loaded`]).
const LANES: usize = 2;

/// Sum over the balls at one displacement.
#[derive(Debug, Clone, Copy)]
struct BallSet {
    /// Force \[N\] that the balls transmit from the inner to the outer ring.
    force: Vector2<f64>,
    /// Tangent stiffness `d force / d(x, y)` \[N/m\].
    stiffness: Matrix2<f64>,
    /// Strain potential of all balls \[J\].
    energy: f64,
    /// Sum of the inner-race ball loads \[N\]: the scale of round-off in `force`.
    load_sum: f64,
    /// Balls loaded on the inner race, and the largest inner-race ball load \[N\].
    loaded: u32,
    max_load: f64,
}

/// The state of a bearing's ball set at one displacement, cage angle and speed: what the
/// equations of motion and their outputs need of the bearing in every evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallSetState {
    /// Force \[N\] that the inner ring passes through the balls to the outer ring (see
    /// [`BallBearing::force_and_stiffness`] for the sign).
    pub force: Vector2<f64>,
    /// Tangent stiffness `d force / d(x, y)` \[N/m\].
    pub stiffness: Matrix2<f64>,
    /// Number of balls in contact with the inner race.
    pub loaded_balls: u32,
    /// Largest inner-race ball load \[N\] (0 when no ball is loaded).
    pub max_ball_load: f64,
    /// Strain potential of all balls \[J\], whose gradient is `force` (the Hertz
    /// contacts' energy less the centrifugal force's work, see
    /// [`super::BallLoad::energy`]).
    pub energy: f64,
}

/// A bearing's contact prepared once for the many evaluations of its ball set (by
/// [`BallBearing::ball_set_contact`]): the Hertz constants with the ball law tabulated
/// (no iteration per ball), and the trigonometry that is fixed for the bearing.
#[derive(Debug, Clone, PartialEq)]
pub struct BallSetContact {
    law: TabulatedLaw,
    trigonometry: Trigonometry,
}

/// The angles of a ball set that do not change with the cage angle.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Trigonometry {
    /// `cos(beta)` \[1\] of the contact angle.
    cos_beta: f64,
    /// Sine and cosine \[1\] of the ball spacing `2 pi/Nb`.
    spacing_sin: f64,
    spacing_cos: f64,
}

impl Trigonometry {
    fn of(bearing: &BallBearing) -> Self {
        let (spacing_sin, spacing_cos) = (TAU / f64::from(bearing.balls)).sin_cos();
        Self {
            cos_beta: bearing.contact_angle.cos(),
            spacing_sin,
            spacing_cos,
        }
    }
}

/// What [`BallBearing::ball_set`] evaluates the balls with: plain Hertz constants (each
/// ball by the bracketed iteration, the trigonometry per call) or a [`BallSetContact`].
trait SetContact {
    /// The ball law at the centrifugal force `centrifugal` \[N\].
    fn ball_law(&self, centrifugal: f64) -> BallLaw<'_>;
    /// The fixed angles of `bearing`'s ball set.
    fn trigonometry(&self, bearing: &BallBearing) -> Trigonometry;
}

impl SetContact for HertzContact {
    fn ball_law(&self, centrifugal: f64) -> BallLaw<'_> {
        self.law(centrifugal)
    }

    fn trigonometry(&self, bearing: &BallBearing) -> Trigonometry {
        Trigonometry::of(bearing)
    }
}

impl SetContact for BallSetContact {
    fn ball_law(&self, centrifugal: f64) -> BallLaw<'_> {
        self.law.law(centrifugal)
    }

    fn trigonometry(&self, _: &BallBearing) -> Trigonometry {
        self.trigonometry
    }
}

/// The stiffness of a statically loaded bearing over one ball passage.
#[derive(Debug, Clone, PartialEq)]
pub struct BallPassage {
    /// Cage angles \[rad\], evenly spaced in `[0, 2 pi/Nb)`.
    pub cage_angle: Vec<f64>,
    /// Tangent stiffness matrix \[N/m\] at each cage angle.
    pub stiffness: Vec<Matrix2<f64>>,
    /// Static displacement \[m\] of the inner ring relative to the outer at each cage angle.
    pub displacement: Vec<Vector2<f64>>,
    /// Inner-race load \[N\] of each ball `k` (at `2 pi k/Nb`) at the first cage angle.
    pub ball_loads: Vec<f64>,
    /// Unit vector `n` along the load (the x axis for a zero load).
    pub load_direction: Vector2<f64>,
    /// Radial stiffness in the load direction `n^T K n` \[N/m\] at each cage angle.
    pub radial_stiffness: Vec<f64>,
}

impl BallPassage {
    /// Stiffness matrix \[N/m\] averaged over the passage: what a model with constant
    /// (mean) bearing stiffness uses, e.g. for modal analysis.
    pub fn mean_stiffness(&self) -> Matrix2<f64> {
        self.stiffness.iter().sum::<Matrix2<f64>>() / self.stiffness.len() as f64
    }

    /// Mean of [`Self::radial_stiffness`] \[N/m\].
    pub fn mean_radial_stiffness(&self) -> f64 {
        self.radial_stiffness.iter().sum::<f64>() / self.radial_stiffness.len() as f64
    }

    /// Minimum of [`Self::radial_stiffness`] \[N/m\].
    pub fn min_radial_stiffness(&self) -> f64 {
        self.radial_stiffness
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }

    /// Maximum of [`Self::radial_stiffness`] \[N/m\].
    pub fn max_radial_stiffness(&self) -> f64 {
        self.radial_stiffness
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

impl BallBearing {
    /// The contact of this bearing prepared for [`Self::ball_set_state`]: tabulating the
    /// ball law costs about as much as a few hundred ball evaluations, once.
    pub fn ball_set_contact(&self) -> BallSetContact {
        BallSetContact {
            law: self.contact().tabulate(),
            trigonometry: Trigonometry::of(self),
        }
    }

    /// Force and tangent stiffness of the bearing for the inner-ring displacement `(x, y)`
    /// \[m\] relative to the outer ring, the cage angle `cage_angle` \[rad\] (ball `k` at
    /// `theta_k = 2 pi k/Nb + cage_angle`) and the centrifugal force of one ball
    /// `centrifugal` \[N\].
    ///
    /// Sign convention: the returned force `f = sum_k Q_k cos(beta) n_k` \[N\] is the load
    /// the inner ring passes through the balls to the outer ring, so the balls push the
    /// inner ring with `-f` and the outer ring with `+f`; it holds a static external load
    /// `F` on the inner ring when `f = F`. The matrix `K = df/d(x, y)` \[N/m\] is
    /// `sum_k k_k cos^2(beta) n_k n_k^T` over the loaded balls: symmetric, positive
    /// semi-definite. No allocation.
    pub fn force_and_stiffness(
        &self,
        x: f64,
        y: f64,
        cage_angle: f64,
        centrifugal: f64,
    ) -> (Vector2<f64>, Matrix2<f64>) {
        let set = self.ball_set(
            &self.ball_set_contact(),
            &Vector2::new(x, y),
            cage_angle,
            centrifugal,
        );
        (set.force, set.stiffness)
    }

    /// The ball set's force, tangent stiffness, loaded balls and largest ball load at the
    /// inner-ring displacement `(x, y)` \[m\], cage angle `cage_angle` \[rad\] and ball
    /// centrifugal force `centrifugal` \[N\], with the contact `contact` prepared once by
    /// [`BallBearing::ball_set_contact`] of this bearing (the hot path of the equations of
    /// motion: no allocation, no curvature work, no iteration).
    pub fn ball_set_state(
        &self,
        contact: &BallSetContact,
        x: f64,
        y: f64,
        cage_angle: f64,
        centrifugal: f64,
    ) -> BallSetState {
        let set = self.ball_set(contact, &Vector2::new(x, y), cage_angle, centrifugal);
        BallSetState {
            force: set.force,
            stiffness: set.stiffness,
            loaded_balls: set.loaded,
            max_ball_load: set.max_load,
            energy: set.energy,
        }
    }

    /// State of every ball, `k = 0..Nb`, at the inner-ring displacement `displacement` \[m\],
    /// cage angle \[rad\] and centrifugal force \[N\] (for tables and checks; allocates).
    pub fn ball_loads(
        &self,
        displacement: Vector2<f64>,
        cage_angle: f64,
        centrifugal: f64,
    ) -> Vec<BallLoad> {
        let law = self.contact().law(centrifugal);
        (0..self.balls)
            .map(|k| {
                law.load(self.normal_approach(&displacement, &self.ball_direction(k, cage_angle)))
            })
            .collect()
    }

    /// Static displacement \[m\] of the inner ring that carries the radial load `load` \[N\]
    /// (`force_and_stiffness` returns `load` there) at cage angle `cage_angle` \[rad\] with
    /// ball centrifugal force `centrifugal` \[N\]. Zero load gives zero displacement (the
    /// centred ring; with positive clearance any position inside the play would do).
    ///
    /// The balance is the minimum of the convex potential `sum(ball energy) - load.u`, so
    /// Newton's method with the tangent matrix, a step limit and a line search on that
    /// potential converges from the Stribeck estimate; a tiny regularisation keeps the step
    /// defined while only one ball (or none) is in contact. Errors on an invalid bearing or
    /// argument, or if the balance is not reached to 1e-13 of the ball loads (or to the
    /// round-off of the ball approaches, for tiny loads in a large clearance).
    pub fn static_displacement(
        &self,
        load: Vector2<f64>,
        cage_angle: f64,
        centrifugal: f64,
    ) -> Result<Vector2<f64>, BearingError> {
        self.validate("unnamed")?;
        check_arguments(load, cage_angle, centrifugal)?;
        if load == Vector2::zeros() {
            return Ok(Vector2::zeros());
        }
        StaticProblem::new(self, load, cage_angle, centrifugal).solve()
    }

    /// The stiffness at the static operating point for `load` \[N\] and `centrifugal` \[N\]
    /// over one ball-passage period: `samples` cage angles evenly in `[0, 2 pi/Nb)`, each
    /// with its static displacement, matrix and radial stiffness along the load, and the
    /// ball loads at the first angle. The matrix repeats with period `2 pi/Nb` in the cage
    /// angle because the ball set looks the same after one ball spacing.
    pub fn stiffness_over_ball_passage(
        &self,
        load: Vector2<f64>,
        centrifugal: f64,
        samples: usize,
    ) -> Result<BallPassage, BearingError> {
        if samples == 0 {
            return Err(invalid("samples", 0.0, "1", "at least 1"));
        }
        let spacing = TAU / f64::from(self.balls);
        let cage_angle: Vec<f64> = (0..samples)
            .map(|j| spacing * j as f64 / samples as f64)
            .collect();
        let displacement = cage_angle
            .iter()
            .map(|&angle| self.static_displacement(load, angle, centrifugal))
            .collect::<Result<Vec<_>, _>>()?;
        let contact = self.ball_set_contact();
        let stiffness: Vec<Matrix2<f64>> = cage_angle
            .iter()
            .zip(&displacement)
            .map(|(&angle, u)| self.ball_set(&contact, u, angle, centrifugal).stiffness)
            .collect();
        let load_direction = load.try_normalize(0.0).unwrap_or_else(Vector2::x);
        Ok(BallPassage {
            radial_stiffness: stiffness
                .iter()
                .map(|k| load_direction.dot(&(k * load_direction)))
                .collect(),
            ball_loads: self
                .ball_loads(displacement[0], cage_angle[0], centrifugal)
                .iter()
                .map(|ball| ball.inner)
                .collect(),
            cage_angle,
            stiffness,
            displacement,
            load_direction,
        })
    }

    /// Force, tangent stiffness and potential of all balls at displacement `u` \[m\].
    fn ball_set(
        &self,
        contact: &impl SetContact,
        u: &Vector2<f64>,
        cage_angle: f64,
        centrifugal: f64,
    ) -> BallSet {
        let Trigonometry {
            cos_beta,
            spacing_sin: s,
            spacing_cos: c,
        } = contact.trigonometry(self);
        let mut set = BallSet {
            force: Vector2::zeros(),
            stiffness: Matrix2::zeros(),
            energy: 0.0,
            load_sum: 0.0,
            loaded: 0,
            max_load: 0.0,
        };
        let law = contact.ball_law(centrifugal);
        // Ball k's direction is ball 0's turned k ball spacings: one rotation
        // per ball instead of a sine and cosine (round-off ~1e-15 over 100 balls).
        let mut n = self.ball_direction(0, cage_angle);
        let half_clearance = 0.5 * self.diametral_clearance;
        let cos2_beta = cos_beta * cos_beta;
        // In batches: first the approaches, keeping the loaded balls without a branch,
        // then the loaded balls' laws, independent of each other, so that the
        // processor overlaps their long chains of roots and divisions.
        let mut approaches = [0.0; BATCH];
        let mut directions = [Vector2::zeros(); BATCH];
        let mut remaining = self.balls as usize;
        while remaining > 0 {
            let mut loaded = 0;
            for _ in 0..remaining.min(BATCH) {
                let approach = (u.dot(&n) - half_clearance) * cos_beta;
                approaches[loaded] = approach;
                directions[loaded] = n;
                // An unloaded ball adds nothing; a NaN approach (or law) goes on to
                // give NaN.
                let unloaded = approach <= law.free();
                loaded += usize::from(!unloaded);
                n = Vector2::new(c * n.x - s * n.y, s * n.x + c * n.y);
            }
            remaining -= remaining.min(BATCH);
            // In groups of LANES; the last group repeats its first ball and drops the
            // copies.
            for group in (0..loaded).step_by(LANES) {
                let lanes = LANES.min(loaded - group);
                let balls = law.loaded(std::array::from_fn::<_, LANES, _>(|l| {
                    approaches[group + if l < lanes { l } else { 0 }]
                }));
                for (ball, m) in balls.iter().zip(&directions[group..]).take(lanes) {
                    set.force += ball.inner * cos_beta * m;
                    let w = ball.stiffness * cos2_beta;
                    let xy = w * m.x * m.y;
                    set.stiffness += Matrix2::new(w * m.x * m.x, xy, xy, w * m.y * m.y);
                    set.energy += ball.energy;
                    set.load_sum += ball.inner;
                    if ball.inner > 0.0 {
                        set.loaded += 1;
                        set.max_load = set.max_load.max(ball.inner);
                    }
                }
            }
        }
        set
    }
}

/// The load, cage angle and centrifugal force must be finite, the force not negative.
fn check_arguments(
    load: Vector2<f64>,
    cage_angle: f64,
    centrifugal: f64,
) -> Result<(), BearingError> {
    for (quantity, value) in [("load x", load.x), ("load y", load.y)] {
        if !value.is_finite() {
            return Err(invalid(quantity, value, "N", "finite"));
        }
    }
    if !cage_angle.is_finite() {
        return Err(invalid("cage_angle", cage_angle, "rad", "finite"));
    }
    if !(centrifugal.is_finite() && centrifugal >= 0.0) {
        return Err(invalid(
            "centrifugal force",
            centrifugal,
            "N",
            "finite and >= 0",
        ));
    }
    Ok(())
}

fn invalid(quantity: &'static str, value: f64, unit: &'static str, allowed: &str) -> BearingError {
    BearingError::InvalidArgument {
        quantity,
        value,
        unit,
        allowed: allowed.to_owned(),
    }
}

/// One Newton iterate of the static problem.
struct State {
    u: Vector2<f64>,
    set: BallSet,
    /// Potential `sum(ball energy) - load.u` \[J\], minimal at the balance.
    potential: f64,
}

/// The static balance `f(u) = load` of one bearing at one cage angle.
struct StaticProblem<'a> {
    bearing: &'a BallBearing,
    contact: BallSetContact,
    load: Vector2<f64>,
    cage_angle: f64,
    centrifugal: f64,
    /// Radial deflection \[m\] of the balls in the Stribeck estimate, clearance excluded.
    deflection: f64,
    /// Secant stiffness \[N/m\] of the Stribeck estimate: regularises steps with no contact.
    secant: f64,
}

impl<'a> StaticProblem<'a> {
    /// The Stribeck estimate: the most loaded ball carries `4.37 F/(Nb cos beta)`.
    fn new(
        bearing: &'a BallBearing,
        load: Vector2<f64>,
        cage_angle: f64,
        centrifugal: f64,
    ) -> Self {
        let contact = bearing.ball_set_contact();
        let cos_beta = bearing.contact_angle.cos();
        let q_max = STRIBECK * load.norm() / (f64::from(bearing.balls) * cos_beta);
        let deflection = contact.law.contact.approach(q_max, centrifugal) / cos_beta;
        Self {
            bearing,
            contact,
            load,
            cage_angle,
            centrifugal,
            deflection,
            secant: load.norm() / deflection,
        }
    }

    fn solve(&self) -> Result<Vector2<f64>, BearingError> {
        let mut state = self.state(self.initial_guess());
        let mut iterations = 0;
        while !self.converged(&state) {
            let next = (iterations < MAX_NEWTON)
                .then(|| self.line_search(&state, self.newton_step(&state)))
                .flatten();
            state = next.ok_or_else(|| self.failure(&state, iterations))?;
            iterations += 1;
        }
        Ok(state.u)
    }

    fn failure(&self, state: &State, iterations: usize) -> BearingError {
        BearingError::NoConvergence {
            load_x: self.load.x,
            load_y: self.load.y,
            iterations,
            residual: self.residual(state).norm(),
        }
    }

    /// Along the load, by the Stribeck deflection plus half the clearance, enlarged by
    /// `1/cos(pi/Nb)` so that the ball nearest to the load direction is in contact.
    fn initial_guess(&self) -> Vector2<f64> {
        let radial = 0.5 * self.bearing.diametral_clearance + self.deflection;
        let reach = radial.max(0.0) / (PI / f64::from(self.bearing.balls)).cos();
        self.load.normalize() * reach
    }

    fn state(&self, u: Vector2<f64>) -> State {
        let set = self
            .bearing
            .ball_set(&self.contact, &u, self.cage_angle, self.centrifugal);
        State {
            u,
            set,
            potential: set.energy - self.load.dot(&u),
        }
    }

    fn residual(&self, state: &State) -> Vector2<f64> {
        self.load - state.set.force
    }

    /// Balance to `FORCE_TOLERANCE` of the ball loads, or to the round-off of the ball
    /// approaches `u.n - c/2` times the stiffness (it dominates when the clearance is much
    /// larger than the Hertz deflection of a tiny load).
    fn converged(&self, state: &State) -> bool {
        let scale = self.load.norm().max(state.set.load_sum);
        let reach = state.u.norm() + 0.5 * self.bearing.diametral_clearance.abs();
        let round_off = 4.0 * f64::EPSILON * state.set.stiffness.trace() * reach;
        self.residual(state).norm() <= FORCE_TOLERANCE * scale + round_off
    }

    /// `(K + mu I)^-1 r` with `mu` 1e-9 of the trace (the secant stiffness when no ball is
    /// in contact), limited to twice the Stribeck deflection plus the clearance.
    fn newton_step(&self, state: &State) -> Vector2<f64> {
        let k = state.set.stiffness;
        let mu = if k.trace() > 0.0 {
            1e-9 * k.trace()
        } else {
            self.secant
        };
        let r = self.residual(state);
        let step = (k + Matrix2::identity() * mu)
            .try_inverse()
            .map_or(r / self.secant, |inverse| inverse * r);
        let limit = self.bearing.diametral_clearance.abs() + 2.0 * self.deflection;
        if step.norm() > limit {
            step * (limit / step.norm())
        } else {
            step
        }
    }

    /// Halves the step until the potential decreases sufficiently (Armijo) or, where the
    /// potential's round-off hides the decrease near the solution, the residual does.
    fn line_search(&self, state: &State, step: Vector2<f64>) -> Option<State> {
        let slope = step.dot(&self.residual(state));
        let residual = self.residual(state).norm();
        let mut alpha = 1.0;
        for _ in 0..MAX_HALVINGS {
            let trial = self.state(state.u + step * alpha);
            let decrease = ARMIJO * alpha;
            if trial.potential <= state.potential - decrease * slope
                || self.residual(&trial).norm() <= (1.0 - decrease) * residual
            {
                return Some(trial);
            }
            alpha *= 0.5;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bearing() -> BallBearing {
        BallBearing {
            balls: 9,
            ball_diameter: 7.94e-3,
            pitch_diameter: 39.04e-3,
            contact_angle: 0.2,
            inner_conformity: 0.52,
            outer_conformity: 0.53,
            diametral_clearance: 4e-6,
            youngs_modulus: 208e9,
            poisson_ratio: 0.3,
            density: 7800.0,
        }
    }

    #[test]
    fn the_potential_is_the_integral_of_the_force() {
        // The line search relies on it: grad(sum of ball energies) = force.
        let b = bearing();
        let contact = b.contact();
        let (cage, fc) = (0.37, 30.0);
        let u = Vector2::new(9e-6, -4e-6);
        let set = b.ball_set(&contact, &u, cage, fc);
        let h = 1e-11;
        for axis in 0..2 {
            let e = Vector2::ith(axis, h);
            let plus = b.ball_set(&contact, &(u + e), cage, fc).energy;
            let minus = b.ball_set(&contact, &(u - e), cage, fc).energy;
            let gradient = (plus - minus) / (2.0 * h);
            assert!((gradient - set.force[axis]).abs() < 1e-6 * set.force.norm());
        }
    }

    #[test]
    fn newton_steps_are_defined_without_contact() {
        // Inside the clearance no ball touches: K = 0, the step follows the load.
        let b = BallBearing {
            diametral_clearance: 100e-6,
            ..bearing()
        };
        let problem = StaticProblem::new(&b, Vector2::new(0.0, 50.0), 0.0, 0.0);
        let state = problem.state(Vector2::zeros());
        assert_eq!(state.set.stiffness, Matrix2::zeros());
        let step = problem.newton_step(&state);
        assert!(step.x.abs() < 1e-15 && step.y > 0.0);
        let u = problem.solve().unwrap();
        assert!(u.y > 50e-6);
    }
}
