//! The mesh-stiffness tables of the whole planetary set, built once from the
//! parameters: the geometry, the teeth of sun, planet and ring, the crack on
//! its gear, and one [`MeshStiffness`] per mesh type.

use super::geometry::{GeometryError, PlanetaryGeometry};
use super::mesh_stiffness::{CrackedFlanks, CrackedMember, MeshCrack, MeshStiffness, MeshTeeth};
use super::tooth::{Crack, CrackError, Material, Tooth};
use crate::params::{CrackedGear, Params};

/// Why the gear set's stiffness cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GearSetError {
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    #[error(transparent)]
    Crack(#[from] CrackError),
    #[error("{0}")]
    Invalid(String),
}

/// Stiffness tables of the planetary set.
#[derive(Debug, Clone)]
pub struct GearSetStiffness {
    pub geometry: PlanetaryGeometry,
    pub material: Material,
    /// Sun–planet mesh of a healthy planet (and of every planet for a sun crack).
    pub sun_planet: MeshStiffness,
    /// Ring–planet mesh of a healthy planet (and of every planet for a ring crack).
    pub ring_planet: MeshStiffness,
    /// Meshes of the cracked planet, when `crack.gear = planet`: (planet index
    /// from 0, its sun mesh, its ring mesh).
    pub cracked_planet: Option<(u32, MeshStiffness, MeshStiffness)>,
    /// Model-validity warnings (e.g. the fillet-foundation fit's range).
    pub warnings: Vec<String>,
}

impl GearSetStiffness {
    /// Builds geometry and every table for the parameter set.
    pub fn new(p: &Params) -> Result<GearSetStiffness, GearSetError> {
        let geometry = PlanetaryGeometry::new(p)?;
        check_bores(p, &geometry)?;
        let material = Material {
            youngs_modulus: p.gear_youngs_modulus,
            poisson_ratio: p.gear_poisson_ratio,
            face_width: p.gear_face_width,
        };
        let sun = Tooth::new(geometry.sun, material, p.sun_bore_diameter / 2.0);
        let planet = Tooth::new(geometry.planet, material, p.planet_bore_diameter / 2.0);
        let ring = Tooth::new(geometry.ring, material, p.ring_outer_diameter / 2.0);
        let warnings = [("sun", &sun), ("planet", &planet)]
            .iter()
            .filter_map(|(n, t)| t.foundation_warning(n))
            .collect();
        let crack = Crack {
            depth: p.crack_depth,
            angle: p.crack_angle,
        };
        check_crack_indices(p)?;
        let sp = MeshTeeth {
            mesh: &geometry.sun_planet,
            driver: &sun,
            driven: &planet,
            material,
        };
        let rp = MeshTeeth {
            mesh: &geometry.ring_planet,
            driver: &planet,
            driven: &ring,
            material,
        };
        let tooth = p.crack_tooth;
        // Sun and ring teeth are loaded on their drive flank only: the crack
        // grew there and closes under coast load. A planet tooth is loaded on
        // both flanks (sun on one, ring on the other): see [`CrackedFlanks`].
        let cracked = |member, flanks, gear| MeshCrack {
            member,
            crack,
            flanks,
            gear,
        };
        let (sun_crack, ring_crack) = match p.crack_gear {
            CrackedGear::Sun => (
                Some(cracked(
                    CrackedMember::Driver(tooth),
                    CrackedFlanks::Drive,
                    "sun",
                )),
                None,
            ),
            CrackedGear::Ring => (
                None,
                Some(cracked(
                    CrackedMember::Driven(tooth),
                    CrackedFlanks::Drive,
                    "ring",
                )),
            ),
            CrackedGear::None | CrackedGear::Planet => (None, None),
        };
        let cracked_planet = match p.crack_gear {
            CrackedGear::Planet => Some((
                p.crack_planet - 1,
                MeshStiffness::new(
                    sp,
                    Some(cracked(
                        CrackedMember::Driven(tooth),
                        CrackedFlanks::Both,
                        "planet",
                    )),
                )?,
                MeshStiffness::new(
                    rp,
                    Some(cracked(
                        CrackedMember::Driver(tooth),
                        CrackedFlanks::Both,
                        "planet",
                    )),
                )?,
            )),
            _ => None,
        };
        Ok(GearSetStiffness {
            sun_planet: MeshStiffness::new(sp, sun_crack)?,
            ring_planet: MeshStiffness::new(rp, ring_crack)?,
            geometry,
            material,
            cracked_planet,
            warnings,
        })
    }

    /// The sun–planet and ring–planet mesh models of planet `n` (from 0).
    pub fn meshes_of_planet(&self, n: u32) -> (&MeshStiffness, &MeshStiffness) {
        match &self.cracked_planet {
            Some((k, sp, rp)) if *k == n => (sp, rp),
            _ => (&self.sun_planet, &self.ring_planet),
        }
    }
}

fn check_bores(p: &Params, g: &PlanetaryGeometry) -> Result<(), GearSetError> {
    let checks = [
        (
            "sun.bore_diameter",
            p.sun_bore_diameter,
            2.0 * g.sun.root_radius,
            true,
        ),
        (
            "planet.bore_diameter",
            p.planet_bore_diameter,
            2.0 * g.planet.root_radius,
            true,
        ),
        (
            "ring.outer_diameter",
            p.ring_outer_diameter,
            2.0 * g.ring.root_radius,
            false,
        ),
    ];
    for (name, value, root, below) in checks {
        if (below && value >= root) || (!below && value <= root) {
            let side = if below { "below" } else { "above" };
            return Err(GearSetError::Invalid(format!(
                "{name} = {value} m must be {side} the root diameter {root:.6} m: no rim is left"
            )));
        }
    }
    Ok(())
}

fn check_crack_indices(p: &Params) -> Result<(), GearSetError> {
    let teeth = match p.crack_gear {
        CrackedGear::None => return Ok(()),
        CrackedGear::Sun => p.sun_teeth,
        CrackedGear::Planet => p.planet_teeth,
        CrackedGear::Ring => p.ring_teeth,
    };
    if p.crack_tooth >= teeth {
        return Err(GearSetError::Invalid(format!(
            "crack.tooth = {} is out of range: allowed 0 to {} for the {} teeth of the cracked gear",
            p.crack_tooth,
            teeth - 1,
            teeth
        )));
    }
    if p.crack_gear == CrackedGear::Planet && p.crack_planet > p.planet_count {
        return Err(GearSetError::Invalid(format!(
            "crack.planet = {} is out of range: allowed 1 to planet.count = {}",
            p.crack_planet, p.planet_count
        )));
    }
    Ok(())
}
