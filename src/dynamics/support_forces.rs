//! The supports' force laws as the equations of motion evaluate them.
//!
//! A Hertzian ball bearing is evaluated ball by ball in every evaluation
//! (docs/model.md §4 and §6): the balls at the cage angle of the current sun
//! angle, each loaded only while its approach exceeds half the diametral
//! clearance, Q = K δ^{3/2} with the ball's centrifugal force at the current
//! cage speed on the outer race. Load zone, stiffness and anisotropy follow
//! any load and speed by themselves; nothing is linearised about a start
//! (`bearing.model = hertz`, the default).
//!
//! Damping follows the contact: c = 2ζ √(m k) with k the bearing's current
//! tangent stiffness (the mean of its principal values), so a ring floating
//! in its clearance is undamped, as it is unsprung.
//!
//! `bearing.model = linearised` replaces the ball law by its tangent about a
//! reference displacement that follows the cage: u_r(cage), the ring's
//! static displacement under the operating point's bearing load F₀ at that
//! cage angle (the varying-compliance path, see
//! [`super::DynamicModel::linearise_bearings`]):
//! F(u, cage) = F(u_r, cage) + K_t(u_r, cage)(u − u_r), damping from
//! K_t(u_r, cage), where F(u_r, cage) = F₀ for every ball configuration. The
//! balls still roll through the load zone, so the linear time-varying system
//! keeps the ball-pass variation of stiffness and the displacement it forces
//! (the same parametric excitation); only the Hertzian dependence on the
//! vibration's departure from that path is gone. It is the small-signal model
//! the paper's modal analysis describes (with the full anisotropic tangent
//! rather than its isotropic mean), and measures how nonlinear an operating
//! point is.
//!
//! The reference follows the cage because the ball passes alone move a
//! planet bearing's ring by ±0.19 µm radially (a fifth of its 1 µm radial
//! deflection), as far as the approach of a ball at the load zone's edge:
//! about one fixed point u₀ the tangent's error over that swing is no small
//! perturbation. The nonlinear model follows the path within 6 nm (rms); about
//! u₀ (the equilibrium at one cage angle, at an end of the swing) the
//! linearised ball-pass response was 4 times the nonlinear one at 17 f_bp and
//! its mean tangent 1.4 % (xx) and 12 % (xy) off the nonlinear model's along
//! its motion (along the path: 0.015 and 0.05 %).

use std::f64::consts::TAU;

use nalgebra::Vector2;

use crate::bearing::{BallBearing, BallSetContact, BearingError};
use crate::params::Params;
use crate::system::{operating_points, PlanetarySystem, Support};

use super::kinematics::Kinematics;

/// Cage angles per ball spacing at which a linearised law's reference path is
/// tabulated (interpolated between by periodic cubic Hermite): the path's
/// swing of ±0.19 µm at the planet bearing is then followed within ~10 pm,
/// three orders below the nonlinear model's own departure from it.
const PATH_SAMPLES: usize = 256;

/// A ball bearing evaluated ball by ball.
#[derive(Debug, Clone, PartialEq)]
pub struct BallContact {
    bearing: BallBearing,
    contact: BallSetContact,
    /// Cage angle relative to the ring of the displacement's frame per radian
    /// of θ (the sun angle relative to the carrier): a kinematic ratio, the
    /// same at every speed and for either sign of it.
    ratio: f64,
}

/// A support's force law.
#[derive(Debug, Clone, PartialEq)]
pub enum SupportLaw {
    /// `bearing.model = constant`: an isotropic linear spring \[N/m\].
    Linear(f64),
    /// `bearing.model = hertz`.
    Hertz(BallContact),
    /// `bearing.model = linearised`: the ball law's tangent about the
    /// reference path `path` \[m\], the static displacement at [`PATH_SAMPLES`]
    /// cage angles evenly over one ball spacing (see the module doc).
    Linearised {
        contact: BallContact,
        path: Vec<[f64; 2]>,
    },
}

