//! Calls the exported fmi2 functions of the crate directly, as a C importer would, with a logger
//! that records every message.
#![allow(dead_code)]

use fmi2::types::*;
pub use fmi2::types::{fmi2Component, fmi2Status};
use planetary_gearbox::c_api::*;
pub use planetary_gearbox::model_description::{vr, GUID};
use std::ffi::{c_void, CStr, CString};
use std::sync::Mutex;

/// One logger call: status, category, format, message.
#[derive(Debug, Clone)]
pub struct Entry {
    pub status: fmi2Status,
    pub category: String,
    pub format: String,
    pub message: String,
}

#[derive(Default)]
pub struct Log {
    pub entries: Mutex<Vec<Entry>>,
}

fn text(p: fmi2String) -> String {
    if p.is_null() {
        "<NULL>".into()
    } else {
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// The FMU calls its logger as `logger(env, name, status, category, "%s", message)`; stable Rust
/// cannot define a C-variadic function, so this one takes the single variadic argument as a
/// sixth fixed one: on the x86_64 and aarch64 Linux C ABIs both arrive in the same register.
unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    message: fmi2String,
) {
    let log = unsafe { &*(env as *const Log) };
    log.entries.lock().unwrap().push(Entry {
        status,
        category: text(category),
        format: text(format),
        message: text(message),
    });
}

pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        fmi2String,
    );
    let logger: fmi2CallbackLogger =
        unsafe { std::mem::transmute::<Fixed, fmi2CallbackLogger>(record) };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: log as *const Log as *mut c_void,
    }
}

/// An instance with its log; freed on drop.
pub struct Fmu {
    pub c: fmi2Component,
    pub log: Box<Log>,
}

pub const OK: fmi2Status = fmi2Status::fmi2OK;
pub const ERROR: fmi2Status = fmi2Status::fmi2Error;
pub const DISCARD: fmi2Status = fmi2Status::fmi2Discard;
/// The rig's sampling interval, 1/10240 s (the default communication step).
pub const H: f64 = 1.0 / 10240.0;

impl Fmu {
    /// Instantiates with no resource location (the built-in paper gearbox).
    pub fn new(name: &str) -> Fmu {
        Self::with_resources(name, None)
    }

    pub fn with_resources(name: &str, resources: Option<&str>) -> Fmu {
        let log = Box::<Log>::default();
        let cb = callbacks(&log);
        let name = CString::new(name).unwrap();
        let guid = CString::new(GUID).unwrap();
        let res = resources.map(|r| CString::new(r).unwrap());
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                res.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
                &cb,
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        assert!(
            !c.is_null(),
            "fmi2Instantiate failed: {:?}",
            log.entries.lock().unwrap()
        );
        Fmu { c, log }
    }

    pub fn setup(&self, stop: Option<f64>) -> fmi2Status {
        unsafe {
            fmi2SetupExperiment(
                self.c,
                FMI2_FALSE,
                0.0,
                0.0,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter(&self) -> fmi2Status {
        unsafe { fmi2EnterInitializationMode(self.c) }
    }

    pub fn exit(&self) -> fmi2Status {
        unsafe { fmi2ExitInitializationMode(self.c) }
    }

    /// Setup (no stop time), enter and exit initialization mode; asserts OK.
    pub fn init(&self) {
        assert_eq!(self.setup(None), OK, "{:?}", self.entries());
        assert_eq!(self.enter(), OK, "{:?}", self.entries());
        assert_eq!(self.exit(), OK, "{:?}", self.entries());
    }

    /// Setup (no stop time) and enter initialization mode, asserting OK; returns the status of
    /// fmi2ExitInitializationMode.
    pub fn init_status(&self) -> fmi2Status {
        assert_eq!(self.setup(None), OK, "{:?}", self.entries());
        assert_eq!(self.enter(), OK, "{:?}", self.entries());
        self.exit()
    }

    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, FMI2_TRUE) }
    }

