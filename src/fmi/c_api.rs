//! The exported fmi2 functions: argument checks, state masks, and a catch of
//! every panic (turned into fmi2Fatal), over [`Instance`].
//!
//! # Unsafe code
//!
//! Every exported function that takes a pointer is `unsafe`: its caller, the
//! FMI master, promises what FMI 2.0 asks of it, and each function's `# Safety`
//! section says what that is. In short: a component is one returned by
//! [`fmi2Instantiate`] and not yet passed to [`fmi2FreeInstance`], with one
//! call at a time on it; an array passed with a length `n` holds `n`
//! elements; a string is NUL-terminated; a pointer for an answer points to
//! writable memory for it; an FMU state is one this component handed out.
//!
//! Inside, the raw pointers are turned into references by a few private
//! `unsafe fn` helpers that each do one thing, each with its own contract and
//! SAFETY note; the references they return borrow the pointer argument, so
//! none outlives the call that received it. The exported functions contain
//! only calls to these helpers in `unsafe` blocks; the rest is safe code.
//! The crate denies `unsafe_op_in_unsafe_fn`, so an `unsafe fn` body is no
//! unsafe block of its own.
#![allow(non_snake_case)]

use std::cell::{Cell, RefCell};
use std::ffi::{c_char, c_int, c_uint, c_void, CStr, CString};
use std::mem::MaybeUninit;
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
/// A state's fmi2FMUstate is the address of its box, which stays where it is
/// while the list changes.
struct Component {
    inst: Instance,
    #[allow(
        clippy::vec_box,
        reason = "the boxes' addresses are the fmi2FMUstate handles the master holds"
    )]
    states: Vec<Box<Snapshot>>,
}

impl Component {
    /// Where the state whose handle is `s` is kept, if this component made it
    /// and has not freed it.
    fn position(&self, s: *mut c_void) -> Option<usize> {
        self.states.iter().position(|kept| handle(kept) == s)
    }

    /// Keeps `snap` and returns its handle.
    fn keep(&mut self, snap: Snapshot) -> *mut c_void {
        let kept = Box::new(snap);
        let h = handle(&kept);
        self.states.push(kept);
        h
    }
}

/// The fmi2FMUstate handle of a kept state: its address. Never dereferenced:
/// a handle that comes back is looked up among the kept states.
fn handle(s: &Snapshot) -> *mut c_void {
    std::ptr::from_ref(s).cast_mut().cast()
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

// The helpers below each do one unsafe thing. A reference one returns borrows
// the pointer argument it was made from (a parameter of the exported
// function, or a closure's capture of it), so it cannot outlive the call.

/// The component behind `*c`, or `None` for NULL, borrowed for as long as
/// `c` is.
///
/// # Safety
/// `*c` is NULL or a component returned by `fmi2Instantiate` and not yet
/// freed, and no other reference to that component is alive during the
/// borrow (FMI 2.0 allows one call at a time on an instance).
unsafe fn component(c: &mut Fmi2Component) -> Option<&mut Component> {
    // SAFETY: a non-NULL `*c` is the `Box<Component>` that fmi2Instantiate
    // gave up with `Box::into_raw`, alive and used by nothing else (this
    // function's contract).
    unsafe { (*c).cast::<Component>().as_mut() }
}

/// Takes back the component that fmi2Instantiate handed out.
///
/// # Safety
/// `c` is a non-NULL component returned by `fmi2Instantiate` and not yet
/// freed, used by nothing else now and never again.
unsafe fn take_component(c: Fmi2Component) -> Box<Component> {
    // SAFETY: `c` came from `Box::into_raw` in fmi2Instantiate, and the master
    // gives it up (this function's contract).
    unsafe { Box::from_raw(c.cast::<Component>()) }
}

/// The callback functions at `*p`, or `None` for NULL, borrowed for as long
/// as `p` is.
///
/// # Safety
/// `*p` is NULL or points to an fmi2CallbackFunctions that stays valid and
/// unchanged during the borrow.
unsafe fn callbacks(p: &*const CallbackFunctions) -> Option<&CallbackFunctions> {
    // SAFETY: NULL or a valid fmi2CallbackFunctions (this function's contract).
    unsafe { (*p).as_ref() }
}

/// The text of the C string at `p` (invalid UTF-8 replaced), or `None` for
/// NULL. The text is copied, so nothing stays borrowed.
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string, valid and unchanged
/// while this function reads it.
unsafe fn c_str(p: *const c_char) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: a NUL-terminated string of the master (this function's contract).
    let text = unsafe { CStr::from_ptr(p) };
    Some(text.to_string_lossy().into_owned())
}

/// The `n` values at `*p`, borrowed for as long as `p` is; no values for
/// `n = 0` whatever `*p` is; for NULL and `n > 0`, the error, logged for
/// `function`.
///
/// # Safety
/// If `n > 0`, `*p` is NULL or points to an array of `n` initialised values
/// of `T` that nothing writes during the borrow (FMI 2.0's arrays of `nvr`
/// elements).
unsafe fn slice<'a, T>(
    comp: &Component,
    function: &str,
    p: &'a *const T,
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
    // SAFETY: a non-NULL array of `n` values, not written while borrowed
    // (this function's contract).
    Ok(unsafe { std::slice::from_raw_parts(*p, n) })
}