/// A support's response at one displacement.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SupportState {
    /// Force along the displacement \[N\] (what the inner ring passes on).
    pub force: [f64; 2],
    /// Tangent stiffness \[xx, xy, yx, yy\] \[N/m\].
    pub stiffness: [f64; 4],
    /// Balls loaded on the inner race (0 for a linear spring).
    pub loaded_balls: u32,
    /// Largest inner-race ball load \[N\].
    pub max_ball_load: f64,
    /// Strain potential \[J\] whose gradient in the displacement is `force`.
    pub energy: f64,
}

impl SupportState {
    /// Radial stiffness along the force, or the mean of xx and yy without one \[N/m\].
    pub fn radial_stiffness(&self) -> f64 {
        let [fx, fy] = self.force;
        // Not `hypot`: a bearing force cannot overflow its square, and libm's
        // hypot was 2 % of a run's time (this is probed at every stage).
        let norm = (fx * fx + fy * fy).sqrt();
        let k = self.stiffness;
        if norm == 0.0 {
            return 0.5 * (k[0] + k[3]);
        }
        let (nx, ny) = (fx / norm, fy / norm);
        nx * (k[0] * nx + k[1] * ny) + ny * (k[2] * nx + k[3] * ny)
    }

    /// Isotropic stiffness for the damping: the mean of the principal values \[N/m\].
    pub fn mean_stiffness(&self) -> f64 {
        0.5 * (self.stiffness[0] + self.stiffness[3])
    }
}

impl SupportLaw {
    /// The response to the displacement `(x, y)` \[m\] of the inner ring relative
    /// to the outer one, in the frame of the ring the cage angle is measured from.
    pub fn state(&self, kin: &Kinematics, x: f64, y: f64) -> SupportState {
        match self {
            SupportLaw::Linear(k) => SupportState {
                force: [k * x, k * y],
                stiffness: [*k, 0.0, 0.0, *k],
                energy: 0.5 * k * (x * x + y * y),
                ..SupportState::default()
            },
            SupportLaw::Hertz(b) => b.state(kin, x, y),
            SupportLaw::Linearised { contact, path } => {
                // Force, tangent and balls of the law at the reference and the
                // current cage angle; the force then follows the tangent. The
                // balls reported are those of the reference; the potential
                // is the reference's plus the tangent law's (K is symmetric).
                let about = contact.reference(path, kin);
                let mut s = contact.state(kin, about[0], about[1]);
                let (dx, dy) = (x - about[0], y - about[1]);
                let k = s.stiffness;
                let added = [k[0] * dx + k[1] * dy, k[2] * dx + k[3] * dy];
                s.energy += (s.force[0] + 0.5 * added[0]) * dx + (s.force[1] + 0.5 * added[1]) * dy;
                s.force[0] += added[0];
                s.force[1] += added[1];
                s
            }
        }
    }

    /// This law linearised about the static equilibrium `about` \[m\] at the
    /// kinematics `kin`: a ball law becomes its tangent along the path of
    /// static displacements that carry the load it has there, F₀, at every
    /// cage angle; a linear spring already is one.
    pub fn linearised(
        &self,
        kin: &Kinematics,
        about: [f64; 2],
    ) -> Result<SupportLaw, BearingError> {
        match self {
            SupportLaw::Linear(k) => Ok(SupportLaw::Linear(*k)),
            SupportLaw::Hertz(contact) | SupportLaw::Linearised { contact, .. } => {
                let load = contact.state(kin, about[0], about[1]).force;
                let spacing = TAU / f64::from(contact.bearing.balls);
                let centrifugal = contact.bearing.centrifugal_force(contact.ratio * kin.rate);
                let path = (0..PATH_SAMPLES)
                    .map(|j| {
                        let cage = spacing * j as f64 / PATH_SAMPLES as f64;
                        let u = contact.bearing.static_displacement(
                            Vector2::new(load[0], load[1]),
                            cage,
                            centrifugal,
                        )?;
                        Ok([u.x, u.y])
                    })
                    .collect::<Result<_, BearingError>>()?;
                Ok(SupportLaw::Linearised {
                    contact: contact.clone(),
                    path,
                })
            }
        }
    }
}

