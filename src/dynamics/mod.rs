//! Time response: the evaluable equations of motion, the integrator, the
//! simulation driver and its outputs.
mod bearings;
pub mod codec;
mod equilibrium;
mod integrator;
mod model;
mod outputs;
mod simulate;

pub use integrator::{Dopri5, IntegrationError};
pub use model::{
    CrackContact, DynamicModel, EndTorques, Inputs, Kinematics, ModelError, Probe, Stiffness,
};
pub use outputs::{evaluate_outputs, output_specs, OutputInputs, OutputSpec};
pub use simulate::{
    record, resolving_sample_rate, Drive, Recording, RunSpec, Sample, Simulation, SimulationError,
};
