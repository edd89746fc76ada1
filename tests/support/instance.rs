//! An FMU instance through the crate's Rust API (the C ABI has `fmi.rs`),
//! with a logger that keeps what the instance logs, and its variables by
//! name. Included with `mod support { pub mod instance; }` by the tests that
//! use it; each uses a part, hence `allow(dead_code)`.
#![allow(dead_code)]

use std::sync::{Arc, Mutex};

use planetary_gearbox::fmi::{guid, variables, Instance, Status, Variant};

/// What an instance logged: status and message.
pub type Log = Arc<Mutex<Vec<(Status, String)>>>;

/// A new instance of `variant` called `name`, and its log.
pub fn instance(name: &str, variant: Variant) -> (Instance, Log) {
    let log = Arc::new(Mutex::new(Vec::new()));
    let sink = Arc::clone(&log);
    let logger = Box::new(move |status: Status, _: &str, message: &str| {
        sink.lock().unwrap().push((status, message.to_string()));
    });
    let inst = Instance::new(name, &guid(variant), variant, logger).unwrap();
    (inst, log)
}

/// The value reference of the variable `name` of `variant`.
pub fn vr(variant: Variant, name: &str) -> u32 {
    variables(variant)
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

/// The Real variable `name`.
pub fn get(inst: &mut Instance, variant: Variant, name: &str) -> f64 {
    let mut out = [0.0];
    assert_eq!(
        inst.get_real(&[vr(variant, name)], &mut out),
        Status::Ok,
        "{name}"
    );
    out[0]
}

/// Sets the Real variable `name` to `x`.
pub fn set(inst: &mut Instance, variant: Variant, name: &str, x: f64) {
    assert_eq!(
        inst.set_real(&[vr(variant, name)], &[x]),
        Status::Ok,
        "{name}"
    );
}
