//! The FMI 2.0 C API (FMI 2.0.4 §2.1, §4.2): the 34 `fmi2*` functions of a co-simulation
//! unit, by hand. Each translates pointers into a call on the safe [`Instance`] and its
//! outcome into an `fmi2Status`, logging the reason of every refusal. No panic crosses the
//! boundary: each body runs under `catch_unwind`, a panic answers `fmi2Fatal` and poisons the
//! instance. Nothing here starts threads (the model is evaluated on the host's thread).

use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::instance::{Instance, Outcome, Saved, Status};

type Fmi2Status = c_int;
type Fmi2Component = *mut c_void;
type Fmi2FmuState = *mut c_void;
type Fmi2Boolean = c_int;

const OK: Fmi2Status = 0;
const WARNING: Fmi2Status = 1;
const DISCARD: Fmi2Status = 2;
const ERROR: Fmi2Status = 3;
const FATAL: Fmi2Status = 4;
const CO_SIMULATION: c_int = 1;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;
/// Largest resource file read at instantiation.
const MAX_RESOURCE_BYTES: u64 = 16 << 20;

type Logger = Option<
    unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, ...),
>;

/// `fmi2CallbackFunctions` (FMI 2.0.4 §2.1.5).
#[repr(C)]
pub struct CallbackFunctions {
    logger: Logger,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Fmi2Status)>,
    component_environment: *mut c_void,
}

/// What `fmi2Component` points to.
struct Component {
    name: CString,
    logger: Logger,
    environment: *mut c_void,
    logging: bool,
    poisoned: bool,
    instance: Instance,
}

fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

/// Calls the host's logger with `message` (passed through `%s`, so it is never read as a
/// format).
fn log(logger: Logger, environment: *mut c_void, name: &CStr, status: Fmi2Status, message: &str) {
    let Some(logger) = logger else { return };
    let category: &CStr = match status {
        OK => c"logEvents",
        WARNING => c"logStatusWarning",
        DISCARD => c"logStatusDiscard",
        FATAL => c"logStatusFatal",
        _ => c"logStatusError",
    };
    let message = c_string(message);
    // SAFETY: `logger` is the host's fmi2CallbackLogger, valid for the instance's life
    // (FMI 2.0.4 §2.1.5); every string is NUL-terminated and outlives the call; the message
    // is an argument of the constant format "%s".
    unsafe {
        logger(
            environment,
            name.as_ptr(),
            status,
            category.as_ptr(),
            c"%s".as_ptr(),
            message.as_ptr(),
        );
    }
}

impl Component {
    fn log(&self, status: Fmi2Status, message: &str) {
        // Refusals and stops are always logged: they are the only way the host learns why.
        if self.logging || status != OK {
            log(self.logger, self.environment, &self.name, status, message);
        }
    }

    fn finish(&self, outcome: Outcome) -> Fmi2Status {
        match outcome {
            Ok(()) => OK,
            Err(f) => {
                let status = match f.status {
                    Status::Ok => OK,
                    Status::Discard => DISCARD,
                    Status::Error => ERROR,
                };
                self.log(status, &f.message);
                status
            }
        }
    }
}

/// The component behind `c`; `None` for null.
///
/// # Safety
/// `c` is null or an instance from [`fmi2Instantiate`] not yet freed, called from one
/// thread at a time (FMI 2.0.4 §2.1.5), so the exclusive borrow is the only one.
unsafe fn component<'a>(c: Fmi2Component) -> Option<&'a mut Component> {
    // SAFETY: the caller's contract; `as_mut` maps null to `None`.
    unsafe { c.cast::<Component>().as_mut() }
}

/// Runs `body` on `component`, catching a panic: `fmi2Fatal`, and the instance is poisoned.
fn with(
    component: Option<&mut Component>,
    body: impl FnOnce(&mut Component) -> Fmi2Status,
) -> Fmi2Status {
    let Some(component) = component else {
        return ERROR;
    };
    if component.poisoned {
        return FATAL;
    }
    match catch_unwind(AssertUnwindSafe(|| body(component))) {
        Ok(status) => status,
        Err(_) => {
            component.poisoned = true;
            component.log(
                FATAL,
                "internal error (a panic): the instance cannot be used",
            );
            FATAL
        }
    }
}

/// `n` elements at `p` as a slice; `None` for a null pointer with `n > 0`.
///
/// # Safety
/// A non-null `p` points to `n` initialised elements, valid and unaliased for `'a`.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if p.is_null() {
        return None;
    }
    // SAFETY: the caller's contract.
    Some(unsafe { std::slice::from_raw_parts(p, n) })
}

