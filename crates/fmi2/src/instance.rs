//! One FMU instance: the state machine, the variable checks, stepping and FMU states, in safe
//! Rust. The `extern "C"` layer (`entry.rs`) only turns pointers into slices and strings.

use super::logger::Logger;
use super::mode::Mode;
use super::model::{FmuModel, Notice, ResourceDir};
use super::number::Num;
use super::state_bytes;
use super::types::fmi2Status;
use super::variables::{Causality, Kind, Value, Values, Variability, Variable, VariableIndex};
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
pub fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// Fraction of the step that a communication point may be off (issue 14, finding 6): rounding
/// of a master's clock is a few ulps of t, far below this; a repeated or skipped step is off by
/// the whole step. So `time_tolerance` holds for steps longer than 1000 x it, and shorter
/// steps get a tolerance of 1e-3 of their own length.
const STEP_TOLERANCE: f64 = 1e-3;

/// The tolerance on a communication point for a step of `h` at the FMU's time `t`: at most
/// `time_tolerance(t)` and `STEP_TOLERANCE` x h, but never below 4 ulps of t (a clock whose
/// resolution is coarser than that cannot be matched more closely).
pub fn point_tolerance(t: f64, h: f64) -> f64 {
    let rounding = 4.0 * f64::EPSILON * t.abs();
    time_tolerance(t).min(STEP_TOLERANCE * h).max(rounding)
}

/// The checks every DoStep makes before it steps (FMI 2.0 and 3.0 alike): a positive, finite
/// step `h` from the FMU's own `time` (`t` within `point_tolerance`), ending after `time`.
pub fn check_step(time: f64, t: f64, h: f64) -> Outcome {
    if !(h > 0.0 && h.is_finite()) {
        return Err(Fail::error(format!(
            "communicationStepSize must be positive and finite, got {}",
            Num(h)
        )));
    }
    if !t.is_finite() || (t - time).abs() > point_tolerance(time, h) {
        return Err(Fail::error(format!(
            "currentCommunicationPoint {} s is not the FMU's time {} s (tolerance {} s for a step of {} s)",
            Num(t),
            Num(time),
            Num(point_tolerance(time, h)),
            Num(h)
        )));
    }
    // The clock never goes back (issue 14, finding 6): a step that would end at or before
    // the FMU's time is refused, so every accepted step moves it forward.
    if t + h <= time {
        return Err(Fail::error(format!(
            "a step of {} s from {} s does not move the clock past the FMU's time {} s",
            Num(h),
            Num(t),
            Num(time)
        )));
    }
    Ok(())
}

/// The unit as a message prints it after a number: nothing for the dimensionless unit "1",
/// which would read as a second number ("crack_depth = 2 1").
fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() || unit == "1" {
        String::new()
    } else {
        format!(" {unit}")
    }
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
    #[error("its time is not a finite number (time {time} s, start time {start_time} s, last successful time {last_successful_time} s)")]
    TimeNotFinite {
        time: f64,
        start_time: f64,
        last_successful_time: f64,
    },
    /// A value the API would refuse (out of range, not finite, a NUL): `message` says which,
    /// as fmi2Set* would (issue 14, finding 12).
    #[error("{message}")]
    InvalidValue {
        variable: &'static str,
        message: String,
    },
    #[error("its mode is {mode:?}, which this FMU never enters")]
    NeverEnteredMode { mode: Mode },
    #[error("its mode is {mode:?} but it says the model is not initialized")]
    NotInitialized { mode: Mode },
    #[error("it holds a model state but not the parameters it was built from")]
    NoBuiltFrom,
    #[error("its model was built from {found} fixed parameters, this FMU has {expected}")]
    BuiltFromCount { found: usize, expected: usize },
    #[error("the parameters its model was built from: {0}")]
    BuiltFrom(Box<SnapshotError>),
    #[error("its time {} s or last successful time {} s is before its start time {} s", Num(*time), Num(*last_successful_time), Num(*start_time))]
    TimeBeforeStart {
        time: f64,
        last_successful_time: f64,
        start_time: f64,
    },
    #[error("its stop time {} s is before its start time {} s", Num(*stop), Num(*start))]
    StopBeforeStart { stop: f64, start: f64 },
}

