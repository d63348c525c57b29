//! What a model provides to be wrapped as an FMI 2.0 co-simulation FMU. The gearbox implements
//! it (`gearbox.rs`); companion FMUs (a motor, a brake) implement it too and reuse every entry
//! point, the state machine, the checks and the state bytes through `export_fmi2!`.

use super::uri::UriError;
use super::variables::{Values, Variable};
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::path::PathBuf;

/// Why the importer's resourceLocation names no usable folder.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ResourceError {
    #[error("resourceLocation: {0}")]
    Uri(#[from] UriError),
    #[error("resourceLocation \"{location}\" is not a file: URI")]
    NotFileUri { location: String },
}

/// Where the unzipped FMU's `resources/` folder is: `Ok(None)` when the importer gave no
/// resourceLocation, `Err` with the reason when it gave one that is not a usable file URI.
pub type ResourceDir = Result<Option<PathBuf>, ResourceError>;

/// A message a model has for the importer's log, beyond the status of the call that raised it.
#[derive(Debug, Clone, PartialEq)]
pub enum Notice {
    /// Something the user should act on (a likely wiring mistake, an unstable coupling); logged
    /// with status fmi2Warning under logStatusWarning. The call itself still succeeds.
    Warning(String),
    /// Something worth knowing (a filter redesigned for a new step); logged under logEvents.
    Event(String),
}

pub trait FmuModel: Sized + 'static {
    /// The generated tables of this model's `modelDescription/<MODEL_IDENTIFIER>.xml`.
    const MODEL_IDENTIFIER: &'static str;
    const GUID: &'static str;
    const VARIABLES: &'static [Variable];
    const LOG_CATEGORIES: &'static [&'static str];

    /// Everything that evolves in time, as plain data (FMU state get/set and serialization).
    type State: Clone + Serialize + DeserializeOwned;

    /// Why a call of the model failed, as the model's own typed error. The FMI layer turns it
    /// into text only where it logs it (with the function's name) and returns fmi2Error; Rust
    /// callers (tests, other tools) keep the variant and its fields. An associated type rather
    /// than a boxed `dyn Error`: each FMU's failures stay one matchable enum, at no cost.
    type Error: std::error::Error + 'static;

    /// Builds the model from the parameter values (fixed and tunable). Errors name the
    /// parameter or file at fault.
    fn build(values: &Values, resources: &ResourceDir) -> Result<Self, Self::Error>;

    /// Tunable parameters changed between two steps: use them from the next step on.
    fn update_parameters(&mut self, values: &Values) -> Result<(), Self::Error>;

    /// Sets the initial state at `start_time` from the inputs and writes the initial outputs.
    fn initialize(&mut self, values: &mut Values, start_time: f64) -> Result<(), Self::Error>;

    /// Advances from `time` by `h` with the inputs in `values` held, writing the outputs.
    /// An error (a diverged integration) puts the instance in the error state.
    fn do_step(&mut self, values: &mut Values, time: f64, h: f64) -> Result<(), Self::Error>;

    fn state(&self) -> Self::State;
    fn restore(&mut self, state: &Self::State);

    /// Checks that a state (from a set or deserialized FMU state) fits this built model before
    /// `restore` takes it: dimensions, finite values. Default: every state of the type fits.
    fn check_state(&self, _state: &Self::State) -> Result<(), Self::Error> {
        Ok(())
    }

    /// The notices raised since the last time they were taken. The FMI layer takes them after
    /// every call into the model and logs them. Default: none (an empty Vec does not allocate).
    fn take_notices(&mut self) -> Vec<Notice> {
        Vec::new()
    }
}