/// As [`slice`], for an array the FMU writes.
///
/// # Safety
/// If `n > 0`, `*p` is NULL or points to an array of `n` initialised values
/// of `T` (any memory for `T = MaybeUninit<_>`) that nothing else reads or
/// writes during the borrow.
unsafe fn slice_mut<'a, T>(
    comp: &Component,
    function: &str,
    p: &'a mut *mut T,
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
    // SAFETY: a non-NULL array of `n` values, used by nothing else while
    // borrowed (this function's contract).
    Ok(unsafe { std::slice::from_raw_parts_mut(*p, n) })
}

/// The place at `*p` for one answer, which need not be initialised, or
/// `None` for NULL; borrowed for as long as `p` is.
///
/// # Safety
/// `*p` is NULL or points to writable memory for a `T`, aligned for `T`,
/// that nothing else reads or writes during the borrow.
unsafe fn answer_place<T>(p: &mut *mut T) -> Option<&mut MaybeUninit<T>> {
    // SAFETY: NULL or writable memory for a `T` (this function's contract);
    // `MaybeUninit<T>` has the layout of `T` and may hold anything.
    unsafe { (*p).cast::<MaybeUninit<T>>().as_mut() }
}

/// The value at `*p`, to read and replace, or `None` for NULL; borrowed for
/// as long as `p` is.
///
/// # Safety
/// `*p` is NULL or points to an initialised, writable `T`, aligned for `T`,
/// that nothing else reads or writes during the borrow.
unsafe fn read_write<T>(p: &mut *mut T) -> Option<&mut T> {
    // SAFETY: NULL or an initialised, writable `T` (this function's contract).
    unsafe { (*p).as_mut() }
}