/// As [`slice`], mutable.
///
/// # Safety
/// As [`slice`], and nothing else reads or writes the elements during `'a`.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if p.is_null() {
        return None;
    }
    // SAFETY: the caller's contract.
    Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A NUL-terminated string from the host, lossily decoded.
///
/// # Safety
/// A non-null `p` points to a NUL-terminated string valid for the call.
unsafe fn text(p: *const c_char) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: the caller's contract.
    Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// The directory of a `file:` URI (RFC 8089: `file:///p`, `file://localhost/p`, `file:/p`),
/// percent-decoded.
fn resource_dir(uri: &str) -> Result<std::path::PathBuf, String> {
    let path = uri
        .strip_prefix("file://localhost/")
        .or_else(|| uri.strip_prefix("file:///"))
        .or_else(|| uri.strip_prefix("file:/").filter(|p| !p.starts_with('/')))
        .map(|p| format!("/{p}"))
        .ok_or_else(|| {
            format!("resource location '{uri}' is not a local file: URI (file:///path)")
        })?;
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).unwrap_or("");
            if let Ok(b) = u8::from_str_radix(hex, 16) {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    let path =
        String::from_utf8(out).map_err(|_| format!("resource location '{uri}' is not UTF-8"))?;
    Ok(std::path::PathBuf::from(path))
}

fn read_resource(dir: &std::path::Path, name: &str) -> Result<String, String> {
    use std::io::Read as _;
    let path = dir.join(name);
    let file = std::fs::File::open(&path)
        .map_err(|e| format!("cannot read resources/{name} ({}): {e}", path.display()))?;
    let mut text = String::new();
    file.take(MAX_RESOURCE_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(|e| format!("cannot read resources/{name}: {e}"))?;
    if text.len() as u64 > MAX_RESOURCE_BYTES {
        return Err(format!(
            "resources/{name} is larger than {MAX_RESOURCE_BYTES} bytes"
        ));
    }
    Ok(text)
}

const fn marker() -> [u8; crate::BUILD_MARKER.len()] {
    let b = crate::BUILD_MARKER.as_bytes();
    let mut out = [0u8; crate::BUILD_MARKER.len()];
    let mut i = 0;
    while i < b.len() {
        out[i] = b[i];
        i += 1;
    }
    out
}

/// The build marker, exported so that it stays in the library whatever the linker keeps:
/// `ahv fmu` finds it in the bytes it packages.
#[unsafe(no_mangle)]
pub static AHV_FMU_BUILD: [u8; crate::BUILD_MARKER.len()] = marker();

/// `fmi2GetTypesPlatform`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: reads `resources/vehicle.toml` and `resources/fmu.toml` and builds the
/// vehicle; NULL, with the reason logged, for a model exchange request, a foreign GUID or a
/// bad vehicle.
///
/// # Safety
/// The FMI 2.0 contract: NUL-terminated strings, `functions` a valid callback table.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let made = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: a non-null `functions` points to the host's callback table (the contract).
        let f = unsafe { &*functions };
        let (logger, environment) = (f.logger, f.component_environment);
        // SAFETY: the contract: a NUL-terminated instance name.
        let name = unsafe { text(instance_name) }.unwrap_or_else(|| "ahv".to_string());
        let cname = c_string(&name);
        let refuse = |message: String| {
            log(logger, environment, &cname, ERROR, &message);
            std::ptr::null_mut()
        };
        if fmu_type != CO_SIMULATION {
            return refuse("this FMU is for co-simulation only (fmi2CoSimulation)".to_string());
        }
        // SAFETY: the contract: a NUL-terminated GUID.
        let guid = unsafe { text(guid) };
        // SAFETY: the contract: a NUL-terminated resource location.
        let location = unsafe { text(resource_location) };
        let Some(guid) = guid else {
            return refuse("no GUID given".to_string());
        };
        let Some(location) = location else {
            return refuse("no resource location given".to_string());
        };
        let made = resource_dir(&location).and_then(|dir| {
            let vehicle = read_resource(&dir, "vehicle.toml")?;
            let export = read_resource(&dir, "fmu.toml")?;
            Instance::new(&guid, &vehicle, &export)
        });
        match made {
            Ok(instance) => {
                let component = Box::new(Component {
                    name: cname.clone(),
                    logger,
                    environment,
                    logging: logging_on != 0,
                    poisoned: false,
                    instance,
                });
                Box::into_raw(component).cast::<c_void>()
            }
            Err(message) => refuse(message),
        }
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` is null or an instance from [`fmi2Instantiate`] not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: the contract: `c` came from `Box::into_raw` in fmi2Instantiate and is freed once.
    let component = unsafe { Box::from_raw(c.cast::<Component>()) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(component)));
}

/// `fmi2SetDebugLogging`: information messages on or off (refusals are always logged).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    _n_categories: usize,
    _categories: *const *const c_char,
) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        comp.logging = logging_on != 0;
        OK
    })
}

/// `fmi2SetupExperiment`: the start time (the tolerance and stop time are not used: the
/// integrator is fixed-step).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: Fmi2Boolean,
    _stop_time: f64,
) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        let o = comp.instance.setup(start_time);
        comp.finish(o)
    })
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        let o = comp.instance.enter_initialization();
        comp.finish(o)
    })
}

/// `fmi2ExitInitializationMode`: the trim at the parameters.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        let o = comp.instance.exit_initialization();
        let status = comp.finish(o);
        if status == OK {
            comp.log(OK, "trimmed: stepping from the level cruise");
        }
        status
    })
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        let o = comp.instance.terminate();
        comp.finish(o)
    })
}

/// `fmi2Reset`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        comp.instance.reset();
        OK
    })
}

/// `fmi2GetReal`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `vr` and `value` arrays of `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: Fmi2Component,
    vr: *const c_uint,
    nvr: usize,
    value: *mut f64,
) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        // SAFETY: the contract: `vr` holds `nvr` elements.
        let refs = unsafe { slice(vr, nvr) };
        // SAFETY: the contract: `value` holds `nvr` writable elements, apart from `vr`.
        let values = unsafe { slice_mut(value, nvr) };
        let (Some(refs), Some(values)) = (refs, values) else {
            return comp.finish(Err(null_array()));
        };
        for (r, v) in refs.iter().zip(values.iter_mut()) {
            match comp.instance.get_real(*r) {
                Ok(x) => *v = x,
                Err(f) => return comp.finish(Err(f)),
            }
        }
        match comp.instance.take_warning() {
            Some(w) => {
                comp.log(WARNING, &w);
                WARNING
            }
            None => OK,
        }
    })
}

