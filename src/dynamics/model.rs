//! The time-varying equations of motion evaluated for the integrator.
//!
//! M q'' = F(t, q, q'): mesh springs with the tabulated time-varying
//! stiffness and the transmission error d → d − e(t), mesh and support
//! damping, ball bearings linearised about their static operating point
//! with the stiffness matrix of the current cage position, gyroscopic,
//! centripetal and Euler terms of the rotating carrier frame, the input
//! torque, and the inertia of the nominal rotation when the speed changes.
//!
//! Kinematics follow one angle: θ, the sun's rotation relative to the
//! carrier (the ring is fixed). The carrier turns at θ z_s/z_r, the planets
//! at −θ z_s/z_p relative to it, planet 1's sun mesh is at θ z_s/2π cycles,
//! and every cage angle is a fixed multiple of θ.
//!
//! With sun and carrier torsionally free the set has a rigid-body mode; the
//! speed is then prescribed (motor and load hold it), the rigid motion is
//! removed from every acceleration, and the torque the load exerts on the
//! carrier to do so is the reaction `λ`: static load torque, inertia and
//! dynamic fluctuation in one.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};

use crate::bearing::LoadedRing;
use crate::gear::GearSetStiffness;
use crate::params::{BearingModel, MeshModel, Params};
use crate::system::{
    modal_analysis, operating_points, planet_offset, Central, Family, PlanetarySystem, SystemError,
};

/// The nominal rotation at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kinematics {
    /// Sun angle relative to the carrier θ [rad].
    pub angle: f64,
    /// θ' [rad/s].
    pub rate: f64,
    /// θ'' [rad/s²].
    pub acceleration: f64,
}

/// The model's inputs at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    pub kinematics: Kinematics,
    /// Torque on the sun [N·m].
    pub input_torque: f64,
    pub stiffness: Stiffness,
}

/// Whether the mesh and bearing stiffnesses are the instantaneous ones or
/// their means (static equilibrium).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stiffness {
    Instantaneous,
    Mean,
}

/// Internal forces recorded during one evaluation, for the outputs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Probe {
    /// Per planet: sun–planet and ring–planet mesh force along the line of action [N].
    pub mesh_force: Vec<[f64; 2]>,
    /// Per planet: sun–planet and ring–planet mesh stiffness [N/m].
    pub mesh_stiffness: Vec<[f64; 2]>,
    /// Per planet: bearing force on the pin (ζ, η) [N].
    pub planet_bearing_force: Vec<[f64; 2]>,
    /// Carrier, ring, sun support force in the housing frame (x, y) [N].
    pub support_force: [[f64; 2]; 3],
    /// Radial stiffness of planet, sun and carrier bearing along their load [N/m].
    pub bearing_stiffness: [f64; 3],
    /// Torque the load applies to the carrier [N·m] (see module doc).
    pub carrier_reaction: f64,
}

/// A ball bearing's linearised force f = K(φ) d + P(φ) over one ball
/// passage, φ the cage angle relative to the loaded ring.
#[derive(Debug, Clone, PartialEq)]
struct BearingTable {
    /// Ball spacing 2π/N_b [rad].
    spacing: f64,
    /// Cage angle relative to the loaded ring per radian of θ.
    ratio: f64,
    /// K as [xx, xy, yx, yy] and P at the samples.
    k: Vec<[f64; 4]>,
    p: Vec<[f64; 2]>,
    load_direction: [f64; 2],
    /// Static load on the inner ring [N] (for a central member: its weight).
    load: [f64; 2],
}

impl BearingTable {
    fn at(&self, theta: f64, mode: Stiffness) -> ([f64; 4], [f64; 2]) {
        let n = self.k.len();
        if mode == Stiffness::Mean {
            let mean4 = |i: usize| self.k.iter().map(|k| k[i]).sum::<f64>() / n as f64;
            let mean2 = |i: usize| self.p.iter().map(|p| p[i]).sum::<f64>() / n as f64;
            return (
                [mean4(0), mean4(1), mean4(2), mean4(3)],
                [mean2(0), mean2(1)],
            );
        }
        let x = (self.ratio * theta / self.spacing).rem_euclid(1.0) * n as f64;
        let i = (x as usize).min(n - 1);
        let j = (i + 1) % n;
        let f = x - i as f64;
        let lerp = |a: f64, b: f64| a + f * (b - a);
        let (ki, kj) = (self.k[i], self.k[j]);
        let (pi, pj) = (self.p[i], self.p[j]);
        (
            [
                lerp(ki[0], kj[0]),
                lerp(ki[1], kj[1]),
                lerp(ki[2], kj[2]),
                lerp(ki[3], kj[3]),
            ],
            [lerp(pi[0], pj[0]), lerp(pi[1], pj[1])],
        )
    }