/// Runs `f` on the component, catching panics; a NULL component is an error.
fn with(comp: Option<&mut Component>, f: impl FnOnce(&mut Component) -> Status) -> Fmi2Status {
    let Some(comp) = comp else {
        return FMI2_ERROR;
    };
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
fn guarded(
    comp: Option<&mut Component>,
    name: &str,
    m: u8,
    f: impl FnOnce(&mut Component) -> Status,
) -> Fmi2Status {
    with(comp, |comp| match comp.inst.allowed(name, m) {
        Ok(()) => f(comp),
        Err(st) => st,
    })
}

/// The FMI 2.0 types platform of this binary ("default").
#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// The FMI version this binary implements ("2.0").
#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// Makes an instance; NULL, with a message through the master's logger when
/// there is one, if it cannot be made.
///
/// # Safety
/// `instance_name`, `guid` and `resource_location` are NULL or NUL-terminated
/// strings; `functions` is NULL or points to an fmi2CallbackFunctions whose
/// logger, if set, and component environment stay usable until the instance
/// is freed (FMI 2.0).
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
    let made = catch(|| {
        // SAFETY: NULL or the master's fmi2CallbackFunctions (# Safety).
        let Some(f) = (unsafe { callbacks(&functions) }) else {
            return std::ptr::null_mut();
        };
        let Some(logger) = f.logger else {
            return std::ptr::null_mut();
        };
        // SAFETY: NULL or a NUL-terminated string (# Safety).
        let name = unsafe { c_str(instance_name) }.unwrap_or_default();
        let master = MasterLogger {
            logger,
            env: f.component_environment,
            name: CString::new(name.replace('\0', " ")).unwrap_or_default(),
        };
        if fmu_type != CO_SIMULATION {
            master.call(Status::Error, "logStatusError", &format!("fmi2Instantiate: fmuType = {fmu_type}: this FMU supports co-simulation (1) only"));
            return std::ptr::null_mut();
        }
        // SAFETY: NULL or a NUL-terminated string (# Safety).
        let resources = unsafe { c_str(resource_location) };
        let made = variant_from_resources(resources.as_deref()).and_then(|variant| {
            // SAFETY: NULL or a NUL-terminated string (# Safety).
            let guid = unsafe { c_str(guid) }.unwrap_or_default();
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
                }))
                .cast::<c_void>()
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

/// Frees an instance and the FMU states it handed out; NULL is ignored.
///
/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; it is not used afterwards, nor
/// are the FMU states it handed out.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch(|| {
        // SAFETY: a live component that the master gives up (# Safety); its
        // kept states go with it.
        drop(unsafe { take_component(c) });
    });
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; if `n > 0`, `categories` is
/// NULL or an array of `n` pointers, each NULL or a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    mut c: Fmi2Component,
    on: c_int,
    n: usize,
    categories: *const *const c_char,
) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, "fmi2SetDebugLogging", mask::DEBUG, |comp| {
        // SAFETY: NULL or an array of `n` string pointers (# Safety).
        let names = match unsafe { slice(comp, "fmi2SetDebugLogging", &categories, n) } {
            Ok(s) => s
                .iter()
                // SAFETY: NULL or a NUL-terminated string (# Safety).
                .map(|&p| unsafe { c_str(p) }.unwrap_or_default())
                .collect::<Vec<_>>(),
            Err(st) => return st,
        };
        comp.inst.set_debug_logging(on != 0, &names)
    })
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    mut c: Fmi2Component,
    tolerance_defined: c_int,
    tolerance: f64,
    start: f64,
    stop_defined: c_int,
    stop: f64,
) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, "fmi2SetupExperiment", mask::SETUP, |comp| {
        comp.inst.setup_experiment(
            (tolerance_defined != 0).then_some(tolerance),
            start,
            (stop_defined != 0).then_some(stop),
        )
    })
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(mut c: Fmi2Component) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(
        comp,
        "fmi2EnterInitializationMode",
        mask::ENTER_INIT,
        |comp| comp.inst.enter_initialization(),
    )
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(mut c: Fmi2Component) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(
        comp,
        "fmi2ExitInitializationMode",
        mask::EXIT_INIT,
        |comp| comp.inst.exit_initialization(),
    )
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(mut c: Fmi2Component) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, "fmi2Terminate", mask::TERMINATE, |comp| {
        comp.inst.terminate()
    })
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(mut c: Fmi2Component) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, "fmi2Reset", mask::RESET, |comp| comp.inst.reset())
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; if `n > 0`, `vr` is NULL or an
/// array of `n` value references and `value` NULL or an array of `n` reals
/// that the FMU writes, used by nothing else during the call.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    mut c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    mut value: *mut f64,
) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, "fmi2GetReal", mask::GET, |comp| {
        // SAFETY: NULL or an array of `n` value references (# Safety).
        let vrs = unsafe { slice(comp, "fmi2GetReal", &vr, n) };
        // SAFETY: NULL or an array of `n` reals for this call alone (# Safety).
        let out = unsafe { slice_mut(comp, "fmi2GetReal", &mut value, n) };
        match (vrs, out) {
            (Ok(vr), Ok(out)) => comp.inst.get_real(vr, out),
            (Err(st), _) | (_, Err(st)) => st,
        }
    })
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; if `n > 0`, `vr` is NULL or an
/// array of `n` value references and `value` NULL or an array of `n`
/// integers that the FMU writes, used by nothing else during the call.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    mut c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    mut value: *mut c_int,
) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, "fmi2GetInteger", mask::GET, |comp| {
        // SAFETY: NULL or an array of `n` value references (# Safety).
        let vrs = unsafe { slice(comp, "fmi2GetInteger", &vr, n) };
        // SAFETY: NULL or an array of `n` integers for this call alone (# Safety).
        let out = unsafe { slice_mut(comp, "fmi2GetInteger", &mut value, n) };
        match (vrs, out) {
            (Ok(vr), Ok(out)) => comp.inst.get_integer(vr, out),
            (Err(st), _) | (_, Err(st)) => st,
        }
    })
}