impl BallContact {
    /// The ball set at the displacement `(x, y)` \[m\], the cage angle of the
    /// kinematics and the centrifugal force of the current cage speed.
    fn state(&self, kin: &Kinematics, x: f64, y: f64) -> SupportState {
        let cage = self.ratio * kin.angle;
        let centrifugal = self.bearing.centrifugal_force(self.ratio * kin.rate);
        let s = self
            .bearing
            .ball_set_state(&self.contact, x, y, cage, centrifugal);
        SupportState {
            force: [s.force.x, s.force.y],
            stiffness: [
                s.stiffness[(0, 0)],
                s.stiffness[(0, 1)],
                s.stiffness[(1, 0)],
                s.stiffness[(1, 1)],
            ],
            loaded_balls: s.loaded_balls,
            max_ball_load: s.max_ball_load,
            energy: s.energy,
        }
    }

    /// The reference displacement \[m\] of the tabulated `path` (one ball
    /// spacing, see [`SupportLaw::Linearised`]) at the cage angle of the
    /// kinematics: periodic cubic Hermite with central-difference slopes
    /// (Catmull–Rom), so the force stays smooth in time between the samples.
    fn reference(&self, path: &[[f64; 2]], kin: &Kinematics) -> [f64; 2] {
        let n = path.len();
        let turns = self.ratio * kin.angle * f64::from(self.bearing.balls) / TAU;
        let x = turns.rem_euclid(1.0) * n as f64;
        // rem_euclid may round up to exactly 1.
        let i = (x as usize).min(n - 1);
        let t = x - i as f64;
        let at = |k: usize| path[(i + n + k - 1) % n];
        let (p0, p1, p2, p3) = (at(0), at(1), at(2), at(3));
        let (h00, h10) = (
            (1.0 + 2.0 * t) * (1.0 - t) * (1.0 - t),
            t * (1.0 - t) * (1.0 - t),
        );
        let (h01, h11) = (t * t * (3.0 - 2.0 * t), t * t * (t - 1.0));
        std::array::from_fn(|c| {
            h00 * p1[c] + h10 * 0.5 * (p2[c] - p0[c]) + h01 * p2[c] + h11 * 0.5 * (p3[c] - p1[c])
        })
    }
}

