//! Random sequences of FMI 2.0 calls through the exported C entry points of the crate, as an
//! importer would make them: odd instantiate arguments, random value references and values
//! (NaN, Inf, huge, negative), steps with wrong times and sizes, FMU states got, set, freed,
//! serialized and deserialized from truncated, flipped or re-checksummed bytes, reset,
//! terminate and free in any order.
//!
//! The pointers the harness passes are always valid (the standard makes the importer
//! responsible for them); everything else is fair game. A finding is a crash, an ASan report,
//! a leak, or a panic anywhere (libfuzzer-sys aborts on every panic, also on one the FMU's
//! panic boundary would have caught: a caught panic is still a bug behind a clean status).
//!
//! Oracles besides crashes: a state serialized, deserialized and serialized again gives the
//! same bytes; after a successful step the outputs are finite; a string from fmi2GetString is
//! readable.
#![no_main]

use fmi2::state_bytes;
use fmi2::types::*;
use gearbox_model::description::GearboxDescription;
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;
use planetary_gearbox::c_api::*;
use planetary_gearbox::model_description::GUID;
use std::ffi::{c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Every value reference of the model description (parameters, inputs, outputs).
const KNOWN_VRS: [u32; 17] = [1, 2, 3, 4, 5, 6, 10, 11, 12, 20, 21, 22, 23, 24, 25, 26, 27];
const OUTPUT_VRS: [u32; 8] = [20, 21, 22, 23, 24, 25, 26, 27];
const SLOTS: usize = 2;
const STATES: usize = 4;
/// Simulated time one input may spend: the model costs real time per simulated second.
const SIM_BUDGET_S: f64 = 0.02;
/// Largest communication step the harness sends (a bigger one is clamped to it).
const MAX_STEP_S: f64 = 1e-3;

/// Files the fuzzer points gearbox_file and resourceLocation at, written once per process into
/// a directory whose name has a space (the FMU itself must write nothing).
struct Files {
    resources: PathBuf,
    good_toml: PathBuf,
    damping_0: PathBuf,
    damping_1: PathBuf,
    not_toml: PathBuf,
    wrong_field: PathBuf,
}

fn files() -> &'static Files {
    static FILES: OnceLock<Files> = OnceLock::new();
    FILES.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("pg fuzz {}", std::process::id()));
        let resources = dir.join("resources");
        std::fs::create_dir_all(&resources).expect("temp dir");
        let paper = GearboxDescription::paper().to_toml_string();
        let write = |name: &str, text: &str| {
            let p = dir.join(name);
            std::fs::write(&p, text).expect("temp file");
            p
        };
        std::fs::write(resources.join("gearbox.toml"), &paper).expect("resources");
        let damping = |z: &str| {
            paper
                .replace("mesh_ratio = 0.05", &format!("mesh_ratio = {z}"))
                .replace("bearing_ratio = 0.05", &format!("bearing_ratio = {z}"))
        };
        Files {
            good_toml: write("good.toml", &paper),
            damping_0: write("damping 0.toml", &damping("0.0")),
            damping_1: write("damping%201.toml", &damping("1.0")),
            not_toml: write("not.toml", "this is [not toml = = \u{0}"),
            wrong_field: write(
                "wrong.toml",
                &paper.replace("sun_teeth = 20", "sun_teeth = \"20\""),
            ),
            resources,
        }
    })
}

fn file_uri(p: &Path) -> String {
    let mut s = String::from("file://");
    for b in p.to_string_lossy().bytes() {
        match b {
            b'a'..=b'z' | b'A'..=b'Z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' => {
                s.push(b as char)
            }
            _ => s.push_str(&format!("%{b:02X}")),
        }
    }
    s
}