    pub fn set_real(&self, r: u32, x: f64) -> fmi2Status {
        unsafe { fmi2SetReal(self.c, &r, 1, &x) }
    }

    pub fn set_integer(&self, r: u32, x: i32) -> fmi2Status {
        unsafe { fmi2SetInteger(self.c, &r, 1, &x) }
    }

    pub fn set_boolean(&self, r: u32, x: bool) -> fmi2Status {
        let x = x as fmi2Boolean;
        unsafe { fmi2SetBoolean(self.c, &r, 1, &x) }
    }

    pub fn set_string(&self, r: u32, x: &str) -> fmi2Status {
        let s = CString::new(x).unwrap();
        let p = s.as_ptr();
        unsafe { fmi2SetString(self.c, &r, 1, &p) }
    }

    pub fn get_reals(&self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![f64::NAN; vrs.len()];
        let status = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        assert_eq!(status, OK, "{:?}", self.entries());
        out
    }

    pub fn get_string(&self, r: u32) -> fmi2String {
        let mut p: fmi2String = std::ptr::null();
        assert_eq!(unsafe { fmi2GetString(self.c, &r, 1, &mut p) }, OK);
        p
    }

    pub fn entries(&self) -> Vec<Entry> {
        self.log.entries.lock().unwrap().clone()
    }

    pub fn clear_log(&self) {
        self.log.entries.lock().unwrap().clear();
    }

    /// The last message logged with this status, if any.
    pub fn last(&self, status: fmi2Status) -> Option<String> {
        self.entries()
            .into_iter()
            .rev()
            .find(|e| e.status == status)
            .map(|e| e.message)
    }

    /// Asserts that the last error message contains every fragment.
    pub fn assert_error_logged(&self, fragments: &[&str]) {
        let m = self
            .last(ERROR)
            .unwrap_or_else(|| panic!("no error logged: {:?}", self.entries()));
        for f in fragments {
            assert!(m.contains(f), "error message {m:?} does not contain {f:?}");
        }
        self.clear_log();
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// The outputs, in value-reference order.
pub const OUTPUTS: [u32; 8] = [
    vr::CARRIER1_ANGULAR_ACCELERATION,
    vr::CARRIER2_ANGULAR_ACCELERATION,
    vr::INPUT_SHAFT_SPEED,
    vr::OUTPUT_SHAFT_SPEED,
    vr::INPUT_SHAFT_TORQUE,
    vr::OUTPUT_SHAFT_TORQUE,
    vr::SUN1_PLANET1_MESH_STIFFNESS,
    vr::SUN1_PLANET1_MESH_FORCE,
];

/// Runs `n` steps of `h` from the instance's current time `t0`; returns the outputs after each.
pub fn run(fmu: &Fmu, t0: f64, n: usize, h: f64) -> Vec<Vec<f64>> {
    (0..n)
        .map(|k| {
            let t = t0 + k as f64 * h;
            assert_eq!(fmu.step(t, h), OK, "{:?}", fmu.entries());
            fmu.get_reals(&OUTPUTS)
        })
        .collect()
}

/// Bit patterns, so that "equal" means bit-identical (NaN and -0 included).
pub fn bits(rows: &[Vec<f64>]) -> Vec<Vec<u64>> {
    rows.iter()
        .map(|r| r.iter().map(|x| x.to_bits()).collect())
        .collect()
}

/// The instance's current state, serialized through fmi2GetFMUstate,
/// fmi2SerializedFMUstateSize and fmi2SerializeFMUstate (the state is freed again).
pub fn serialized_state(fmu: &Fmu) -> Vec<u8> {
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut state) }, OK);
    let mut size = 0usize;
    assert_eq!(
        unsafe { fmi2SerializedFMUstateSize(fmu.c, state, &mut size) },
        OK
    );
    let mut bytes = vec![0u8; size];
    assert_eq!(
        unsafe { fmi2SerializeFMUstate(fmu.c, state, bytes.as_mut_ptr().cast(), size) },
        OK
    );
    assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut state) }, OK);
    bytes
}