/// `fmi2SetReal`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `vr` and `value` arrays of `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: Fmi2Component,
    vr: *const c_uint,
    nvr: usize,
    value: *const f64,
) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        // SAFETY: the contract: `vr` holds `nvr` elements.
        let refs = unsafe { slice(vr, nvr) };
        // SAFETY: the contract: `value` holds `nvr` elements.
        let values = unsafe { slice(value, nvr) };
        let (Some(refs), Some(values)) = (refs, values) else {
            return comp.finish(Err(null_array()));
        };
        for (r, v) in refs.iter().zip(values) {
            if let Err(f) = comp.instance.set_real(*r, *v) {
                return comp.finish(Err(f));
            }
        }
        OK
    })
}

fn null_array() -> crate::instance::Failure {
    crate::instance::Failure {
        status: Status::Error,
        message: "a null array was passed with a non-zero length".to_string(),
    }
}

/// The unit has Real variables only: an Integer, Boolean or String access of any variable is
/// refused; of none, it is a no-op.
/// # Safety
/// As [`with`].
unsafe fn no_variables(c: Fmi2Component, nvr: usize, kind: &str) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        if nvr == 0 {
            return OK;
        }
        comp.log(ERROR, &format!("this FMU has no {kind} variables"));
        ERROR
    })
}

/// `fmi2GetInteger`: no Integer variables.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Fmi2Component,
    _vr: *const c_uint,
    nvr: usize,
    _value: *mut c_int,
) -> Fmi2Status {
    // SAFETY: `c` is as this function's contract says.
    unsafe { no_variables(c, nvr, "Integer") }
}

/// `fmi2SetInteger`: no Integer variables.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Fmi2Component,
    _vr: *const c_uint,
    nvr: usize,
    _value: *const c_int,
) -> Fmi2Status {
    // SAFETY: `c` is as this function's contract says.
    unsafe { no_variables(c, nvr, "Integer") }
}

/// `fmi2GetBoolean`: no Boolean variables.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Fmi2Component,
    _vr: *const c_uint,
    nvr: usize,
    _value: *mut Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: `c` is as this function's contract says.
    unsafe { no_variables(c, nvr, "Boolean") }
}