/// The logger the FMU calls as `logger(env, name, status, category, "%s", message)`. Stable
/// Rust cannot define a C-variadic function; on the x86_64 and aarch64 Linux C ABIs the one
/// variadic argument arrives where a sixth fixed one would. Every string is read in full, so
/// ASan sees a dangling or unterminated one.
unsafe extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    name: fmi2String,
    _status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    message: fmi2String,
) {
    let count = unsafe { &mut *(env as *mut usize) };
    for p in [name, category, format, message] {
        assert!(!p.is_null(), "the FMU passed a NULL string to the logger");
        *count += unsafe { CStr::from_ptr(p) }.to_bytes().len();
    }
    assert_eq!(unsafe { CStr::from_ptr(format) }.to_bytes(), b"%s");
}

fn callbacks(env: *mut usize, with_logger: bool) -> fmi2CallbackFunctions {
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        fmi2String,
    );
    // SAFETY: see `logger`: same registers for the fixed and the one variadic argument.
    let l: fmi2CallbackLogger = unsafe { std::mem::transmute::<Fixed, fmi2CallbackLogger>(logger) };
    fmi2CallbackFunctions {
        logger: with_logger.then_some(l),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: env.cast::<c_void>(),
    }
}

#[derive(Arbitrary, Debug)]
enum Text {
    Null,
    Empty,
    Good,
    Raw(String),
}

#[derive(Arbitrary, Debug)]
enum Guid {
    Null,
    Empty,
    Good,
    Braceless,
    Raw(String),
}

#[derive(Arbitrary, Debug)]
enum Resources {
    Null,
    Empty,
    /// file:// URI of a real resources folder, the space %-encoded.
    Encoded,
    /// The same folder as a plain absolute path.
    Plain,
    /// The same URI but with a raw space and file://localhost/.
    Localhost,
    Missing,
    BadEscape,
    Http,
    RemoteHost,
    Relative,
    Raw(String),
}

#[derive(Arbitrary, Debug, Clone, Copy)]
enum Real {
    Zero,
    Nan,
    Inf,
    NegInf,
    Max,
    Min,
    Tiny,
    NegZero,
    /// m * 10^(e mod 9 - 4): ordinary values of every size and sign.
    Scaled(i16, u8),
    Raw(f64),
}

impl Real {
    fn get(self) -> f64 {
        match self {
            Real::Zero => 0.0,
            Real::Nan => f64::NAN,
            Real::Inf => f64::INFINITY,
            Real::NegInf => f64::NEG_INFINITY,
            Real::Max => f64::MAX,
            Real::Min => f64::MIN,
            Real::Tiny => f64::MIN_POSITIVE / 4.0,
            Real::NegZero => -0.0,
            Real::Scaled(m, e) => f64::from(m) * 10f64.powi(i32::from(e % 9) - 4),
            Real::Raw(x) => x,
        }
    }
}

#[derive(Arbitrary, Debug, Clone, Copy)]
enum Vr {
    Known(u8),
    Raw(u32),
}

impl Vr {
    fn get(self) -> u32 {
        match self {
            Vr::Known(i) => KNOWN_VRS[usize::from(i) % KNOWN_VRS.len()],
            Vr::Raw(r) => r,
        }
    }
}

#[derive(Arbitrary, Debug)]
enum Str {
    Empty,
    Missing,
    Directory,
    GoodToml,
    GoodUri,
    Damping0,
    Damping1Uri,
    NotToml,
    WrongField,
    BadUri,
    Raw(String),
}

/// Paths that are not plain files (devices, /proc, FIFOs) are kept away from gearbox_file:
/// /dev/zero is a known hang (docs/robustness.md, finding F1) and would stall the fuzzer.
fn harmless(s: String) -> String {
    let Ok(path) = fmi2::uri::path_or_uri(&s) else {
        return s;
    };
    let path = if path.is_absolute() {
        path
    } else {
        std::env::current_dir().unwrap_or_default().join(path)
    };
    let real = std::fs::canonicalize(&path).unwrap_or(path);
    let special = ["/dev", "/proc", "/sys", "/run"]
        .iter()
        .any(|p| real.starts_with(p));
    let odd_type = std::fs::metadata(&real).is_ok_and(|m| !(m.is_file() || m.is_dir()));
    if special || odd_type {
        String::new()
    } else {
        s
    }
}

