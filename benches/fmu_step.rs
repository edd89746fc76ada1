//! The FMU's own cost per fmi2DoStep at a 10 kHz communication rate, against
//! the native simulation of the same 1.2 s (recorded at 10 kHz):
//! `cargo bench --bench fmu_step`. Not a test: no thresholds.
//!
//! `FMU_STEP_DURATION=0.05` shortens both runs, e.g. to count their
//! instructions apart, free of the machine's noise:
//! `valgrind --tool=callgrind --toggle-collect='*fmu_run*'` (or `'*native_run*'`)
//! on the bench binary.

use std::time::Instant;

use planetary_gearbox::dynamics::{record, RunSpec};
use planetary_gearbox::fmi::{guid, variables, Instance};
use planetary_gearbox::params::Params;

const STEP: f64 = 1e-4;

/// Simulated seconds of each run: 1.2, or `FMU_STEP_DURATION`.
fn duration() -> f64 {
    std::env::var("FMU_STEP_DURATION")
        .ok()
        .map(|v| v.parse().expect("FMU_STEP_DURATION: seconds"))
        .unwrap_or(1.2)
}

#[inline(never)]
fn fmu_run(duration: f64) -> f64 {
    let mut inst = Instance::new("bench", &guid(3), 3, Box::new(|_, _, _| {})).unwrap();
    let outputs: Vec<u32> = variables(3)
        .iter()
        .filter(|v| {
            ["sun.rotating.vy", "sensor.acceleration", "output_torque"].contains(&v.name.as_str())
        })
        .map(|v| v.value_reference)
        .collect();
    let mut values = vec![0.0; outputs.len()];
    inst.setup_experiment(None, 0.0, None);
    inst.enter_initialization();
    inst.exit_initialization();
    let steps = (duration / STEP).round() as usize;
    let start = Instant::now();
    for k in 0..steps {
        inst.do_step(k as f64 * STEP, STEP);
        inst.get_real(&outputs, &mut values);
    }
    start.elapsed().as_secs_f64()
}

#[inline(never)]
fn native_run(duration: f64) -> f64 {
    let p = Params::default();
    let start = Instant::now();
    record(
        &p,
        &RunSpec {
            settle: 0.0,
            duration,
            sample_rate: 1.0 / STEP,
            final_speed: p.operating_input_speed,
        },
    )
    .unwrap();
    start.elapsed().as_secs_f64()
}

fn main() {
    let duration = duration();
    let (fmu, native) = (fmu_run(duration), native_run(duration));
    let steps = duration / STEP;
    println!(
        "fmu: {:.1} µs per doStep (1e-4 s steps, {:.3} s wall per simulated s); native: {:.3} s wall per simulated s; fmu/native = {:.2}",
        fmu / steps * 1e6,
        fmu / duration,
        native / duration,
        fmu / native
    );
}
