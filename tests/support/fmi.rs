//! Helpers of the tests that drive the FMU through its C ABI
//! (`tests/fmi_fuzz.rs`, `tests/fmi_faults.rs`, `tests/fmi_tolerance.rs`): a
//! recording logger, instantiation through the C ABI, value-reference lookup
//! and serialisation through the C ABI.
//!
//! Included with `mod support { pub mod fmi; }` (`tests/fmi_fuzz.rs`: with
//! `#[path = "support/fmi.rs"] mod fmi;`), only by the tests that use it: it
//! builds on x86-64 Linux only, see below. Each test uses a part of it, hence
//! `allow(dead_code)`.
//!
//! # The logger
//!
//! `fmi2CallbackLogger` is variadic (`const char* message, ...`). Stable Rust
//! cannot define a variadic function, but this FMU always calls the logger as
//! `logger(env, name, status, category, "%s", text)` (see `MasterLogger::call`
//! in `src/fmi/c_api.rs`). We therefore define a non-variadic
//! `extern "C" fn(env, name, status, category, fmt, text)` and transmute it to
//! the variadic pointer type. On x86-64 System V the two are call-compatible
//! for this argument list: all six arguments are integer-class and travel in
//! rdi, rsi, rdx, rcx, r8, r9 either way; the only difference is that a
//! variadic call also sets `al` to the number of vector registers used, which
//! a non-variadic callee ignores. The logger reads `text` as the `%s`
//! argument and checks that `fmt` really is `"%s"` (it records a protocol
//! violation otherwise). On other targets the tests refuse to build.
#![allow(dead_code)]

#[cfg(not(all(target_arch = "x86_64", target_os = "linux")))]
compile_error!("the non-variadic logger shim relies on the x86-64 System V calling convention");

use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::sync::Mutex;

use planetary_gearbox::fmi::c_api::{self, CallbackFunctions, Fmi2Component};
use planetary_gearbox::fmi::{guid, variables, VarType};

pub const OK: c_int = 0;
pub const WARNING: c_int = 1;
pub const DISCARD: c_int = 2;
pub const ERROR: c_int = 3;
pub const FATAL: c_int = 4;
pub const CO_SIMULATION: c_int = 1;
pub const DO_STEP_STATUS: c_int = 0;
pub const PENDING_STATUS: c_int = 1;
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
pub const TERMINATED: c_int = 3;

/// What the logger saw for one instance.
#[derive(Debug, Default)]
pub struct Log {
    /// (status, category, message), in order.
    pub entries: Vec<(c_int, String, String)>,
    /// Calls whose format was not "%s" (would be a bug of the FMU).
    pub bad_format: usize,
}

/// The per-instance environment handed to the FMU as componentEnvironment.
/// Boxed, so its address is stable.
#[derive(Debug, Default)]
pub struct Env {
    pub log: Mutex<Log>,
}

impl Env {
    pub fn new() -> Box<Env> {
        Box::default()
    }
    /// Number of entries so far.
    pub fn len(&self) -> usize {
        self.log.lock().unwrap().entries.len()
    }
    /// Entries from index `from` on.
    pub fn since(&self, from: usize) -> Vec<(c_int, String, String)> {
        self.log.lock().unwrap().entries[from..].to_vec()
    }
    /// All messages joined (for assertion messages).
    pub fn dump(&self) -> String {
        self.log
            .lock()
            .unwrap()
            .entries
            .iter()
            .map(|(s, c, m)| format!("[{s} {c}] {m}"))
            .collect::<Vec<_>>()
            .join("\n")
    }
}

unsafe extern "C" fn record_logger(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    fmt: *const c_char,
    text: *const c_char,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: env is the Box<Env> we passed as componentEnvironment; the
    // strings are NUL-terminated (the FMU makes them with CString).
    let env = unsafe { &*(env as *const Env) };
    let s = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let mut log = env.log.lock().unwrap_or_else(|e| e.into_inner());
    if s(fmt) != "%s" {
        log.bad_format += 1;
        log.entries.push((status, s(category), s(fmt)));
    } else {
        log.entries.push((status, s(category), s(text)));
    }
}

type VariadicLogger =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

/// The recording logger as the variadic fmi2CallbackLogger type (see the module doc).
pub fn logger() -> VariadicLogger {
    type Fixed = unsafe extern "C" fn(
        *mut c_void,
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const c_char,
    );
    let f: Fixed = record_logger;
    // SAFETY: call-compatible on x86-64 SysV for the (ptr, ptr, int, ptr, "%s", ptr) calls the FMU makes.
    unsafe { std::mem::transmute::<Fixed, VariadicLogger>(f) }
}

