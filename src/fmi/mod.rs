//! The FMI 2.0 co-simulation layer: the variable table, the model
//! description generated from it, the instance state machine, FMU-state
//! serialisation and the C interface. It knows the gearbox only through the
//! parameter table ([`crate::params`]), its variable table and the run
//! facade ([`crate::dynamics::run`]).
pub mod c_api;
mod instance;
mod model_description;
mod resources;
mod variables;

pub use instance::{mask, Instance, Logger, Phase, Snapshot, Status, MAX_OUTPUT_DERIVATIVE_ORDER};
pub use model_description::{guid, model_description_xml, LOG_CATEGORIES, MODEL_IDENTIFIER};
pub use resources::{resources_text, variant_from_resources, RESOURCES_FILE};
pub use variables::{
    variables, Calculated, Ports, Role, Source, VarType, Variable, Variant, CHARACTERISTIC,
    INDICATORS, RIGID_SET, SAMPLE_RATE,
};
