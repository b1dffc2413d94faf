//! The FMI 3.0 co-simulation functions over the same instance as FMI 2.0's ([`crate::ffi`]),
//! from the standard's `fmi3Functions.h`. The road's rates are input variables here
//! (`der(r_1)`…, value references 1000–1003) and hold until set again.
//!
//! Safety: as for FMI 2.0 — an instance is null or one `fmi3InstantiateCoSimulation` returned
//! and `fmi3FreeInstance` has not freed, used from one thread at a time; arrays hold the counts
//! given; strings are NUL-terminated.
//!
//! What this FMU does not do (model exchange, scheduled execution, event mode, clocks, FMU
//! state, derivatives, configuration) is still exported, so that an importer that resolves every
//! symbol at load finds them: each returns `fmi3Error` with a message. Their stubs take the
//! instance only: in the C calling conventions of the supported platforms a caller's further
//! arguments are simply not read.
#![allow(non_snake_case)]

use std::ffi::{CString, c_char, c_int, c_void};
use std::panic::catch_unwind;

use crate::description::{TIME_REFERENCE, guid};
use crate::ffi::{slice, slice_mut, text};
use crate::slave::Slave;

type Status = c_int;
const ERROR: Status = 3;

type Logger = Option<unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char)>;

struct Instance {
    slave: Slave,
    logger: Logger,
    environment: *mut c_void,
}

/// Sends `message` through the importer's logger, if it gave one.
fn send(logger: Logger, environment: *mut c_void, status: Status, message: &str) {
    if let Some(logger) = logger {
        let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the importer's callback, with valid C strings that outlive the call.
        unsafe {
            logger(
                environment,
                status,
                c"logStatusError".as_ptr(),
                text.as_ptr(),
            )
        };
    }
}

impl Instance {
    fn log(&self, status: Status, message: &str) {
        send(self.logger, self.environment, status, message);
    }
}

impl crate::ffi::Logged for Instance {
    fn slave(&mut self) -> &mut Slave {
        &mut self.slave
    }
    fn log(&self, status: c_int, message: &str) {
        Instance::log(self, status, message);
    }
}

fn with(c: *mut c_void, f: impl FnOnce(&mut Slave) -> Result<(), String>) -> Status {
    crate::ffi::with_instance::<Instance>(c, f)
}

/// What an FMI 3.0 value reference names.
#[derive(Debug)]
enum Reference {
    Time,
    Variable(usize),
    Rate(usize),
}