    /// A constant isotropic spring k (bearing.model = constant).
    fn constant(k: f64) -> BearingTable {
        BearingTable {
            spacing: 2.0 * PI,
            ratio: 0.0,
            k: vec![[k, 0.0, 0.0, k]],
            p: vec![[0.0, 0.0]],
            load_direction: [1.0, 0.0],
            load: [0.0, 0.0],
        }
    }

    fn radial(&self, k: [f64; 4]) -> f64 {
        let [nx, ny] = self.load_direction;
        nx * (k[0] * nx + k[1] * ny) + ny * (k[2] * nx + k[3] * ny)
    }
}

/// Samples of each bearing table over a ball passage.
const BEARING_SAMPLES: usize = 32;

/// The evaluable model.
#[derive(Debug, Clone)]
pub struct DynamicModel {
    pub system: PlanetarySystem,
    gears: GearSetStiffness,
    inv_mass: Vec<f64>,
    /// Per planet: (sin, cos) of 2π times the sun- and ring-mesh phase offsets.
    phase_trig: Vec<[(f64, f64); 2]>,
    /// Mesh damping coefficients, sun–planet and ring–planet [N·s/m].
    mesh_damping: [f64; 2],
    planet_bearing: BearingTable,
    planet_bearing_damping: f64,
    /// Carrier and sun bearing tables (housing frame); the ring mount is constant.
    central_bearing: [BearingTable; 2],
    /// Translational and torsional (u-coordinate) damping of carrier, ring, sun.
    central_damping: [[f64; 2]; 3],
    transmission_error: f64,
    /// The mesh stiffness follows the tables (else the constant means).
    time_varying_mesh: bool,
    /// Rigid-body mode, mass-normalised, if sun and carrier are free.
    rigid: Option<Vec<f64>>,
    teeth: [f64; 3],
}

/// A parameter set whose dynamics cannot be built.
pub type ModelError = SystemError;

fn invalid(msg: String) -> ModelError {
    SystemError::Invalid(msg)
}

impl DynamicModel {
    /// Builds the model: gear tables, system, bearing tables, damping.
    pub fn new(p: &Params) -> Result<DynamicModel, ModelError> {
        let gears = GearSetStiffness::new(p).map_err(|e| invalid(e.to_string()))?;
        let system = PlanetarySystem::new(p, &gears)?;
        let m = system.mass_diagonal();
        let g = &system.geometry;
        let teeth = [g.sun.teeth, g.planet.teeth, g.ring.teeth].map(f64::from);
        let [carrier_table, planet_table, sun_table] = bearing_tables(p, &system)?;
        let phase_trig = system
            .planets
            .iter()
            .enumerate()
            .map(|(n, _)| {
                let trig = |x: f64| (2.0 * PI * x).sin_cos();
                [trig(system.phasing.sun[n]), trig(system.phasing.ring[n])]
            })
            .collect();
        let modal = modal_analysis(&system);
        let rigid = modal
            .modes
            .iter()
            .find(|mode| mode.family == Family::Rigid && mode.multiplicity == 1)
            .map(|mode| mode.shapes[0].as_slice().to_vec());
        if modal
            .modes
            .iter()
            .any(|mode| mode.family == Family::Rigid && mode.multiplicity > 1)
        {
            return Err(invalid(
                "the set has more than one rigid-body mode (sun, carrier and ring all torsionally free): hold the ring (ring.torsional_stiffness > 0)".into(),
            ));
        }
        let damping = Damping::new(p, &system, &m);
        Ok(DynamicModel {
            inv_mass: m.iter().map(|x| 1.0 / x).collect(),
            phase_trig,
            mesh_damping: damping.mesh,
            planet_bearing: planet_table,
            planet_bearing_damping: damping.planet_bearing,
            central_bearing: [carrier_table, sun_table],
            central_damping: damping.central,
            transmission_error: p.mesh_transmission_error,
            time_varying_mesh: p.mesh_model == MeshModel::PotentialEnergy,
            rigid,
            teeth,
            gears,
            system,
        })
    }

