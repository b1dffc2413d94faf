//! The FMI 2.0 co-simulation functions, as the standard's C header declares them. Each checks
//! its pointers, runs the instance's Rust under `catch_unwind` (a panic must not cross into the
//! importer), and reports failures as `fmi2Error` with a message through the logger callback.
//!
//! Safety: the importer calls them as the standard says: a component is null or one
//! `fmi2Instantiate` returned and `fmi2FreeInstance` has not freed, used from one thread at a
//! time; an array argument of `n` elements is valid for them (null is refused when `n > 0`);
//! strings are NUL-terminated.
#![allow(non_snake_case)]

use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::description::{MODEL_IDENTIFIER, guid};
use crate::slave::Slave;

type Fmi2Status = c_int;
const OK: Fmi2Status = 0;
const ERROR: Fmi2Status = 3;
const FATAL: Fmi2Status = 4;
const CO_SIMULATION: c_int = 1;

/// `fmi2CallbackLogger`: C-variadic, called with the message as a `%s` argument.
type Logger = Option<
    unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, ...),
>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct CallbackFunctions {
    logger: Logger,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Fmi2Status)>,
    component_environment: *mut c_void,
}

/// An instance as the importer holds it.
struct Instance {
    slave: Slave,
    name: CString,
    logger: Logger,
    environment: *mut c_void,
}