/// `fmi2SetBoolean`: no Boolean variables.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    _vr: *const c_uint,
    nvr: usize,
    _value: *const Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: `c` is as this function's contract says.
    unsafe { no_variables(c, nvr, "Boolean") }
}

/// `fmi2GetString`: no String variables.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    _vr: *const c_uint,
    nvr: usize,
    _value: *mut *const c_char,
) -> Fmi2Status {
    // SAFETY: `c` is as this function's contract says.
    unsafe { no_variables(c, nvr, "String") }
}

/// `fmi2SetString`: no String variables.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    _vr: *const c_uint,
    nvr: usize,
    _value: *const *const c_char,
) -> Fmi2Status {
    // SAFETY: `c` is as this function's contract says.
    unsafe { no_variables(c, nvr, "String") }
}

/// `fmi2GetFMUstate`: a copy of the state (a new one, or written over `*state`).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `state` points to null or to a state from this function.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        if state.is_null() {
            return comp.finish(Err(null_array()));
        }
        let saved = comp.instance.save();
        // SAFETY: the contract: `state` is a valid place for an fmi2FMUstate.
        let slot = unsafe { &mut *state };
        if slot.is_null() {
            *slot = Box::into_raw(Box::new(saved)).cast::<c_void>();
        } else {
            // SAFETY: a non-null state is one this function made (`Box<Saved>`), not freed.
            let old = unsafe { &mut *slot.cast::<Saved>() };
            *old = saved;
        }
        OK
    })
}

/// `fmi2SetFMUstate`: back to a saved state (a rollback).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `state` from [`fmi2GetFMUstate`], not freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        if state.is_null() {
            return comp.finish(Err(null_array()));
        }
        // SAFETY: the contract: a state made by fmi2GetFMUstate (`Box<Saved>`), not freed.
        let saved = unsafe { &*state.cast::<Saved>() };
        let o = comp.instance.restore(saved);
        comp.finish(o)
    })
}

/// `fmi2FreeFMUstate`: frees the state whatever the component's condition (a state owns
/// nothing of its instance).
///
/// # Safety
/// `state` points to null or to a state from [`fmi2GetFMUstate`], freed once.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    _c: Fmi2Component,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    if state.is_null() {
        return OK;
    }
    // SAFETY: the contract: `state` is a valid place for an fmi2FMUstate.
    let slot = unsafe { &mut *state };
    if !slot.is_null() {
        // SAFETY: a state made by fmi2GetFMUstate with `Box::into_raw`, freed once.
        let saved = unsafe { Box::from_raw(slot.cast::<Saved>()) };
        let _ = catch_unwind(AssertUnwindSafe(move || drop(saved)));
        *slot = std::ptr::null_mut();
    }
    OK
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `state` from [`fmi2GetFMUstate`]; `size` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        if state.is_null() || size.is_null() {
            return comp.finish(Err(null_array()));
        }
        // SAFETY: the contract: a state made by fmi2GetFMUstate, not freed.
        let saved = unsafe { &*state.cast::<Saved>() };
        // SAFETY: the contract: `size` is writable.
        unsafe { *size = saved.to_bytes().len() };
        OK
    })
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// As [`fmi2SerializedFMUstateSize`]; `bytes` holds `size` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut c_char,
    size: usize,
) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        if state.is_null() {
            return comp.finish(Err(null_array()));
        }
        // SAFETY: the contract: a state made by fmi2GetFMUstate, not freed.
        let saved = unsafe { &*state.cast::<Saved>() };
        let data = saved.to_bytes();
        // SAFETY: the contract: `bytes` holds `size` writable bytes.
        let Some(out) = (unsafe { slice_mut(bytes.cast::<u8>(), size) }) else {
            return comp.finish(Err(null_array()));
        };
        if out.len() < data.len() {
            comp.log(
                ERROR,
                &format!("serialised state is {} bytes, {size} given", data.len()),
            );
            return ERROR;
        }
        out[..data.len()].copy_from_slice(&data);
        OK
    })
}

/// `fmi2DeSerializeFMUstate`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `bytes` holds `size` bytes; `state` as for
/// [`fmi2GetFMUstate`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    bytes: *const c_char,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        // SAFETY: the contract: `bytes` holds `size` bytes.
        let Some(data) = (unsafe { slice(bytes.cast::<u8>(), size) }) else {
            return comp.finish(Err(null_array()));
        };
        if state.is_null() {
            return comp.finish(Err(null_array()));
        }
        let saved = match Saved::from_bytes(data) {
            Ok(s) => s,
            Err(m) => {
                comp.log(ERROR, &m);
                return ERROR;
            }
        };
        // SAFETY: the contract: `state` is a valid place for an fmi2FMUstate.
        let slot = unsafe { &mut *state };
        if slot.is_null() {
            *slot = Box::into_raw(Box::new(saved)).cast::<c_void>();
        } else {
            // SAFETY: a non-null state is one fmi2GetFMUstate made, not freed.
            let old = unsafe { &mut *slot.cast::<Saved>() };
            *old = saved;
        }
        OK
    })
}