    /// Number of coordinates.
    pub fn dofs(&self) -> usize {
        self.system.dofs()
    }

    /// Whether the speed is prescribed through a rigid-body mode.
    pub fn has_rigid_mode(&self) -> bool {
        self.rigid.is_some()
    }

    /// Mesh position of planet 1's sun mesh [cycles] for sun angle θ relative to the carrier.
    pub fn mesh_position(&self, angle: f64) -> f64 {
        angle * self.teeth[0] / (2.0 * PI)
    }

    /// Carrier angle and speed for the kinematics.
    pub fn carrier(&self, kin: &Kinematics) -> (f64, f64, f64) {
        let r = self.teeth[0] / self.teeth[2];
        (kin.angle * r, kin.rate * r, kin.acceleration * r)
    }

    /// The relative sun rate θ' for an input (sun) speed ω_s [rad/s].
    pub fn relative_rate(&self, input_speed: f64) -> f64 {
        input_speed * self.teeth[2] / (self.teeth[0] + self.teeth[2])
    }

    /// The mesh positions (cycles) where a pair enters or leaves contact:
    /// the integrator steps onto them.
    pub fn event_fractions(&self) -> Vec<f64> {
        let mut out = Vec::new();
        if !self.time_varying_mesh {
            return out;
        }
        for (n, _) in self.system.planets.iter().enumerate() {
            let (sp, rp) = self.gears.meshes_of_planet(n as u32);
            for (offset, mesh) in [
                (self.system.phasing.sun[n], sp),
                (self.system.phasing.ring[n], rp),
            ] {
                let eps = mesh.contact_ratio();
                for f in [0.0, eps - eps.floor()] {
                    out.push((f - offset).rem_euclid(1.0));
                }
            }
        }
        out.sort_by(f64::total_cmp);
        out.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        out
    }

    /// Accelerations q'' for the state (q, q') into `acc`; records the
    /// internal forces into `probe` when given.
    pub fn accelerations(
        &self,
        inputs: &Inputs,
        q: &[f64],
        v: &[f64],
        acc: &mut [f64],
        mut probe: Option<&mut Probe>,
    ) {
        let (kin, mode, input_torque) = (&inputs.kinematics, inputs.stiffness, inputs.input_torque);
        acc.iter_mut().for_each(|a| *a = 0.0);
        let (theta_c, omega, omega_dot) = self.carrier(kin);
        self.add_meshes(kin, q, v, acc, mode, probe.as_deref_mut());
        self.add_planet_bearings(kin, q, v, acc, mode, probe.as_deref_mut());
        self.add_central_supports(kin, theta_c, omega, q, v, acc, mode, probe.as_deref_mut());
        self.add_frame_terms(kin, omega, omega_dot, q, v, acc);
        acc[Central::Sun.offset() + 2] += input_torque / self.system.radius[2];
        let reaction = self.rigid.as_ref().map_or(0.0, |phi| {
            let uc = Central::Carrier.offset() + 2;
            let lambda = -phi.iter().zip(acc.iter()).map(|(a, b)| a * b).sum::<f64>() / phi[uc];
            acc[uc] += lambda;
            lambda
        });
        for (a, w) in acc.iter_mut().zip(&self.inv_mass) {
            *a *= w;
        }
        if let Some(pr) = probe {
            pr.carrier_reaction = reaction * self.system.radius[0];
        }
    }

    fn add_meshes(
        &self,
        kin: &Kinematics,
        q: &[f64],
        v: &[f64],
        f: &mut [f64],
        mode: Stiffness,
        mut probe: Option<&mut Probe>,
    ) {
        let phi = self.mesh_position(kin.angle);
        let (s0, c0) = (2.0 * PI * phi).sin_cos();
        for (n, planet) in self.system.planets.iter().enumerate() {
            let (sp, rp) = self.gears.meshes_of_planet(n as u32);
            let ph = &self.system.phasing;
            let mut record = [[0.0; 2]; 2];
            for (m, (spring, mesh, offset)) in [
                (&planet.sun_mesh, sp, ph.sun[n]),
                (&planet.ring_mesh, rp, ph.ring[n]),
            ]
            .into_iter()
            .enumerate()
            {
                let k = match mode {
                    Stiffness::Instantaneous if self.time_varying_mesh => mesh.at(phi + offset),
                    _ => self.system.mesh_stiffness[m],
                };
                let (so, co) = self.phase_trig[n][m];
                let e = match mode {
                    Stiffness::Instantaneous => self.transmission_error * (s0 * co + c0 * so),
                    Stiffness::Mean => 0.0,
                };
                let force = k * (spring.of(q) - e) + self.mesh_damping[m] * spring.of(v);
                spring.add_to(f, -force);
                record[m] = [force, k];
            }
            if let Some(pr) = probe.as_deref_mut() {
                pr.mesh_force[n] = [record[0][0], record[1][0]];
                pr.mesh_stiffness[n] = [record[0][1], record[1][1]];
            }
        }
    }