pub struct Instance<M: FmuModel> {
    pub logger: Logger,
    state: InstanceState,
    resources: ResourceDir,
    model: Option<M>,
    /// fmi2GetString's results, valid until the next fmi2GetString on this instance.
    strings: Vec<CString>,
    /// The calculated values (`calculated`) before the current step, to put back if the step
    /// failed or produced NaN or Inf.
    previous_outputs: Vec<Value>,
    /// Table positions of the calculated variables (outputs, locals, calculated parameters):
    /// what a step writes, so what is saved before it and checked after it. Only these, not the
    /// whole table: the copy of every value and the scan cost about 1 400 instructions a step of
    /// the gearbox (callgrind, docs/performance.md).
    calculated: Vec<usize>,
    /// An input changed since the outputs were computed (direct feedthrough on the next get).
    inputs_changed: bool,
    /// Where each value reference sits in `M::VARIABLES`.
    index: VariableIndex,
}

impl<M: FmuModel> Instance<M> {
    pub fn new(logger: Logger, resources: ResourceDir) -> Instance<M> {
        let state = InstanceState::start(M::VARIABLES);
        let calculated: Vec<usize> = (0..M::VARIABLES.len())
            .filter(|&i| Self::calculated(&M::VARIABLES[i]))
            .collect();
        Instance {
            logger,
            // One slot per calculated value from the start (the table never changes size).
            previous_outputs: calculated
                .iter()
                .map(|&i| state.values.values[i].clone())
                .collect(),
            calculated,
            state,
            resources,
            model: None,
            strings: Vec::new(),
            inputs_changed: false,
            index: VariableIndex::new(M::VARIABLES),
        }
    }

    /// The state-machine mode (FMI 2.0, 4.2.4).
    pub fn mode(&self) -> Mode {
        self.state.mode
    }

    /// The FMU's time: the end of the last step (the start time before the first).
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// Every variable's current value, in table order (outputs as of the last step).
    pub fn values(&self) -> &Values {
        &self.state.values
    }

