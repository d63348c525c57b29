//! The co-simulation state machine of FMI 2.0 (section 4.2.4, Fig. 10): one bit per state, and
//! per function the mask of states in which it may be called, as the Modelica Reference-FMUs
//! keep it. A call outside its mask returns fmi2Error and logs the illegal call sequence.

use serde::{Deserialize, Serialize};

/// A state of the slave. `StepInProgress` and `StepCanceled` exist in the standard but are never
/// entered: `fmi2DoStep` is synchronous here.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    StepInProgress = 1 << 3,
    StepFailed = 1 << 4,
    StepCanceled = 1 << 5,
    Terminated = 1 << 6,
    Error = 1 << 7,
}

impl Mode {
    pub const fn bit(self) -> u32 {
        self as u32
    }
}

use Mode::*;

const fn mask(modes: &[Mode]) -> u32 {
    let mut m = 0;
    let mut i = 0;
    while i < modes.len() {
        m |= modes[i] as u32;
        i += 1;
    }
    m
}

/// Every state an instance can be in after fmi2Instantiate.
const ANY: u32 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);

pub const SET_DEBUG_LOGGING: u32 = ANY;
pub const FREE_INSTANCE: u32 = ANY & !StepInProgress.bit();
pub const SETUP_EXPERIMENT: u32 = mask(&[Instantiated]);
pub const ENTER_INITIALIZATION_MODE: u32 = mask(&[Instantiated]);
pub const EXIT_INITIALIZATION_MODE: u32 = mask(&[InitializationMode]);
pub const TERMINATE: u32 = mask(&[StepComplete, StepFailed]);
pub const RESET: u32 = ANY & !StepInProgress.bit();
pub const GET: u32 = mask(&[
    InitializationMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
/// Which variables may be set in which state is checked per variable (see `Instance::set`).
pub const SET: u32 = mask(&[Instantiated, InitializationMode, StepComplete]);
pub const FMU_STATE: u32 = ANY & !StepInProgress.bit();
pub const GET_DIRECTIONAL_DERIVATIVE: u32 = GET;
pub const SET_REAL_INPUT_DERIVATIVES: u32 = SET;
pub const GET_REAL_OUTPUT_DERIVATIVES: u32 =
    mask(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]);
pub const DO_STEP: u32 = mask(&[StepComplete]);
pub const CANCEL_STEP: u32 = mask(&[StepInProgress]);
pub const GET_STATUS: u32 = mask(&[StepComplete, StepInProgress, StepFailed, Terminated]);