    fn add_planet_bearings(
        &self,
        kin: &Kinematics,
        q: &[f64],
        v: &[f64],
        f: &mut [f64],
        mode: Stiffness,
        mut probe: Option<&mut Probe>,
    ) {
        let (k, pre) = self.planet_bearing.at(kin.angle, mode);
        let c = self.planet_bearing_damping;
        for (n, planet) in self.system.planets.iter().enumerate() {
            let (dr, dt) = (planet.bearing_radial.of(q), planet.bearing_tangential.of(q));
            let (vr, vt) = (planet.bearing_radial.of(v), planet.bearing_tangential.of(v));
            let fr = k[0] * dr + k[1] * dt + pre[0] + c * vr;
            let ft = k[2] * dr + k[3] * dt + pre[1] + c * vt;
            planet.bearing_radial.add_to(f, -fr);
            planet.bearing_tangential.add_to(f, -ft);
            if let Some(pr) = probe.as_deref_mut() {
                pr.planet_bearing_force[n] = [fr, ft];
            }
        }
        if let Some(pr) = probe {
            pr.bearing_stiffness[0] = self.planet_bearing.radial(k);
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn add_central_supports(
        &self,
        kin: &Kinematics,
        theta_c: f64,
        omega: f64,
        q: &[f64],
        v: &[f64],
        f: &mut [f64],
        mode: Stiffness,
        mut probe: Option<&mut Probe>,
    ) {
        let (s, c) = theta_c.sin_cos();
        for (b, central) in Central::ALL.into_iter().enumerate() {
            let i = central.offset();
            let r = self.system.radius[b];
            let support = self.system.supports[b];
            let (x, y, u) = (q[i], q[i + 1], q[i + 2]);
            // Housing-frame displacement of the body centre.
            let (xh, yh) = (c * x - s * y, s * x + c * y);
            let ring_mount = [support.translational, 0.0, 0.0, support.translational];
            let (k, pre, weight) = match central {
                Central::Ring => (ring_mount, [0.0; 2], [0.0; 2]),
                Central::Carrier | Central::Sun => {
                    let table = &self.central_bearing[usize::from(central == Central::Sun)];
                    let (k, pre) = table.at(kin.angle, mode);
                    (k, pre, table.load)
                }
            };
            // Bearing force on the housing; the body's weight, which the
            // static operating point put on this bearing, acts on the body.
            let fxh = k[0] * xh + k[1] * yh + pre[0];
            let fyh = k[2] * xh + k[3] * yh + pre[1];
            let (gx, gy) = (weight[0] - fxh, weight[1] - fyh);
            // Damping of the housing-frame velocity R (v + Ω × x), back in the carrier frame.
            let [ct, cu] = self.central_damping[b];
            f[i] += c * gx + s * gy - ct * (v[i] - omega * y);
            f[i + 1] += -s * gx + c * gy - ct * (v[i + 1] + omega * x);
            f[i + 2] -= support.torsional / (r * r) * u + cu * v[i + 2];
            if let Some(pr) = probe.as_deref_mut() {
                pr.support_force[b] = [fxh, fyh];
                match central {
                    Central::Carrier => pr.bearing_stiffness[2] = self.central_bearing[0].radial(k),
                    Central::Sun => pr.bearing_stiffness[1] = self.central_bearing[1].radial(k),
                    Central::Ring => {}
                }
            }
        }
    }

    /// Gyroscopic, centripetal and Euler forces of the rotating frame, the
    /// planets' centrifugal force, and the inertia of the nominal rotation.
    fn add_frame_terms(
        &self,
        kin: &Kinematics,
        omega: f64,
        omega_dot: f64,
        q: &[f64],
        v: &[f64],
        f: &mut [f64],
    ) {
        let b = &self.system.bodies;
        let a = self.system.radius[0];
        let zs_zp = self.teeth[0] / self.teeth[1];
        let nominal = [
            (b.carrier, self.system.radius[0], omega_dot),
            (b.ring, self.system.radius[1], 0.0),
            (b.sun, self.system.radius[2], omega_dot + kin.acceleration),
        ];
        let planet = (
            b.planet,
            self.system.radius[3],
            omega_dot - kin.acceleration * zs_zp,
        );
        let bodies = nominal
            .into_iter()
            .chain(std::iter::repeat_n(planet, self.system.planets.len()));
        for (k, (body, r, alpha)) in bodies.enumerate() {
            let i = 3 * k;
            let m = body.mass;
            f[i] += m * (2.0 * omega * v[i + 1] + omega * omega * q[i] + omega_dot * q[i + 1]);
            f[i + 1] += m * (-2.0 * omega * v[i] + omega * omega * q[i + 1] - omega_dot * q[i]);
            f[i + 2] -= body.inertia * alpha / r;
        }
        for n in 0..self.system.planets.len() {
            f[planet_offset(n)] += b.planet.mass * a * omega * omega;
        }
    }

    /// The static equilibrium under the input torque at constant relative
    /// rate `rate`, with the mean stiffnesses or with the instantaneous ones
    /// (and the transmission error) at angle 0: solves F(q) = 0 with the rigid
    /// mode held by the carrier reaction. Returns q.
    pub fn static_equilibrium(
        &self,
        rate: f64,
        input_torque: f64,
        stiffness: Stiffness,
    ) -> Result<Vec<f64>, ModelError> {
        let n = self.dofs();
        let kin = Kinematics {
            angle: 0.0,
            rate,
            acceleration: 0.0,
        };
        let zero = vec![0.0; n];
        let force = |q: &[f64]| {
            let mut acc = vec![0.0; n];
            self.accelerations(
                &Inputs {
                    kinematics: kin,
                    input_torque,
                    stiffness,
                },
                q,
                &zero,
                &mut acc,
                None,
            );
            DVector::from_iterator(n, acc.iter().zip(&self.inv_mass).map(|(a, w)| a / w))
        };
        // The forces are affine in q: F(q) = F0 − K q, K from unit displacements.
        let f0 = force(&zero);
        let mut k = DMatrix::zeros(n, n);
        let mut e = vec![0.0; n];
        for j in 0..n {
            e[j] = 1e-6;
            k.set_column(j, &((&f0 - force(&e)) / 1e-6));
            e[j] = 0.0;
        }
        // The rigid projection makes K singular along the rigid mode; pin that
        // direction by adding M φ φᵀ M (φᵀ M q = 0 at the solution).
        if let Some(phi) = &self.rigid {
            let mphi: Vec<f64> = phi.iter().zip(&self.inv_mass).map(|(p, w)| p / w).collect();
            let scale = k.diagonal().amax();
            for i in 0..n {
                for j in 0..n {
                    k[(i, j)] += scale * mphi[i] * mphi[j];
                }
            }
        }
        let q = k.lu().solve(&f0).ok_or_else(|| {
            invalid(
                "no static equilibrium: the stiffness matrix is singular (a body without support?)"
                    .into(),
            )
        })?;
        if q.iter().any(|x| !x.is_finite()) {
            return Err(invalid("static equilibrium is not finite".into()));
        }
        Ok(q.as_slice().to_vec())
    }

    /// Projects the rigid-body motion out of a state vector (q or q').
    pub fn remove_rigid(&self, x: &mut [f64]) {
        if let Some(phi) = &self.rigid {
            let c: f64 = phi
                .iter()
                .zip(x.iter())
                .zip(&self.inv_mass)
                .map(|((p, y), w)| p * y / w)
                .sum();
            for (y, p) in x.iter_mut().zip(phi) {
                *y -= c * p;
            }
        }
    }

    /// A probe sized for this model.
    pub fn probe(&self) -> Probe {
        let n = self.system.planets.len();
        Probe {
            mesh_force: vec![[0.0; 2]; n],
            mesh_stiffness: vec![[0.0; 2]; n],
            planet_bearing_force: vec![[0.0; 2]; n],
            ..Probe::default()
        }
    }
}

/// Damping coefficients from the damping ratios.
struct Damping {
    mesh: [f64; 2],
    planet_bearing: f64,
    central: [[f64; 2]; 3],
}

impl Damping {
    /// Mesh: c = 2ζ√(k̄ m_e), m_e = 1/(Σ 1/m_u) of the two bodies' u-masses
    /// I/r² (the ring as held: its u-mass plus none). Supports: c = 2ζ√(k m)
    /// with the supported body's mass (I/r² for torsion).
    fn new(p: &Params, sys: &PlanetarySystem, m: &DVector<f64>) -> Damping {
        let um = |c: Central| m[c.offset() + 2];
        let up = m[planet_offset(0) + 2];
        let pair = |a: f64, b: f64| a * b / (a + b);
        let mesh = [
            2.0 * p.mesh_damping_ratio
                * (sys.mesh_stiffness[0] * pair(um(Central::Sun), up)).sqrt(),
            2.0 * p.mesh_damping_ratio
                * (sys.mesh_stiffness[1] * pair(um(Central::Ring), up)).sqrt(),
        ];
        let zb = p.bearing_damping_ratio;
        let central = Central::ALL.map(|c| {
            let s = sys.supports[c as usize];
            let r = sys.radius[c as usize];
            [
                2.0 * zb * (s.translational * m[c.offset()]).sqrt(),
                2.0 * zb * (s.torsional / (r * r) * um(c)).sqrt(),
            ]
        });
        Damping {
            mesh,
            planet_bearing: 2.0 * zb * (sys.planet_bearing * m[planet_offset(0)]).sqrt(),
            central,
        }
    }
}

/// Bearing tables of carrier, planet and sun bearings.
fn bearing_tables(p: &Params, sys: &PlanetarySystem) -> Result<[BearingTable; 3], ModelError> {
    if p.bearing_model == BearingModel::Constant {
        return Ok([
            BearingTable::constant(sys.supports[0].translational),
            BearingTable::constant(sys.planet_bearing),
            BearingTable::constant(sys.supports[2].translational),
        ]);
    }
    let g = &sys.geometry;
    // θ' per unit input speed: 1 − ω_c/ω_s.
    let relative = 1.0 - g.carrier_speed(1.0);
    // The cage turns with the input speed: its angle per radian of θ is a
    // kinematic ratio, the same at every speed (so a run from standstill
    // has its ball passes too).
    let unit = Params {
        operating_input_speed: 1.0,
        ..p.clone()
    };
    let kinematic = operating_points(&unit, g, &sys.bodies);
    let mut tables = Vec::new();
    for (op, unit_op) in operating_points(p, g, &sys.bodies)
        .into_iter()
        .zip(kinematic)
    {
        let name = op.support.name();
        let passage = op
            .bearing
            .stiffness_over_ball_passage(op.load, op.centrifugal_force(), BEARING_SAMPLES)
            .map_err(|e| invalid(format!("{name} bearing: {e}")))?;
        let loaded = match unit_op.loaded_ring {
            LoadedRing::Inner => unit_op.inner_speed,
            LoadedRing::Outer => unit_op.outer_speed,
        };
        // Cage angle relative to the loaded ring per radian of θ (θ' = ω_s − ω_c).
        let ratio = (unit_op.cage_speed() - loaded) / relative;
        let k: Vec<[f64; 4]> = passage
            .stiffness
            .iter()
            .map(|m| [m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]])
            .collect();
        let pre = passage
            .stiffness
            .iter()
            .zip(&passage.displacement)
            .map(|(m, d)| {
                let kd = m * d;
                [op.load.x - kd.x, op.load.y - kd.y]
            })
            .collect();
        tables.push((
            op.support,
            BearingTable {
                spacing: 2.0 * PI / f64::from(op.bearing.balls),
                ratio,
                k,
                p: pre,
                load_direction: [passage.load_direction.x, passage.load_direction.y],
                load: [op.load.x, op.load.y],
            },
        ));
    }
    let take = |s: crate::system::Support| {
        tables
            .iter()
            .find(|(t, _)| *t == s)
            .map(|(_, b)| b.clone())
            .expect("all three bearings are built")
    };
    use crate::system::Support;
    Ok([
        take(Support::Carrier),
        take(Support::Planet),
        take(Support::Sun),
    ])
}
