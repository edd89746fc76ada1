//! The exported fmi2 functions: argument checks, state masks, and a catch of
//! every panic (turned into fmi2Fatal), over [`Instance`].
#![allow(non_snake_case)]
#![allow(clippy::missing_safety_doc)]

use std::cell::{Cell, RefCell};
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::panic::{AssertUnwindSafe, PanicHookInfo};
use std::sync::Once;

use super::instance::{mask, Instance, Phase, Snapshot, Status};
use super::resources::variant_from_resources;

pub type Fmi2Component = *mut c_void;
pub type Fmi2Status = c_int;
type LoggerFn =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

/// fmi2CallbackFunctions.
#[repr(C)]
pub struct CallbackFunctions {
    pub logger: Option<LoggerFn>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    pub component_environment: *mut c_void,
}

const FMI2_ERROR: Fmi2Status = 3;
const FMI2_FATAL: Fmi2Status = 4;
const CO_SIMULATION: c_int = 1;

thread_local! {
    /// Whether this thread is inside an fmi2 call (its panics stay silent).
    static IN_FMI_CALL: Cell<bool> = const { Cell::new(false) };
    /// The last panic's message and place, for the fmi2Fatal log message.
    static LAST_PANIC: RefCell<String> = const { RefCell::new(String::new()) };
}

/// Installs, once, a panic hook that keeps panics inside fmi2 calls off the
/// master's stderr (the FMU never prints) and remembers them for the log;
/// panics anywhere else go to the hook that was there before.
fn install_quiet_panic_hook() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info: &PanicHookInfo<'_>| {
            if IN_FMI_CALL.with(Cell::get) {
                let text = match (info.payload_as_str(), info.location()) {
                    (Some(m), Some(l)) => format!("{m} at {}:{}", l.file(), l.line()),
                    (Some(m), None) => m.to_string(),
                    (None, _) => "a panic without a message".to_string(),
                };
                LAST_PANIC.with(|p| *p.borrow_mut() = text);
            } else {
                previous(info);
            }
        }));
    });
}

/// Runs `f`, turning a panic into `Err` with its message, silently.
fn catch<R>(f: impl FnOnce() -> R) -> Result<R, String> {
    install_quiet_panic_hook();
    let outer = IN_FMI_CALL.with(|c| c.replace(true));
    let result = std::panic::catch_unwind(AssertUnwindSafe(f));
    IN_FMI_CALL.with(|c| c.set(outer));
    result.map_err(|_| LAST_PANIC.with(|p| p.take()))
}

/// An instance and the FMU states it handed out (only those may come back).
struct Component {
    inst: Instance,
    states: Vec<*mut Snapshot>,
}

/// The master's logger, callable from any thread the instance is used on.
struct MasterLogger {
    logger: LoggerFn,
    env: *mut c_void,
    name: CString,
}

// SAFETY: the FMI standard makes the master's logger and environment usable
// from whichever thread calls the instance (one thread at a time).
unsafe impl Send for MasterLogger {}