impl Str {
    fn get(self) -> String {
        let f = files();
        let p = |p: &Path| p.to_string_lossy().into_owned();
        match self {
            Str::Empty => String::new(),
            Str::Missing => "/nonexistent/gearbox.toml".into(),
            Str::Directory => p(&f.resources),
            Str::GoodToml => p(&f.good_toml),
            Str::GoodUri => file_uri(&f.good_toml),
            Str::Damping0 => p(&f.damping_0),
            Str::Damping1Uri => file_uri(&f.damping_1),
            Str::NotToml => p(&f.not_toml),
            Str::WrongField => p(&f.wrong_field),
            Str::BadUri => "file:///tmp/%zz".into(),
            Str::Raw(s) => harmless(s),
        }
    }
}

#[derive(Arbitrary, Debug)]
enum Time {
    Current,
    Offset(Real),
    Raw(Real),
}

#[derive(Arbitrary, Debug)]
enum Step {
    Rig,
    Micro(u16),
    Small(u16),
    Raw(Real),
}

#[derive(Arbitrary, Debug)]
enum Corrupt {
    None,
    Empty,
    Truncate(u16),
    Flip(u16, u8),
    Extend(Vec<u8>),
    Raw(Vec<u8>),
    /// Flip a payload byte and recompute the checksum: reaches the bincode decoder and the
    /// consistency checks of fmi2SetFMUstate behind the envelope.
    PayloadFlip(u16, u8),
    PayloadTruncate(u16),
    PayloadRaw(Vec<u8>),
}

#[derive(Arbitrary, Debug)]
enum Op {
    Instantiate {
        slot: u8,
        name: Text,
        fmu_type: i8,
        guid: Guid,
        resources: Resources,
        logging_on: bool,
        no_callbacks: bool,
        no_logger: bool,
    },
    Free(u8),
    DebugLogging {
        slot: u8,
        on: bool,
        categories: Vec<u8>,
        unknown: Option<String>,
    },
    Setup {
        slot: u8,
        tolerance: Option<Real>,
        start: Real,
        stop: Option<Real>,
    },
    Enter(u8),
    Exit(u8),
    Terminate(u8),
    Reset(u8),
    SetReal(u8, Vec<(Vr, Real)>),
    GetReal(u8, Vec<Vr>),
    SetInteger(u8, Vec<(Vr, i32)>),
    GetInteger(u8, Vec<Vr>),
    SetBoolean(u8, Vec<(Vr, i32)>),
    GetBoolean(u8, Vec<Vr>),
    SetString(u8, Vec<(Vr, Str)>),
    GetString(u8, Vec<Vr>),
    DoStep {
        slot: u8,
        time: Time,
        step: Step,
    },
    CancelStep(u8),
    Status {
        slot: u8,
        which: u8,
        kind: i32,
    },
    Unsupported(u8, u8),
    GetState {
        slot: u8,
        state: u8,
    },
    SetState {
        slot: u8,
        state: u8,
    },
    FreeState {
        slot: u8,
        state: u8,
    },
    Serialize {
        slot: u8,
        state: u8,
        short_by: u8,
    },
    Deserialize {
        slot: u8,
        bytes: u8,
        corrupt: Corrupt,
        into: u8,
    },
}

struct Harness {
    instances: [fmi2Component; SLOTS],
    states: [fmi2FMUstate; STATES],
    buffers: [Vec<u8>; STATES],
    /// Bytes the logger received (its environment pointer).
    log_bytes: Box<usize>,
    simulated: f64,
}

fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "")).expect("NULs removed")
}

impl Harness {
    fn new() -> Harness {
        Harness {
            instances: [std::ptr::null_mut(); SLOTS],
            states: [std::ptr::null_mut(); STATES],
            buffers: Default::default(),
            log_bytes: Box::new(0),
            simulated: 0.0,
        }
    }

