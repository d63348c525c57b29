//! What a model provides to be wrapped as an FMI 2.0 co-simulation FMU. The gearbox implements
//! it (`gearbox.rs`); companion FMUs (a motor, a brake) implement it too and reuse every entry
//! point, the state machine, the checks and the state bytes through `export_fmi2!`.

use super::variables::{Values, Variable};
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::path::PathBuf;

/// Where the unzipped FMU's `resources/` folder is: `Ok(None)` when the importer gave no
/// resourceLocation, `Err` with the reason when it gave one that is not a usable file URI.
pub type ResourceDir = Result<Option<PathBuf>, String>;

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

    /// Builds the model from the parameter values (fixed and tunable). Errors name the
    /// parameter or file at fault.
    fn build(values: &Values, resources: &ResourceDir) -> Result<Self, String>;

    /// Tunable parameters changed between two steps: use them from the next step on.
    fn update_parameters(&mut self, values: &Values) -> Result<(), String>;

    /// Sets the initial state at `start_time` from the inputs and writes the initial outputs.
    fn initialize(&mut self, values: &mut Values, start_time: f64) -> Result<(), String>;

    /// Advances from `time` by `h` with the inputs in `values` held, writing the outputs.
    /// An error (a diverged integration) puts the instance in the error state.
    fn do_step(&mut self, values: &mut Values, time: f64, h: f64) -> Result<(), String>;

    fn state(&self) -> Self::State;
    fn restore(&mut self, state: &Self::State);

    /// Checks that a state (from a set or deserialized FMU state) fits this built model before
    /// `restore` takes it: dimensions, finite values. Default: every state of the type fits.
    fn check_state(&self, _state: &Self::State) -> Result<(), String> {
        Ok(())
    }

    /// The notices raised since the last time they were taken. The FMI layer takes them after
    /// every call into the model and logs them. Default: none (an empty Vec does not allocate).
    fn take_notices(&mut self) -> Vec<Notice> {
        Vec::new()
    }
}
