//! One FMU instance: the state machine, the variable checks, stepping and FMU states, in safe
//! Rust. The `extern "C"` layer (`entry.rs`) only turns pointers into slices and strings.

use super::logger::Logger;
use super::mode::Mode;
use super::model::{FmuModel, Notice, ResourceDir};
use super::state_bytes;
use super::types::fmi2Status;
use super::variables::{Causality, Kind, Value, Values, Variability, Variable};
use serde::{Deserialize, Serialize};
use std::ffi::CString;

/// A failed call: the status to return and the message to log. This is where errors become
/// text: the FMI boundary logs `message` and returns `status`.
#[derive(Debug)]
pub struct Fail {
    pub status: fmi2Status,
    pub message: String,
}

impl Fail {
    /// An fmi2Error with the text of `message` (a typed error of the model or of this crate
    /// becomes text here, where it is logged).
    pub fn error(message: impl std::fmt::Display) -> Fail {
        Fail {
            status: fmi2Status::fmi2Error,
            message: message.to_string(),
        }
    }
    pub fn discard(message: impl std::fmt::Display) -> Fail {
        Fail {
            status: fmi2Status::fmi2Discard,
            message: message.to_string(),
        }
    }
}

pub type Outcome<T = ()> = Result<T, Fail>;

/// How far the master's clock may be from the FMU's: libcosim counts integer nanoseconds, so its
/// communication points differ from a float sum of the steps by rounding; a wrong point is off
/// by a whole step or more. Relative part: 1e-9 of the time; absolute: 1 ns.
fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// The instance's own part of an FMU state: the mode, the clocks and every variable's value.
/// `Instance` holds it as one field, so that saving and restoring it is one assignment.
#[derive(Clone, Serialize, Deserialize)]
struct InstanceState {
    mode: Mode,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    last_successful_time: f64,
    terminated: bool,
    last_step_status: i32,
    values: Values,
    /// Parameters or inputs changed since the initial state was computed (before stepping).
    needs_init: bool,
    /// The fixed-parameter values the model was built from.
    built_from: Option<Vec<Value>>,
}

impl InstanceState {
    fn start(variables: &[Variable]) -> InstanceState {
        InstanceState {
            mode: Mode::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            last_successful_time: 0.0,
            terminated: false,
            last_step_status: 0,
            values: Values::start(variables),
            needs_init: true,
            built_from: None,
        }
    }
}

/// What fmi2GetFMUstate copies and fmi2SerializeFMUstate writes: the instance's state with the
/// model's, so a state restored into a fresh instance continues bit-identically. (bincode writes
/// the fields of `instance` in place, so the bytes are those of the earlier flat layout.)
#[derive(Clone, Serialize, Deserialize)]
pub struct Snapshot<S> {
    instance: InstanceState,
    model: Option<S>,
}

/// Why a snapshot cannot be restored into this FMU, whatever its origin (a deserialized state may
/// have been edited with its checksum recomputed).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SnapshotError {
    #[error("it has {found} values, this FMU has {expected} variables")]
    ValueCount { found: usize, expected: usize },
    #[error("{variable} holds a value of another type")]
    ValueType { variable: &'static str },
    #[error("its mode is {mode:?} but it holds no model state")]
    NoModelState { mode: Mode },
    #[error("its time is not a finite number (time {time} s, start time {start_time} s)")]
    TimeNotFinite { time: f64, start_time: f64 },
}

pub struct Instance<M: FmuModel> {
    pub logger: Logger,
    state: InstanceState,
    resources: ResourceDir,
    model: Option<M>,
    /// fmi2GetString's results, valid until the next fmi2GetString on this instance.
    strings: Vec<CString>,
    /// The outputs before the current step, to put back if the step produced NaN or Inf.
    previous_outputs: Vec<Value>,
}

