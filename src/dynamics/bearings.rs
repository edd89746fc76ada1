//! The supports' force laws as the equations of motion evaluate them.
//!
//! A Hertzian ball bearing is evaluated ball by ball in every evaluation
//! (physics.md §4 and §6): the balls at the cage angle of the current sun
//! angle, each loaded only while its approach exceeds half the diametral
//! clearance, Q = K δ^{3/2} with the ball's centrifugal force at the current
//! cage speed on the outer race. Load zone, stiffness and anisotropy follow
//! any load and speed by themselves; nothing is linearised about a start.
//!
//! Damping follows the contact: c = 2ζ √(m k) with k the bearing's current
//! tangent stiffness (the mean of its principal values), so a ring floating
//! in its clearance is undamped, as it is unsprung.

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
            SupportLaw::Hertz(b) => {
                let cage = b.ratio * kin.angle;
                let centrifugal = b.bearing.centrifugal_force(b.ratio * kin.rate);
                let s = b
                    .bearing
                    .ball_set_state(&b.contact, x, y, cage, centrifugal);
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
    }
}

/// The force laws of the carrier, planet and sun bearings.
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
