//! Time response: the evaluable equations of motion, the integrator, the
//! simulation driver, its recordings and the run facade that the FMU and
//! the CLI share.
//!
//! - [`DynamicModel`] (`model`): the equations of motion M q'' = F(t, q, q')
//!   with the contact laws of the meshes and the supports (`support_forces`).
//! - [`Simulation`] (`simulation`): the static start (`start`), the drive of
//!   the rotation (`drive`), the mesh events (`mesh_events`), the outputs
//!   (`outputs`, from the forces an evaluation records in a [`Probe`]) and the
//!   saved state (`saved_state`, `codec`).
//! - [`record`] (`recording`): a settled run sampled at a fixed rate.
//! - [`Run`] (`run`): a simulation with its running indicators and the
//!   frequencies derived from its parameters, the one door of the FMU and the CLI.
pub mod codec;
mod drive;
mod equilibrium;
mod error;
mod integrator;
mod kinematics;
mod measurement;
mod mesh_events;
mod mesh_friction;
mod model;
mod outputs;
mod probe;
mod recording;
pub mod run;
mod saved_state;
mod simulation;
mod start;
mod support_forces;

pub use drive::Drive;
pub use error::SimulationError;
pub use integrator::{Dopri5, IntegrationError, Sampling};
pub use kinematics::{EndTorques, Inputs, Kinematics, Stiffness};
pub use measurement::{AntiAlias, ORDER as ANTI_ALIAS_ORDER};
pub use model::{CrackContact, DynamicModel, ModelError};
pub use outputs::{evaluate_outputs, output_specs, Measure, OutputInputs, OutputSpec};
pub use probe::{BearingProbe, MeshProbe, PlanetMeshes, Probe, ShaftProbe};
pub use recording::{record, resolving_sample_rate, Recording, RunSpec};
pub use run::{Derived, Run, RUNNING_INDICATORS};
pub use simulation::{Sample, Simulation, RATE_STEP};