impl MasterLogger {
    fn call(&self, status: Status, category: &str, message: &str) {
        let clean = |s: &str| CString::new(s.replace('\0', " ")).unwrap_or_default();
        let (category, message) = (clean(category), clean(message));
        // SAFETY: a logger supplied by the master per fmi2CallbackFunctions; the
        // message goes through "%s" so it is never taken as a format.
        unsafe {
            (self.logger)(
                self.env,
                self.name.as_ptr(),
                status as c_int,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

fn to_c(status: Status) -> Fmi2Status {
    status as Fmi2Status
}

/// Runs `f` on the component, catching panics; a NULL component is an error.
unsafe fn with(c: Fmi2Component, f: impl FnOnce(&mut Component) -> Status) -> Fmi2Status {
    if c.is_null() {
        return FMI2_ERROR;
    }
    // SAFETY: non-null components are the boxes made by fmi2Instantiate.
    let comp = unsafe { &mut *(c as *mut Component) };
    match catch(|| f(comp)) {
        Ok(status) => {
            if status == Status::Error {
                comp.inst.enter_error();
            }
            to_c(status)
        }
        Err(why) => {
            comp.inst.enter_fatal();
            let _ = catch(|| {
                comp.inst.log(
                    Status::Fatal,
                    &format!("internal error (panic) caught at the FMI boundary: {why}"),
                );
            });
            FMI2_FATAL
        }
    }
}

/// Checks the state mask, then runs `f`.
unsafe fn guarded(
    c: Fmi2Component,
    name: &str,
    m: u8,
    f: impl FnOnce(&mut Component) -> Status,
) -> Fmi2Status {
    unsafe {
        with(c, |comp| match comp.inst.allowed(name, m) {
            Ok(()) => f(comp),
            Err(st) => st,
        })
    }
}

/// A slice from a pointer and a length, or the error for a NULL array.
unsafe fn slice<'a, T>(
    comp: &Component,
    function: &str,
    p: *const T,
    n: usize,
) -> Result<&'a [T], Status> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        comp.inst.log(
            Status::Error,
            &format!("{function}: NULL array for {n} values"),
        );
        return Err(Status::Error);
    }
    // SAFETY: the master passes arrays of n elements (FMI calling convention).
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

unsafe fn slice_mut<'a, T>(
    comp: &Component,
    function: &str,
    p: *mut T,
    n: usize,
) -> Result<&'a mut [T], Status> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        comp.inst.log(
            Status::Error,
            &format!("{function}: NULL array for {n} values"),
        );
        return Err(Status::Error);
    }
    // SAFETY: as for `slice`.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

unsafe fn c_str(p: *const c_char) -> Option<String> {
    // SAFETY: NUL-terminated strings from the master.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: c_int,
    logging_on: c_int,
) -> Fmi2Component {
    let made = catch(|| unsafe {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        let f = &*functions;
        let Some(logger) = f.logger else {
            return std::ptr::null_mut();
        };
        let name = c_str(instance_name).unwrap_or_default();
        let master = MasterLogger {
            logger,
            env: f.component_environment,
            name: CString::new(name.replace('\0', " ")).unwrap_or_default(),
        };
        if fmu_type != CO_SIMULATION {
            master.call(Status::Error, "logStatusError", &format!("fmi2Instantiate: fmuType = {fmu_type}: this FMU supports co-simulation (1) only"));
            return std::ptr::null_mut();
        }
        let made =
            variant_from_resources(c_str(resource_location).as_deref()).and_then(|variant| {
                let guid = c_str(guid).unwrap_or_default();
                let log = Box::new(move |s: Status, c: &str, m: &str| master.call(s, c, m));
                Instance::new(&name, &guid, variant, log)
            });
        match made {
            Ok(mut inst) => {
                if logging_on != 0 {
                    inst.set_debug_logging(true, &[]);
                }
                Box::into_raw(Box::new(Component {
                    inst,
                    states: Vec::new(),
                })) as Fmi2Component
            }
            Err(msg) => {
                // The instance was not made: report through a logger of our own.
                let fallback = MasterLogger {
                    logger,
                    env: f.component_environment,
                    name: CString::new(name.replace('\0', " ")).unwrap_or_default(),
                };
                fallback.call(Status::Error, "logStatusError", &msg);
                std::ptr::null_mut()
            }
        }
    });
    made.unwrap_or(std::ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch(|| unsafe {
        let comp = Box::from_raw(c as *mut Component);
        for s in &comp.states {
            drop(Box::from_raw(*s));
        }
    });
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    on: c_int,
    n: usize,
    categories: *const *const c_char,
) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2SetDebugLogging", mask::DEBUG, |comp| {
            let names = match slice(comp, "fmi2SetDebugLogging", categories, n) {
                Ok(s) => s
                    .iter()
                    .map(|&p| c_str(p).unwrap_or_default())
                    .collect::<Vec<_>>(),
                Err(st) => return st,
            };
            comp.inst.set_debug_logging(on != 0, &names)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    tolerance_defined: c_int,
    tolerance: f64,
    start: f64,
    stop_defined: c_int,
    stop: f64,
) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2SetupExperiment", mask::SETUP, |comp| {
            comp.inst.setup_experiment(
                (tolerance_defined != 0).then_some(tolerance),
                start,
                (stop_defined != 0).then_some(stop),
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2EnterInitializationMode", mask::ENTER_INIT, |comp| {
            comp.inst.enter_initialization()
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2ExitInitializationMode", mask::EXIT_INIT, |comp| {
            comp.inst.exit_initialization()
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2Terminate", mask::TERMINATE, |comp| {
            comp.inst.terminate()
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    unsafe { guarded(c, "fmi2Reset", mask::RESET, |comp| comp.inst.reset()) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    value: *mut f64,
) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2GetReal", mask::GET, |comp| {
            match (
                slice(comp, "fmi2GetReal", vr, n),
                slice_mut(comp, "fmi2GetReal", value, n),
            ) {
                (Ok(vr), Ok(out)) => comp.inst.get_real(vr, out),
                (Err(st), _) | (_, Err(st)) => st,
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    value: *mut c_int,
) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2GetInteger", mask::GET, |comp| {
            match (
                slice(comp, "fmi2GetInteger", vr, n),
                slice_mut(comp, "fmi2GetInteger", value, n),
            ) {
                (Ok(vr), Ok(out)) => comp.inst.get_integer(vr, out),
                (Err(st), _) | (_, Err(st)) => st,
            }
        })
    }
}

