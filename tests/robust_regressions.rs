//! Minimal reproducers of what the robustness work (fuzz/, docs/robustness.md) found in the FMI
//! layer, through the exported C functions.
//!
//! Each test asserts the correct behaviour; the bugs they found are fixed (docs/robustness.md).
#![allow(clippy::undocumented_unsafe_blocks)]

mod fmi_common;

use fmi2::state_bytes;
use fmi2::types::{fmi2FMUstate, FMI2_FALSE, FMI2_LAST_SUCCESSFUL_TIME};
use fmi_common::*;
use planetary_gearbox::c_api::*;

/// Deserializes and sets the state; returns the two statuses.
fn restore(fmu: &Fmu, bytes: &[u8]) -> (fmi2Status, fmi2Status) {
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    let d =
        unsafe { fmi2DeSerializeFMUstate(fmu.c, bytes.as_ptr().cast(), bytes.len(), &mut state) };
    let s = if d == OK {
        let s = unsafe { fmi2SetFMUstate(fmu.c, state) };
        assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut state) }, OK);
        s
    } else {
        d
    };
    (d, s)
}

/// F2 (docs/robustness.md). The state envelope's checksum (FNV-1a) guards against accidents,
/// not against a state edited on purpose, and nothing behind it checks that the decoded
/// snapshot is consistent: a state taken before initialization (no model) with its mode byte
/// changed to StepComplete deserializes and is set with fmi2OK; the next fmi2DoStep then
/// panics on `self.model.as_mut().expect("built in step mode")` (crates/fmi2/src/instance.rs), which
/// the panic boundary turns into fmi2Error "internal error (caught panic)".
/// Fixed: `Instance::restore` checks the snapshot (a model state in the step modes, every
/// value's kind against the variable table, the model state's dimensions) and refuses it with a
/// message, leaving the instance as it was.
#[test]
fn edited_state_with_step_mode_but_no_model_is_refused_not_panicking() {
    let a = Fmu::new("before init");
    let bytes = serialized_state(&a);
    let payload = state_bytes::unwrap(GUID, &bytes).expect("our own bytes");
    // Snapshot's first field is the mode, a u32 variant index in bincode: 0 Instantiated,
    // 2 StepComplete (crates/fmi2/src/mode.rs order).
    assert_eq!(&payload[..4], &0u32.to_le_bytes(), "layout assumption");
    let mut edited = payload.to_vec();
    edited[..4].copy_from_slice(&2u32.to_le_bytes());
    let forged = state_bytes::wrap(GUID, &edited);

    let b = Fmu::new("victim");
    b.init();
    let (d, s) = restore(&b, &forged);
    assert_eq!(s, ERROR, "the forged state must be refused when set");
    b.assert_error_logged(&["no model state"]);
    // The instance is still usable where it was.
    let stepped = b.step(0.0, H);
    let panicked = b
        .entries()
        .iter()
        .any(|e| e.message.contains("caught panic"));
    assert!(
        d == ERROR || s == ERROR || (stepped == OK && !panicked),
        "a state whose mode says stepping but has no model must be refused \
         (deserialize {d:?}, set {s:?}, step {stepped:?}, log {:?})",
        b.entries()
    );
}

/// The same edit made by accident (a flipped bit anywhere, checksum not recomputed) is caught
/// by the envelope: this part works.
#[test]
fn the_same_edit_without_a_new_checksum_is_refused() {
    let a = Fmu::new("before init");
    let mut bytes = serialized_state(&a);
    let payload_start = bytes.len() - 8 - state_bytes::unwrap(GUID, &bytes).unwrap().len();
    bytes[payload_start] = 2;
    let b = Fmu::new("victim");
    b.init();
    assert_eq!(restore(&b, &bytes).0, ERROR);
    b.assert_error_logged(&["checksum"]);
}

// ---- Issue 14: the adversarial findings (docs/robustness.md, "Issue 14") ----------------------

use gearbox_model::description::{GearboxDescription, MAX_NESTING};
use std::path::PathBuf;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pg-robust-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `text` to `dir/name` and returns the path as a string.
fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_owned()
}