/// # Safety
/// As [`with`].
unsafe fn unsupported(c: Fmi2Component, what: &str) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        comp.log(ERROR, &format!("{what} is not provided by this FMU"));
        ERROR
    })
}

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    _unknown: *const c_uint,
    _n_unknown: usize,
    _known: *const c_uint,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> Fmi2Status {
    // SAFETY: `c` is as this function's contract says.
    unsafe { unsupported(c, "fmi2GetDirectionalDerivative") }
}

/// `fmi2SetRealInputDerivatives`: not provided (`canInterpolateInputs="false"`).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    _vr: *const c_uint,
    _nvr: usize,
    _order: *const c_int,
    _value: *const f64,
) -> Fmi2Status {
    // SAFETY: `c` is as this function's contract says.
    unsafe {
        unsupported(
            c,
            "fmi2SetRealInputDerivatives (inputs are held over a step)",
        )
    }
}

/// `fmi2GetRealOutputDerivatives`: not provided (`maxOutputDerivativeOrder="0"`).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const c_uint,
    _nvr: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> Fmi2Status {
    // SAFETY: `c` is as this function's contract says.
    unsafe { unsupported(c, "fmi2GetRealOutputDerivatives") }
}

/// `fmi2DoStep`: RK4 sub-steps no longer than the `step` parameter, inputs held; `fmi2Discard`
/// when the vehicle leaves its envelope inside the step (the state stays at the last
/// successful sub-step, [`fmi2GetRealStatus`] tells its time).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        let o = comp
            .instance
            .do_step(current_communication_point, communication_step_size);
        comp.finish(o)
    })
}

/// `fmi2CancelStep`: steps are synchronous, there is nothing to cancel.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    // SAFETY: `c` is as this function's contract says.
    unsafe { unsupported(c, "fmi2CancelStep (steps are synchronous)") }
}

/// `fmi2GetStatus`: steps are synchronous, no status to give (`fmi2Discard`, FMI 2.0.4
/// §4.2.3).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(
    c: Fmi2Component,
    _kind: c_int,
    _value: *mut Fmi2Status,
) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |_| DISCARD)
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `value` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut f64,
) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        if kind != LAST_SUCCESSFUL_TIME || value.is_null() {
            return DISCARD;
        }
        // SAFETY: the contract: `value` is writable.
        unsafe { *value = comp.instance.last_successful_time() };
        OK
    })
}

/// `fmi2GetIntegerStatus`: none (`fmi2Discard`).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    _kind: c_int,
    _value: *mut c_int,
) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |_| DISCARD)
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated`, true once a step has stopped early.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `value` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |comp| {
        if kind != TERMINATED || value.is_null() {
            return DISCARD;
        }
        // SAFETY: the contract: `value` is writable.
        unsafe { *value = Fmi2Boolean::from(comp.instance.terminated()) };
        OK
    })
}

/// `fmi2GetStringStatus`: none (`fmi2Discard`).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    _kind: c_int,
    _value: *mut *const c_char,
) -> Fmi2Status {
    // SAFETY: `c` is as the FMI contract (and this function's safety section) says.
    let component = unsafe { component(c) };
    with(component, |_| DISCARD)
}

#[cfg(test)]
mod tests {
    use super::resource_dir;

    /// The URI forms of RFC 8089 that importers pass, percent-decoded.
    #[test]
    fn resource_uris() {
        for (uri, path) in [
            ("file:///tmp/a%20b/resources", "/tmp/a b/resources"),
            ("file://localhost/tmp/r/", "/tmp/r/"),
            ("file:/tmp/r", "/tmp/r"),
            ("file:///tmp/100%", "/tmp/100%"),
        ] {
            assert_eq!(
                resource_dir(uri).expect("a file URI"),
                std::path::Path::new(path)
            );
        }
        for remote in ["http://x/resources", "file://host/tmp/r", "file:relative"] {
            assert!(resource_dir(remote).is_err(), "{remote}");
        }
    }
}