/// Booleans and strings: this FMU has none, so any value reference is unknown.
///
/// # Safety
/// `c` is NULL or a component returned by `fmi2Instantiate` and not yet
/// freed, with no other call on it running; if `n > 0`, `vr` is NULL or an
/// array of `n` value references.
unsafe fn no_variables(
    mut c: Fmi2Component,
    name: &str,
    m: u8,
    vr: *const c_uint,
    n: usize,
) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, name, m, |comp| {
        // SAFETY: NULL or an array of `n` value references (# Safety).
        match unsafe { slice(comp, name, &vr, n) } {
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
        }
    })
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; if `n > 0`, `vr` is NULL or an
/// array of `n` value references (`value` is not used: this FMU has no
/// Boolean variables).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    _value: *mut c_int,
) -> Fmi2Status {
    // SAFETY: the contract of no_variables is this function's (# Safety).
    unsafe { no_variables(c, "fmi2GetBoolean", mask::GET, vr, n) }
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; if `n > 0`, `vr` is NULL or an
/// array of `n` value references (`value` is not used: this FMU has no
/// String variables).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    _value: *mut *const c_char,
) -> Fmi2Status {
    // SAFETY: the contract of no_variables is this function's (# Safety).
    unsafe { no_variables(c, "fmi2GetString", mask::GET, vr, n) }
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; if `n > 0`, `vr` is NULL or an
/// array of `n` value references and `value` NULL or an array of `n` reals.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    mut c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    value: *const f64,
) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, "fmi2SetReal", mask::SET_TUNABLE, |comp| {
        // SAFETY: NULL or an array of `n` value references (# Safety).
        let vrs = unsafe { slice(comp, "fmi2SetReal", &vr, n) };
        // SAFETY: NULL or an array of `n` reals (# Safety).
        let values = unsafe { slice(comp, "fmi2SetReal", &value, n) };
        match (vrs, values) {
            (Ok(vr), Ok(v)) => comp.inst.set_real(vr, v),
            (Err(st), _) | (_, Err(st)) => st,
        }
    })
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; if `n > 0`, `vr` is NULL or an
/// array of `n` value references and `value` NULL or an array of `n`
/// integers.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    mut c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    value: *const c_int,
) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, "fmi2SetInteger", mask::SET_TUNABLE, |comp| {
        // SAFETY: NULL or an array of `n` value references (# Safety).
        let vrs = unsafe { slice(comp, "fmi2SetInteger", &vr, n) };
        // SAFETY: NULL or an array of `n` integers (# Safety).
        let values = unsafe { slice(comp, "fmi2SetInteger", &value, n) };
        match (vrs, values) {
            (Ok(vr), Ok(v)) => comp.inst.set_integer(vr, v),
            (Err(st), _) | (_, Err(st)) => st,
        }
    })
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; if `n > 0`, `vr` is NULL or an
/// array of `n` value references (`value` is not used: this FMU has no
/// Boolean variables).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    _value: *const c_int,
) -> Fmi2Status {
    // SAFETY: the contract of no_variables is this function's (# Safety).
    unsafe { no_variables(c, "fmi2SetBoolean", mask::SET_TUNABLE, vr, n) }
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; if `n > 0`, `vr` is NULL or an
/// array of `n` value references (`value` is not used: this FMU has no
/// String variables).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    _value: *const *const c_char,
) -> Fmi2Status {
    // SAFETY: the contract of no_variables is this function's (# Safety).
    unsafe { no_variables(c, "fmi2SetString", mask::SET_TUNABLE, vr, n) }
}