    /// The FMU's stop time, if the importer gave one.
    pub fn stop_time(&self) -> Option<f64> {
        self.state.stop_time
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
        self.check_outputs_finite(|| "the initial outputs".to_owned())?;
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

    /// Refuses NaN or Inf in a calculated value; `when` names the moment (built only on a
    /// refusal: the check runs after every step).
    fn check_outputs_finite(&self, when: impl Fn() -> String) -> Outcome {
        for &i in &self.calculated {
            if let Value::Real(x) = &self.state.values.values[i] {
                if !x.is_finite() {
                    return Err(Fail::error(format!(
                        "{}: {} = {x} at t = {} s; the integration diverged",
                        when(),
                        M::VARIABLES[i].name,
                        self.state.time
                    )));
                }
            }
        }
        Ok(())
    }

    /// Keeps the calculated values before a step (`previous_outputs`).
    fn save_outputs(&mut self) {
        let values = &self.state.values.values;
        for (p, &i) in self.previous_outputs.iter_mut().zip(&self.calculated) {
            p.clone_from(&values[i]);
        }
    }

    /// Puts back the calculated values `save_outputs` kept.
    fn restore_outputs(&mut self) {
        let values = &mut self.state.values.values;
        for (p, &i) in self.previous_outputs.iter().zip(&self.calculated) {
            values[i].clone_from(p);
        }
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Outcome {
        if !start.is_finite() {
            return Err(Fail::error(format!(
                "startTime must be finite, got {}",
                Num(start)
            )));
        }
        if let Some(stop) = stop {
            if stop.is_nan() || stop < start {
                return Err(Fail::error(format!(
                    "stopTime {} must not be before startTime {}",
                    Num(stop),
                    Num(start)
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

    fn variable(&self, vr: u32) -> Outcome<(usize, &'static Variable)> {
        let i = self
            .index
            .position(vr)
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
    fn resolve(&self, vrs: &[u32], kind: Kind) -> Outcome {
        for &vr in vrs {
            let (_, v) = self.variable(vr)?;
            Self::check_kind(v, vr, kind)?;
        }
        Ok(())
    }

    /// Is `v` computed by the model (an output or calculated value), not set by the master?
    fn calculated(v: &Variable) -> bool {
        !matches!(v.causality, Causality::Parameter | Causality::Input)
    }

    /// fmi2Get*: `write(k, value)` receives the value of `vrs[k]`. Parameters and inputs read
    /// back as set, also when the model cannot be built; a calculated value needs the model:
    /// in initialization mode it is computed first, after a failed initialization it is refused.
    pub fn get(
        &mut self,
        vrs: &[u32],
        kind: Kind,
        mut write: impl FnMut(usize, &Value),
    ) -> Outcome {
        self.resolve(vrs, kind)?;
        let calculated = vrs
            .iter()
            .filter_map(|&vr| self.index.position(vr))
            .map(|i| &M::VARIABLES[i])
            .find(|v| Self::calculated(v));
        if let Some(v) = calculated {
            if self.state.mode == Mode::InitializationMode {
                self.refresh_initial()?;
            } else if self.state.needs_init || self.model.is_none() {
                return Err(Fail::error(format!(
                    "{} has no value: the model was never initialized (fmi2ExitInitializationMode failed)",
                    v.name
                )));
            } else if self.inputs_changed {
                // Outputs with a direct dependency on an input follow it at once (the
                // ModelStructure's declared dependencies); other outputs are left as they were.
                let model = self.model.as_ref().expect("checked above");
                model.direct_feedthrough(&mut self.state.values);
                self.inputs_changed = false;
            }
        }
        for (k, &vr) in vrs.iter().enumerate() {
            let i = self.index.position(vr).expect("resolved");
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
                    return Err(Fail::error(format!(
                        "{} must be finite, got {}",
                        v.name,
                        Num(*x)
                    )));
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
        let unit = unit_suffix(v.unit);
        if let Some(min) = v.min {
            if x < min {
                return Err(Fail::error(format!(
                    "{} = {}{unit} is below its minimum {}{unit}",
                    v.name,
                    Num(x),
                    Num(min)
                )));
            }
        }
        if let Some(max) = v.max {
            if x > max {
                return Err(Fail::error(format!(
                    "{} = {}{unit} is above its maximum {}{unit}",
                    v.name,
                    Num(x),
                    Num(max)
                )));
            }
        }
        Ok(())
    }

    /// fmi2Set*: every value is checked before any is stored; in step mode changed tunable
    /// parameters reach the model at once (so a bad combination is refused here, not later).
    /// `value_at(k)` is the value for `vrs[k]`.
    pub fn set(&mut self, vrs: &[u32], kind: Kind, value_at: impl Fn(usize) -> Value) -> Outcome {
        self.resolve(vrs, kind)?;
        for (k, &vr) in vrs.iter().enumerate() {
            let (_, v) = self.variable(vr)?;
            self.check_settable(v)?;
            Self::check_value(v, &value_at(k))?;
        }
        // The values before this call, kept only when a parameter changes (the model may then
        // refuse it): taken before anything is stored, so a refusal puts back the inputs of the
        // same call too (issue 14, finding 10).
        let parameter_changes = vrs.iter().enumerate().any(|(k, &vr)| {
            self.variable(vr).is_ok_and(|(i, v)| {
                v.causality == Causality::Parameter && self.state.values.values[i] != value_at(k)
            })
        });
        let before = parameter_changes.then(|| self.state.values.clone());
        for (k, &vr) in vrs.iter().enumerate() {
            let (i, v) = self.variable(vr)?;
            let value = value_at(k);
            if v.causality == Causality::Input && self.state.values.values[i] != value {
                self.inputs_changed = true;
            }
            if v.causality == Causality::Parameter && self.state.values.values[i] != value {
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
        check_step(self.state.time, t, h)?;
        if let Some(stop) = self.state.stop_time {
            if t + h > stop + time_tolerance(stop) {
                self.state.mode = Mode::StepFailed;
                self.state.terminated = true;
                self.state.last_successful_time = self.state.time;
                self.state.last_step_status = fmi2Status::fmi2Discard as i32;
                return Err(Fail::discard(format!(
                    "a step from {} s by {} s would pass stopTime {} s",
                    Num(t),
                    Num(h),
                    Num(stop)
                )));
            }
        }
        let model = self.model.as_mut().expect("built in step mode");
        // A step the model cannot take in bounded time is refused before anything changes, so
        // the instance stays usable (issue 14, finding 11).
        model.check_step(h).map_err(Fail::error)?;
        self.save_outputs();
        // Step from the master's clock (within the tolerance above) by exactly its h.
        let model = self.model.as_mut().expect("built in step mode");
        let stepped = model.do_step(&mut self.state.values, t, h);
        self.log_notices();
        if let Err(e) = stepped {
            self.restore_outputs();
            self.state.mode = Mode::Error;
            return Err(Fail::error(e));
        }
        let end = t + h;
        if let Err(fail) = self.check_outputs_finite(|| format!("the step to {end} s")) {
            self.restore_outputs();
            self.state.mode = Mode::Error;
            return Err(fail);
        }
        self.state.time = end;
        self.state.last_successful_time = end;
        self.state.last_step_status = fmi2Status::fmi2OK as i32;
        self.inputs_changed = false;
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
                    // The model the state belongs to is the one built from `built_from`, which in
                    // initialization mode may differ from the fixed parameters set since
                    // (issue 14, findings 4 and 7); the next initialization rebuilds if they do.
                    let built_from = snap
                        .instance
                        .built_from
                        .as_deref()
                        .expect("checked with the model");
                    let values = Self::with_fixed_parameters(&snap.instance.values, built_from);
                    fresh = Some(M::build(&values, &self.resources).map_err(Fail::error)?);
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
        // The snapshot's outputs may predate an input set just before it was taken.
        self.inputs_changed = true;
        self.logger.log(
            fmi2Status::fmi2OK,
            &format!(
                "FMU state restored at t = {} s ({:?})",
                self.state.time, self.state.mode
            ),
        );
        Ok(())
    }

    /// `values` with the fixed parameters replaced, in `fixed_parameters` order.
    fn with_fixed_parameters(values: &Values, fixed: &[Value]) -> Values {
        let mut values = values.clone();
        let slots = M::VARIABLES
            .iter()
            .zip(values.values.iter_mut())
            .filter(|(v, _)| {
                v.causality == Causality::Parameter && v.variability != Variability::Tunable
            });
        for ((_, slot), x) in slots.zip(fixed) {
            slot.clone_from(x);
        }
        values
    }

    /// Does `value` fit `v` as if the master had set it: the type, and for parameters and
    /// inputs the range, finiteness and no NUL (`check_value`); a calculated value is finite
    /// and NUL-free.
    fn check_restored(v: &'static Variable, value: &Value) -> Result<(), SnapshotError> {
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
        let checked = if Self::calculated(v) {
            match value {
                Value::Real(x) if !x.is_finite() => {
                    Err(Fail::error(format!("{} is not finite ({x})", v.name)))
                }
                Value::String(s) if s.contains('\0') => {
                    Err(Fail::error(format!("{} contains a NUL character", v.name)))
                }
                _ => Ok(()),
            }
        } else {
            Self::check_value(v, value)
        };
        checked.map_err(|f| SnapshotError::InvalidValue {
            variable: v.name,
            message: f.message,
        })
    }

    /// What a snapshot must satisfy whatever its origin (a deserialized state may have been
    /// edited with its checksum recomputed, issue 14 finding 12): every value as if set
    /// through the API, the fixed parameters its model was built from likewise, a mode the
    /// instance can be in, a model state exactly in the modes that have a built model, times
    /// in order.
    fn check_snapshot(snap: &Snapshot<M::State>) -> Result<(), SnapshotError> {
        let saved = &snap.instance;
        if saved.values.values.len() != M::VARIABLES.len() {
            return Err(SnapshotError::ValueCount {
                found: saved.values.values.len(),
                expected: M::VARIABLES.len(),
            });
        }
        for (v, value) in M::VARIABLES.iter().zip(&saved.values.values) {
            Self::check_restored(v, value)?;
        }
        // fmi2DoStep is synchronous: no instance is ever in these modes, and one restored into
        // StepInProgress could never be freed or reset.
        if matches!(saved.mode, Mode::StepInProgress | Mode::StepCanceled) {
            return Err(SnapshotError::NeverEnteredMode { mode: saved.mode });
        }
        let stepping = matches!(
            saved.mode,
            Mode::StepComplete | Mode::StepFailed | Mode::Terminated
        );
        if stepping && snap.model.is_none() {
            return Err(SnapshotError::NoModelState { mode: saved.mode });
        }
        if stepping && saved.needs_init {
            return Err(SnapshotError::NotInitialized { mode: saved.mode });
        }
        if snap.model.is_some() {
            let fixed: Vec<&'static Variable> = M::VARIABLES
                .iter()
                .filter(|v| {
                    v.causality == Causality::Parameter && v.variability != Variability::Tunable
                })
                .collect();
            let built_from = saved
                .built_from
                .as_ref()
                .ok_or(SnapshotError::NoBuiltFrom)?;
            if built_from.len() != fixed.len() {
                return Err(SnapshotError::BuiltFromCount {
                    found: built_from.len(),
                    expected: fixed.len(),
                });
            }
            for (v, value) in fixed.into_iter().zip(built_from) {
                Self::check_restored(v, value)
                    .map_err(|e| SnapshotError::BuiltFrom(Box::new(e)))?;
            }
        }
        let times = [saved.time, saved.start_time, saved.last_successful_time];
        if times.iter().any(|t| !t.is_finite()) {
            return Err(SnapshotError::TimeNotFinite {
                time: saved.time,
                start_time: saved.start_time,
                last_successful_time: saved.last_successful_time,
            });
        }
        if saved.time < saved.start_time || saved.last_successful_time < saved.start_time {
            return Err(SnapshotError::TimeBeforeStart {
                time: saved.time,
                last_successful_time: saved.last_successful_time,
                start_time: saved.start_time,
            });
        }
        if let Some(stop) = saved.stop_time {
            if stop.is_nan() || stop < saved.start_time {
                return Err(SnapshotError::StopBeforeStart {
                    stop,
                    start: saved.start_time,
                });
            }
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