/// A `file:` URI of a resources folder for the `planets`-planet FMU, as
/// fmu_build packs it (written once per process under cargo's target/tmp).
pub fn resources_uri(planets: usize) -> CString {
    static DIRS: Mutex<Vec<(usize, CString)>> = Mutex::new(Vec::new());
    let mut dirs = DIRS.lock().unwrap();
    if let Some((_, uri)) = dirs.iter().find(|(n, _)| *n == planets) {
        return uri.clone();
    }
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("fmu-resources-{}-{planets}", std::process::id()))
        .join("resources");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join(planetary_gearbox::fmi::RESOURCES_FILE),
        planetary_gearbox::fmi::resources_text(planets),
    )
    .unwrap();
    let uri = CString::new(format!("file://{}", dir.display())).unwrap();
    dirs.push((planets, uri.clone()));
    uri
}

/// Callback functions with our logger and `env` as componentEnvironment.
pub fn callbacks(env: &Env) -> Box<CallbackFunctions> {
    Box::new(CallbackFunctions {
        logger: Some(logger()),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: env as *const Env as *mut c_void,
    })
}

/// One instance made through the C ABI, with its log. Frees itself on drop
/// unless already freed.
pub struct Fmu {
    pub c: Fmi2Component,
    pub env: Box<Env>,
    pub cb: Box<CallbackFunctions>,
    pub name: CString,
}

// SAFETY: an instance may be used from any thread, one at a time; the Env is Sync.
unsafe impl Send for Fmu {}

impl Fmu {
    /// Instantiates the 3-planet FMU (with its resources folder).
    pub fn new(name: &str) -> Fmu {
        let env = Env::new();
        let cb = callbacks(&env);
        let name = CString::new(name).unwrap();
        let g = CString::new(guid(3)).unwrap();
        let res = resources_uri(3);
        let c = unsafe {
            c_api::fmi2Instantiate(
                name.as_ptr(),
                CO_SIMULATION,
                g.as_ptr(),
                res.as_ptr(),
                &*cb,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "instantiate failed: {}", env.dump());
        Fmu { c, env, cb, name }
    }

    pub fn setup(&self, tol: Option<f64>, start: f64, stop: Option<f64>) -> c_int {
        unsafe {
            c_api::fmi2SetupExperiment(
                self.c,
                tol.is_some() as c_int,
                tol.unwrap_or(0.0),
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0),
            )
        }
    }
    pub fn enter_init(&self) -> c_int {
        unsafe { c_api::fmi2EnterInitializationMode(self.c) }
    }
    pub fn exit_init(&self) -> c_int {
        unsafe { c_api::fmi2ExitInitializationMode(self.c) }
    }
    /// Setup at t = 0, enter and exit initialisation; panics unless all OK.
    pub fn init(&self) {
        assert_eq!(self.setup(None, 0.0, None), OK, "{}", self.env.dump());
        assert_eq!(self.enter_init(), OK, "{}", self.env.dump());
        assert_eq!(self.exit_init(), OK, "{}", self.env.dump());
    }
    pub fn step(&self, t: f64, h: f64) -> c_int {
        unsafe { c_api::fmi2DoStep(self.c, t, h, 1) }
    }
    pub fn set_real(&self, vr: u32, x: f64) -> c_int {
        unsafe { c_api::fmi2SetReal(self.c, &vr as *const u32 as *const c_uint, 1, &x) }
    }
    pub fn set_int(&self, vr: u32, x: i32) -> c_int {
        unsafe { c_api::fmi2SetInteger(self.c, &vr as *const u32 as *const c_uint, 1, &x) }
    }
    pub fn get_real(&self, vr: u32) -> (c_int, f64) {
        let mut x = f64::NAN;
        let st =
            unsafe { c_api::fmi2GetReal(self.c, &vr as *const u32 as *const c_uint, 1, &mut x) };
        (st, x)
    }
    pub fn get_reals(&self, vrs: &[u32]) -> (c_int, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        let st = unsafe {
            c_api::fmi2GetReal(
                self.c,
                vrs.as_ptr() as *const c_uint,
                vrs.len(),
                out.as_mut_ptr(),
            )
        };
        (st, out)
    }
    pub fn last_successful_time(&self) -> (c_int, f64) {
        let mut x = f64::NAN;
        let st = unsafe { c_api::fmi2GetRealStatus(self.c, LAST_SUCCESSFUL_TIME, &mut x) };
        (st, x)
    }
    pub fn terminated(&self) -> (c_int, c_int) {
        let mut x = -1;
        let st = unsafe { c_api::fmi2GetBooleanStatus(self.c, TERMINATED, &mut x) };
        (st, x)
    }
    pub fn reset(&self) -> c_int {
        unsafe { c_api::fmi2Reset(self.c) }
    }
    pub fn terminate(&self) -> c_int {
        unsafe { c_api::fmi2Terminate(self.c) }
    }
    pub fn get_state(&self) -> (c_int, *mut c_void) {
        let mut s: *mut c_void = std::ptr::null_mut();
        let st = unsafe { c_api::fmi2GetFMUstate(self.c, &mut s) };
        (st, s)
    }
    /// Serialises `state` through the C ABI.
    pub fn serialize(&self, state: *mut c_void) -> (c_int, Vec<u8>) {
        let mut size = 0usize;
        let st = unsafe { c_api::fmi2SerializedFMUstateSize(self.c, state, &mut size) };
        if st != OK {
            return (st, Vec::new());
        }
        let mut buf = vec![0u8; size];
        let st = unsafe {
            c_api::fmi2SerializeFMUstate(self.c, state, buf.as_mut_ptr() as *mut c_char, size)
        };
        (st, buf)
    }
    /// Deserialises `bytes` through the C ABI.
    pub fn deserialize(&self, bytes: &[u8]) -> (c_int, *mut c_void) {
        let mut s: *mut c_void = std::ptr::null_mut();
        let st = unsafe {
            c_api::fmi2DeSerializeFMUstate(
                self.c,
                bytes.as_ptr() as *const c_char,
                bytes.len(),
                &mut s,
            )
        };
        (st, s)
    }
    /// Frees the instance now (idempotent).
    pub fn free(&mut self) {
        if !self.c.is_null() {
            unsafe { c_api::fmi2FreeInstance(self.c) };
            self.c = std::ptr::null_mut();
        }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        self.free();
    }
}