/// Where the state with handle `s` is kept, or the error if this component
/// did not make it or has freed it.
fn own_state(comp: &Component, function: &str, s: *mut c_void) -> Result<usize, Status> {
    match comp.position(s) {
        Some(i) => Ok(i),
        None => {
            comp.inst.log(
                Status::Error,
                &format!(
                    "{function}: FMU state {s:p} was not made by this instance or was already freed"
                ),
            );
            Err(Status::Error)
        }
    }
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; `state` is NULL or points to an
/// fmi2FMUstate that is NULL or one this component handed out (it is then
/// overwritten in place), used by nothing else during the call.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    mut c: Fmi2Component,
    mut state: *mut *mut c_void,
) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, "fmi2GetFMUstate", mask::STATE, |comp| {
        // SAFETY: NULL or an initialised fmi2FMUstate for this call alone
        // (# Safety).
        let Some(state) = (unsafe { read_write(&mut state) }) else {
            comp.inst
                .log(Status::Error, "fmi2GetFMUstate: NULL state pointer");
            return Status::Error;
        };
        let snap = comp.inst.snapshot();
        match comp.position(*state) {
            Some(i) => *comp.states[i] = snap,
            None => *state = comp.keep(snap),
        }
        Status::Ok
    })
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running. `state` may be anything: only a
/// state this component handed out is accepted, and it is not dereferenced.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(mut c: Fmi2Component, state: *mut c_void) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(
        comp,
        "fmi2SetFMUstate",
        mask::STATE,
        |comp| match own_state(comp, "fmi2SetFMUstate", state) {
            Ok(i) => {
                comp.inst.restore(&comp.states[i]);
                Status::Ok
            }
            Err(st) => st,
        },
    )
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; `state` is NULL or points to an
/// initialised fmi2FMUstate (NULL, or a state; only one this component handed
/// out is freed), used by nothing else during the call.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    mut c: Fmi2Component,
    mut state: *mut *mut c_void,
) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, "fmi2FreeFMUstate", mask::STATE, |comp| {
        // SAFETY: NULL or an initialised fmi2FMUstate for this call alone
        // (# Safety).
        let Some(state) = (unsafe { read_write(&mut state) }) else {
            return Status::Ok;
        };
        if state.is_null() {
            return Status::Ok;
        }
        match own_state(comp, "fmi2FreeFMUstate", *state) {
            Ok(i) => {
                drop(comp.states.remove(i));
                *state = std::ptr::null_mut();
                Status::Ok
            }
            Err(st) => st,
        }
    })
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; `state` is not dereferenced (only
/// one this component handed out is accepted); `size` is NULL or points to
/// writable memory for a `size_t`, used by nothing else during the call.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    mut c: Fmi2Component,
    state: *mut c_void,
    mut size: *mut usize,
) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, "fmi2SerializedFMUstateSize", mask::STATE, |comp| {
        // SAFETY: NULL or a place for a `size_t` for this call alone (# Safety).
        let size = unsafe { answer_place(&mut size) };
        match (own_state(comp, "fmi2SerializedFMUstateSize", state), size) {
            (Ok(i), Some(size)) => {
                size.write(comp.inst.serialize(&comp.states[i]).len());
                Status::Ok
            }
            (Ok(_), None) => {
                comp.inst.log(
                    Status::Error,
                    "fmi2SerializedFMUstateSize: NULL size pointer",
                );
                Status::Error
            }
            (Err(st), _) => st,
        }
    })
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; `state` is not dereferenced (only
/// one this component handed out is accepted); `bytes` is NULL or points to
/// `size` writable bytes, used by nothing else during the call.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    mut c: Fmi2Component,
    state: *mut c_void,
    bytes: *mut c_char,
    size: usize,
) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, "fmi2SerializeFMUstate", mask::STATE, |comp| {
        let i = match own_state(comp, "fmi2SerializeFMUstate", state) {
            Ok(i) => i,
            Err(st) => return st,
        };
        let data = comp.inst.serialize(&comp.states[i]);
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
        let mut bytes = bytes.cast::<MaybeUninit<u8>>();
        // SAFETY: NULL or at least `size` >= `data.len()` writable bytes for
        // this call alone (# Safety), which `MaybeUninit` lets be anything.
        match unsafe { slice_mut(comp, "fmi2SerializeFMUstate", &mut bytes, data.len()) } {
            Ok(out) => {
                for (o, b) in out.iter_mut().zip(&data) {
                    o.write(*b);
                }
                Status::Ok
            }
            Err(st) => st,
        }
    })
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; if `size > 0`, `bytes` is NULL or
/// points to `size` bytes; `state` is NULL or points to writable memory for
/// an fmi2FMUstate; neither is used by anything else during the call.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    mut c: Fmi2Component,
    bytes: *const c_char,
    size: usize,
    mut state: *mut *mut c_void,
) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, "fmi2DeSerializeFMUstate", mask::STATE, |comp| {
        // SAFETY: NULL or a place for an fmi2FMUstate for this call alone
        // (# Safety).
        let Some(state) = (unsafe { answer_place(&mut state) }) else {
            comp.inst
                .log(Status::Error, "fmi2DeSerializeFMUstate: NULL state pointer");
            return Status::Error;
        };
        let bytes = bytes.cast::<u8>();
        // SAFETY: NULL or an array of `size` bytes (# Safety).
        let data = match unsafe { slice(comp, "fmi2DeSerializeFMUstate", &bytes, size) } {
            Ok(d) => d,
            Err(st) => return st,
        };
        match comp.inst.deserialize(data) {
            Ok(snap) => {
                state.write(comp.keep(snap));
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

/// Functions this FMU does not provide: log and refuse.
fn unsupported(comp: Option<&mut Component>, name: &str) -> Fmi2Status {
    with(comp, |comp| {
        comp.inst.log(
            Status::Error,
            &format!("{name} is not supported by this FMU"),
        );
        Status::Error
    })
}

/// Partial derivatives of unknowns with respect to knowns along a seed
/// ([`Instance::get_directional_derivative`]).
///
/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; `u` (`nu` value references) and
/// `z` (`nz`) are NULL or arrays of value references, `dv` NULL or `nz`
/// reals, `dz` NULL or `nu` reals the FMU writes, used by nothing else
/// during the call.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    mut c: Fmi2Component,
    u: *const c_uint,
    nu: usize,
    z: *const c_uint,
    nz: usize,
    dv: *const f64,
    mut dz: *mut f64,
) -> Fmi2Status {
    const NAME: &str = "fmi2GetDirectionalDerivative";
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, NAME, mask::DIRECTIONAL_DERIVATIVE, |comp| {
        // SAFETY: NULL or an array of `nu` value references (# Safety).
        let unknowns = unsafe { slice(comp, NAME, &u, nu) };
        // SAFETY: NULL or an array of `nz` value references (# Safety).
        let knowns = unsafe { slice(comp, NAME, &z, nz) };
        // SAFETY: NULL or an array of `nz` reals (# Safety).
        let seed = unsafe { slice(comp, NAME, &dv, nz) };
        // SAFETY: NULL or an array of `nu` reals for this call alone (# Safety).
        let out = unsafe { slice_mut(comp, NAME, &mut dz, nu) };
        match (unknowns, knowns, seed, out) {
            (Ok(u), Ok(z), Ok(dv), Ok(dz)) => comp.inst.get_directional_derivative(u, z, dv, dz),
            (Err(st), ..) | (_, Err(st), ..) | (_, _, Err(st), _) | (.., Err(st)) => st,
        }
    })
}

/// The inputs' first time derivatives for the next fmi2DoStep, which then
/// extrapolates the inputs linearly from the values set (`canInterpolateInputs`).
///
/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; if `n > 0`, `vr`, `order` and
/// `v` are NULL or arrays of `n` value references, orders and reals.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    mut c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    order: *const c_int,
    v: *const f64,
) -> Fmi2Status {
    const NAME: &str = "fmi2SetRealInputDerivatives";
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, NAME, mask::INPUT_DERIVATIVES, |comp| {
        // SAFETY: NULL or an array of `n` value references (# Safety).
        let vrs = unsafe { slice(comp, NAME, &vr, n) };
        // SAFETY: NULL or an array of `n` orders (# Safety).
        let orders = unsafe { slice(comp, NAME, &order, n) };
        // SAFETY: NULL or an array of `n` reals (# Safety).
        let values = unsafe { slice(comp, NAME, &v, n) };
        match (vrs, orders, values) {
            (Ok(vr), Ok(o), Ok(x)) => comp.inst.set_real_input_derivatives(vr, o, x),
            (Err(st), _, _) | (_, Err(st), _) | (_, _, Err(st)) => st,
        }
    })
}