    /// An instance of the slot, or NULL (which every function must refuse cleanly).
    fn c(&self, slot: u8) -> fmi2Component {
        self.instances[usize::from(slot) % SLOTS]
    }

    fn env(&mut self) -> *mut usize {
        &mut *self.log_bytes
    }

    fn instantiate_with(&mut self, op: Op) {
        let Op::Instantiate {
            slot,
            name,
            fmu_type,
            guid,
            resources,
            logging_on,
            no_callbacks,
            no_logger,
        } = op
        else {
            return;
        };
        let i = usize::from(slot) % SLOTS;
        if !self.instances[i].is_null() {
            return;
        }
        let name = match name {
            Text::Null => None,
            Text::Empty => Some(c_string("")),
            Text::Good => Some(c_string("fuzzed instance")),
            Text::Raw(s) => Some(c_string(&s)),
        };
        let guid = match guid {
            Guid::Null => None,
            Guid::Empty => Some(c_string("")),
            Guid::Good => Some(c_string(GUID)),
            Guid::Braceless => Some(c_string(GUID.trim_matches(|c| c == '{' || c == '}'))),
            Guid::Raw(s) => Some(c_string(&s)),
        };
        let res_dir = files().resources.clone();
        let location = match resources {
            Resources::Null => None,
            Resources::Empty => Some(String::new()),
            Resources::Encoded => Some(file_uri(&res_dir)),
            Resources::Plain => Some(res_dir.to_string_lossy().into_owned()),
            Resources::Localhost => Some(format!("file://localhost{}", res_dir.display())),
            Resources::Missing => Some("file:///nonexistent/resources".into()),
            Resources::BadEscape => Some("file:///tmp/%4".into()),
            Resources::Http => Some("http://example.com/resources".into()),
            Resources::RemoteHost => Some("file://server/share/resources".into()),
            Resources::Relative => Some("resources".into()),
            Resources::Raw(s) => Some(s),
        }
        .map(|s| c_string(&s));
        let fmu_type = if fmu_type % 4 == 0 {
            FMI2_CO_SIMULATION
        } else {
            fmi2Type::from(fmu_type)
        };
        let cb = callbacks(self.env(), !no_logger);
        let ptr = |s: &Option<CString>| s.as_ref().map_or(std::ptr::null(), |s| s.as_ptr());
        let c = unsafe {
            fmi2Instantiate(
                ptr(&name),
                fmu_type,
                ptr(&guid),
                ptr(&location),
                if no_callbacks { std::ptr::null() } else { &cb },
                FMI2_FALSE,
                fmi2Boolean::from(logging_on),
            )
        };
        self.instances[i] = c;
    }