/// Sends `message` through the importer's logger, if it gave one.
fn send(logger: Logger, environment: *mut c_void, name: &CStr, status: Fmi2Status, message: &str) {
    if let Some(logger) = logger {
        let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the importer gave this logger for this instance; the format is a fixed "%s"
        // and its argument a valid C string that lives through the call.
        unsafe {
            logger(
                environment,
                name.as_ptr(),
                status,
                c"logStatusError".as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }
}

impl Instance {
    fn log(&self, status: Fmi2Status, message: &str) {
        send(self.logger, self.environment, &self.name, status, message);
    }
}

/// An instance of either FMI version: its Rust instance and its logger.
pub(crate) trait Logged {
    /// The instance.
    fn slave(&mut self) -> &mut Slave;
    /// Sends a message through the importer's logger.
    fn log(&self, status: c_int, message: &str);
}

impl Logged for Instance {
    fn slave(&mut self) -> &mut Slave {
        &mut self.slave
    }
    fn log(&self, status: c_int, message: &str) {
        Instance::log(self, status, message);
    }
}

/// Runs `f` on the instance behind `c`: its error, or a panic, is logged and returned as the
/// error status (FMI 2.0 and 3.0 number their statuses alike: 3 error, 4 fatal).
pub(crate) fn with_instance<I: Logged>(
    c: *mut c_void,
    f: impl FnOnce(&mut Slave) -> Result<(), String>,
) -> c_int {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-null component is one the instantiate function returned and the free
    // function has not freed; the importer calls an instance from one thread at a time.
    let instance = unsafe { &mut *c.cast::<I>() };
    match catch_unwind(AssertUnwindSafe(|| f(instance.slave()))) {
        Ok(Ok(())) => OK,
        Ok(Err(message)) => {
            instance.log(ERROR, &message);
            ERROR
        }
        Err(_) => {
            instance.log(
                FATAL,
                "internal error in fullcar (a panic); the instance is lost",
            );
            FATAL
        }
    }
}

fn with(c: *mut c_void, f: impl FnOnce(&mut Slave) -> Result<(), String>) -> Fmi2Status {
    with_instance::<Instance>(c, f)
}

/// The `n` values at `p`, or none for a null pointer with `n > 0`.
pub(crate) fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the importer passes arrays of `n` elements, per the standard.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

pub(crate) fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: as `slice`, an array the importer owns for the call.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

pub(crate) fn text(p: *const c_char) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: the importer passes NUL-terminated strings.
    Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// The directory of a `file:` URI (`file:///tmp/x/resources`, `file:/tmp/x`), percent-decoded.
fn resource_directory(uri: &str) -> Option<std::path::PathBuf> {
    let rest = uri
        .strip_prefix("file://")
        .or_else(|| uri.strip_prefix("file:"))?;
    // `file://localhost/path` and `file:///path` name the same path.
    let rest = rest.strip_prefix("localhost").unwrap_or(rest);
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(std::path::PathBuf::from(String::from_utf8(out).ok()?))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// `functions` must be null or point to the importer's callbacks, and the strings must be null
/// or NUL-terminated, as the standard requires.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    fmu_guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: c_int,
    _logging_on: c_int,
) -> *mut c_void {
    let result = catch_unwind(|| {
        let name = text(instance_name).unwrap_or_else(|| "fullcar".into());
        // SAFETY: per this function's contract.
        let callbacks = unsafe { functions.as_ref() };
        let logger = callbacks.and_then(|f| f.logger);
        let environment = callbacks.map_or(std::ptr::null_mut(), |f| f.component_environment);
        let refuse = |message: String| {
            let shown = CString::new(name.clone()).unwrap_or_default();
            send(logger, environment, &shown, ERROR, &message);
            std::ptr::null_mut::<c_void>()
        };
        if fmu_type != CO_SIMULATION {
            return refuse(format!(
                "{MODEL_IDENTIFIER} is a co-simulation FMU (fmi2CoSimulation), not model exchange"
            ));
        }
        let Some(directory) = text(resource_location)
            .as_deref()
            .and_then(resource_directory)
        else {
            return refuse("the resource location is not a file: URI".into());
        };
        let file = directory.join("car.toml");
        let toml = match std::fs::read_to_string(&file) {
            Ok(t) => t,
            Err(e) => return refuse(format!("cannot read {}: {e}", file.display())),
        };
        let expected = guid(&toml, 2);
        if text(fmu_guid).as_deref() != Some(expected.as_str()) {
            return refuse(format!(
                "the GUID given is not this FMU's {expected}: the model description and the resources do not belong together"
            ));
        }
        let mut vehicle = fullcar::model::Vehicle::default();
        if let Err(e) =
            fullcar::config::vehicle_from_toml(&toml, &file.display().to_string(), &mut vehicle)
        {
            return refuse(e.to_string());
        }
        let instance = Box::new(Instance {
            slave: Slave::new(vehicle),
            name: CString::new(name).unwrap_or_default(),
            logger,
            environment,
        });
        Box::into_raw(instance).cast::<c_void>()
    });
    result.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` must be null or an instance from `fmi2Instantiate`, not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: *mut c_void) {
    if !c.is_null() {
        // SAFETY: per this function's contract; the box was made by fmi2Instantiate.
        let _ = catch_unwind(|| drop(unsafe { Box::from_raw(c.cast::<Instance>()) }));
    }
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: *mut c_void,
    _logging_on: c_int,
    _n: usize,
    _categories: *const *const c_char,
) -> Fmi2Status {
    with(c, |_| Ok(()))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: *mut c_void,
    _tolerance_defined: c_int,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: c_int,
    _stop_time: f64,
) -> Fmi2Status {
    with(c, |s| s.setup(start_time))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: *mut c_void) -> Fmi2Status {
    with(c, Slave::enter_initialisation)
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: *mut c_void) -> Fmi2Status {
    with(c, Slave::exit_initialisation)
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2Terminate(c: *mut c_void) -> Fmi2Status {
    with(c, Slave::terminate)
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2Reset(c: *mut c_void) -> Fmi2Status {
    with(c, |s| {
        s.reset();
        Ok(())
    })
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2GetReal(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *mut f64,
) -> Fmi2Status {
    with(c, |s| {
        let (Some(vr), Some(value)) = (slice(vr, n), slice_mut(value, n)) else {
            return Err("fmi2GetReal: null array".into());
        };
        for (r, v) in vr.iter().zip(value.iter_mut()) {
            *v = s.get(*r as usize)?;
        }
        Ok(())
    })
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2SetReal(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    value: *const f64,
) -> Fmi2Status {
    with(c, |s| {
        let (Some(vr), Some(value)) = (slice(vr, n), slice(value, n)) else {
            return Err("fmi2SetReal: null array".into());
        };
        for (r, v) in vr.iter().zip(value) {
            s.set(*r as usize, *v)?;
        }
        Ok(())
    })
}

/// The integer, boolean and string accessors: the FMU has no such variables.
fn none_of(kind: &str, n: usize) -> Result<(), String> {
    if n == 0 {
        Ok(())
    } else {
        Err(format!("this FMU has no {kind} variables"))
    }
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2GetInteger(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _v: *mut c_int,
) -> Fmi2Status {
    with(c, |_| none_of("integer", n))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2SetInteger(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _v: *const c_int,
) -> Fmi2Status {
    with(c, |_| none_of("integer", n))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2GetBoolean(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _v: *mut c_int,
) -> Fmi2Status {
    with(c, |_| none_of("boolean", n))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2SetBoolean(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _v: *const c_int,
) -> Fmi2Status {
    with(c, |_| none_of("boolean", n))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2GetString(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _v: *mut *const c_char,
) -> Fmi2Status {
    with(c, |_| none_of("string", n))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2SetString(
    c: *mut c_void,
    _vr: *const c_uint,
    n: usize,
    _v: *const *const c_char,
) -> Fmi2Status {
    with(c, |_| none_of("string", n))
}

/// What the FMU does not do (it says so in its model description).
fn unsupported(what: &str) -> Result<(), String> {
    Err(format!("{what} is not supported by this FMU"))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2GetFMUstate(c: *mut c_void, _state: *mut *mut c_void) -> Fmi2Status {
    with(c, |_| unsupported("fmi2GetFMUstate"))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2SetFMUstate(c: *mut c_void, _state: *mut c_void) -> Fmi2Status {
    with(c, |_| unsupported("fmi2SetFMUstate"))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2FreeFMUstate(c: *mut c_void, _state: *mut *mut c_void) -> Fmi2Status {
    with(c, |_| unsupported("fmi2FreeFMUstate"))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: *mut c_void,
    _state: *mut c_void,
    _size: *mut usize,
) -> Fmi2Status {
    with(c, |_| unsupported("fmi2SerializedFMUstateSize"))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: *mut c_void,
    _state: *mut c_void,
    _bytes: *mut c_char,
    _size: usize,
) -> Fmi2Status {
    with(c, |_| unsupported("fmi2SerializeFMUstate"))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: *mut c_void,
    _bytes: *const c_char,
    _size: usize,
    _state: *mut *mut c_void,
) -> Fmi2Status {
    with(c, |_| unsupported("fmi2DeSerializeFMUstate"))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: *mut c_void,
    _unknown: *const c_uint,
    _n_unknown: usize,
    _known: *const c_uint,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> Fmi2Status {
    with(c, |_| unsupported("fmi2GetDirectionalDerivative"))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: *mut c_void,
    vr: *const c_uint,
    n: usize,
    order: *const c_int,
    value: *const f64,
) -> Fmi2Status {
    with(c, |s| {
        let (Some(vr), Some(order), Some(value)) = (slice(vr, n), slice(order, n), slice(value, n))
        else {
            return Err("fmi2SetRealInputDerivatives: null array".into());
        };
        for ((r, k), v) in vr.iter().zip(order).zip(value) {
            s.set_derivative(*r as usize, *k, *v)?;
        }
        Ok(())
    })
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: *mut c_void,
    _vr: *const c_uint,
    _n: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> Fmi2Status {
    with(c, |_| {
        unsupported("fmi2GetRealOutputDerivatives (maxOutputDerivativeOrder is 0)")
    })
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2DoStep(
    c: *mut c_void,
    current: f64,
    step: f64,
    _no_set_prior: c_int,
) -> Fmi2Status {
    with(c, |s| s.step(current, step))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2CancelStep(c: *mut c_void) -> Fmi2Status {
    with(c, |_| {
        unsupported("fmi2CancelStep (the steps are not asynchronous)")
    })
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2GetStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut c_int,
) -> Fmi2Status {
    with(c, |_| unsupported("fmi2GetStatus"))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: *mut c_void,
    kind: c_int,
    value: *mut f64,
) -> Fmi2Status {
    with(c, |s| {
        // fmi2LastSuccessfulTime (2) is the one real status.
        if kind != 2 || value.is_null() {
            return unsupported("this fmi2GetRealStatus kind");
        }
        // SAFETY: checked non-null; the importer passes a place for one value.
        unsafe { *value = s.time() };
        Ok(())
    })
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut c_int,
) -> Fmi2Status {
    with(c, |_| unsupported("fmi2GetIntegerStatus"))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut c_int,
) -> Fmi2Status {
    with(c, |_| unsupported("fmi2GetBooleanStatus"))
}

#[unsafe(no_mangle)]
/// # Safety
/// `c` and the arrays are the importer's, as the FMI 2.0 standard defines them (see the module).
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: *mut c_void,
    _kind: c_int,
    _value: *mut *const c_char,
) -> Fmi2Status {
    with(c, |_| unsupported("fmi2GetStringStatus"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris_become_paths() {
        assert_eq!(
            resource_directory("file:///tmp/a%20b/resources"),
            Some("/tmp/a b/resources".into())
        );
        assert_eq!(resource_directory("file:/tmp/x"), Some("/tmp/x".into()));
        assert_eq!(
            resource_directory("file://localhost/tmp/x"),
            Some("/tmp/x".into())
        );
        assert_eq!(resource_directory("http://x"), None);
        assert_eq!(resource_directory("file:///bad%zz"), None);
    }
}