/// The outputs' first time derivatives at the time reached
/// ([`Instance::get_real_output_derivatives`]).
///
/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; if `n > 0`, `vr` and `order` are
/// NULL or arrays of `n` value references and orders, `v` NULL or `n` reals
/// the FMU writes, used by nothing else during the call.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    mut c: Fmi2Component,
    vr: *const c_uint,
    n: usize,
    order: *const c_int,
    mut v: *mut f64,
) -> Fmi2Status {
    const NAME: &str = "fmi2GetRealOutputDerivatives";
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, NAME, mask::OUTPUT_DERIVATIVES, |comp| {
        // SAFETY: NULL or an array of `n` value references (# Safety).
        let vrs = unsafe { slice(comp, NAME, &vr, n) };
        // SAFETY: NULL or an array of `n` orders (# Safety).
        let orders = unsafe { slice(comp, NAME, &order, n) };
        // SAFETY: NULL or an array of `n` reals for this call alone (# Safety).
        let out = unsafe { slice_mut(comp, NAME, &mut v, n) };
        match (vrs, orders, out) {
            (Ok(vr), Ok(o), Ok(x)) => comp.inst.get_real_output_derivatives(vr, o, x),
            (Err(st), ..) | (_, Err(st), _) | (.., Err(st)) => st,
        }
    })
}

