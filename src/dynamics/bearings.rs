//! The supports' force laws as the equations of motion evaluate them.
//!
//! A Hertzian ball bearing is evaluated ball by ball in every evaluation
//! (physics.md §4 and §6): the balls at the cage angle of the current sun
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
//! displacement u₀ (the operating point's static equilibrium, see
//! [`super::DynamicModel::linearise_bearings`]):
//! F(u, cage) = F(u₀, cage) + K_t(u₀, cage)(u − u₀), damping from K_t(u₀, cage).
//! The balls still roll through the load zone, so the linear time-varying
//! system keeps the ball-pass variation of force and stiffness (the same
//! parametric excitation); only the Hertzian dependence on the vibration's
//! own displacement is gone. It is the small-signal model the paper's modal
//! analysis describes (with the full anisotropic tangent rather than its
//! isotropic mean), and measures how nonlinear an operating point is.

use crate::bearing::{BallBearing, BallSetContact};
use crate::params::Params;
use crate::system::{operating_points, PlanetarySystem, Support};

use super::model::Kinematics;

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
    /// `bearing.model = constant`: an isotropic linear spring [N/m].
    Linear(f64),
    /// `bearing.model = hertz`.
    Hertz(BallContact),
    /// `bearing.model = linearised`: the ball law's tangent about the
    /// displacement `about` [m] (see the module doc).
    Linearised {
        contact: BallContact,
        about: [f64; 2],
    },
}

/// A support's response at one displacement.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SupportState {
    /// Force along the displacement [N] (what the inner ring passes on).
    pub force: [f64; 2],
    /// Tangent stiffness [xx, xy, yx, yy] [N/m].
    pub stiffness: [f64; 4],
    /// Balls loaded on the inner race (0 for a linear spring).
    pub loaded_balls: u32,
    /// Largest inner-race ball load [N].
    pub max_ball_load: f64,
}

impl SupportState {
    /// Radial stiffness along the force, or the mean of xx and yy without one [N/m].
    pub fn radial_stiffness(&self) -> f64 {
        let [fx, fy] = self.force;
        let norm = fx.hypot(fy);
        let k = self.stiffness;
        if norm == 0.0 {
            return 0.5 * (k[0] + k[3]);
        }
        let (nx, ny) = (fx / norm, fy / norm);
        nx * (k[0] * nx + k[1] * ny) + ny * (k[2] * nx + k[3] * ny)
    }

    /// Isotropic stiffness for the damping: the mean of the principal values [N/m].
    pub fn mean_stiffness(&self) -> f64 {
        0.5 * (self.stiffness[0] + self.stiffness[3])
    }
}

impl SupportLaw {
    /// The response to the displacement `(x, y)` [m] of the inner ring relative
    /// to the outer one, in the frame of the ring the cage angle is measured from.
    pub fn state(&self, kin: &Kinematics, x: f64, y: f64) -> SupportState {
        match self {
            SupportLaw::Linear(k) => SupportState {
                force: [k * x, k * y],
                stiffness: [*k, 0.0, 0.0, *k],
                ..SupportState::default()
            },
            SupportLaw::Hertz(b) => b.state(kin, x, y),
            SupportLaw::Linearised { contact, about } => {
                // Force, tangent and balls of the law at u₀ and the current
                // cage angle; the force then follows the tangent. The balls
                // reported are those of u₀.
                let mut s = contact.state(kin, about[0], about[1]);
                let (dx, dy) = (x - about[0], y - about[1]);
                let k = s.stiffness;
                s.force[0] += k[0] * dx + k[1] * dy;
                s.force[1] += k[2] * dx + k[3] * dy;
                s
            }
        }
    }

    /// This law linearised about the displacement `about` [m]: a ball law
    /// becomes its tangent there; a linear spring already is one.
    pub fn linearised(&self, about: [f64; 2]) -> SupportLaw {
        match self {
            SupportLaw::Linear(k) => SupportLaw::Linear(*k),
            SupportLaw::Hertz(contact) | SupportLaw::Linearised { contact, .. } => {
                SupportLaw::Linearised {
                    contact: contact.clone(),
                    about,
                }
            }
        }
    }
}

impl BallContact {
    /// The ball set at the displacement `(x, y)` [m], the cage angle of the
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
        }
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

    /// The planet bearing's ball law of the defaults.
    fn planet_law() -> SupportLaw {
        let p = Params::default();
        let gears = GearSetStiffness::new(&p).unwrap();
        let sys = PlanetarySystem::new(&p, &gears).unwrap();
        let [_, planet, _] = support_laws(&p, &sys);
        planet
    }

    #[test]
    fn the_linearised_law_is_the_ball_laws_tangent_at_its_point() {
        let law = planet_law();
        let kin = Kinematics {
            angle: 0.37,
            rate: 80.0,
            acceleration: 0.0,
        };
        // The static deflection under the default's pin load (radial 35 N,
        // tangential 465 N): a few balls loaded, none so close to the load
        // zone's edge that 0.2 µm moves it across (the ratio below).
        let SupportLaw::Hertz(ball) = &law else {
            panic!("the defaults' bearings are ball bearings")
        };
        let u = ball
            .bearing
            .static_displacement(
                nalgebra::Vector2::new(-35.0, -465.0),
                ball.ratio * kin.angle,
                ball.bearing.centrifugal_force(ball.ratio * kin.rate),
            )
            .unwrap();
        let about = [u.x, u.y];
        let lin = law.linearised(about);
        let at_point = law.state(&kin, about[0], about[1]);
        assert!(at_point.loaded_balls >= 3, "{at_point:?}");
        assert_eq!(lin.state(&kin, about[0], about[1]), at_point);
        for direction in [[1.0, 0.0], [0.0, 1.0], [0.6, -0.8]] {
            let at = |h: f64| {
                let (x, y) = (about[0] + h * direction[0], about[1] + h * direction[1]);
                (law.state(&kin, x, y), lin.state(&kin, x, y))
            };
            // Affine: the force moves by the tangent at u₀, which it keeps.
            let (_, a) = at(1e-7);
            let (_, b) = at(2e-7);
            let (_, c) = at(0.0);
            for i in 0..2 {
                let second = b.force[i] - 2.0 * a.force[i] + c.force[i];
                assert!(second.abs() < 1e-12 * c.force[i].abs().max(1.0));
            }
            assert_eq!(a.stiffness, c.stiffness);
            // The ball law departs from it at second order: halving the
            // offset quarters the difference.
            let gap = |h: f64| {
                let (nl, l) = at(h);
                (nl.force[0] - l.force[0]).hypot(nl.force[1] - l.force[1])
            };
            let ratio = gap(1e-7) / gap(0.5e-7);
            assert!((ratio - 4.0).abs() < 0.1, "{direction:?}: ratio {ratio}");
        }
    }
}