/// Runs `body` on a thread of its own and fails the test if it has not returned within `limit`
/// (a hang fails instead of stalling the test run).
fn within<T: Send + 'static>(limit: Duration, body: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(body());
    });
    rx.recv_timeout(limit)
        .unwrap_or_else(|_| panic!("did not return within {limit:?}"))
}

/// Calls `fmi2GetReal` for one variable; returns the status.
fn get_real_status(fmu: &Fmu, r: u32) -> fmi2Status {
    let mut x = f64::NAN;
    unsafe { fmi2GetReal(fmu.c, &r, 1, &mut x) }
}

/// Takes the instance's FMU state as a live state pointer (the caller frees it).
fn take_state(fmu: &Fmu) -> fmi2FMUstate {
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut state) }, OK);
    state
}

fn set_state(fmu: &Fmu, state: fmi2FMUstate) -> fmi2Status {
    unsafe { fmi2SetFMUstate(fmu.c, state) }
}

fn free_state(fmu: &Fmu, mut state: fmi2FMUstate) {
    assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut state) }, OK);
}

/// Finding 1: inline tables nested 30 deep overflowed a 128 kB thread stack in the TOML parser
/// (SIGSEGV, which would abort this whole test binary). Fixed by a depth scan before parsing
/// (`description::validate::nesting`, at most `MAX_NESTING` = 8): the deep file is refused with
/// a message, and a file nested exactly `MAX_NESTING` deep still parses on the same stack; deep
/// dotted keys and table headers (no brackets to count) do not recurse and pass too.
#[test]
fn nested_gearbox_file_is_refused_on_a_128_kb_thread_stack() {
    let dir = scratch("nesting");
    let nested = |depth: usize| {
        format!(
            "name = \"x\"\nkey = {}1{}\n",
            "{ a = ".repeat(depth),
            " }".repeat(depth)
        )
    };
    let deep = write(&dir, "deep.toml", &nested(30));
    let deeper = write(&dir, "deeper.toml", &nested(50));
    let at_limit = write(&dir, "limit.toml", &nested(MAX_NESTING));
    let dotted = write(
        &dir,
        "dotted.toml",
        &format!(
            "{} = 1\n[{}]\n",
            vec!["a"; 200].join("."),
            vec!["b"; 200].join(".")
        ),
    );
    let exit_with = |file: String| {
        let fmu = Fmu::new("small stack");
        assert_eq!(fmu.set_string(vr::GEARBOX_FILE, &file), OK);
        assert_eq!(fmu.setup(None), OK);
        assert_eq!(fmu.enter(), OK);
        let status = fmu.exit();
        (status, fmu.last(ERROR).unwrap_or_default())
    };
    let on_stack = |kb: usize, file: String| {
        std::thread::Builder::new()
            .stack_size(kb * 1024)
            .spawn(move || exit_with(file))
            .unwrap()
            .join()
            .expect("the thread ran to its end")
    };
    for (kb, file) in [(128, deep), (256, deeper)] {
        let (status, message) = on_stack(kb, file);
        assert_eq!(status, ERROR);
        assert!(message.contains("nest more than 8 deep"), "{message}");
    }
    // Parsed (and then refused for the unknown key), not overflowing.
    let (status, message) = on_stack(128, at_limit);
    assert_eq!(status, ERROR);
    assert!(message.contains("unknown field"), "{message}");
    // Refused by the parser's own limit for dotted keys, not overflowing.
    let (status, message) = on_stack(128, dotted);
    assert_eq!(status, ERROR);
    assert!(message.contains("recursion limit"), "{message}");
    // Strings and comments are not counted.
    let text = GearboxDescription::paper().to_toml_string();
    let quoted = format!(
        "{}# {}\n",
        text.replacen(
            "name = \"",
            &format!("name = \"{}\\\" '", "[{".repeat(20)),
            1
        ),
        "[".repeat(20)
    );
    GearboxDescription::from_toml_str(&quoted).expect("brackets in strings and comments");
}