/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    mut c: Fmi2Component,
    t: f64,
    h: f64,
    _no_set_prior: c_int,
) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, "fmi2DoStep", mask::DO_STEP, |comp| {
        comp.inst.do_step(t, h)
    })
}

/// Not provided by this FMU (it steps synchronously): logs that and returns
/// fmi2Error.
///
/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(mut c: Fmi2Component) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    unsupported(comp, "fmi2CancelStep (asynchronous stepping)")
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
///
/// # Safety
/// `c` is NULL or a component returned by `fmi2Instantiate` and not yet
/// freed, with no other call on it running; `value` is NULL or points to
/// writable memory for a `T`, used by nothing else during the call.
unsafe fn status_query<T>(
    mut c: Fmi2Component,
    function: &str,
    kind: c_int,
    mut value: *mut T,
    answer: impl FnOnce(&Instance) -> Result<T, String>,
) -> Fmi2Status {
    // SAFETY: NULL or a live component used by this call only (# Safety).
    let comp = unsafe { component(&mut c) };
    guarded(comp, function, mask::STATUS, |comp| {
        // SAFETY: NULL or a place for a `T` for this call alone (# Safety).
        let Some(value) = (unsafe { answer_place(&mut value) }) else {
            comp.inst.log(
                Status::Error,
                &format!("{function}({}): NULL value pointer", kind_name(kind)),
            );
            return Status::Error;
        };
        match answer(&comp.inst) {
            Ok(v) => {
                value.write(v);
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
///
/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; `value` is NULL or points to
/// writable memory for an fmi2Status, used by nothing else during the call.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut c_int,
) -> Fmi2Status {
    let answer = |inst: &Instance| match kind {
        DO_STEP_STATUS => match inst.phase() {
            Phase::StepComplete => Ok(to_c(Status::Ok)),
            Phase::StepFailed => Ok(to_c(Status::Discard)),
            _ => Err("the FMU has been terminated; the status of its last step is not kept".into()),
        },
        _ => asked_elsewhere(kind),
    };
    // SAFETY: the contract of status_query is this function's (# Safety).
    unsafe { status_query(c, "fmi2GetStatus", kind, value, answer) }
}

/// fmi2LastSuccessfulTime: the end of the last step that succeeded.
///
/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; `value` is NULL or points to
/// writable memory for an fmi2Real, used by nothing else during the call.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut f64,
) -> Fmi2Status {
    let answer = |inst: &Instance| match kind {
        LAST_SUCCESSFUL_TIME => Ok(inst.last_successful_time()),
        _ => asked_elsewhere(kind),
    };
    // SAFETY: the contract of status_query is this function's (# Safety).
    unsafe { status_query(c, "fmi2GetRealStatus", kind, value, answer) }
}

/// FMI 2.0 defines no integer status; every kind is answered with fmi2Discard.
///
/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; `value` is NULL or points to
/// writable memory for an fmi2Integer, used by nothing else during the call.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut c_int,
) -> Fmi2Status {
    let answer = |_: &Instance| asked_elsewhere(kind);
    // SAFETY: the contract of status_query is this function's (# Safety).
    unsafe { status_query(c, "fmi2GetIntegerStatus", kind, value, answer) }
}

/// fmi2Terminated: whether the FMU has been terminated.
///
/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; `value` is NULL or points to
/// writable memory for an fmi2Boolean, used by nothing else during the call.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut c_int,
) -> Fmi2Status {
    let answer = |inst: &Instance| match kind {
        TERMINATED => Ok(c_int::from(inst.terminated())),
        _ => asked_elsewhere(kind),
    };
    // SAFETY: the contract of status_query is this function's (# Safety).
    unsafe { status_query(c, "fmi2GetBooleanStatus", kind, value, answer) }
}

/// fmi2PendingStatus describes a running asynchronous step; this FMU has
/// none, so it is answered with fmi2Discard and a message.
///
/// # Safety
/// `c` is NULL or a component returned by [`fmi2Instantiate`] and not yet
/// freed, with no other call on it running; `value` is NULL or points to
/// writable memory for an fmi2String, used by nothing else during the call.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut *const c_char,
) -> Fmi2Status {
    let answer = |_: &Instance| {
        match kind {
        PENDING_STATUS => Err(
            "no step is pending: this FMU steps synchronously (fmi2DoStep never returns fmi2Pending)"
                .into(),
        ),
        _ => asked_elsewhere(kind),
    }
    };
    // SAFETY: the contract of status_query is this function's (# Safety).
    unsafe { status_query(c, "fmi2GetStringStatus", kind, value, answer) }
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