/// The force laws of the carrier, planet and sun bearings: the ball laws for
/// `hertz` and for `linearised` (whose linearisation point, the static
/// equilibrium, needs the laws themselves first).
pub fn support_laws(p: &Params, sys: &PlanetarySystem) -> [SupportLaw; 3] {
    use crate::params::BearingModel;
    if p.bearing_model == BearingModel::Constant {
        return [
            SupportLaw::Linear(sys.supports[0].translational),
            SupportLaw::Linear(sys.planet_bearing),
            SupportLaw::Linear(sys.supports[2].translational),
        ];
    }
    let g = &sys.geometry;
    // θ' per unit input speed: 1 − ω_c/ω_s.
    let relative = 1.0 - g.carrier_speed(1.0);
    let unit = Params {
        operating_input_speed: 1.0,
        ..p.clone()
    };
    let law = |support: Support| {
        let op = operating_points(&unit, g, &sys.bodies)
            .into_iter()
            .find(|op| op.support == support)
            .expect("every support has an operating point");
        let frame_ring = match op.loaded_ring {
            crate::bearing::LoadedRing::Inner => op.inner_speed,
            crate::bearing::LoadedRing::Outer => op.outer_speed,
        };
        SupportLaw::Hertz(BallContact {
            bearing: op.bearing,
            contact: op.bearing.ball_set_contact(),
            ratio: (op.cage_speed() - frame_ring) / relative,
        })
    };
    [
        law(Support::Carrier),
        law(Support::Planet),
        law(Support::Sun),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gear::GearSetStiffness;
    use nalgebra::Vector2;

    /// The planet bearing's ball law of the defaults.
    fn planet_law() -> SupportLaw {
        let p = Params::default();
        let gears = GearSetStiffness::new(&p).unwrap();
        let sys = PlanetarySystem::new(&p, &gears).unwrap();
        let [_, planet, _] = support_laws(&p, &sys);
        planet
    }

    #[test]
    fn the_linearised_law_is_the_ball_laws_tangent_along_its_reference_path() {
        let law = planet_law();
        let SupportLaw::Hertz(ball) = &law else {
            panic!("the defaults' bearings are ball bearings")
        };
        let kin = Kinematics {
            angle: 0.37,
            rate: 80.0,
            acceleration: 0.0,
        };
        // The static deflection under the default's pin load (radial 35 N,
        // tangential 465 N): 4–5 balls loaded.
        let load = Vector2::new(-35.0, -465.0);
        let centrifugal = ball.bearing.centrifugal_force(ball.ratio * kin.rate);
        let u = ball
            .bearing
            .static_displacement(load, ball.ratio * kin.angle, centrifugal)
            .unwrap();
        let lin = law.linearised(&kin, [u.x, u.y]).unwrap();
        let SupportLaw::Linearised { contact, path } = &lin else {
            panic!("a ball law linearises into a linearised one")
        };
        // Over one ball spacing, between the path's samples as well as on them.
        let spacing = TAU / (f64::from(ball.bearing.balls) * ball.ratio);
        let mut balls = Vec::new();
        for j in 0..41 {
            let kin = Kinematics {
                angle: kin.angle + spacing * j as f64 / 40.3,
                ..kin
            };
            let r = contact.reference(path, &kin);
            let at_reference = law.state(&kin, r[0], r[1]);
            balls.push(at_reference.loaded_balls);
            // At the reference the ball law itself: the same force, tangent
            // and balls, and the force the load for every ball configuration
            // (to the interpolation of the path).
            assert_eq!(lin.state(&kin, r[0], r[1]), at_reference);
            let gap = (Vector2::from(at_reference.force) - load).norm();
            assert!(gap < 1e-5 * load.norm(), "{j}: {at_reference:?}");
            for direction in [[1.0, 0.0], [0.0, 1.0], [0.6, -0.8]] {
                let at = |h: f64| {
                    let (x, y) = (r[0] + h * direction[0], r[1] + h * direction[1]);
                    (law.state(&kin, x, y), lin.state(&kin, x, y))
                };
                // Affine: the force moves by the tangent at the reference,
                // which it keeps.
                let (_, a) = at(1e-8);
                let (_, b) = at(2e-8);
                let (_, c) = at(0.0);
                for i in 0..2 {
                    let second = b.force[i] - 2.0 * a.force[i] + c.force[i];
                    assert!(second.abs() < 1e-12 * c.force[i].abs().max(1.0));
                }
                assert_eq!(a.stiffness, c.stiffness);
                // The ball law departs from it at second order: halving the
                // offset (10 nm, short of any ball's edge of contact at these
                // angles) quarters the difference.
                let departure = |h: f64| {
                    let (nl, l) = at(h);
                    (nl.force[0] - l.force[0]).hypot(nl.force[1] - l.force[1])
                };
                let ratio = departure(1e-8) / departure(0.5e-8);
                assert!(
                    (ratio - 4.0).abs() < 0.1,
                    "{j}, {direction:?}: ratio {ratio}"
                );
            }
        }
        // The spacing holds ball configurations of 4 and of 5 loaded balls.
        assert!(balls.contains(&4) && balls.contains(&5), "{balls:?}");
    }
}