/// The value reference of a variable of the 3-planet FMU.
pub fn vr(name: &str) -> u32 {
    variables(3)
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

/// Value references of the Real variables, and of the Integer ones.
pub fn vrs_by_type() -> (Vec<u32>, Vec<u32>) {
    let vars = variables(3);
    let real = vars
        .iter()
        .filter(|v| v.var_type == VarType::Real)
        .map(|v| v.value_reference)
        .collect();
    let int = vars
        .iter()
        .filter(|v| v.var_type != VarType::Real)
        .map(|v| v.value_reference)
        .collect();
    (real, int)
}

/// Value references of every output (outputs are never NaN or infinite).
pub fn output_vrs() -> Vec<u32> {
    variables(3)
        .iter()
        .filter(|v| v.role == planetary_gearbox::fmi::Role::Output)
        .map(|v| v.value_reference)
        .collect()
}

/// `bearing.model = constant` (Enumeration code 2): linear springs, no
/// Hertzian stiffening to bound a resonance.
pub const LINEAR_BEARINGS: [(&str, i32); 1] = [("bearing.model", 2)];
/// No damping and no backlash. With backlash, contact loss detunes a
/// resonance and bounds it (the meshes only push), and so does the
/// stiffening of Hertzian balls; without both (with [`LINEAR_BEARINGS`]) an
/// undamped resonance grows without bound, and must end in Discard.
pub const UNDAMPED_TIGHT: [(&str, f64); 4] = [
    ("mesh.damping_ratio", 0.0),
    ("bearing.damping_ratio", 0.0),
    ("mesh.sun_planet_backlash", 0.0),
    ("mesh.ring_planet_backlash", 0.0),
];

/// Sets the given Real and Integer parameters, then sets up at t = 0, enters
/// and exits initialisation; the status of fmi2ExitInitializationMode.
pub fn init_with(f: &Fmu, reals: &[(&str, f64)], ints: &[(&str, i32)]) -> c_int {
    for (name, x) in reals {
        assert_eq!(f.set_real(vr(name), *x), OK, "{name}: {}", f.env.dump());
    }
    for (name, n) in ints {
        assert_eq!(f.set_int(vr(name), *n), OK, "{name}: {}", f.env.dump());
    }
    assert_eq!(f.setup(None, 0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    f.exit_init()
}

/// How [`drive_into_discard`] ended.
pub struct Divergence {
    /// Status of the step that did not complete.
    pub status: c_int,
    /// Its start time [s], its size [s], the torque and speed set for it.
    pub t: f64,
    pub h: f64,
    pub torque: f64,
    pub speed: f64,
    /// A state saved right after initialisation.
    pub saved: *mut c_void,
}

/// Initialises `f` undamped on linear bearings with tight meshes and drives
/// it with ±3000 N·m at its 6th natural frequency, 20 steps per period,
/// until a step does not complete (a few milliseconds).
pub fn drive_into_discard(f: &Fmu) -> Divergence {
    assert_eq!(init_with(f, &UNDAMPED_TIGHT, &LINEAR_BEARINGS), OK);
    let freq = f.get_real(vr("modal.frequency[6]")).1;
    let (_, saved) = f.get_state();
    let speed = f.get_real(vr("input_speed")).1;
    let h = 1.0 / (20.0 * freq);
    let mut t = 0.0;
    loop {
        let torque = 30.0 + 3000.0 * (2.0 * std::f64::consts::PI * freq * t).sin();
        assert_eq!(f.set_real(vr("input_torque"), torque), OK);
        assert_eq!(f.set_real(vr("input_speed"), speed), OK);
        let status = f.step(t, h);
        // fmi2Warning: the resonant torque goes beyond the ISO 6336 rating;
        // the run goes on until the step fails.
        if status != OK && status != WARNING {
            return Divergence {
                status,
                t,
                h,
                torque,
                speed,
                saved,
            };
        }
        t += h;
        assert!(t < 0.1, "no divergence: {}", f.env.dump());
    }
}
