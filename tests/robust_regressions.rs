//! Minimal reproducers of what the robustness work (fuzz/, docs/robustness.md) found in the FMI
//! layer, through the exported C functions.
//!
//! Each test asserts the correct behaviour; the bugs they found are fixed (docs/robustness.md).
#![allow(clippy::undocumented_unsafe_blocks)]

mod fmi_common;

use fmi2::state_bytes;
use fmi2::types::fmi2FMUstate;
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