impl<M: FmuModel> Instance<M> {
    pub fn new(logger: Logger, resources: ResourceDir) -> Instance<M> {
        Instance {
            logger,
            state: InstanceState::start(M::VARIABLES),
            resources,
            model: None,
            strings: Vec::new(),
            previous_outputs: Vec::new(),
        }
    }

    /// The state-machine mode (FMI 2.0, 4.2.4).
    pub fn mode(&self) -> Mode {
        self.state.mode
    }

    /// Puts the instance in the error state (a panic was caught in a call).
    pub fn set_error_mode(&mut self) {
        self.state.mode = Mode::Error;
    }

    fn fixed_parameters(&self) -> Vec<Value> {
        M::VARIABLES
            .iter()
            .zip(&self.state.values.values)
            .filter(|(v, _)| {
                v.causality == Causality::Parameter && v.variability != Variability::Tunable
            })
            .map(|(_, x)| x.clone())
            .collect()
    }

    /// Builds (if the fixed parameters changed) and initializes the model from the current
    /// parameters and inputs.
    fn refresh_initial(&mut self) -> Outcome {
        if !self.state.needs_init && self.model.is_some() {
            return Ok(());
        }
        let fixed = self.fixed_parameters();
        match (&mut self.model, &self.state.built_from) {
            (Some(model), Some(from)) if *from == fixed => model
                .update_parameters(&self.state.values)
                .map_err(Fail::error)?,
            _ => {
                self.model = None;
                let model = M::build(&self.state.values, &self.resources).map_err(Fail::error)?;
                self.model = Some(model);
                self.state.built_from = Some(fixed);
            }
        }
        let model = self.model.as_mut().expect("built above");
        let initialized = model.initialize(&mut self.state.values, self.state.start_time);
        self.log_notices();
        initialized.map_err(Fail::error)?;
        self.check_outputs_finite("the initial outputs")?;
        self.state.needs_init = false;
        Ok(())
    }

    /// Logs what the model has to say (FmuModel::take_notices).
    fn log_notices(&mut self) {
        let Some(model) = self.model.as_mut() else {
            return;
        };
        for notice in model.take_notices() {
            match notice {
                Notice::Warning(m) => self.logger.log(fmi2Status::fmi2Warning, &m),
                Notice::Event(m) => self.logger.log(fmi2Status::fmi2OK, &m),
            }
        }
    }