/// Finding 2: a sun bearing of 1e24 N/m (finite, positive) made fmi2ExitInitializationMode
/// spin in nalgebra's uncapped Schur iteration (the stability limit's spectral radius). Fixed
/// twice: the description refuses implausible stiffnesses, masses and inertias naming the
/// field (`validate.rs`: at most 1e12 N/m ...), and the spectral radius uses a Schur
/// decomposition capped at LAPACK's 30 iterations per eigenvalue, which reports an error.
#[test]
fn implausible_stiffness_is_refused_naming_the_field_and_the_eigen_solver_is_bounded() {
    let refused = |edit: &dyn Fn(&mut GearboxDescription), field: &str| {
        let mut d = GearboxDescription::paper();
        edit(&mut d);
        let e = d.validate().expect_err(field);
        assert_eq!(e.field(), field, "{e}");
        assert!(e.to_string().contains("implausib"), "{e}");
    };
    refused(
        &|d| d.stages[0].supports.sun_bearing = 1e24,
        "stage[0].supports.sun_bearing",
    );
    refused(
        &|d| d.stages[1].lumped.sun_planet_mesh_stiffness = Some(1e20),
        "stage[1].lumped.sun_planet_mesh_stiffness",
    );
    refused(&|d| d.shafts.load_inertia = 1e-30, "shafts.load_inertia");
    // Through the FMU: refused at once, naming the field, instead of never returning.
    let dir = scratch("stiff");
    let text = GearboxDescription::paper().to_toml_string().replacen(
        "sun_bearing = 100000000.0",
        "sun_bearing = 1e24",
        1,
    );
    let file = write(&dir, "stiff.toml", &text);
    let message = within(Duration::from_secs(20), move || {
        let fmu = Fmu::new("stiff");
        assert_eq!(fmu.set_string(vr::GEARBOX_FILE, &file), OK);
        fmu.init_status();
        fmu.last(ERROR).unwrap_or_default()
    });
    assert!(
        message.contains("stage[0].supports.sun_bearing") && message.contains("1e24"),
        "{message}"
    );
    // The bound itself is the unit test
    // `dynamics::stability::tests::an_unresolvable_amplification_is_an_error_in_bounded_time`.
    // The largest plausible values still build.
    use gearbox_model::description::CrackLevel;
    use gearbox_model::dynamics::{Model, ModelOptions};
    let mut d = GearboxDescription::paper();
    d.stages[0].supports.sun_bearing = 1e12;
    d.stages[0].lumped.sun_planet_mesh_stiffness = Some(1e12);
    Model::new(&d, ModelOptions::default(), CrackLevel::HEALTHY)
        .expect("the plausible extreme builds");
}

