//! Numerical faults and corrupted FMU states, through the C ABI.
//!
//! Numerical faults: near-zero damping driven at a natural frequency, a huge
//! torque, a crack at its depth limit, a fast speed ramp through the
//! resonances. Each run must either stay finite (every output of every step)
//! or end in fmi2Discard/fmi2Error with a logged message before any output
//! turns non-finite; after a Discard, fmi2GetRealStatus(fmi2LastSuccessfulTime)
//! is the start of the failed step and the instance can be reset and reused.
//!
//! Corrupted states: truncated, bit-flipped (every header bit, a sample of
//! payload bits), another FMU's GUID, a future format version, and payloads
//! with a recomputed checksum whose content is inconsistent: all must be
//! refused by fmi2DeSerializeFMUstate with fmi2Error and a message.
//!
//! The findings of `scripts/reliability/README.md` (F1 to F7) each have a
//! reproduction here; all are fixed and run as ordinary tests. A new finding
//! gets a test marked `#[ignore = "bug: ..."]` until it is fixed.

mod support {
    pub mod fmi;
}

use std::f64::consts::PI;
use std::ffi::{c_int, c_void};
use std::time::{Duration, Instant};

use planetary_gearbox::dynamics::output_specs;
use planetary_gearbox::fmi::c_api as api;
use planetary_gearbox::fmi::{guid, variables, INDICATORS};
use planetary_gearbox::gear::{Material, PlanetaryGeometry, Tooth};
use planetary_gearbox::params::{Params, Value, PARAMETERS};
use support::fmi::*;

/// How a driven run ended.
#[derive(Debug)]
enum End {
    /// Every step OK, every output finite.
    Finite { steps: usize, t: f64 },
    /// A step was discarded (or refused) with a message at time `t`.
    Stopped {
        status: c_int,
        t: f64,
        message: String,
    },
}

/// Steps `f` over `duration` with step `h`, setting the inputs from `inputs(t)`
/// before each step. After every OK step all outputs must be readable and
/// finite. A Discard or Error must come with a message, leave the last
/// successful time at the step's start and every readable output finite; then
/// the instance is reset and reused (initialised at the defaults and stepped).
fn drive(f: &Fmu, h: f64, duration: f64, inputs: impl Fn(f64) -> (f64, f64)) -> End {
    let outs = output_vrs();
    let (vt, vs) = (vr("input_torque"), vr("input_speed"));
    let mut t = 0.0;
    let mut steps = 0;
    while t < duration {
        let (torque, speed) = inputs(t);
        assert_eq!(f.set_real(vt, torque), OK, "{}", f.env.dump());
        assert_eq!(f.set_real(vs, speed), OK, "{}", f.env.dump());
        let mark = f.env.len();
        let st = f.step(t, h);
        match st {
            // fmi2Warning: a step longer than the measurement chain protects
            // (once per instance; tests/fmi_measurement.rs).
            OK | WARNING => {
                t += h;
                steps += 1;
                let (st, v) = f.get_reals(&outs);
                assert_eq!(
                    st,
                    OK,
                    "outputs after an OK step at t = {t}: {}",
                    f.env.dump()
                );
                if let Some(k) = v.iter().position(|x| !x.is_finite()) {
                    panic!(
                        "output vr {} = {} after an OK step at t = {t}",
                        outs[k], v[k]
                    );
                }
            }
            DISCARD | ERROR => {
                let entries = f.env.since(mark);
                let message = entries
                    .iter()
                    .find(|(s, _, m)| *s == st && !m.is_empty())
                    .map(|(_, _, m)| m.clone())
                    .unwrap_or_else(|| panic!("status {st} at t = {t} without a message"));
                if st == DISCARD {
                    let (s2, last) = f.last_successful_time();
                    assert_eq!(s2, OK);
                    assert_eq!(last, t, "fmi2LastSuccessfulTime after a Discard");
                    // Outputs readable in the failed state are finite, or refused with a message.
                    let mark = f.env.len();
                    let (s3, v) = f.get_reals(&outs);
                    if s3 == OK {
                        assert!(
                            v.iter().all(|x| x.is_finite()),
                            "non-finite output after the Discard"
                        );
                    } else {
                        assert!(f.env.len() > mark, "refused without a message");
                    }
                }
                reset_and_reuse(f);
                return End::Stopped {
                    status: st,
                    t,
                    message,
                };
            }
            other => panic!("fmi2DoStep returned {other} at t = {t}: {}", f.env.dump()),
        }
    }
    End::Finite { steps, t }
}

/// fmi2Reset, then the default parameters initialise and step finitely.
fn reset_and_reuse(f: &Fmu) {
    assert_eq!(f.reset(), OK, "{}", f.env.dump());
    f.init();
    let mut t = 0.0;
    for _ in 0..50 {
        assert_eq!(f.step(t, 1e-4), OK, "{}", f.env.dump());
        t += 1e-4;
    }
    let (st, v) = f.get_reals(&output_vrs());
    assert_eq!(st, OK);
    assert!(v.iter().all(|x| x.is_finite()));
    let (st, last) = f.last_successful_time();
    assert_eq!((st, last), (OK, t));
}

fn assert_ends_safely(what: &str, end: &End) {
    match end {
        End::Finite { steps, t } => println!("{what}: finite over {steps} steps to t = {t:.4} s"),
        End::Stopped { status, t, message } => {
            assert!(*status == DISCARD || *status == ERROR);
            println!("{what}: status {status} at t = {t:.5} s: {message}");
        }
    }
}

// ---------------------------------------------------------------------------
// Numerical faults
// ---------------------------------------------------------------------------

/// Undamped tight meshes on linear bearings (`UNDAMPED_TIGHT`), the torque oscillating at
/// natural frequency k (several modes, two amplitudes), 20 steps per period.
#[test]
fn undamped_resonance_ends_in_discard_or_stays_finite() {
    let mut discards = 0;
    for k in [2, 4, 6, 7] {
        for amp in [30.0, 3000.0] {
            let f = Fmu::new("resonance");
            let st = init_with(&f, &UNDAMPED_TIGHT, &LINEAR_BEARINGS);
            assert_eq!(st, OK, "{}", f.env.dump());
            let (st, freq) = f.get_real(vr(&format!("modal.frequency[{k}]")));
            assert_eq!(st, OK);
            assert!(
                freq.is_finite() && freq > 0.0,
                "modal.frequency[{k}] = {freq}"
            );
            let speed = f.get_real(vr("input_speed")).1;
            let end = drive(&f, 1.0 / (20.0 * freq), 0.06, |t| {
                (30.0 + amp * (2.0 * PI * freq * t).sin(), speed)
            });
            assert_ends_safely(&format!("mode {k} ({freq:.1} Hz), ±{amp} N.m"), &end);
            discards += matches!(end, End::Stopped { .. }) as usize;
        }
    }
    // The 1.9 kHz mode at ±3000 N.m diverges within a few ms: the Discard path is exercised.
    assert!(
        discards >= 1,
        "no resonance run diverged: the Discard path was not exercised"
    );
}