    fn check_outputs_finite(&self, when: &str) -> Outcome {
        for (v, x) in M::VARIABLES.iter().zip(&self.state.values.values) {
            if let Value::Real(x) = x {
                if !x.is_finite() {
                    return Err(Fail::error(format!(
                        "{when}: {} = {x} at t = {} s; the integration diverged",
                        v.name, self.state.time
                    )));
                }
            }
        }
        Ok(())
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Outcome {
        if !start.is_finite() {
            return Err(Fail::error(format!(
                "startTime must be finite, got {start}"
            )));
        }
        if let Some(stop) = stop {
            if stop.is_nan() || stop < start {
                return Err(Fail::error(format!(
                    "stopTime {stop} must not be before startTime {start}"
                )));
            }
        }
        self.state.start_time = start;
        self.state.stop_time = stop;
        self.state.time = start;
        self.state.last_successful_time = start;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.state.time = self.state.start_time;
        self.state.needs_init = true;
        self.state.mode = Mode::InitializationMode;
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Outcome {
        if let Err(fail) = self.refresh_initial() {
            self.state.mode = Mode::Error;
            return Err(fail);
        }
        self.state.time = self.state.start_time;
        self.state.last_successful_time = self.state.time;
        self.state.mode = Mode::StepComplete;
        self.logger.log(
            fmi2Status::fmi2OK,
            &format!("initialized at t = {} s", self.state.time),
        );
        Ok(())
    }

    pub fn terminate(&mut self) -> Outcome {
        self.state.mode = Mode::Terminated;
        Ok(())
    }

    pub fn reset(&mut self) -> Outcome {
        let logger = std::mem::replace(
            &mut self.logger,
            Logger::new(None, std::ptr::null_mut(), "", M::LOG_CATEGORIES, false),
        );
        let resources = std::mem::replace(&mut self.resources, Ok(None));
        *self = Instance::new(logger, resources);
        Ok(())
    }

    fn variable(vr: u32) -> Outcome<(usize, &'static Variable)> {
        let i = Values::index(M::VARIABLES, vr)
            .ok_or_else(|| Fail::error(format!("unknown value reference {vr}")))?;
        Ok((i, &M::VARIABLES[i]))
    }

    fn check_kind(v: &Variable, vr: u32, kind: Kind) -> Outcome {
        if v.kind != kind {
            return Err(Fail::error(format!(
                "value reference {vr} is {} of type {:?}, not {kind:?}",
                v.name, v.kind
            )));
        }
        Ok(())
    }

    /// Checks that every value reference exists and has this type; returns nothing so that
    /// the hot path (inputs and outputs every step) does not allocate.
    fn resolve(vrs: &[u32], kind: Kind) -> Outcome {
        for &vr in vrs {
            let (_, v) = Self::variable(vr)?;
            Self::check_kind(v, vr, kind)?;
        }
        Ok(())
    }

    /// fmi2Get*: `write(k, value)` receives the value of `vrs[k]`.
    pub fn get(
        &mut self,
        vrs: &[u32],
        kind: Kind,
        mut write: impl FnMut(usize, &Value),
    ) -> Outcome {
        if self.state.mode == Mode::InitializationMode {
            self.refresh_initial()?;
        }
        Self::resolve(vrs, kind)?;
        for (k, &vr) in vrs.iter().enumerate() {
            let i = Values::index(M::VARIABLES, vr).expect("resolved");
            write(k, &self.state.values.values[i]);
        }
        Ok(())
    }

    /// fmi2GetString: the strings live in the instance until its next fmi2GetString.
    pub fn get_strings(&mut self, vrs: &[u32]) -> Outcome<&[CString]> {
        let mut strings = Vec::with_capacity(vrs.len());
        self.get(vrs, Kind::String, |_, x| {
            if let Value::String(s) = x {
                strings.push(CString::new(s.as_str()).expect("set rejects NUL"));
            }
        })?;
        self.strings = strings;
        Ok(&self.strings)
    }

    /// May `v` be set in the current mode? (FMI 2.0, 4.2.4 and the causality/variability table.)
    fn check_settable(&self, v: &Variable) -> Outcome {
        match v.causality {
            Causality::Parameter | Causality::Input => {}
            other => {
                return Err(Fail::error(format!(
                    "{} has causality {other:?} and cannot be set",
                    v.name
                )))
            }
        }
        if v.variability == Variability::Constant {
            return Err(Fail::error(format!("{} is a constant", v.name)));
        }
        let after_init = matches!(self.state.mode, Mode::StepComplete);
        if after_init
            && v.causality == Causality::Parameter
            && v.variability != Variability::Tunable
        {
            return Err(Fail::error(format!(
                "{} is a fixed parameter and cannot be set after initialization (reset the instance to change it)",
                v.name
            )));
        }
        Ok(())
    }

    fn check_value(v: &Variable, value: &Value) -> Outcome {
        let x = match value {
            Value::Real(x) => {
                if !x.is_finite() {
                    return Err(Fail::error(format!("{} must be finite, got {x}", v.name)));
                }
                *x
            }
            Value::Integer(i) => f64::from(*i),
            Value::Boolean(_) => return Ok(()),
            Value::String(s) => {
                if s.contains('\0') {
                    return Err(Fail::error(format!("{} contains a NUL character", v.name)));
                }
                return Ok(());
            }
        };
        let unit = if v.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", v.unit)
        };
        if let Some(min) = v.min {
            if x < min {
                return Err(Fail::error(format!(
                    "{} = {x}{unit} is below its minimum {min}{unit}",
                    v.name
                )));
            }
        }
        if let Some(max) = v.max {
            if x > max {
                return Err(Fail::error(format!(
                    "{} = {x}{unit} is above its maximum {max}{unit}",
                    v.name
                )));
            }
        }
        Ok(())
    }

    /// fmi2Set*: every value is checked before any is stored; in step mode changed tunable
    /// parameters reach the model at once (so a bad combination is refused here, not later).
    /// `value_at(k)` is the value for `vrs[k]`.
    pub fn set(&mut self, vrs: &[u32], kind: Kind, value_at: impl Fn(usize) -> Value) -> Outcome {
        Self::resolve(vrs, kind)?;
        for (k, &vr) in vrs.iter().enumerate() {
            let (_, v) = Self::variable(vr)?;
            self.check_settable(v)?;
            Self::check_value(v, &value_at(k))?;
        }
        let mut before: Option<Values> = None;
        for (k, &vr) in vrs.iter().enumerate() {
            let (i, v) = Self::variable(vr)?;
            let value = value_at(k);
            if v.causality == Causality::Parameter && self.state.values.values[i] != value {
                before.get_or_insert_with(|| self.state.values.clone());
                self.logger.log(
                    fmi2Status::fmi2OK,
                    &format!("{} := {value:?} at t = {} s", v.name, self.state.time),
                );
            }
            self.state.values.values[i] = value;
        }
        match self.state.mode {
            Mode::StepComplete => {
                if let Some(before) = before {
                    let model = self.model.as_mut().expect("built in step mode");
                    if let Err(e) = model.update_parameters(&self.state.values) {
                        self.state.values = before;
                        let _ = model.update_parameters(&self.state.values);
                        self.log_notices();
                        return Err(Fail::error(e));
                    }
                }
            }
            _ => self.state.needs_init = true,
        }
        self.log_notices();
        Ok(())
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Outcome {
        if !(h > 0.0 && h.is_finite()) {
            return Err(Fail::error(format!(
                "communicationStepSize must be positive and finite, got {h}"
            )));
        }
        if !t.is_finite() || (t - self.state.time).abs() > time_tolerance(self.state.time) {
            return Err(Fail::error(format!(
                "currentCommunicationPoint {t} s is not the FMU's time {} s",
                self.state.time
            )));
        }
        if let Some(stop) = self.state.stop_time {
            if t + h > stop + time_tolerance(stop) {
                self.state.mode = Mode::StepFailed;
                self.state.terminated = true;
                self.state.last_successful_time = self.state.time;
                self.state.last_step_status = fmi2Status::fmi2Discard as i32;
                return Err(Fail::discard(format!(
                    "a step from {t} s by {h} s would pass stopTime {stop} s"
                )));
            }
        }
        let model = self.model.as_mut().expect("built in step mode");
        self.previous_outputs.clone_from(&self.state.values.values);
        // Step from the master's clock (within the tolerance above) by exactly its h.
        let stepped = model.do_step(&mut self.state.values, t, h);
        self.log_notices();
        if let Err(e) = stepped {
            self.state.values.values.clone_from(&self.previous_outputs);
            self.state.mode = Mode::Error;
            return Err(Fail::error(e));
        }
        let end = t + h;
        if let Err(fail) = self.check_outputs_finite(&format!("the step to {end} s")) {
            self.state.values.values.clone_from(&self.previous_outputs);
            self.state.mode = Mode::Error;
            return Err(fail);
        }
        self.state.time = end;
        self.state.last_successful_time = end;
        self.state.last_step_status = fmi2Status::fmi2OK as i32;
        Ok(())
    }

    pub fn last_successful_time(&self) -> f64 {
        self.state.last_successful_time
    }
    pub fn terminated(&self) -> bool {
        self.state.terminated
    }
    pub fn last_step_status(&self) -> i32 {
        self.state.last_step_status
    }

    pub fn snapshot(&self) -> Snapshot<M::State> {
        Snapshot {
            instance: self.state.clone(),
            model: self.model.as_ref().map(M::state),
        }
    }

    /// fmi2SetFMUstate: rebuilds the model if its fixed parameters differ from the snapshot's.
    pub fn restore(&mut self, snap: &Snapshot<M::State>) -> Outcome {
        Self::check_snapshot(snap)
            .map_err(|e| Fail::error(format!("the FMU state is refused: {e}")))?;
        // Build or check everything first, so that a refused state leaves the instance as it was.
        match &snap.model {
            Some(model_state) => {
                let rebuild =
                    self.model.is_none() || self.state.built_from != snap.instance.built_from;
                let mut fresh = None;
                if rebuild {
                    fresh = Some(
                        M::build(&snap.instance.values, &self.resources).map_err(Fail::error)?,
                    );
                }
                let model = match fresh.as_mut() {
                    Some(m) => m,
                    None => self
                        .model
                        .as_mut()
                        .ok_or_else(|| Fail::error("no model to restore into"))?,
                };
                model
                    .check_state(model_state)
                    .map_err(|e| Fail::error(format!("the FMU state is refused: {e}")))?;
                model
                    .update_parameters(&snap.instance.values)
                    .map_err(Fail::error)?;
                model.restore(model_state);
                if let Some(m) = fresh {
                    self.model = Some(m);
                }
            }
            None => self.model = None,
        }
        self.state.clone_from(&snap.instance);
        self.logger.log(
            fmi2Status::fmi2OK,
            &format!(
                "FMU state restored at t = {} s ({:?})",
                self.state.time, self.state.mode
            ),
        );
        Ok(())
    }

    /// What a snapshot must satisfy whatever its origin: one value per variable, of the
    /// variable's type; a model state exactly in the modes that have a built model.
    fn check_snapshot(snap: &Snapshot<M::State>) -> Result<(), SnapshotError> {
        let saved = &snap.instance;
        if saved.values.values.len() != M::VARIABLES.len() {
            return Err(SnapshotError::ValueCount {
                found: saved.values.values.len(),
                expected: M::VARIABLES.len(),
            });
        }
        for (v, value) in M::VARIABLES.iter().zip(&saved.values.values) {
            let fits = matches!(
                (v.kind, value),
                (Kind::Real, Value::Real(_))
                    | (Kind::Integer, Value::Integer(_))
                    | (Kind::Boolean, Value::Boolean(_))
                    | (Kind::String, Value::String(_))
            );
            if !fits {
                return Err(SnapshotError::ValueType { variable: v.name });
            }
        }
        let needs_model = matches!(
            saved.mode,
            Mode::StepComplete | Mode::StepInProgress | Mode::StepFailed | Mode::StepCanceled
        );
        if needs_model && snap.model.is_none() {
            return Err(SnapshotError::NoModelState { mode: saved.mode });
        }
        if !saved.time.is_finite() || !saved.start_time.is_finite() {
            return Err(SnapshotError::TimeNotFinite {
                time: saved.time,
                start_time: saved.start_time,
            });
        }
        Ok(())
    }

    pub fn serialize(snap: &Snapshot<M::State>) -> Outcome<Vec<u8>> {
        let payload = bincode::serialize(snap)
            .map_err(|e| Fail::error(format!("cannot serialize the FMU state: {e}")))?;
        Ok(state_bytes::wrap(M::GUID, &payload))
    }

    pub fn deserialize(bytes: &[u8]) -> Outcome<Snapshot<M::State>> {
        let payload = state_bytes::unwrap(M::GUID, bytes).map_err(Fail::error)?;
        bincode::deserialize(payload)
            .map_err(|e| Fail::error(format!("serialized FMU state does not decode: {e}")))
    }
}