/// Finding 3: the regular-file check looked at the path and then opened the path again; a
/// symlink flipped to a FIFO in between made the open block forever. Fixed: the file is opened
/// first with O_NONBLOCK, then the opened handle's metadata is checked. Here a symlink is
/// flipped between a small TOML file and a FIFO as fast as possible while it is read 20 000
/// times: every read returns (the file's text refused as no gearbox, or "not a regular file"),
/// and both outcomes occur. The old order (metadata of the path, then open) blocked in 2 of 3
/// such runs on the shared 2-core machine, after 59 and 2390 reads.
#[cfg(unix)]
#[test]
fn a_symlink_flipped_to_a_fifo_is_refused_without_blocking() {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;
    let dir = scratch("fifo");
    // Read and parsed, then refused as no gearbox (quick: the race needs many reads).
    let good = write(&dir, "good.toml", "x = 1\n");
    let fifo = dir.join("fifo");
    assert!(std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let link = dir.join("link");
    std::os::unix::fs::symlink(&good, &link).unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let flipper = {
        let (stop, dir, link) = (stop.clone(), dir.clone(), link.clone());
        let targets = [PathBuf::from(&good), fifo.clone()];
        std::thread::spawn(move || {
            let tmp = dir.join("link.tmp");
            let mut k = 0;
            while !stop.load(Ordering::Relaxed) {
                let _ = std::fs::remove_file(&tmp);
                std::os::unix::fs::symlink(&targets[k % 2], &tmp).unwrap();
                std::fs::rename(&tmp, &link).unwrap();
                k += 1;
            }
        })
    };
    let (read, refused) = within(Duration::from_secs(60), move || {
        let (mut read, mut refused) = (0, 0);
        for _ in 0..20_000 {
            match GearboxDescription::from_file(&link) {
                Err(e) if e.to_string().contains("not a regular file") => refused += 1,
                Err(e) if e.to_string().contains("unknown field") => read += 1,
                other => panic!("unexpected: {other:?}"),
            }
        }
        (read, refused)
    });
    stop.store(true, Ordering::Relaxed);
    flipper.join().unwrap();
    assert!(read > 0 && refused > 0, "read {read}, refused {refused}");
}

/// Finding 4: in initialization mode after a fmi2GetReal (the flexible model built), then
/// `flexible_bodies = false`, a state restored into a fresh instance rebuilt the model from the
/// state's values (rigid) but kept the record that it was built flexible; setting
/// `flexible_bodies = true` again then ran the rigid model under a flexible label. Fixed:
/// restore rebuilds the model from the fixed parameters it was built from (`built_from`).
#[test]
fn a_restored_state_runs_the_model_its_parameters_say() {
    let reference = |flexible: bool| {
        let fmu = Fmu::new("reference");
        assert_eq!(fmu.set_boolean(vr::FLEXIBLE_BODIES, flexible), OK);
        fmu.init();
        bits(&run(&fmu, 0.0, 20, H))
    };
    let (flexible, rigid) = (reference(true), reference(false));
    assert_ne!(flexible, rigid, "the two fidelities differ");

    let a = Fmu::new("A");
    assert_eq!(a.setup(None), OK);
    assert_eq!(a.enter(), OK);
    a.get_reals(&OUTPUTS); // builds the flexible model
    assert_eq!(a.set_boolean(vr::FLEXIBLE_BODIES, false), OK);
    let state = take_state(&a);
    let b = Fmu::new("B");
    assert_eq!(set_state(&b, state), OK, "{:?}", b.entries());
    // A itself, after fmi2Reset, is a fresh instance too.
    assert_eq!(unsafe { fmi2Reset(a.c) }, OK);
    assert_eq!(set_state(&a, state), OK, "{:?}", a.entries());
    free_state(&a, state);
    for fmu in [&a, &b] {
        assert_eq!(fmu.set_boolean(vr::FLEXIBLE_BODIES, true), OK);
        assert_eq!(fmu.exit(), OK, "{:?}", fmu.entries());
        assert_eq!(
            bits(&run(fmu, 0.0, 20, H)),
            flexible,
            "runs the flexible model"
        );
    }
    // Left rigid, the restored instance runs the rigid model.
    let c = Fmu::new("C");
    assert_eq!(c.setup(None), OK);
    assert_eq!(c.enter(), OK);
    c.get_reals(&OUTPUTS);
    assert_eq!(c.set_boolean(vr::FLEXIBLE_BODIES, false), OK);
    let state = take_state(&c);
    let d = Fmu::new("D");
    assert_eq!(set_state(&d, state), OK);
    free_state(&c, state);
    assert_eq!(d.exit(), OK);
    assert_eq!(bits(&run(&d, 0.0, 20, H)), rigid);
}

/// A copy of the paper gearbox with a third stage (stage 2 repeated), as a file.
fn three_stage_file(dir: &std::path::Path) -> String {
    let mut d = GearboxDescription::paper();
    d.stages.push(d.stages[1].clone());
    write(dir, "three.toml", &d.to_toml_string())
}

/// Finding 7: a state taken in initialization mode after a fmi2GetReal and a change of
/// `gearbox_file` (to a 3-stage file) was refused everywhere, its own instance included ("q has
/// 41 coordinates, this gearbox has 62"): the model was rebuilt from the new file while the
/// model state belonged to the old one. Fixed with finding 4: rebuilt from `built_from`.
#[test]
fn a_state_taken_after_changing_the_gearbox_file_restores() {
    let dir = scratch("three");
    let three = three_stage_file(&dir);
    let a = Fmu::new("A");
    assert_eq!(a.setup(None), OK);
    assert_eq!(a.enter(), OK);
    a.get_reals(&OUTPUTS);
    assert_eq!(a.set_string(vr::GEARBOX_FILE, &three), OK);
    let state = take_state(&a);
    assert_eq!(set_state(&a, state), OK, "{:?}", a.entries());
    let b = Fmu::new("B");
    assert_eq!(set_state(&b, state), OK, "{:?}", b.entries());
    free_state(&a, state);
    let reference = Fmu::new("reference");
    assert_eq!(reference.set_string(vr::GEARBOX_FILE, &three), OK);
    reference.init();
    let expected = bits(&run(&reference, 0.0, 5, H));
    for fmu in [&a, &b] {
        assert_eq!(fmu.exit(), OK, "{:?}", fmu.entries());
        assert_eq!(
            bits(&run(fmu, 0.0, 5, H)),
            expected,
            "the 3-stage gearbox runs"
        );
    }
}

/// Finding 6: a communication point within 1e-9 max(1, |t|) of the FMU's time was accepted and
/// the clock set to that point plus h: 0.9 ns behind at t = 1 with a 0.1 ns step moved the
/// clock back, and at t = 2e5 s (tolerance 2e-4 s) the previous 1e-4 s step could be repeated.
/// Fixed: the tolerance is at most 1e-3 of the step (and 1e-9 max(1, |t|)), never below 4 ulps
/// of t, and a step that would not move the clock forward is refused.
#[test]
fn the_clock_never_goes_back_nor_repeats_a_step() {
    let at = |start: f64| {
        let fmu = Fmu::new("clock");
        assert_eq!(
            unsafe { fmi2SetupExperiment(fmu.c, FMI2_FALSE, 0.0, start, FMI2_FALSE, 0.0) },
            OK
        );
        assert_eq!(fmu.enter(), OK);
        assert_eq!(fmu.exit(), OK);
        fmu
    };
    let last_time = |fmu: &Fmu| {
        let mut t = f64::NAN;
        assert_eq!(
            unsafe { fmi2GetRealStatus(fmu.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) },
            OK
        );
        t
    };
    let fmu = at(1.0);
    assert_eq!(fmu.step(1.0 - 0.9e-9, 1e-10), ERROR);
    fmu.assert_error_logged(&["is not the FMU's time"]);
    assert_eq!(last_time(&fmu), 1.0);
    // A master's rounding (one ulp) is still accepted, and the clock moves forward.
    assert_eq!(fmu.step(1.0 + f64::EPSILON, H), OK);
    assert!(last_time(&fmu) > 1.0);

    let fmu = at(2e5);
    assert_eq!(fmu.step(2e5, 1e-4), OK);
    assert_eq!(fmu.step(2e5, 1e-4), ERROR, "the same step again");
    fmu.assert_error_logged(&["is not the FMU's time"]);
    assert_eq!(fmu.step(2e5 + 1e-4, 1e-4), OK);
    assert_eq!(last_time(&fmu), 2e5 + 1e-4 + 1e-4);
    // A step below the clock's resolution at 2e5 s (ulp 2.9e-11 s) would not move it.
    assert_eq!(fmu.step(last_time(&fmu), 1e-12), ERROR);
    fmu.assert_error_logged(&["does not move the clock"]);
}

/// Finding 9: with `gearbox_file` pointing to a missing file, reading back any parameter in
/// initialization mode returned fmi2Error (every get built the model first). Fixed: parameters
/// and inputs read back as set; only calculated values need the model (and name the file).
#[test]
fn parameters_read_back_when_the_model_cannot_be_built() {
    let fmu = Fmu::new("missing file");
    assert_eq!(
        fmu.set_string(vr::GEARBOX_FILE, "/nonexistent/gearbox.toml"),
        OK
    );
    assert_eq!(fmu.set_real(vr::CRACK_DEPTH, 0.25), OK);
    assert_eq!(fmu.setup(None), OK);
    assert_eq!(fmu.enter(), OK);
    let p = fmu.get_string(vr::GEARBOX_FILE);
    assert_eq!(
        unsafe { std::ffi::CStr::from_ptr(p) }.to_str().unwrap(),
        "/nonexistent/gearbox.toml"
    );
    assert_eq!(fmu.get_reals(&[vr::CRACK_DEPTH, vr::LOAD_TORQUE])[0], 0.25);
    let mut mode = 0;
    assert_eq!(
        unsafe { fmi2GetInteger(fmu.c, &vr::DRIVE_MODE, 1, &mut mode) },
        OK
    );
    assert_eq!(mode, 1);
    assert_eq!(get_real_status(&fmu, vr::OUTPUT_SHAFT_SPEED), ERROR);
    fmu.assert_error_logged(&["/nonexistent/gearbox.toml"]);
}

/// "Also": after a failed initialization, fmi2GetReal of an output returned fmi2OK with zeros.
/// Fixed: refused, saying initialization failed; parameters still read back.
#[test]
fn outputs_after_a_failed_initialization_are_refused() {
    let fmu = Fmu::new("failed init");
    assert_eq!(
        fmu.set_string(vr::GEARBOX_FILE, "/nonexistent/gearbox.toml"),
        OK
    );
    assert_eq!(fmu.setup(None), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.exit(), ERROR);
    assert_eq!(get_real_status(&fmu, vr::OUTPUT_SHAFT_SPEED), ERROR);
    fmu.assert_error_logged(&["output_shaft_speed", "never initialized"]);
    assert_eq!(get_real_status(&fmu, vr::CRACK_DEPTH), OK);
}

/// Finding 10: fmi2SetReal(load_torque = 500, crack_width = 8 mm, input_speed = 100) on a
/// gearbox with a 5 mm face width returned fmi2Error but left load_torque at 500: the values
/// to put back were copied only when the first parameter was reached. Fixed: copied before
/// anything is stored.
#[test]
fn a_refused_set_real_applies_nothing() {
    let dir = scratch("narrow");
    let mut d = GearboxDescription::paper();
    d.stages[0].face_width = 5e-3;
    let file = write(&dir, "narrow.toml", &d.to_toml_string());
    let fmu = Fmu::new("narrow");
    assert_eq!(fmu.set_string(vr::GEARBOX_FILE, &file), OK);
    fmu.init();
    let vrs = [vr::LOAD_TORQUE, vr::CRACK_WIDTH, vr::INPUT_SPEED];
    let before = fmu.get_reals(&vrs);
    let values = [500.0, 8e-3, 100.0];
    assert_eq!(
        unsafe { fmi2SetReal(fmu.c, vrs.as_ptr(), 3, values.as_ptr()) },
        ERROR
    );
    fmu.assert_error_logged(&["crack_width"]);
    assert_eq!(bits(&[fmu.get_reals(&vrs)]), bits(&[before]));
}

/// Finding 11: a step needing more than 1e9 substeps (about 6500 s) put the instance in the
/// error state, and a legal step could block for about 11 minutes. Fixed: a step of more than
/// 1e7 substeps (`MAX_SUBSTEPS_PER_STEP`, about 68 s with the default gearbox) is refused up
/// front, the message giving the longest step in exponent form, and the instance steps on.
#[test]
fn a_too_long_step_is_refused_and_the_instance_stays_usable() {
    let fmu = Fmu::new("long step");
    fmu.init();
    for h in [7000.0, 1e300] {
        let started = Instant::now();
        assert_eq!(fmu.step(0.0, h), ERROR);
        assert!(started.elapsed() < Duration::from_secs(1));
    }
    fmu.assert_error_logged(&["1e300 s", "at most 10000000 ", "split the step"]);
    assert_eq!(fmu.step(0.0, H), OK, "{:?}", fmu.entries());
}

/// Patches one field of a serialized state (a byte pattern that occurs once) and re-wraps it
/// with a correct checksum, as a hand edit would.
fn forge(bytes: &[u8], find: &[u8], replace: &[u8]) -> Vec<u8> {
    let payload = state_bytes::unwrap(GUID, bytes).unwrap();
    let at: Vec<usize> = (0..=payload.len() - find.len())
        .filter(|&i| &payload[i..i + find.len()] == find)
        .collect();
    assert_eq!(at.len(), 1, "the pattern occurs once");
    let mut edited = payload[..at[0]].to_vec();
    edited.extend_from_slice(replace);
    edited.extend_from_slice(&payload[at[0] + find.len()..]);
    state_bytes::wrap(GUID, &edited)
}

/// Finding 12: hand-edited states with a recomputed checksum got through: a `gearbox_file`
/// with a NUL (the next fmi2GetString panicked), mode StepInProgress (never freed or reset
/// again), `drive_mode` 7, `input_speed` outside its range. Fixed: `check_snapshot` checks
/// every restored value as if set through the API, and the modes the FMU never enters.
#[test]
fn hand_edited_states_are_refused_field_by_field() {
    // bincode: a Value is its variant index (u32: Real 0, Integer 1, Boolean 2, String 3) and
    // its payload; a String is its u64 length and bytes.
    let fmu = Fmu::new("source");
    assert_eq!(fmu.set_string(vr::GEARBOX_FILE, "/tmp/xQx.toml"), OK);
    assert_eq!(fmu.set_real(vr::INPUT_SPEED, 123.456), OK);
    assert_eq!(fmu.set_integer(vr::DRIVE_MODE, 2), OK);
    let bytes = serialized_state(&fmu);
    let int = |i: i32| [1u32.to_le_bytes(), i.to_le_bytes()].concat();
    let real = |x: f64| [&0u32.to_le_bytes()[..], &x.to_le_bytes()].concat();
    let cases = [
        (
            "NUL",
            forge(&bytes, b"xQx", b"x\0x"),
            "gearbox_file contains a NUL",
        ),
        (
            "drive_mode",
            forge(&bytes, &int(2), &int(7)),
            "drive_mode = 7",
        ),
        (
            "input_speed",
            forge(&bytes, &real(123.456), &real(5000.0)),
            "input_speed = 5000 rad/s is above",
        ),
    ];
    let victim = Fmu::new("victim");
    assert_eq!(victim.setup(None), OK);
    assert_eq!(victim.enter(), OK);
    for (what, forged, message) in cases {
        let (d, s) = restore(&victim, &forged);
        assert_eq!((d, s), (OK, ERROR), "{what}");
        victim.assert_error_logged(&[message]);
        // Nothing was taken: the instance still has its own values.
        assert!(
            unsafe { std::ffi::CStr::from_ptr(victim.get_string(vr::GEARBOX_FILE)) }
                .to_bytes()
                .is_empty()
        );
    }
    // Mode StepInProgress (variant 3) on a state taken in step mode.
    let stepping = Fmu::new("stepping");
    stepping.init();
    let bytes = serialized_state(&stepping);
    let payload = state_bytes::unwrap(GUID, &bytes).unwrap();
    assert_eq!(&payload[..4], &2u32.to_le_bytes(), "StepComplete first");
    let mut edited = payload.to_vec();
    edited[..4].copy_from_slice(&3u32.to_le_bytes());
    let (_, s) = restore(&stepping, &state_bytes::wrap(GUID, &edited));
    assert_eq!(s, ERROR);
    stepping.assert_error_logged(&["StepInProgress"]);
    assert_eq!(unsafe { fmi2Reset(stepping.c) }, OK, "still resettable");
}

/// "Also": the out-of-range message printed the unit "1" as if it were part of the number
/// ("crack_depth = 2 1 is above its maximum 1 1"), and extreme numbers in 300 digits.
#[test]
fn range_messages_have_no_unit_1_and_extremes_in_exponent_form() {
    let fmu = Fmu::new("messages");
    assert_eq!(fmu.set_real(vr::CRACK_DEPTH, 2.0), ERROR);
    fmu.assert_error_logged(&["crack_depth = 2 is above its maximum 1"]);
    assert_eq!(fmu.set_real(vr::LOAD_TORQUE, 1e300), ERROR);
    let m = fmu.last(ERROR).unwrap();
    assert!(m.contains("load_torque = 1e300 N.m is above"), "{m}");
}

/// "Also": `FILE://` is a file URI, `?query` and `#fragment` are not part of the path, and a
/// relative `gearbox_file` is resolved against the FMU's `resources/` (never against the
/// host's working directory), or refused when there is no resource location.
#[test]
fn gearbox_file_uris_and_relative_paths() {
    let dir = scratch("uris");
    let file = write(
        &dir,
        "g.toml",
        &GearboxDescription::paper().to_toml_string(),
    );
    for uri in [
        format!("FILE://{file}"),
        format!("file://{file}?version=2"),
        format!("File://localhost{file}#stage"),
    ] {
        let fmu = Fmu::new("uri");
        assert_eq!(fmu.set_string(vr::GEARBOX_FILE, &uri), OK);
        assert_eq!(fmu.init_status(), OK, "{uri}: {:?}", fmu.entries());
    }
    // Relative: against resources/ (here `dir`), whatever the working directory.
    let resources = format!("file://{}", dir.display());
    let fmu = Fmu::with_resources("relative", Some(&resources));
    assert_eq!(fmu.set_string(vr::GEARBOX_FILE, "g.toml"), OK);
    assert_eq!(fmu.init_status(), OK, "{:?}", fmu.entries());
    let fmu = Fmu::new("relative without resources");
    assert_eq!(fmu.set_string(vr::GEARBOX_FILE, "g.toml"), OK);
    assert_eq!(fmu.init_status(), ERROR);
    fmu.assert_error_logged(&["relative path", "no resource location"]);
}

/// "Also": a 900 kB unknown key was logged whole (twice: as the field and in the parser's
/// message). Fixed: the description's parse error keeps 200 bytes of each and says how long
/// it was, and the logger cuts every message to about 2 kB (`logger::MAX_MESSAGE_BYTES`),
/// keeping its start and end.
#[test]
fn a_huge_user_string_is_cut_in_the_log() {
    let dir = scratch("longkey");
    let text = format!(
        "{} = 1\n{}",
        "k".repeat(900_000),
        GearboxDescription::paper().to_toml_string()
    );
    let file = write(&dir, "long.toml", &text);
    let fmu = Fmu::new("long key");
    assert_eq!(fmu.set_string(vr::GEARBOX_FILE, &file), OK);
    assert_eq!(fmu.init_status(), ERROR);
    let m = fmu.last(ERROR).unwrap();
    assert!(
        m.len() <= fmi2::logger::MAX_MESSAGE_BYTES + 64,
        "{} bytes",
        m.len()
    );
    assert!(m.contains("unknown field"), "{m}");
    assert!(m.contains("(900000 bytes in all)"), "{m}");
    // The logger's own cut, for any message: start and end kept.
    let cut = fmi2::logger::shorten(&text);
    assert!(cut.len() <= fmi2::logger::MAX_MESSAGE_BYTES + 64);
    assert!(cut.contains("bytes cut") && cut.ends_with(&text[text.len() - 100..]));
}

/// Finding 8: `load_torque` was declared on [0, 10000] N.m, but from about 1190 N.m the
/// default gearbox's stage-2 meshes deflect past the divergence check's 0.1 mm plausibility
/// limit, and the error ("spring 35 deflects by ...") did not name the input. Fixed: declared
/// on [-1000, 1000] N.m (the default gearbox runs at the top of it; negative: the signed
/// convention's overrunning load), and a divergence names the
/// inputs it ran with (here: a gearbox with meshes ten times softer, at the same load).
#[test]
fn load_torque_range_is_what_the_model_carries_and_a_divergence_names_it() {
    let fmu = Fmu::new("top load");
    assert_eq!(fmu.set_real(vr::LOAD_TORQUE, 1000.0), OK);
    fmu.init();
    run(&fmu, 0.0, 512, H); // 50 ms: the start transient's peak included
    let fmu = Fmu::new("over");
    assert_eq!(fmu.set_real(vr::LOAD_TORQUE, 1001.0), ERROR);
    fmu.assert_error_logged(&["load_torque = 1001 N.m is above its maximum 1000 N.m"]);
    // The signed convention's overrunning load has the same bound.
    assert_eq!(fmu.set_real(vr::LOAD_TORQUE, -1001.0), ERROR);
    fmu.assert_error_logged(&["load_torque = -1001 N.m is below its minimum -1000 N.m"]);

    let dir = scratch("soft");
    let mut d = GearboxDescription::paper();
    d.stages[1].lumped.sun_planet_mesh_stiffness = Some(3e7);
    d.stages[1].lumped.ring_planet_mesh_stiffness = Some(3e7);
    let file = write(&dir, "soft.toml", &d.to_toml_string());
    let fmu = Fmu::new("soft");
    assert_eq!(fmu.set_string(vr::GEARBOX_FILE, &file), OK);
    assert_eq!(fmu.set_real(vr::LOAD_TORQUE, 1000.0), OK);
    assert_eq!(fmu.init_status(), ERROR);
    fmu.assert_error_logged(&["diverged", "load_torque = 1000 N.m"]);
}