fn reference(vr: u32, count: usize) -> Result<Reference, String> {
    if vr == TIME_REFERENCE {
        return Ok(Reference::Time);
    }
    if (1000..1004).contains(&vr) {
        return Ok(Reference::Rate((vr - 1000) as usize));
    }
    match (vr as usize).checked_sub(1) {
        Some(index) if index < count => Ok(Reference::Variable(index)),
        _ => Err(format!(
            "value reference {vr} is not a variable of this FMU (0 to {count}, 1000 to 1003)"
        )),
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// # Safety
/// The importer's strings and callback, as `fmi3Functions.h` declares them.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    _instance_name: *const c_char,
    token: *const c_char,
    resource_path: *const c_char,
    _visible: bool,
    _logging_on: bool,
    event_mode_used: bool,
    _early_return_allowed: bool,
    _required: *const u32,
    _n_required: usize,
    environment: *mut c_void,
    logger: Logger,
    _intermediate_update: *const c_void,
) -> *mut c_void {
    catch_unwind(|| {
        let refuse = |message: String| {
            send(logger, environment, ERROR, &message);
            std::ptr::null_mut::<c_void>()
        };
        if event_mode_used {
            return refuse("this FMU has no event mode (hasEventMode is false)".into());
        }
        let Some(directory) = text(resource_path) else {
            return refuse("no resource path".into());
        };
        let file = std::path::Path::new(&directory).join("car.toml");
        let toml = match std::fs::read_to_string(&file) {
            Ok(t) => t,
            Err(e) => return refuse(format!("cannot read {}: {e}", file.display())),
        };
        let expected = guid(&toml, 3);
        if text(token).as_deref() != Some(expected.as_str()) {
            return refuse(format!(
                "the instantiation token given is not this FMU's {expected}: the model description and the resources do not belong together"
            ));
        }
        let mut vehicle = fullcar::model::Vehicle::default();
        if let Err(e) =
            fullcar::config::vehicle_from_toml(&toml, &file.display().to_string(), &mut vehicle)
        {
            return refuse(e.to_string());
        }
        let mut slave = Slave::new(vehicle);
        slave.hold_rates(true);
        Box::into_raw(Box::new(Instance {
            slave,
            logger,
            environment,
        }))
        .cast::<c_void>()
    })
    .unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` null or a live instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(c: *mut c_void) {
    if !c.is_null() {
        // SAFETY: made by fmi3InstantiateCoSimulation.
        let _ = catch_unwind(|| drop(unsafe { Box::from_raw(c.cast::<Instance>()) }));
    }
}

/// # Safety
/// As the module says.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    c: *mut c_void,
    _on: bool,
    _n: usize,
    _categories: *const *const c_char,
) -> Status {
    with(c, |_| Ok(()))
}

/// # Safety
/// As the module says.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    c: *mut c_void,
    _tolerance_defined: bool,
    _tolerance: f64,
    start_time: f64,
    _stop_time_defined: bool,
    _stop_time: f64,
) -> Status {
    with(c, |s| {
        s.setup(start_time)?;
        s.enter_initialisation()
    })
}

/// # Safety
/// As the module says.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3ExitInitializationMode(c: *mut c_void) -> Status {
    with(c, Slave::exit_initialisation)
}

/// # Safety
/// As the module says.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Terminate(c: *mut c_void) -> Status {
    with(c, Slave::terminate)
}

/// # Safety
/// As the module says.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3Reset(c: *mut c_void) -> Status {
    with(c, |s| {
        s.reset();
        Ok(())
    })
}

/// # Safety
/// As the module says.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    values: *mut f64,
    n_values: usize,
) -> Status {
    with(c, |s| {
        if n_values != n {
            return Err(format!(
                "fmi3GetFloat64: {n_values} values for {n} scalar variables"
            ));
        }
        let (Some(vr), Some(values)) = (slice(vr, n), slice_mut(values, n)) else {
            return Err("fmi3GetFloat64: null array".into());
        };
        for (r, v) in vr.iter().zip(values.iter_mut()) {
            *v = match reference(*r, s.variable_count())? {
                Reference::Time => s.time(),
                Reference::Rate(w) => s.rate(w).unwrap_or(0.0),
                Reference::Variable(i) => s.get(i)?,
            };
        }
        Ok(())
    })
}

/// # Safety
/// As the module says.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    c: *mut c_void,
    vr: *const u32,
    n: usize,
    values: *const f64,
    n_values: usize,
) -> Status {
    with(c, |s| {
        if n_values != n {
            return Err(format!(
                "fmi3SetFloat64: {n_values} values for {n} scalar variables"
            ));
        }
        let (Some(vr), Some(values)) = (slice(vr, n), slice(values, n)) else {
            return Err("fmi3SetFloat64: null array".into());
        };
        for (r, v) in vr.iter().zip(values) {
            match reference(*r, s.variable_count())? {
                Reference::Time => {
                    return Err("time is the independent variable: it cannot be set".into());
                }
                // The road heights are the first four variables: index w is r_{w+1}.
                Reference::Rate(w) => s.set_derivative(w, 1, *v)?,
                Reference::Variable(i) => s.set(i, *v)?,
            }
        }
        Ok(())
    })
}

/// # Safety
/// As the module says; the flags' pointers may be null.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    c: *mut c_void,
    current: f64,
    step: f64,
    _no_set_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Status {
    let status = with(c, |s| s.step(current, step));
    // SAFETY: the importer's places for the flags, checked non-null.
    unsafe {
        for flag in [event_handling_needed, terminate_simulation, early_return] {
            if !flag.is_null() {
                *flag = false;
            }
        }
        if !last_successful_time.is_null() && !c.is_null() {
            *last_successful_time = (*c.cast::<Instance>()).slave.time();
        }
    }
    status
}

/// The typed accessors of kinds of variable this FMU has none of.
macro_rules! none_of {
    ($($name:ident: $t:ty),* $(,)?) => {$(
        /// # Safety
        /// As the module says.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: *mut c_void,
            _vr: *const u32,
            n: usize,
            _values: $t,
            _n_values: usize,
        ) -> Status {
            with(c, |_| {
                if n == 0 {
                    Ok(())
                } else {
                    Err(format!("{}: this FMU has only Float64 variables", stringify!($name)))
                }
            })
        }
    )*};
}

none_of!(
    fmi3GetFloat32: *mut f32, fmi3SetFloat32: *const f32,
    fmi3GetInt8: *mut i8, fmi3SetInt8: *const i8,
    fmi3GetUInt8: *mut u8, fmi3SetUInt8: *const u8,
    fmi3GetInt16: *mut i16, fmi3SetInt16: *const i16,
    fmi3GetUInt16: *mut u16, fmi3SetUInt16: *const u16,
    fmi3GetInt32: *mut i32, fmi3SetInt32: *const i32,
    fmi3GetUInt32: *mut u32, fmi3SetUInt32: *const u32,
    fmi3GetInt64: *mut i64, fmi3SetInt64: *const i64,
    fmi3GetUInt64: *mut u64, fmi3SetUInt64: *const u64,
    fmi3GetBoolean: *mut bool, fmi3SetBoolean: *const bool,
    fmi3GetString: *mut *const c_char, fmi3SetString: *const *const c_char,
);

/// What the FMU does not do: `fmi3Error` and a message (see the module on the signatures).
macro_rules! unsupported {
    ($($name:ident),* $(,)?) => {$(
        /// # Safety
        /// As the module says.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(c: *mut c_void) -> Status {
            with(c, |_| Err(format!("{} is not supported by this FMU", stringify!($name))))
        }
    )*};
}

unsupported!(
    fmi3EnterEventMode,
    fmi3GetBinary,
    fmi3SetBinary,
    fmi3GetClock,
    fmi3SetClock,
    fmi3GetNumberOfVariableDependencies,
    fmi3GetVariableDependencies,
    fmi3GetFMUState,
    fmi3SetFMUState,
    fmi3FreeFMUState,
    fmi3SerializedFMUStateSize,
    fmi3SerializeFMUState,
    fmi3DeserializeFMUState,
    fmi3GetDirectionalDerivative,
    fmi3GetAdjointDerivative,
    fmi3EnterConfigurationMode,
    fmi3ExitConfigurationMode,
    fmi3GetIntervalDecimal,
    fmi3GetIntervalFraction,
    fmi3GetShiftDecimal,
    fmi3GetShiftFraction,
    fmi3SetIntervalDecimal,
    fmi3SetIntervalFraction,
    fmi3SetShiftDecimal,
    fmi3SetShiftFraction,
    fmi3EvaluateDiscreteStates,
    fmi3UpdateDiscreteStates,
    fmi3EnterContinuousTimeMode,
    fmi3CompletedIntegratorStep,
    fmi3SetTime,
    fmi3SetContinuousStates,
    fmi3GetContinuousStateDerivatives,
    fmi3GetEventIndicators,
    fmi3GetContinuousStates,
    fmi3GetNominalsOfContinuousStates,
    fmi3GetNumberOfEventIndicators,
    fmi3GetNumberOfContinuousStates,
    fmi3EnterStepMode,
    fmi3GetOutputDerivatives,
    fmi3ActivateModelPartition,
);

/// Model exchange and scheduled execution are not offered: no instance.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateModelExchange() -> *mut c_void {
    std::ptr::null_mut()
}

/// As [`fmi3InstantiateModelExchange`].
#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateScheduledExecution() -> *mut c_void {
    std::ptr::null_mut()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_name_time_the_variables_and_the_rates() {
        let vehicle = fullcar::model::Vehicle::default();
        let variables = crate::variables(&vehicle);
        let n = variables.len();
        assert!(matches!(reference(0, n), Ok(Reference::Time)));
        assert!(matches!(reference(1, n), Ok(Reference::Variable(0))));
        assert!(matches!(reference(1003, n), Ok(Reference::Rate(3))));
        let count = n as u32;
        assert!(matches!(reference(count, n), Ok(Reference::Variable(i)) if i as u32 == count - 1));
        assert!(reference(count + 1, n).is_err());
        assert!(reference(1004, n).unwrap_err().contains("1004"));
        // The rates' targets: the first four variables are the road heights.
        for (w, var) in variables.iter().take(4).enumerate() {
            assert_eq!(var.kind, crate::Kind::Road(w));
        }
    }
}