    fn time_of(&self, c: fmi2Component) -> f64 {
        let mut t = 0.0;
        unsafe { fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) };
        t
    }

    fn check_outputs_finite(&self, c: fmi2Component) {
        let mut out = [0.0; OUTPUT_VRS.len()];
        let s = unsafe { fmi2GetReal(c, OUTPUT_VRS.as_ptr(), OUTPUT_VRS.len(), out.as_mut_ptr()) };
        assert_eq!(
            s,
            fmi2Status::fmi2OK,
            "fmi2GetReal of the outputs after an OK step"
        );
        assert!(
            out.iter().all(|x| x.is_finite()),
            "non-finite output after an OK step: {out:?}"
        );
    }

    fn run(&mut self, op: Op) {
        match op {
            op @ Op::Instantiate { .. } => self.instantiate_with(op),
            Op::Free(slot) => {
                let i = usize::from(slot) % SLOTS;
                unsafe { fmi2FreeInstance(self.instances[i]) };
                self.instances[i] = std::ptr::null_mut();
            }
            Op::DebugLogging {
                slot,
                on,
                categories,
                unknown,
            } => {
                const NAMES: [&CStr; 6] = [
                    c"logEvents",
                    c"logStatusWarning",
                    c"logStatusDiscard",
                    c"logStatusError",
                    c"logStatusFatal",
                    c"logAll",
                ];
                let unknown = unknown.map(|u| c_string(&u));
                let mut ptrs: Vec<fmi2String> = categories
                    .iter()
                    .take(8)
                    .map(|k| NAMES[usize::from(*k) % NAMES.len()].as_ptr())
                    .collect();
                if let Some(u) = &unknown {
                    ptrs.push(u.as_ptr());
                }
                unsafe {
                    fmi2SetDebugLogging(
                        self.c(slot),
                        fmi2Boolean::from(on),
                        ptrs.len(),
                        ptrs.as_ptr(),
                    )
                };
            }
            Op::Setup {
                slot,
                tolerance,
                start,
                stop,
            } => unsafe {
                fmi2SetupExperiment(
                    self.c(slot),
                    fmi2Boolean::from(tolerance.is_some()),
                    tolerance.map_or(0.0, Real::get),
                    start.get(),
                    fmi2Boolean::from(stop.is_some()),
                    stop.map_or(0.0, Real::get),
                );
            },
            Op::Enter(slot) => {
                unsafe { fmi2EnterInitializationMode(self.c(slot)) };
            }
            Op::Exit(slot) => {
                unsafe { fmi2ExitInitializationMode(self.c(slot)) };
            }
            Op::Terminate(slot) => {
                unsafe { fmi2Terminate(self.c(slot)) };
            }
            Op::Reset(slot) => {
                unsafe { fmi2Reset(self.c(slot)) };
            }
            Op::SetReal(slot, items) => {
                let (vrs, xs): (Vec<u32>, Vec<f64>) = items
                    .iter()
                    .take(20)
                    .map(|(r, x)| (r.get(), x.get()))
                    .unzip();
                let c = self.c(slot);
                let s = unsafe { fmi2SetReal(c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) };
                if s == fmi2Status::fmi2OK && !vrs.is_empty() {
                    // What was accepted reads back unchanged (inputs and parameters).
                    let mut back = vec![f64::NAN; vrs.len()];
                    let g = unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), back.as_mut_ptr()) };
                    if g == fmi2Status::fmi2OK {
                        // The last write of a repeated vr wins.
                        for (k, r) in vrs.iter().enumerate() {
                            let last = vrs.iter().rposition(|q| q == r).expect("present");
                            assert!(
                                back[k].to_bits() == xs[last].to_bits(),
                                "vr {r}: set {} read back {}",
                                xs[last],
                                back[k]
                            );
                        }
                    }
                }
            }
            Op::GetReal(slot, vrs) => {
                let vrs: Vec<u32> = vrs.iter().take(20).map(|r| r.get()).collect();
                let mut out = vec![0.0; vrs.len()];
                unsafe { fmi2GetReal(self.c(slot), vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
            }
            Op::SetInteger(slot, items) => {
                let (vrs, xs): (Vec<u32>, Vec<i32>) =
                    items.iter().take(20).map(|(r, x)| (r.get(), *x)).unzip();
                unsafe { fmi2SetInteger(self.c(slot), vrs.as_ptr(), vrs.len(), xs.as_ptr()) };
            }
            Op::GetInteger(slot, vrs) => {
                let vrs: Vec<u32> = vrs.iter().take(20).map(|r| r.get()).collect();
                let mut out = vec![0; vrs.len()];
                unsafe { fmi2GetInteger(self.c(slot), vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
            }
            Op::SetBoolean(slot, items) => {
                let (vrs, xs): (Vec<u32>, Vec<i32>) =
                    items.iter().take(20).map(|(r, x)| (r.get(), *x)).unzip();
                unsafe { fmi2SetBoolean(self.c(slot), vrs.as_ptr(), vrs.len(), xs.as_ptr()) };
            }
            Op::GetBoolean(slot, vrs) => {
                let vrs: Vec<u32> = vrs.iter().take(20).map(|r| r.get()).collect();
                let mut out = vec![0; vrs.len()];
                unsafe { fmi2GetBoolean(self.c(slot), vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
            }
            Op::SetString(slot, items) => {
                let (vrs, texts): (Vec<u32>, Vec<CString>) = items
                    .into_iter()
                    .take(8)
                    .map(|(r, s)| (r.get(), c_string(&s.get())))
                    .unzip();
                let ptrs: Vec<fmi2String> = texts.iter().map(|t| t.as_ptr()).collect();
                unsafe { fmi2SetString(self.c(slot), vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) };
            }
            Op::GetString(slot, vrs) => {
                let vrs: Vec<u32> = vrs.iter().take(20).map(|r| r.get()).collect();
                let mut out: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
                let s = unsafe {
                    fmi2GetString(self.c(slot), vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
                };
                if s == fmi2Status::fmi2OK {
                    for p in out {
                        assert!(!p.is_null(), "fmi2GetString returned OK with a NULL string");
                        std::hint::black_box(unsafe { CStr::from_ptr(p) }.to_bytes().len());
                    }
                }
            }
            Op::DoStep { slot, time, step } => {
                let c = self.c(slot);
                let now = if c.is_null() { 0.0 } else { self.time_of(c) };
                let t = match time {
                    Time::Current => now,
                    Time::Offset(d) => now + d.get(),
                    Time::Raw(x) => x.get(),
                };
                let mut h = match step {
                    Step::Rig => 1.0 / 10240.0,
                    Step::Micro(k) => f64::from(k % 1000 + 1) * 1e-9,
                    Step::Small(k) => f64::from(k % 1000 + 1) * 1e-6,
                    Step::Raw(x) => x.get(),
                };
                if h.is_finite() && h > MAX_STEP_S {
                    h = MAX_STEP_S;
                }
                if h.is_finite() && h > 0.0 {
                    if self.simulated + h > SIM_BUDGET_S {
                        return;
                    }
                    self.simulated += h;
                }
                let s = unsafe { fmi2DoStep(c, t, h, FMI2_TRUE) };
                if s == fmi2Status::fmi2OK {
                    self.check_outputs_finite(c);
                }
            }
            Op::CancelStep(slot) => {
                unsafe { fmi2CancelStep(self.c(slot)) };
            }
            Op::Status { slot, which, kind } => {
                let c = self.c(slot);
                let kind = if kind.unsigned_abs() < 8 {
                    kind
                } else {
                    kind % 5
                };
                unsafe {
                    match which % 5 {
                        0 => {
                            let mut v = fmi2Status::fmi2OK;
                            fmi2GetStatus(c, kind, &mut v);
                        }
                        1 => {
                            let mut v = 0.0;
                            fmi2GetRealStatus(c, kind, &mut v);
                        }
                        2 => {
                            let mut v = 0;
                            fmi2GetIntegerStatus(c, kind, &mut v);
                        }
                        3 => {
                            let mut v = 0;
                            fmi2GetBooleanStatus(c, kind, &mut v);
                        }
                        _ => {
                            let mut v: fmi2String = std::ptr::null();
                            if fmi2GetStringStatus(c, kind, &mut v) == fmi2Status::fmi2OK
                                && !v.is_null()
                            {
                                std::hint::black_box(CStr::from_ptr(v).to_bytes().len());
                            }
                        }
                    }
                };
            }
            Op::Unsupported(slot, which) => {
                let c = self.c(slot);
                let vr = [10u32];
                let order = [1];
                let mut x = [0.0];
                unsafe {
                    match which % 3 {
                        0 => fmi2GetDirectionalDerivative(
                            c,
                            vr.as_ptr(),
                            1,
                            vr.as_ptr(),
                            1,
                            x.as_ptr(),
                            x.as_mut_ptr(),
                        ),
                        1 => fmi2SetRealInputDerivatives(
                            c,
                            vr.as_ptr(),
                            1,
                            order.as_ptr(),
                            x.as_ptr(),
                        ),
                        _ => fmi2GetRealOutputDerivatives(
                            c,
                            vr.as_ptr(),
                            1,
                            order.as_ptr(),
                            x.as_mut_ptr(),
                        ),
                    }
                };
            }
            Op::GetState { slot, state } => {
                let k = usize::from(state) % STATES;
                // A NULL slot gets a new state; a live one is overwritten in place.
                unsafe { fmi2GetFMUstate(self.c(slot), &mut self.states[k]) };
            }
            Op::SetState { slot, state } => {
                let k = usize::from(state) % STATES;
                unsafe { fmi2SetFMUstate(self.c(slot), self.states[k]) };
            }
            Op::FreeState { slot, state } => {
                let k = usize::from(state) % STATES;
                unsafe { fmi2FreeFMUstate(self.c(slot), &mut self.states[k]) };
            }
            Op::Serialize {
                slot,
                state,
                short_by,
            } => self.serialize(slot, state, short_by),
            Op::Deserialize {
                slot,
                bytes,
                corrupt,
                into,
            } => {
                let source = &self.buffers[usize::from(bytes) % STATES];
                let data = corrupted(source, corrupt);
                let k = usize::from(into) % STATES;
                unsafe {
                    fmi2DeSerializeFMUstate(
                        self.c(slot),
                        data.as_ptr().cast(),
                        data.len(),
                        &mut self.states[k],
                    )
                };
            }
        }
    }

    fn serialize(&mut self, slot: u8, state: u8, short_by: u8) {
        let c = self.c(slot);
        let k = usize::from(state) % STATES;
        let st = self.states[k];
        let mut size = 0usize;
        if unsafe { fmi2SerializedFMUstateSize(c, st, &mut size) } != fmi2Status::fmi2OK {
            return;
        }
        let len = size.saturating_sub(usize::from(short_by % 4));
        let mut buf = vec![0u8; len];
        let s = unsafe { fmi2SerializeFMUstate(c, st, buf.as_mut_ptr().cast(), buf.len()) };
        if len < size {
            assert_ne!(
                s,
                fmi2Status::fmi2OK,
                "a buffer {} bytes short was accepted",
                size - len
            );
            return;
        }
        assert_eq!(
            s,
            fmi2Status::fmi2OK,
            "fmi2SerializeFMUstate after a good size"
        );
        // Oracle: deserialize and serialize again gives the same bytes.
        let mut copy: fmi2FMUstate = std::ptr::null_mut();
        let d = unsafe { fmi2DeSerializeFMUstate(c, buf.as_ptr().cast(), buf.len(), &mut copy) };
        assert_eq!(
            d,
            fmi2Status::fmi2OK,
            "the FMU's own bytes do not deserialize"
        );
        let mut size2 = 0usize;
        assert_eq!(
            unsafe { fmi2SerializedFMUstateSize(c, copy, &mut size2) },
            fmi2Status::fmi2OK
        );
        let mut buf2 = vec![0u8; size2];
        assert_eq!(
            unsafe { fmi2SerializeFMUstate(c, copy, buf2.as_mut_ptr().cast(), size2) },
            fmi2Status::fmi2OK
        );
        assert!(
            buf == buf2,
            "serialize(deserialize(bytes)) differs from bytes"
        );
        assert_eq!(
            unsafe { fmi2FreeFMUstate(c, &mut copy) },
            fmi2Status::fmi2OK
        );
        self.buffers[usize::from(state) % STATES] = buf;
    }

    /// Frees what the sequence left: states (through a live instance or a fresh one), then the
    /// instances, so LeakSanitizer sees only what the FMU itself leaked.
    fn finish(&mut self) {
        if self.states.iter().any(|s| !s.is_null()) {
            let mut c = self.instances.iter().copied().find(|c| !c.is_null());
            let mut own = std::ptr::null_mut();
            if c.is_none() {
                let cb = callbacks(self.env(), true);
                let guid = c_string(GUID);
                own = unsafe {
                    fmi2Instantiate(
                        c"cleanup".as_ptr(),
                        FMI2_CO_SIMULATION,
                        guid.as_ptr(),
                        std::ptr::null(),
                        &cb,
                        0,
                        0,
                    )
                };
                assert!(!own.is_null(), "a good fmi2Instantiate failed");
                c = Some(own);
            }
            let c = c.expect("an instance");
            for s in &mut self.states {
                if !s.is_null() {
                    assert_eq!(unsafe { fmi2FreeFMUstate(c, s) }, fmi2Status::fmi2OK);
                    assert!(s.is_null(), "fmi2FreeFMUstate left the pointer");
                }
            }
            if !own.is_null() {
                unsafe { fmi2FreeInstance(own) };
            }
        }
        for c in &mut self.instances {
            unsafe { fmi2FreeInstance(*c) };
            *c = std::ptr::null_mut();
        }
    }
}

fn corrupted(source: &[u8], corrupt: Corrupt) -> Vec<u8> {
    let rewrap = |f: &dyn Fn(&mut Vec<u8>)| -> Vec<u8> {
        match state_bytes::unwrap(GUID, source) {
            Ok(payload) => {
                let mut p = payload.to_vec();
                f(&mut p);
                state_bytes::wrap(GUID, &p)
            }
            Err(_) => source.to_vec(),
        }
    };
    match corrupt {
        Corrupt::None => source.to_vec(),
        Corrupt::Empty => Vec::new(),
        Corrupt::Truncate(n) => source[..usize::from(n).min(source.len())].to_vec(),
        Corrupt::Flip(at, bits) => {
            let mut v = source.to_vec();
            if !v.is_empty() {
                let i = usize::from(at) % v.len();
                v[i] ^= bits.max(1);
            }
            v
        }
        Corrupt::Extend(tail) => [source, &tail].concat(),
        Corrupt::Raw(bytes) => bytes,
        Corrupt::PayloadFlip(at, bits) => rewrap(&|p| {
            if !p.is_empty() {
                let i = usize::from(at) % p.len();
                p[i] ^= bits.max(1);
            }
        }),
        Corrupt::PayloadTruncate(n) => rewrap(&|p| p.truncate(usize::from(n))),
        Corrupt::PayloadRaw(bytes) => state_bytes::wrap(GUID, &bytes),
    }
}

/// Where a sequence starts: a bare process, or slot 0 already instantiated, initialized, or
/// initialized with a crack (so that short inputs reach stepping and FMU states).
#[derive(Arbitrary, Debug)]
enum Prelude {
    Nothing,
    Instantiated,
    Initialized,
    Cracked,
}

impl Harness {
    fn prelude(&mut self, p: Prelude) {
        if matches!(p, Prelude::Nothing) {
            return;
        }
        let cb = callbacks(self.env(), true);
        let guid = c_string(GUID);
        let c = unsafe {
            fmi2Instantiate(
                c"prelude".as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &cb,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "a good fmi2Instantiate failed");
        self.instances[0] = c;
        if matches!(p, Prelude::Instantiated) {
            return;
        }
        unsafe {
            assert_eq!(
                fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
                fmi2Status::fmi2OK
            );
            assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::fmi2OK);
            if matches!(p, Prelude::Cracked) {
                let vrs = [1u32, 2];
                let xs = [0.4, 0.005];
                assert_eq!(
                    fmi2SetReal(c, vrs.as_ptr(), 2, xs.as_ptr()),
                    fmi2Status::fmi2OK
                );
            }
            assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::fmi2OK);
        }
    }
}

fuzz_target!(|input: (Prelude, Vec<Op>)| {
    let (prelude, ops) = input;
    let mut h = Harness::new();
    h.prelude(prelude);
    for op in ops.into_iter().take(64) {
        h.run(op);
    }
    h.finish();
});