/// The largest torque the input allows, from the start and as a sudden step.
#[test]
fn huge_torque_ends_in_discard_or_stays_finite() {
    let f = Fmu::new("torque-start");
    assert_eq!(
        init_with(&f, &[("input_torque", 1e5)], &[]),
        OK,
        "{}",
        f.env.dump()
    );
    let speed = f.get_real(vr("input_speed")).1;
    assert_ends_safely(
        "1e5 N.m from the start",
        &drive(&f, 1e-4, 0.02, |_| (1e5, speed)),
    );

    let f = Fmu::new("torque-jump");
    f.init();
    assert_ends_safely(
        "30 → 1e5 N.m in one step",
        &drive(&f, 1e-4, 0.02, |_| (1e5, speed)),
    );

    let f = Fmu::new("torque-reversal");
    f.init();
    assert_ends_safely(
        "±1e5 N.m at 1 kHz",
        &drive(&f, 5e-5, 0.02, |t| {
            (1e5 * (2.0 * PI * 1e3 * t).sin(), speed)
        }),
    );
}

/// A sun crack at 60°: just below the depth limit (the sun tooth's root half
/// thickness over sin 60°: the crack reaches the centre line) initialises and
/// steps finitely; just above, initialisation fails with a message naming the limit.
#[test]
fn crack_at_its_depth_limit() {
    const SUN: i32 = 2;
    let angle = 60f64.to_radians();
    let try_depth = |depth: f64| {
        let f = Fmu::new("crack");
        let st = init_with(
            &f,
            &[("crack.depth", depth), ("crack.angle", angle)],
            &[("crack.gear", SUN)],
        );
        (st, f)
    };
    let p = Params::default();
    let material = Material {
        youngs_modulus: p.gear_youngs_modulus,
        poisson_ratio: p.gear_poisson_ratio,
        face_width: p.gear_face_width,
    };
    let sun = PlanetaryGeometry::new(&p).unwrap().sun;
    let limit =
        Tooth::new(sun, material, p.sun_bore_diameter / 2.0).root_half_thickness() / angle.sin();
    // Bisect the limit between two depths either side of it.
    let (mut lo, mut hi) = (limit - 5e-6, limit + 5e-6);
    assert_eq!(try_depth(lo).0, OK);
    assert_eq!(try_depth(hi).0, ERROR);
    while hi - lo > 1e-13 {
        let mid = 0.5 * (lo + hi);
        if try_depth(mid).0 == OK {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    println!("crack depth limit at 60°: {lo:.9e} m");
    assert!((lo - limit).abs() < 1e-9, "limit {lo} vs {limit}");

    // Just below: a valid, very deep crack; outputs and calculated values finite.
    for depth in [lo, lo * (1.0 - 1e-6), 0.999 * lo] {
        let (st, f) = try_depth(depth);
        assert_eq!(st, OK, "depth {depth}: {}", f.env.dump());
        for k in 1..=18 {
            let (st, x) = f.get_real(vr(&format!("modal.frequency[{k}]")));
            assert!(
                st == OK && x.is_finite(),
                "modal.frequency[{k}] = {x} at depth {depth}"
            );
        }
        let speed = f.get_real(vr("input_speed")).1;
        // Long enough for the cracked sun tooth to mesh several times (it meets
        // a planet at N (f_s - f_c) ≈ 40 Hz, so 30 ms covers one pass per planet).
        let end = drive(&f, 2e-4, 0.03, |_| (30.0, speed));
        assert_ends_safely(&format!("crack depth {depth:.9e} m"), &end);
    }
    // Just above: refused at initialisation, with the reason.
    for depth in [hi, hi * (1.0 + 1e-9), limit + 1e-6] {
        let (st, f) = try_depth(depth);
        assert_eq!(st, ERROR, "depth {depth} was accepted");
        let log = f.env.dump();
        assert!(
            log.contains("crack.depth") && log.contains("largest depth"),
            "message: {log}"
        );
        // The instance is in the error state: reset brings it back.
        reset_and_reuse(&f);
    }
}

/// Finding F3 (fixed in e58a63b and b2f2bb6): the divergence limit was 1000
/// times the static deflection at the torque the instance was initialised
/// with, so a master that initialised at the default 30 N.m and later raised
/// the input to 1e5 N.m (the top of its range, 3333 times more) got
/// fmi2Discard "the solution diverged" although
/// the same torque from the start runs finitely (see
/// `huge_torque_ends_in_discard_or_stays_finite`). Here the torque ramps
/// slowly (over 20 ms, with the default damping): no resonance, no
/// instability, and a step must not be discarded.
#[test]
fn raising_the_torque_after_initialisation_is_not_a_divergence() {
    let f = Fmu::new("torque-ramp");
    f.init();
    let speed = f.get_real(vr("input_speed")).1;
    let end = drive(&f, 1e-4, 0.03, |t| {
        (30.0 + (1e5 - 30.0) * (t / 0.02).min(1.0), speed)
    });
    assert!(
        matches!(end, End::Finite { .. }),
        "a slow torque ramp 30 → 1e5 N.m was stopped: {end:?}"
    );
}

/// A parameter set inside the declared ranges either initialises into a model
/// that can step (calculated natural frequencies finite, the elastic ones
/// positive) or is refused at initialisation with a message. Finding F6 (fixed
/// in e58a63b: lumped masses below 1 g are refused):
/// planet.mass = 1e-300 kg (range 0 to 1e4) initialises, every
/// modal.frequency reads 0 and the first step is discarded ("non-finite
/// state"); masses from 1e-100 to 1e-6 kg are refused with an unrelated
/// message ("more than one rigid-body mode ... hold the ring").
#[test]
fn degenerate_masses_are_refused_at_initialisation() {
    for m in [1e-300, 1e-100, 1e-12] {
        let f = Fmu::new("mass");
        let st = init_with(&f, &[("planet.mass", m)], &[]);
        if st == ERROR {
            assert!(f.env.len() > 0, "refused without a message");
            continue;
        }
        assert_eq!(st, OK);
        let modal: Vec<f64> = (1..=18)
            .map(|k| f.get_real(vr(&format!("modal.frequency[{k}]"))).1)
            .collect();
        assert!(
            modal.iter().all(|x| x.is_finite()) && modal[1..].iter().all(|x| *x > 0.0),
            "planet.mass = {m:e}: modal frequencies {modal:?}"
        );
        assert_eq!(
            f.step(0.0, 1e-4),
            OK,
            "planet.mass = {m:e}: {}",
            f.env.dump()
        );
    }
}

/// From standstill to the largest input speed (2000 rad/s) in 50 ms, through
/// every mesh resonance, then held.
#[test]
fn fast_speed_ramp_through_the_resonances() {
    for (damping, label) in [(None, "default damping"), (Some(0.0), "zero damping")] {
        let f = Fmu::new("ramp");
        let reals: Vec<(&str, f64)> = match damping {
            None => vec![("input_speed", 0.0)],
            Some(z) => vec![
                ("input_speed", 0.0),
                ("mesh.damping_ratio", z),
                ("bearing.damping_ratio", z),
            ],
        };
        assert_eq!(init_with(&f, &reals, &[]), OK, "{}", f.env.dump());
        let t0 = Instant::now();
        let end = drive(&f, 1e-4, 0.06, |t| (30.0, (2000.0 * t / 0.05).min(2000.0)));
        assert_ends_safely(&format!("0 → 2000 rad/s in 50 ms, {label}"), &end);
        println!("  ({:.2} s wall)", t0.elapsed().as_secs_f64());
    }
}

/// After fmi2Discard, only the FMI functions that the stepFailed state allows
/// pass; doStep is refused; fmi2Terminated is false; and the instance comes
/// back through fmi2SetFMUstate as well as through fmi2Reset.

#[test]
fn after_discard_the_state_machine_and_recovery() {
    let f = Fmu::new("discard");
    let Divergence {
        status: st,
        t,
        h,
        saved,
        ..
    } = drive_into_discard(&f);
    assert_eq!(st, DISCARD, "{}", f.env.dump());
    assert_eq!(f.last_successful_time(), (OK, t));
    assert_eq!(f.terminated(), (OK, 0));
    // doStep is not allowed in stepFailed.
    let mark = f.env.len();
    assert_eq!(f.step(t, h), ERROR);
    assert!(f.env.since(mark).iter().any(|(s, _, _)| *s == ERROR));
    // The saved state brings it back to stepping.
    assert_eq!(
        unsafe { api::fmi2SetFMUstate(f.c, saved) },
        OK,
        "{}",
        f.env.dump()
    );
    assert_eq!(f.last_successful_time(), (OK, 0.0));
    assert_eq!(f.step(0.0, 1e-4), OK, "{}", f.env.dump());
}

// ---------------------------------------------------------------------------
// Step sizes (findings)
// ---------------------------------------------------------------------------

/// The standard lets a master make any positive step (e.g. to land on an
/// event); the FMU should advance by it. Finding F1 (fixed in e58a63b: negligible
/// steps are no-ops): steps below ~1e-15 s (relative
/// to t) come back as fmi2Discard "step size underflow … too stiff", and
/// the instance is then stuck in stepFailed.
#[test]
fn tiny_positive_steps_are_accepted() {
    for (t0, h) in [
        (0.0, 1e-16),
        (0.0, 1e-300),
        (1.0 / 1024.0, 1e-17),
        (1.0 / 1024.0, 1e-16),
    ] {
        let f = Fmu::new("tiny");
        f.init();
        if t0 > 0.0 {
            // fmi2Warning: 1/1024 s is longer than the measurement chain protects.
            assert_eq!(f.step(0.0, t0), WARNING);
        }
        let st = f.step(t0, h);
        assert_eq!(st, OK, "doStep(t = {t0}, h = {h:e}): {}", f.env.dump());
        assert_eq!(f.last_successful_time(), (OK, t0 + h));
    }
}

/// Runs one step of `h` seconds at input speed `speed` in a child process
/// (memory limited to 4 GiB) and reports how it ended within `limit`: the
/// child's report line (status and the call's own duration), or why there
/// is none.
fn huge_step_in_child(h: f64, speed: Option<f64>, limit: Duration) -> String {
    let exe = std::env::current_exe().unwrap();
    let mut child = std::process::Command::new(exe)
        .args([
            "child_huge_step",
            "--exact",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env("FMI_FAULTS_HUGE_STEP", format!("{h:e}"))
        .env(
            "FMI_FAULTS_HUGE_SPEED",
            speed.map_or(String::new(), |s| format!("{s:e}")),
        )
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let out = child.wait_with_output().unwrap();
            let text = String::from_utf8_lossy(&out.stdout).to_string()
                + &String::from_utf8_lossy(&out.stderr);
            // The harness writes "test child_huge_step ... " before the
            // child's own output, on the same line.
            let line = text
                .lines()
                .find_map(|l| l.find("HUGE STEP").map(|k| &l[k..]))
                .unwrap_or("")
                .to_string();
            return format!(
                "exited ({status}) after {:.1} s: {line}",
                start.elapsed().as_secs_f64()
            );
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return format!("did not return within {limit:?} (killed)");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// The child side of [`huge_steps_return_within_the_call_bound`].
#[test]
#[ignore = "run by huge_steps_return_within_the_call_bound in a child process"]
fn child_huge_step() {
    let Ok(h) = std::env::var("FMI_FAULTS_HUGE_STEP") else {
        return;
    };
    let h: f64 = h.parse().unwrap();
    let limit = libc::rlimit {
        rlim_cur: 4 << 30,
        rlim_max: 4 << 30,
    };
    unsafe { libc::setrlimit(libc::RLIMIT_AS, &limit) };
    let f = Fmu::new("huge");
    if let Some(speed) = std::env::var("FMI_FAULTS_HUGE_SPEED")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
    {
        assert_eq!(f.set_real(vr("input_speed"), speed), OK);
    }
    f.init();
    let t0 = Instant::now();
    let st = f.step(0.0, h);
    println!(
        "HUGE STEP h = {h:e}: status {st} after {:.3} s: {}",
        t0.elapsed().as_secs_f64(),
        f.env.dump()
    );
}

/// A master may propose any step; a call must return, with Discard or Error
/// if the FMU cannot or will not do it. Finding F2 (fixed
/// in e58a63b: steps above 10 s are refused at once): a huge step without a
/// stop time ran for as long as the simulated time takes (about 0.8 s per
/// simulated second at the default speed: 1e3 s ≈ 13 min), and one near
/// 1e300 s never ended: the list of indicator sample times grew without bound
/// until the allocation failed and the process aborted (SIGABRT).
#[test]
fn huge_steps_return_within_the_call_bound() {
    let mut failures = Vec::new();
    for h in [1e3, 1e300, f64::MAX] {
        // 60 s only guards against a hang; the step must be refused at once.
        let r = huge_step_in_child(h, None, Duration::from_secs(60));
        println!("h = {h:e}: {r}");
        let ok = r.contains("exited (exit status: 0)") && r.contains(&format!("status {ERROR} "));
        if !ok {
            failures.push(format!("h = {h:e}: {r}"));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The longest step the FMU accepts (10 s) must also return within a bound,
/// at the default speed and at the top of the input speed range. Finding
/// F2b (fixed: a work budget per call): the 10 s cap bounded the simulated
/// time, not the work, and one such call took 8-28 s of wall time. Now a
/// call that needs more than its budget of evaluations ends in fmi2Discard
/// at the time it reached, with a consistent state there: the outputs equal
/// those of a run that steps to that time in short steps (within the
/// solver's tolerance), and the master can restore a saved state and go on
/// with shorter steps. Deterministic: the budget counts work, not seconds.
#[test]
fn a_step_beyond_the_work_budget_ends_in_discard_at_the_time_reached() {
    let compared = [
        "sun.x",
        "sun.y",
        "ring.x",
        "ring.y",
        "carrier.x",
        "carrier.y",
    ];
    // At the top of the speed range with 300 N.m: with 30 N.m the meshes
    // rattle there (separated a third of the time), the response is chaotic,
    // and no two differently stepped runs stay close for half a second.
    let at_speed = |f: &Fmu, w: f64| {
        assert_eq!(f.set_real(vr("input_speed"), w), OK);
        assert_eq!(f.set_real(vr("input_torque"), 300.0), OK);
    };
    for speed in [None, Some(2000.0)] {
        let f = Fmu::new("budget");
        if let Some(w) = speed {
            at_speed(&f, w);
        }
        f.init();
        let (_, saved) = f.get_state();
        let mark = f.env.len();
        assert_eq!(
            f.step(0.0, 10.0),
            DISCARD,
            "speed {speed:?}: {}",
            f.env.dump()
        );
        let logged = f.env.since(mark);
        assert!(
            logged
                .iter()
                .any(|(st, _, m)| *st == DISCARD && m.contains("evaluations")),
            "speed {speed:?}: {logged:?}"
        );
        let (st, reached) = f.last_successful_time();
        assert_eq!(st, OK);
        assert!(reached > 0.0 && reached < 10.0, "reached {reached}");
        println!("speed {speed:?}: discarded at t = {reached} s");
        let vrs: Vec<u32> = compared.iter().map(|n| vr(n)).collect();
        let (st, at_discard) = f.get_reals(&vrs);
        assert_eq!(st, OK, "{}", f.env.dump());
        // An independent run to the same time in 1 ms steps.
        let g = Fmu::new("reference");
        if let Some(w) = speed {
            at_speed(&g, w);
        }
        g.init();
        let mut t = 0.0;
        while t < reached {
            let h = (reached - t).min(1e-3);
            // fmi2Warning once: 1 ms is longer than the measurement chain protects.
            let st = g.step(t, h);
            assert!(st == OK || st == WARNING, "{st}: {}", g.env.dump());
            t += h;
        }
        let (_, reference) = g.get_reals(&vrs);
        let scale = reference.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for ((name, a), b) in compared.iter().zip(&at_discard).zip(&reference) {
            assert!(
                (a - b).abs() <= 1e-3 * scale,
                "speed {speed:?}, {name} at t = {reached}: {a:e} after the discard, {b:e} stepping"
            );
        }
        // Back to the saved start, and on with a shorter step.
        assert_eq!(unsafe { api::fmi2SetFMUstate(f.c, saved) }, OK);
        // fmi2Warning: the instance's first completed step longer than the
        // measurement chain protects.
        assert_eq!(f.step(0.0, 0.01), WARNING, "{}", f.env.dump());
    }
}

// ---------------------------------------------------------------------------
// Corrupted states
// ---------------------------------------------------------------------------

/// Byte offsets in the serialised state (see `Instance::serialize`).
struct Layout {
    header: usize,
    phase: usize,
    torque: usize,
    speed: usize,
    last_time: usize,
    has_sim: usize,
}

fn layout() -> Layout {
    let header = 8 + 8 + 8 + guid(3).len() + 8 + 8;
    let phase = header;
    let params_end = phase + 8 + 16 * PARAMETERS.len();
    let torque = params_end + 8;
    Layout {
        header,
        phase,
        torque,
        speed: torque + 8,
        // start f64, stop (bool + f64), tolerance (bool + f64), then the last successful time.
        last_time: torque + 16 + 8 + 9 + 9,
        has_sim: torque + 16 + 8 + 9 + 9 + 8,
    }
}

fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    })
}

/// Recomputes the payload checksum of a (modified) serialised state.
fn refit(b: &mut [u8]) {
    let l = layout();
    let sum = fnv(&b[l.header..]);
    b[l.header - 8..l.header].copy_from_slice(&sum.to_le_bytes());
}

/// A serialised state of an instance after `steps` steps (0: right after initialisation;
/// None: right after instantiation).
fn blob(steps: Option<usize>) -> (Fmu, Vec<u8>) {
    let f = Fmu::new("blob");
    if let Some(n) = steps {
        f.init();
        for k in 0..n {
            assert_eq!(f.step(k as f64 * 1e-4, 1e-4), OK);
        }
    }
    let (st, s) = f.get_state();
    assert_eq!(st, OK);
    let (st, b) = f.serialize(s);
    assert_eq!(st, OK);
    // The layout is what this test believes it is.
    let l = layout();
    assert_eq!(&b[..8], b"PGBXSTAT");
    let rd = |o: usize| f64::from_le_bytes(b[o..o + 8].try_into().unwrap());
    assert_eq!(rd(l.torque), 30.0, "layout changed: torque");
    let speed = match variables(3)
        .iter()
        .find(|v| v.name == "input_speed")
        .unwrap()
        .start
    {
        Some(Value::Real(x)) => x,
        _ => unreachable!(),
    };
    assert_eq!(rd(l.speed), speed, "layout changed: speed");
    assert_eq!(
        b[l.has_sim],
        steps.is_some() as u8,
        "layout changed: has_sim"
    );
    (f, b)
}

/// Deserialising `bytes` into a fresh instance must fail with a message; returns the message.
fn refused(into: &Fmu, bytes: &[u8], what: &str) -> String {
    let mark = into.env.len();
    let (st, s) = into.deserialize(bytes);
    assert_eq!(st, ERROR, "{what}: accepted");
    assert!(s.is_null(), "{what}: a state was handed out");
    let e = into.env.since(mark);
    let m = e
        .iter()
        .find(|(s, _, m)| *s == ERROR && !m.is_empty())
        .unwrap_or_else(|| panic!("{what}: refused without a message"));
    m.2.clone()
}

#[test]
fn truncated_states_are_refused_with_a_message() {
    let (_src, b) = blob(Some(30));
    let into = Fmu::new("into");
    for n in 0..b.len() {
        let m = refused(&into, &b[..n], &format!("truncated to {n} of {}", b.len()));
        assert!(
            m.contains("truncated")
                || m.contains("magic")
                || m.contains("length")
                || m.contains("GUID"),
            "truncated to {n}: {m}"
        );
    }
    // And padded.
    let mut p = b.clone();
    p.extend_from_slice(&[0; 9]);
    refused(&into, &p, "padded");
    // The untouched one is fine, in a fresh instance right after instantiation.
    let fresh = Fmu::new("fresh");
    let (st, s) = fresh.deserialize(&b);
    assert_eq!(st, OK, "{}", fresh.env.dump());
    assert_eq!(unsafe { api::fmi2SetFMUstate(fresh.c, s) }, OK);
    let (st, t) = fresh.last_successful_time();
    assert_eq!(st, OK);
    assert_eq!(fresh.step(t, 1e-4), OK, "{}", fresh.env.dump());
}

#[test]
fn bit_flipped_states_are_refused_with_a_message() {
    let (_src, b) = blob(Some(30));
    let into = Fmu::new("into");
    let header = layout().header;
    let mut flips = 0;
    // Every bit of the header.
    for bit in 0..header * 8 {
        let mut c = b.clone();
        c[bit / 8] ^= 1 << (bit % 8);
        refused(&into, &c, &format!("header bit {bit}"));
        flips += 1;
    }
    // A sample of payload bits (every 61st, so every bit position in a byte and
    // every field kind is hit).
    for bit in (header * 8..b.len() * 8).step_by(61) {
        let mut c = b.clone();
        c[bit / 8] ^= 1 << (bit % 8);
        let m = refused(&into, &c, &format!("payload bit {bit}"));
        assert!(m.contains("checksum"), "payload bit {bit}: {m}");
        flips += 1;
    }
    println!(
        "{flips} single-bit flips refused ({} header bits, state of {} bytes)",
        header * 8,
        b.len()
    );
}

#[test]
fn states_of_another_fmu_or_format_version_are_refused() {
    let (_src, b) = blob(Some(5));
    let into = Fmu::new("into");
    // A 4-planet build's GUID (same length) in place of ours.
    let g4 = guid(4);
    assert_eq!(g4.len(), guid(3).len());
    let mut c = b.clone();
    c[24..24 + g4.len()].copy_from_slice(g4.as_bytes());
    let m = refused(&into, &c, "GUID of the 4-planet FMU");
    assert!(m.contains("another FMU") && m.contains(&g4), "{m}");
    // A GUID of another length.
    let mut c = b[..16].to_vec();
    c.extend_from_slice(&40u64.to_le_bytes());
    c.extend_from_slice(b"{00000000-0000-0000-0000-000000000000}xx");
    c.extend_from_slice(&b[24 + 38..]);
    refused(&into, &c, "GUID of 40 bytes");
    // Future versions.
    let current = u64::from_le_bytes(b[8..16].try_into().unwrap());
    for v in [current + 1, current + 6, u64::MAX] {
        let mut c = b.clone();
        c[8..16].copy_from_slice(&v.to_le_bytes());
        let m = refused(&into, &c, &format!("version {v}"));
        assert!(m.contains("version"), "{m}");
    }
    // Wrong magic.
    let mut c = b.clone();
    c[..8].copy_from_slice(b"FMUSTATE");
    refused(&into, &c, "magic");
    // Huge length fields: refused without trying to allocate them.
    for (at, v) in [
        (16usize, u64::MAX),
        (16, 1 << 40),
        (62, u64::MAX),
        (62, 1 << 40),
    ] {
        let mut c = b.clone();
        c[at..at + 8].copy_from_slice(&v.to_le_bytes());
        refused(&into, &c, &format!("length {v} at {at}"));
    }
}

/// Payloads with a recomputed checksum: the checksum protects against
/// corruption, not against a state whose content is inconsistent, so the
/// decoder itself must validate. Huge counts must be refused (no allocation
/// from them).
#[test]
fn refitted_checksum_with_huge_counts_is_refused() {
    let (_src, b) = blob(Some(30));
    let into = Fmu::new("into");
    let l = layout();
    // The inputs vector length, the integrator's size (right after has_sim and three f64).
    for (at, what) in [
        (l.torque - 8, "inputs vector length"),
        (l.has_sim + 1 + 24, "integrator size"),
    ] {
        for v in [u64::MAX, 1 << 40, 3] {
            let mut c = b.clone();
            c[at..at + 8].copy_from_slice(&v.to_le_bytes());
            refit(&mut c);
            refused(&into, &c, &format!("{what} = {v}"));
        }
    }
    // The indicator sample count is the last u64 before the samples: after 30
    // steps of 1e-4 s less than a carrier revolution has passed, so the
    // samples are at the end.
    let f = |c: &[u8], n: usize| {
        u64::from_le_bytes(c[c.len() - 8 * n - 8..c.len() - 8 * n].try_into().unwrap())
    };
    let samples = (0..b.len() / 8)
        .find(|&n| f(&b, n) == n as u64)
        .expect("indicator sample count");
    for v in [u64::MAX, 1 << 40, samples as u64 + 1] {
        let mut c = b.clone();
        let at = c.len() - 8 * samples - 8;
        c[at..at + 8].copy_from_slice(&v.to_le_bytes());
        refit(&mut c);
        refused(&into, &c, &format!("indicator samples = {v}"));
    }
}

/// Non-finite values in a state with a recomputed checksum must be refused
/// ("outputs are never NaN or infinite"). Finding F4b (fixed in e58a63b): the
/// decoder checked the integrator's state but not the inputs and times.
#[test]
fn refitted_checksum_with_non_finite_values_is_refused() {
    let (_src, b) = blob(Some(5));
    let into = Fmu::new("into");
    let l = layout();
    let mut accepted = Vec::new();
    for (at, what) in [
        (l.torque, "input_torque"),
        (l.speed, "input_speed"),
        (l.last_time, "last successful time"),
    ] {
        for x in [f64::NAN, f64::INFINITY] {
            let mut c = b.clone();
            c[at..at + 8].copy_from_slice(&x.to_le_bytes());
            refit(&mut c);
            let (st, _) = into.deserialize(&c);
            if st != ERROR {
                accepted.push(format!("{what} = {x}: status {st}"));
            }
        }
    }
    assert!(accepted.is_empty(), "accepted: {accepted:#?}");
}

/// The same for the rest of the state: the simulation's tolerance, the
/// integrator's absolute tolerances and stage derivatives, the outputs and
/// indicators. Finding F4c (fixed: every float of the decoded integrator
/// must be finite, its step sizes and tolerances positive, and the
/// operating point and tolerance in their parameter ranges): with the checksum recomputed, a NaN in the
/// simulation tolerance, an absolute tolerance or a stage derivative is
/// accepted (outputs and indicator values are refused); a NaN stage makes the
/// next step a Discard ("non-finite state or error estimate").
#[test]
fn refitted_checksum_with_non_finite_solver_or_output_values_is_refused() {
    let (_src, b) = blob(Some(30));
    let into = Fmu::new("into");
    let l = layout();
    let u = |at: usize| u64::from_le_bytes(b[at..at + 8].try_into().unwrap()) as usize;
    // After the simulation flag: torque, speed, tolerance, then the integrator:
    // n, t, y (len + n), h, rtol, atol (len + n), h_max, k[0] (len + n), ...
    let sim = l.has_sim + 1;
    let n = u(sim + 24);
    assert_eq!(u(sim + 40), n, "layout changed: integrator state vector");
    let atol = sim + 40 + 8 + 8 * n + 16;
    let k0 = atol + 8 + 8 * n + 8;
    assert_eq!(u(k0), n, "layout changed: stage derivatives");
    // From the end: samples, their count, last[4] (len + 4), last_sample, start_angle, outputs.
    let samples = (0..b.len() / 8)
        .find(|&m| u(b.len() - 8 * m - 8) == m)
        .expect("indicator sample count");
    let outputs_end = b.len() - 8 * samples - 8 - 40 - 16;
    // The state stores every output of the table and the indicators, also
    // the port quantities this FMU takes in as inputs.
    let stored = output_specs(3).len() + INDICATORS.len();
    let outputs = outputs_end - 8 * stored;
    assert_eq!(u(outputs - 8), stored, "layout changed: outputs");
    let mut accepted = Vec::new();
    for (at, what) in [
        (sim + 16, "simulation tolerance"),
        (atol + 8, "absolute tolerance[0]"),
        (k0 + 8, "stage derivative k0[0]"),
        (outputs, "output[0]"),
        (outputs_end - 8, "indicator value"),
    ] {
        let mut c = b.clone();
        c[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
        refit(&mut c);
        let (st, _) = into.deserialize(&c);
        if st != ERROR {
            accepted.push(format!("{what} = NaN: status {st}"));
        }
    }
    assert!(accepted.is_empty(), "accepted: {accepted:#?}");
}

/// Every state the FMU hands out must deserialise again (in a fresh
/// instance, right after instantiation), in every reachable phase, with and
/// without a simulation built. Finding F7 (found by the long fuzz run, case
/// 20381, introduced with the F4a check; fixed: Terminated may come without
/// a simulation): a state taken in Terminated
/// without a simulation (an error before initialisation, then
/// fmi2Terminate, which the error state allows) serialises, but
/// fmi2DeSerializeFMUstate refuses it: "corrupt state: a state in phase
/// Terminated without its simulation".
#[test]
fn every_state_the_fmu_hands_out_deserialises() {
    // (label, how to get there); value reference 1 000 000 is unknown.
    type Setup = fn(&Fmu);
    let paths: [(&str, Setup); 8] = [
        ("instantiated", |_| {}),
        ("initialisation, not built", |f| {
            f.setup(None, 0.0, None);
            f.enter_init();
        }),
        ("stepComplete", |f| {
            f.init();
            f.step(0.0, 1e-4);
        }),
        ("terminated after stepping", |f| {
            f.init();
            f.step(0.0, 1e-4);
            f.terminate();
        }),
        ("error before initialisation", |f| {
            f.set_real(1_000_000, 1.0);
        }),
        ("terminated after an error before initialisation", |f| {
            f.set_real(1_000_000, 1.0);
            f.terminate();
        }),
        ("error while stepping", |f| {
            f.init();
            f.step(0.0, 1e-4);
            f.set_real(1_000_000, 1.0);
        }),
        ("terminated after an error while stepping", |f| {
            f.init();
            f.step(0.0, 1e-4);
            f.set_real(1_000_000, 1.0);
            f.terminate();
        }),
    ];
    let mut refused = Vec::new();
    for (label, path) in paths {
        let f = Fmu::new("source");
        path(&f);
        let (st, s) = f.get_state();
        assert_eq!(st, OK, "{label}: {}", f.env.dump());
        let (st, b) = f.serialize(s);
        assert_eq!(st, OK, "{label}: {}", f.env.dump());
        let into = Fmu::new("into");
        let (st, _) = into.deserialize(&b);
        if st != OK {
            refused.push(format!("{label}: {}", into.env.dump()));
        }
    }
    assert!(refused.is_empty(), "own states refused: {refused:#?}");
}

/// A state whose phase says "stepping" without a simulation in it (the
/// state of a just-instantiated FMU with its phase byte changed to
/// stepComplete, checksum recomputed). It must be refused, or at least never
/// make a later call panic (fmi2Fatal). Finding F4a (fixed in e58a63b): it was
/// accepted and fmi2DoStep panicked ("built when leaving initialisation").
#[test]
fn inconsistent_state_is_refused_or_harmless() {
    let (_src, mut b) = blob(None);
    let l = layout();
    b[l.phase..l.phase + 8].copy_from_slice(&2u64.to_le_bytes());
    refit(&mut b);
    let f = Fmu::new("victim");
    let (st, s) = f.deserialize(&b);
    if st == ERROR {
        assert!(f.env.len() > 0, "refused without a message");
        return;
    }
    assert_eq!(st, OK);
    assert_eq!(unsafe { api::fmi2SetFMUstate(f.c, s) }, OK);
    let st = f.step(0.0, 1e-4);
    assert_ne!(st, FATAL, "doStep on the restored state: {}", f.env.dump());
}

/// After fmi2Fatal only fmi2FreeInstance is allowed: every other call returns
/// fmi2Error (or fmi2Fatal) and does nothing. Fatal is reached through the
/// inconsistent state above; when the FMU no longer panics there, there is no
/// way left to reach Fatal and the test only says so.
#[test]
fn after_fatal_only_free_instance_works() {
    let (_src, mut b) = blob(None);
    let l = layout();
    b[l.phase..l.phase + 8].copy_from_slice(&2u64.to_le_bytes());
    refit(&mut b);
    let mut f = Fmu::new("fatal");
    let (st, s) = f.deserialize(&b);
    if st != OK || unsafe { api::fmi2SetFMUstate(f.c, s) } != OK || f.step(0.0, 1e-4) != FATAL {
        println!(
            "fmi2Fatal could not be provoked (the inconsistent state is handled): nothing to check"
        );
        return;
    }
    assert!(f.env.dump().contains("panic"), "{}", f.env.dump());
    let not_error = |st: c_int| st != ERROR && st != FATAL;
    let vrs = [vr("input_torque")];
    let mut x = [0.0f64];
    let mut state: *mut c_void = std::ptr::null_mut();
    let calls: Vec<(&str, c_int)> = unsafe {
        vec![
            ("doStep", f.step(0.0, 1e-4)),
            ("reset", f.reset()),
            ("terminate", f.terminate()),
            ("setup", f.setup(None, 0.0, None)),
            ("enterInit", f.enter_init()),
            ("exitInit", f.exit_init()),
            (
                "getReal",
                api::fmi2GetReal(f.c, vrs.as_ptr(), 1, x.as_mut_ptr()),
            ),
            (
                "setReal",
                api::fmi2SetReal(f.c, vrs.as_ptr(), 1, x.as_ptr()),
            ),
            ("getFMUstate", api::fmi2GetFMUstate(f.c, &mut state)),
            ("setFMUstate", api::fmi2SetFMUstate(f.c, s)),
            (
                "setDebugLogging",
                api::fmi2SetDebugLogging(f.c, 1, 0, std::ptr::null()),
            ),
            ("lastSuccessfulTime", f.last_successful_time().0),
            ("cancelStep", api::fmi2CancelStep(f.c)),
        ]
    };
    let passed: Vec<_> = calls.iter().filter(|(_, st)| not_error(*st)).collect();
    assert!(
        passed.is_empty(),
        "calls let through after fmi2Fatal: {passed:?}"
    );
    f.free();
}

// ---------------------------------------------------------------------------
// Status queries, resources and messages (issue 16)
// ---------------------------------------------------------------------------

/// Every status function with every kind (and one that is no kind): the
/// status it returned, the value written (integers as i64, the time as
/// its bits, a string as 1 when one was written) and the messages logged.
fn status_queries(f: &Fmu) -> Vec<(String, c_int, i64, Vec<String>)> {
    let mut out = Vec::new();
    for kind in [
        DO_STEP_STATUS,
        PENDING_STATUS,
        LAST_SUCCESSFUL_TIME,
        TERMINATED,
        7,
    ] {
        for function in ["Status", "Real", "Integer", "Boolean", "String"] {
            let mark = f.env.len();
            let (mut i, mut x, mut s): (c_int, f64, *const std::ffi::c_char) =
                (-7, f64::NAN, std::ptr::null());
            let st = unsafe {
                match function {
                    "Status" => api::fmi2GetStatus(f.c, kind, &mut i),
                    "Real" => api::fmi2GetRealStatus(f.c, kind, &mut x),
                    "Integer" => api::fmi2GetIntegerStatus(f.c, kind, &mut i),
                    "Boolean" => api::fmi2GetBooleanStatus(f.c, kind, &mut i),
                    _ => api::fmi2GetStringStatus(f.c, kind, &mut s),
                }
            };
            let value = match function {
                "Real" => x.to_bits() as i64,
                "String" => i64::from(!s.is_null()),
                _ => i64::from(i),
            };
            let messages = f.env.since(mark);
            for (status, category, _) in &messages {
                assert_eq!(
                    (*status, category.as_str()),
                    (st, "logStatusDiscard"),
                    "{function} {kind}"
                );
            }
            out.push((
                format!(
                    "fmi2Get{}Status({kind})",
                    if function == "Status" { "" } else { function }
                ),
                st,
                value,
                messages.into_iter().map(|(_, _, m)| m).collect(),
            ));
        }
    }
    out
}

/// What status queries answer in a state: the queries that return fmi2OK
/// (with their values), and that every other one is fmi2Discard with a
/// message naming the function and the kind.
fn answered(f: &Fmu) -> Vec<(String, i64)> {
    let mut ok = Vec::new();
    for (what, st, value, messages) in status_queries(f) {
        match st {
            OK => {
                assert!(messages.is_empty(), "{what}: {messages:?}");
                ok.push((what, value));
            }
            DISCARD => {
                assert_eq!(messages.len(), 1, "{what}: {messages:?}");
                let name = what.split('(').next().unwrap();
                assert!(messages[0].starts_with(name), "{what}: {}", messages[0]);
            }
            other => panic!("{what} returned {other}: {messages:?}"),
        }
    }
    ok
}

/// FMI 2.0.2, 2.1.3: "for co-simulation, fmi2Discard is returned also if the
/// slave is not able to return the required status information". After a
/// normal step the FMU answers fmi2DoStepStatus (fmi2OK: it steps
/// synchronously), fmi2LastSuccessfulTime and fmi2Terminated, and every
/// other query is fmi2Discard with a message; the instance goes on stepping.
#[test]
fn status_queries_after_a_normal_step_answer_or_discard_and_the_instance_goes_on() {
    let f = Fmu::new("status");
    f.init();
    assert_eq!(f.step(0.0, 1e-4), OK, "{}", f.env.dump());
    let ok = answered(&f);
    assert_eq!(
        ok,
        vec![
            ("fmi2GetStatus(0)".to_string(), i64::from(OK)),
            ("fmi2GetRealStatus(2)".to_string(), 1e-4f64.to_bits() as i64),
            ("fmi2GetBooleanStatus(3)".to_string(), 0),
        ]
    );
    let mark = f.env.len();
    let mut s: *const std::ffi::c_char = std::ptr::null();
    assert_eq!(
        unsafe { api::fmi2GetStringStatus(f.c, PENDING_STATUS, &mut s) },
        DISCARD
    );
    let message = &f.env.since(mark)[0].2;
    assert!(
        message.contains("fmi2PendingStatus") && message.contains("synchronously"),
        "{message}"
    );
    // Nothing of it moved the instance out of stepComplete.
    assert_eq!(f.step(1e-4, 1e-4), OK, "{}", f.env.dump());
    assert_eq!(f.last_successful_time(), (OK, 2e-4));
    // A NULL value pointer is an error of the master, as for any function.
    let mark = f.env.len();
    assert_eq!(
        unsafe { api::fmi2GetStatus(f.c, DO_STEP_STATUS, std::ptr::null_mut()) },
        ERROR
    );
    assert!(f.env.since(mark)[0].2.contains("NULL value pointer"));
    // After fmi2Terminate the step status is no longer kept.
    assert_eq!(f.reset(), OK);
    f.init();
    assert_eq!(f.step(0.0, 1e-4), OK);
    assert_eq!(f.terminate(), OK);
    assert_eq!(
        answered(&f),
        vec![
            ("fmi2GetRealStatus(2)".to_string(), 1e-4f64.to_bits() as i64),
            ("fmi2GetBooleanStatus(3)".to_string(), 1),
        ]
    );
}

/// After a discarded step: fmi2DoStepStatus is fmi2Discard, the last
/// successful time the step's start, fmi2Terminated false, every other
/// query fmi2Discard with a message; the instance stays in stepFailed, from
/// where a saved state brings it back to stepping.
#[test]
fn status_queries_after_a_discard_answer_and_leave_the_instance_recoverable() {
    let f = Fmu::new("status-discard");
    let Divergence {
        status: st,
        t,
        saved,
        ..
    } = drive_into_discard(&f);
    assert_eq!(st, DISCARD, "{}", f.env.dump());
    assert_eq!(
        answered(&f),
        vec![
            ("fmi2GetStatus(0)".to_string(), i64::from(DISCARD)),
            ("fmi2GetRealStatus(2)".to_string(), t.to_bits() as i64),
            ("fmi2GetBooleanStatus(3)".to_string(), 0),
        ]
    );
    // Still stepFailed: the queries did not turn it into Error.
    assert_eq!(answered(&f).len(), 3);
    assert_eq!(
        unsafe { api::fmi2SetFMUstate(f.c, saved) },
        OK,
        "{}",
        f.env.dump()
    );
    assert_eq!(f.step(0.0, 1e-4), OK, "{}", f.env.dump());
}

/// fmi2Instantiate without resources, or with resources of another build,
/// returns NULL with a message naming the cause; with the 4-planet FMU's
/// resources (and its GUID) the instance has 4 planets.
#[test]
fn instantiate_checks_the_resources() {
    let instantiate = |guid_of: usize, res: Option<&std::ffi::CStr>| {
        let env = Env::new();
        let cb = callbacks(&env);
        let g = std::ffi::CString::new(guid(guid_of)).unwrap();
        let c = unsafe {
            api::fmi2Instantiate(
                c"resources".as_ptr(),
                CO_SIMULATION,
                g.as_ptr(),
                res.map_or(std::ptr::null(), |r| r.as_ptr()),
                &*cb,
                0,
                0,
            )
        };
        (c, env.since(0))
    };
    let refused = |guid_of: usize, res: Option<&std::ffi::CStr>| {
        let (c, log) = instantiate(guid_of, res);
        assert!(c.is_null(), "an instance was made: {log:?}");
        assert_eq!(log.len(), 1, "{log:?}");
        assert_eq!(log[0].0, ERROR);
        log[0].2.clone()
    };
    let m = refused(3, None);
    assert!(
        m.contains("fmuResourceLocation is NULL") && m.contains("build.txt"),
        "{m}"
    );
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("resources-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let uri = std::ffi::CString::new(format!("file://{}", dir.display())).unwrap();
    let m = refused(3, Some(&uri));
    assert!(
        m.contains(&format!("cannot read {}/build.txt", dir.display())) && m.contains("missing"),
        "{m}"
    );
    let file = dir.join(planetary_gearbox::fmi::RESOURCES_FILE);
    let text = planetary_gearbox::fmi::resources_text(3);
    std::fs::write(
        &file,
        text.replace(&guid(3), "{0badc0de-0000-0000-0000-000000000000}"),
    )
    .unwrap();
    let m = refused(3, Some(&uri));
    assert!(
        m.contains("written for GUID {0badc0de-0000-0000-0000-000000000000}")
            && m.contains(&guid(3))
            && m.contains("another build"),
        "{m}"
    );
    std::fs::write(&file, "3\n").unwrap();
    let m = refused(3, Some(&uri));
    assert!(m.contains("no `planet.count = ...` line"), "{m}");
    // The 4-planet FMU's resources with the 3-planet model description.
    let m = refused(3, Some(&resources_uri(4)));
    assert!(m.contains("GUID") && m.contains("does not match"), "{m}");
    let (c, log) = instantiate(4, Some(&resources_uri(4)));
    assert!(!c.is_null(), "{log:?}");
    let mut n = 0;
    let count = [vr_in(4, "planet.count")];
    unsafe {
        assert_eq!(api::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(api::fmi2EnterInitializationMode(c), OK);
        assert_eq!(api::fmi2GetInteger(c, count.as_ptr(), 1, &mut n), OK);
        api::fmi2FreeInstance(c);
    }
    assert_eq!(n, 4);
    std::fs::remove_dir_all(&dir).unwrap();
}

fn vr_in(planets: usize, name: &str) -> u32 {
    variables(planets)
        .iter()
        .find(|v| v.name == name)
        .unwrap()
        .value_reference
}

/// Range messages print a dimensionless value without the unit "1".
#[test]
fn range_messages_print_no_unit_1() {
    let f = Fmu::new("messages");
    let mark = f.env.len();
    assert_eq!(f.set_real(vr("mesh.damping_ratio"), -1.0), ERROR);
    assert_eq!(
        f.env.since(mark)[0].2,
        "fmi2SetReal: parameter `mesh.damping_ratio` = -1 is out of range: allowed 0 to 1"
    );
    let f = Fmu::new("messages-input");
    let mark = f.env.len();
    assert_eq!(f.set_real(vr("input_speed"), 2500.0), ERROR);
    assert_eq!(
        f.env.since(mark)[0].2,
        "fmi2SetReal: input_speed = 2500 rad/s is out of range: allowed -2000 to 2000 rad/s"
    );
}