/// Booleans and strings: this FMU has none, so any value reference is unknown.
unsafe fn no_variables(
    c: Fmi2Component,
    name: &str,
    m: u8,
    vr: *const c_uint,
    n: usize,
) -> Fmi2Status {
    unsafe {
        guarded(c, name, m, |comp| match slice(comp, name, vr, n) {
            Ok([]) => Status::Ok,
            Ok(vrs) => {
                comp.inst.log(
                    Status::Error,
                    &format!(
                        "{name}: unknown value reference {} (this FMU has no such variables)",
                        vrs[0]
                    ),
                );
                Status::Error
            }
            Err(st) => st,
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    _value: *mut c_int,
) -> Fmi2Status {
    unsafe { no_variables(c, "fmi2GetBoolean", mask::GET, vr, n) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    _value: *mut *const c_char,
) -> Fmi2Status {
    unsafe { no_variables(c, "fmi2GetString", mask::GET, vr, n) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    value: *const f64,
) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2SetReal", mask::SET_TUNABLE, |comp| {
            match (
                slice(comp, "fmi2SetReal", vr, n),
                slice(comp, "fmi2SetReal", value, n),
            ) {
                (Ok(vr), Ok(v)) => comp.inst.set_real(vr, v),
                (Err(st), _) | (_, Err(st)) => st,
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    value: *const c_int,
) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2SetInteger", mask::SET_TUNABLE, |comp| {
            match (
                slice(comp, "fmi2SetInteger", vr, n),
                slice(comp, "fmi2SetInteger", value, n),
            ) {
                (Ok(vr), Ok(v)) => comp.inst.set_integer(vr, v),
                (Err(st), _) | (_, Err(st)) => st,
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    _value: *const c_int,
) -> Fmi2Status {
    unsafe { no_variables(c, "fmi2SetBoolean", mask::SET_TUNABLE, vr, n) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    _value: *const *const c_char,
) -> Fmi2Status {
    unsafe { no_variables(c, "fmi2SetString", mask::SET_TUNABLE, vr, n) }
}

/// A state pointer handed out by this component, or the error.
fn own_state(comp: &Component, function: &str, s: *mut c_void) -> Result<*mut Snapshot, Status> {
    let p = s as *mut Snapshot;
    if comp.states.contains(&p) {
        Ok(p)
    } else {
        comp.inst.log(
            Status::Error,
            &format!(
                "{function}: FMU state {s:p} was not made by this instance or was already freed"
            ),
        );
        Err(Status::Error)
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut *mut c_void) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2GetFMUstate", mask::STATE, |comp| {
            if state.is_null() {
                comp.inst
                    .log(Status::Error, "fmi2GetFMUstate: NULL state pointer");
                return Status::Error;
            }
            let snap = comp.inst.snapshot();
            let existing = *state as *mut Snapshot;
            if !existing.is_null() && comp.states.contains(&existing) {
                *existing = snap;
            } else {
                let p = Box::into_raw(Box::new(snap));
                comp.states.push(p);
                *state = p as *mut c_void;
            }
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: *mut c_void) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2SetFMUstate", mask::STATE, |comp| {
            match own_state(comp, "fmi2SetFMUstate", state) {
                Ok(p) => {
                    comp.inst.restore(&*p);
                    Status::Ok
                }
                Err(st) => st,
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, state: *mut *mut c_void) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2FreeFMUstate", mask::STATE, |comp| {
            if state.is_null() || (*state).is_null() {
                return Status::Ok;
            }
            match own_state(comp, "fmi2FreeFMUstate", *state) {
                Ok(p) => {
                    comp.states.retain(|q| *q != p);
                    drop(Box::from_raw(p));
                    *state = std::ptr::null_mut();
                    Status::Ok
                }
                Err(st) => st,
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: *mut c_void,
    size: *mut usize,
) -> Fmi2Status {
    unsafe {
        guarded(
            c,
            "fmi2SerializedFMUstateSize",
            mask::STATE,
            |comp| match own_state(comp, "fmi2SerializedFMUstateSize", state) {
                Ok(p) if !size.is_null() => {
                    *size = comp.inst.serialize(&*p).len();
                    Status::Ok
                }
                Ok(_) => {
                    comp.inst.log(
                        Status::Error,
                        "fmi2SerializedFMUstateSize: NULL size pointer",
                    );
                    Status::Error
                }
                Err(st) => st,
            },
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: *mut c_void,
    bytes: *mut c_char,
    size: usize,
) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2SerializeFMUstate", mask::STATE, |comp| {
            let p = match own_state(comp, "fmi2SerializeFMUstate", state) {
                Ok(p) => p,
                Err(st) => return st,
            };
            let data = comp.inst.serialize(&*p);
            if size < data.len() {
                comp.inst.log(
                    Status::Error,
                    &format!(
                        "fmi2SerializeFMUstate: buffer of {size} bytes, {} needed",
                        data.len()
                    ),
                );
                return Status::Error;
            }
            match slice_mut(comp, "fmi2SerializeFMUstate", bytes as *mut u8, data.len()) {
                Ok(out) => {
                    out.copy_from_slice(&data);
                    Status::Ok
                }
                Err(st) => st,
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    bytes: *const c_char,
    size: usize,
    state: *mut *mut c_void,
) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2DeSerializeFMUstate", mask::STATE, |comp| {
            if state.is_null() {
                comp.inst
                    .log(Status::Error, "fmi2DeSerializeFMUstate: NULL state pointer");
                return Status::Error;
            }
            let data = match slice(comp, "fmi2DeSerializeFMUstate", bytes as *const u8, size) {
                Ok(d) => d,
                Err(st) => return st,
            };
            match comp.inst.deserialize(data) {
                Ok(snap) => {
                    let p = Box::into_raw(Box::new(snap));
                    comp.states.push(p);
                    *state = p as *mut c_void;
                    Status::Ok
                }
                Err(msg) => {
                    comp.inst
                        .log(Status::Error, &format!("fmi2DeSerializeFMUstate: {msg}"));
                    Status::Error
                }
            }
        })
    }
}

/// Functions this FMU does not provide: log and refuse.
unsafe fn unsupported(c: Fmi2Component, name: &str) -> Fmi2Status {
    unsafe {
        with(c, |comp| {
            comp.inst.log(
                Status::Error,
                &format!("{name} is not supported by this FMU"),
            );
            Status::Error
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    _u: *const c_uint,
    _nu: usize,
    _z: *const c_uint,
    _nz: usize,
    _dv: *const f64,
    _dz: *mut f64,
) -> Fmi2Status {
    unsafe { unsupported(c, "fmi2GetDirectionalDerivative") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    _vr: *const c_uint,
    _n: usize,
    _order: *const c_int,
    _v: *const f64,
) -> Fmi2Status {
    unsafe { unsupported(c, "fmi2SetRealInputDerivatives") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const c_uint,
    _n: usize,
    _order: *const c_int,
    _v: *mut f64,
) -> Fmi2Status {
    unsafe { unsupported(c, "fmi2GetRealOutputDerivatives") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    t: f64,
    h: f64,
    _no_set_prior: c_int,
) -> Fmi2Status {
    unsafe {
        guarded(c, "fmi2DoStep", mask::DO_STEP, |comp| {
            comp.inst.do_step(t, h)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    unsafe { unsupported(c, "fmi2CancelStep (asynchronous stepping)") }
}

// fmi2StatusKind.
const DO_STEP_STATUS: c_int = 0;
const PENDING_STATUS: c_int = 1;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

fn kind_name(kind: c_int) -> String {
    match kind {
        DO_STEP_STATUS => "fmi2DoStepStatus".into(),
        PENDING_STATUS => "fmi2PendingStatus".into(),
        LAST_SUCCESSFUL_TIME => "fmi2LastSuccessfulTime".into(),
        TERMINATED => "fmi2Terminated".into(),
        k => format!("status kind {k} (not an fmi2StatusKind)"),
    }
}

/// A status query (FMI 2.0, 4.2.3): in the states that allow it, writes the
/// answer and returns fmi2OK, or, for a kind this FMU cannot answer through
/// this function, logs why and returns fmi2Discard ("fmi2Discard is returned
/// also if the slave is not able to return the required status
/// information"), leaving the instance's state as it was. A NULL value
/// pointer is an error of the master (fmi2Error).
unsafe fn status_query<T>(
    c: Fmi2Component,
    function: &str,
    kind: c_int,
    value: *mut T,
    answer: impl FnOnce(&Instance) -> Result<T, String>,
) -> Fmi2Status {
    unsafe {
        guarded(c, function, mask::STATUS, |comp| {
            if value.is_null() {
                comp.inst.log(
                    Status::Error,
                    &format!("{function}({}): NULL value pointer", kind_name(kind)),
                );
                return Status::Error;
            }
            match answer(&comp.inst) {
                Ok(v) => {
                    *value = v;
                    Status::Ok
                }
                Err(why) => {
                    comp.inst.log(
                        Status::Discard,
                        &format!("{function}({}): {why}", kind_name(kind)),
                    );
                    Status::Discard
                }
            }
        })
    }
}

/// The answer for a kind that belongs to another status function.
fn asked_elsewhere<T>(kind: c_int) -> Result<T, String> {
    Err(match kind {
        DO_STEP_STATUS => "not available here; fmi2GetStatus answers it".into(),
        PENDING_STATUS => {
            "not available here; fmi2GetStringStatus answers it (no step is ever pending)".into()
        }
        LAST_SUCCESSFUL_TIME => "not available here; fmi2GetRealStatus answers it".into(),
        TERMINATED => "not available here; fmi2GetBooleanStatus answers it".into(),
        _ => "this FMU has no such status".into(),
    })
}

/// fmi2DoStepStatus: this FMU steps synchronously (never fmi2Pending), so
/// the answer is the outcome of the last fmi2DoStep as the state records
/// it: fmi2OK in stepComplete (also before the first step), fmi2Discard in
/// stepFailed; after fmi2Terminate it is not kept (fmi2Discard).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut c_int,
) -> Fmi2Status {
    unsafe {
        status_query(c, "fmi2GetStatus", kind, value, |inst| match kind {
            DO_STEP_STATUS => match inst.phase() {
                Phase::StepComplete => Ok(to_c(Status::Ok)),
                Phase::StepFailed => Ok(to_c(Status::Discard)),
                _ => Err(
                    "the FMU has been terminated; the status of its last step is not kept".into(),
                ),
            },
            _ => asked_elsewhere(kind),
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut f64,
) -> Fmi2Status {
    unsafe {
        status_query(c, "fmi2GetRealStatus", kind, value, |inst| match kind {
            LAST_SUCCESSFUL_TIME => Ok(inst.last_successful_time()),
            _ => asked_elsewhere(kind),
        })
    }
}

/// FMI 2.0 defines no integer status; every kind is answered with fmi2Discard.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut c_int,
) -> Fmi2Status {
    unsafe {
        status_query(c, "fmi2GetIntegerStatus", kind, value, |_| {
            asked_elsewhere(kind)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut c_int,
) -> Fmi2Status {
    unsafe {
        status_query(c, "fmi2GetBooleanStatus", kind, value, |inst| match kind {
            TERMINATED => Ok(c_int::from(inst.terminated())),
            _ => asked_elsewhere(kind),
        })
    }
}

/// fmi2PendingStatus describes a running asynchronous step; this FMU has
/// none, so it is answered with fmi2Discard and a message.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut *const c_char,
) -> Fmi2Status {
    unsafe {
        status_query(c, "fmi2GetStringStatus", kind, value, |_| {
            match kind {
            PENDING_STATUS => Err(
                "no step is pending: this FMU steps synchronously (fmi2DoStep never returns fmi2Pending)"
                    .into(),
            ),
            _ => asked_elsewhere(kind),
        }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs `f` with the process's stderr (fd 2) sent into a pipe and
    /// returns what was written there.
    fn stderr_of(f: impl FnOnce()) -> Vec<u8> {
        let mut fds = [0; 2];
        // SAFETY: plain POSIX calls on descriptors this function owns.
        unsafe {
            assert_eq!(libc::pipe(fds.as_mut_ptr()), 0);
            let saved = libc::dup(2);
            libc::dup2(fds[1], 2);
            f();
            libc::dup2(saved, 2);
            libc::close(saved);
            libc::close(fds[1]);
            let mut out = Vec::new();
            let mut buf = [0u8; 4096];
            loop {
                let n = libc::read(fds[0], buf.as_mut_ptr().cast(), buf.len());
                if n <= 0 {
                    break;
                }
                out.extend_from_slice(&buf[..n as usize]);
            }
            libc::close(fds[0]);
            out
        }
    }

    /// Finding F5 of the reliability campaign: a panic caught at the FMI
    /// boundary went through the default hook to the master's stderr. Now it
    /// prints nothing and its message and place reach the caller (for the
    /// fmi2Fatal log message). Runs in a child process without the test
    /// harness's output capture, so that the hooks write to the real stderr.
    #[test]
    fn a_caught_panic_prints_nothing_and_keeps_its_message() {
        const CHILD: &str = "PGBX_PANIC_HOOK_CHILD";
        if std::env::var_os(CHILD).is_none() {
            let out = std::process::Command::new(std::env::current_exe().unwrap())
                .args([
                    "fmi::c_api::tests::a_caught_panic_prints_nothing_and_keeps_its_message",
                    "--exact",
                    "--nocapture",
                    "--test-threads=1",
                ])
                .env(CHILD, "1")
                .output()
                .unwrap();
            let text = String::from_utf8_lossy(&out.stdout).to_string()
                + &String::from_utf8_lossy(&out.stderr);
            assert!(out.status.success(), "{text}");
            assert!(text.contains("1 passed"), "{text}");
            return;
        }
        let mut result = Ok(());
        let printed = stderr_of(|| result = catch(|| panic!("tooth {} broke", 7)));
        assert!(printed.is_empty(), "{}", String::from_utf8_lossy(&printed));
        let why = result.unwrap_err();
        assert!(
            why.starts_with("tooth 7 broke at src/fmi/c_api.rs:"),
            "{why}"
        );
        // Outside an fmi2 call the previous hook still reports (and shows
        // that this test sees what a hook prints).
        let printed = stderr_of(|| {
            let _ = std::panic::catch_unwind(|| panic!("outside"));
        });
        assert!(
            String::from_utf8_lossy(&printed).contains("outside"),
            "{}",
            String::from_utf8_lossy(&printed)
        );
    }
}
