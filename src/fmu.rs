//! The gearbox as an FMU model: `gearbox_model::dynamics::Model` behind the `FmuModel` trait.

use crate::coupling_watch::CouplingWatch;
use crate::model_description::{vr, VARIABLES};
use fmi2::number::Num;
use fmi2::uri::{self, UriError};
use fmi2::variables::Values;
use fmi2::{FmuModel, Notice, ResourceDir, ResourceError};
use gearbox_model::description::{CrackLevel, DescriptionError, GearboxDescription};
use gearbox_model::dynamics::{
    Drive, Fidelity, Inputs, LoadConvention, Model, ModelError, ModelOptions, Outputs, State,
    StepError,
};
use gearbox_model::sensors::HistoryError;
use serde::{Deserialize, Serialize};

/// The table position of the variable with value reference `vr::$name`, resolved at compile
/// time (`Values::slot`): the inputs read and the outputs written on every step need no search
/// of the table.
macro_rules! slot {
    ($name:ident) => {
        const { Values::slot(VARIABLES, vr::$name) }
    };
}

/// Why the gearbox FMU refused a call; each variant names the parameter, file or state part at
/// fault. The FMI layer logs the text.
#[derive(Debug, thiserror::Error)]
pub enum GearboxError {
    #[error("the built-in gearbox (gearbox_file is empty): {0}")]
    BuiltIn(#[source] DescriptionError),
    #[error("gearbox_file is empty, so the gearbox is read from resources/gearbox.toml, but {0}")]
    NoResources(#[source] ResourceError),
    #[error("gearbox_file: {0}")]
    GearboxFileUri(#[source] UriError),
    #[error("gearbox_file: {0}")]
    GearboxFile(#[source] DescriptionError),
    #[error("the gearbox has {stages} stage(s); this FMU's outputs name two carriers")]
    StageCount { stages: usize },
    #[error("drive_mode must be 1 or 2, got {0}")]
    DriveMode(i32),
    #[error("load_convention must be 1 or 2, got {0}")]
    LoadConvention(i32),
    #[error("load_torque_slope = {slope:e} N.m.s/rad is above {limit:e}, the most the internal step takes with load_inertia {load_inertia:e} kg.m^2 (load_inertia / internal step); a load this stiff needs a heavier load rotor in the gearbox file")]
    LoadSlope {
        slope: f64,
        limit: f64,
        load_inertia: f64,
    },
    #[error("input_torque_slope = {slope:e} N.m.s/rad is below -{limit:e}, the most the internal step takes with drive_inertia {drive_inertia:e} kg.m^2 (drive_inertia / internal step)")]
    InputSlope {
        slope: f64,
        limit: f64,
        drive_inertia: f64,
    },
    #[error("cannot build the gearbox model: {0}")]
    Build(#[source] ModelError),
    #[error("crack: {0}")]
    Crack(#[source] ModelError),
    #[error("gearbox_file \"{file}\" is a relative path and no resource location was given to resolve it against (use an absolute path or a file:// URI)")]
    RelativeWithoutResources { file: String },
    #[error(
        "gearbox_file \"{file}\" is a relative path, resolved against resources/, but {source}"
    )]
    RelativeBadResources {
        file: String,
        #[source]
        source: ResourceError,
    },
    /// A divergence names the inputs it ran with (issue 14, finding 8).
    #[error("initial outputs with {inputs}: {source}")]
    InitialOutputs {
        inputs: InputsAt,
        #[source]
        source: StepError,
    },
    #[error("{source} (with {inputs})")]
    Step {
        inputs: InputsAt,
        #[source]
        source: StepError,
    },
    /// A communication step above `MAX_SUBSTEPS_PER_STEP` internal steps (issue 14, finding 11).
    #[error("communicationStepSize {} s needs {} internal steps of {} s; one fmi2DoStep takes at most {} (a step of at most {} s with this gearbox): split the step", Num(*h), Num(*substeps), Num(*internal_step), Num(MAX_SUBSTEPS_PER_STEP), Num(MAX_SUBSTEPS_PER_STEP * internal_step))]
    StepTooLong {
        h: f64,
        substeps: f64,
        internal_step: f64,
    },
    /// A restored FMU state that does not fit the built gearbox.
    #[error("its model state {part} has {found} coordinates, this gearbox has {expected}")]
    StateSize {
        part: &'static str,
        found: usize,
        expected: usize,
    },
    #[error("its model state {part} holds a non-finite number")]
    StateNotFinite { part: &'static str },
    #[error("its model time or drive angle is not finite")]
    StateClockNotFinite,
    #[error("its outputs do not fit this gearbox")]
    StateOutputs,
    #[error("{0}")]
    StateFilter(#[from] HistoryError),
}

/// The gearbox model with its state, inputs and outputs of the current step.
pub struct GearboxFmu {
    model: Model,
    state: State,
    outputs: Outputs,
    /// Substeps per step of the anti-alias design last reported to the logger.
    logged_design: Option<usize>,
    /// How the master couples the gearbox: what it has been told once, and the watches on the
    /// exchanged torques (not part of the FMU state: they only decide about warnings).
    usage: Usage,
    notices: Vec<Notice>,
}

/// The warnings about the master's wiring, each raised once per instance.
#[derive(Debug, Clone, Default)]
struct Usage {
    /// `input_speed` at initialization (drive_mode 2: a later change has no effect).
    initial_input_speed_input: f64,
    warned_torque_in_speed_mode: bool,
    warned_speed_in_torque_mode: bool,
    load: CouplingWatch,
    drive: CouplingWatch,
}

/// What evolves in time (the outputs too, so a restored instance reports them at once).
#[derive(Clone, Serialize, Deserialize)]
pub struct GearboxState {
    state: State,
    outputs: Outputs,
}

/// Most internal steps one fmi2DoStep takes. A step is refused up front above it, leaving the
/// instance usable (issue 14, finding 11), so that no single call blocks the host for long: a
/// substep of the default gearbox takes 0.66 us on a quiet machine (issue 14's measurement) to
/// 1.37 us on the shared 2-core one under load (a 10 s step: 2.0 s of wall time,
/// docs/robustness.md), so 1e7 substeps are 7 to 14 s of wall time and 68 s simulated; longer
/// intervals are stepped in pieces.
pub const MAX_SUBSTEPS_PER_STEP: f64 = 1e7;

/// Reads the gearbox: `gearbox_file` (a path or a file:// URI), or when it is empty the built-in
/// gearbox the FMU ships as `resources/gearbox.toml` (without a resource location: the same
/// description compiled in). A relative path is resolved against `resources/`, never against
/// the host's working directory (which the FMU does not know and should not depend on); without
/// a resource location it is refused.
fn load_description(
    file: &str,
    resources: &ResourceDir,
) -> Result<GearboxDescription, GearboxError> {
    if file.is_empty() {
        return match resources {
            Ok(Some(dir)) => GearboxDescription::from_file(&dir.join("gearbox.toml"))
                .map_err(GearboxError::BuiltIn),
            Ok(None) => Ok(GearboxDescription::paper()),
            Err(e) => Err(GearboxError::NoResources(e.clone())),
        };
    }
    let path = uri::path_or_uri(file).map_err(GearboxError::GearboxFileUri)?;
    let path = if path.is_relative() {
        match resources {
            Ok(Some(dir)) => dir.join(path),
            Ok(None) => {
                return Err(GearboxError::RelativeWithoutResources {
                    file: file.to_owned(),
                })
            }
            Err(e) => {
                return Err(GearboxError::RelativeBadResources {
                    file: file.to_owned(),
                    source: e.clone(),
                })
            }
        }
    } else {
        path
    };
    GearboxDescription::from_file(&path).map_err(GearboxError::GearboxFile)
}

fn crack(values: &Values) -> CrackLevel {
    CrackLevel {
        depth_fraction: values.real(VARIABLES, vr::CRACK_DEPTH),
        width: values.real(VARIABLES, vr::CRACK_WIDTH),
        through: values.boolean(VARIABLES, vr::CRACK_THROUGH),
    }
}

/// The inputs a step ran with, as a message names them: a divergence caused by an input names
/// it (issue 14, finding 8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputsAt {
    pub input_speed: f64,
    pub input_torque: f64,
    pub load_torque: f64,
}

impl InputsAt {
    fn of(inputs: &Inputs) -> InputsAt {
        InputsAt {
            input_speed: inputs.input_speed,
            input_torque: inputs.input_torque,
            load_torque: inputs.load_torque,
        }
    }
}

impl std::fmt::Display for InputsAt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "input_speed = {} rad/s, input_torque = {} N.m, load_torque = {} N.m",
            Num(self.input_speed),
            Num(self.input_torque),
            Num(self.load_torque)
        )
    }
}

fn inputs(values: &Values) -> Inputs {
    Inputs {
        input_speed: values.real_at(slot!(INPUT_SPEED)),
        input_torque: values.real_at(slot!(INPUT_TORQUE)),
        load_torque: values.real_at(slot!(LOAD_TORQUE)),
        input_torque_slope: values.real_at(slot!(INPUT_TORQUE_SLOPE)),
        load_torque_slope: values.real_at(slot!(LOAD_TORQUE_SLOPE)),
    }
}

/// The inputs the initial state is built from: in drive_mode 2 the train starts at
/// `initial_input_speed` (from rest by default), whatever `input_speed` holds.
fn starting_inputs(values: &Values, drive: Drive) -> Inputs {
    let mut i = inputs(values);
    if drive == Drive::Torque {
        i.input_speed = values.real(VARIABLES, vr::INITIAL_INPUT_SPEED);
    }
    i
}

fn write_outputs(out: &Outputs, values: &mut Values) {
    let set = |values: &mut Values, slot, x| values.set_real_at(slot, x);
    set(
        values,
        slot!(CARRIER1_ANGULAR_ACCELERATION),
        out.carrier_antialiased_angular_acceleration[0],
    );
    set(
        values,
        slot!(CARRIER2_ANGULAR_ACCELERATION),
        out.carrier_antialiased_angular_acceleration[1],
    );
    set(
        values,
        slot!(CARRIER1_ANGULAR_ACCELERATION_INSTANTANEOUS),
        out.carrier_angular_acceleration[0],
    );
    set(
        values,
        slot!(CARRIER2_ANGULAR_ACCELERATION_INSTANTANEOUS),
        out.carrier_angular_acceleration[1],
    );
    set(values, slot!(ANTIALIAS_DELAY), out.antialias_delay);
    set(values, slot!(INPUT_SHAFT_ANGLE), out.input_shaft_angle);
    set(values, slot!(CARRIER1_ANGLE), out.carrier_angle[0]);
    set(values, slot!(CARRIER2_ANGLE), out.carrier_angle[1]);
    set(values, slot!(HOUSING1_VIBRATION), out.housing_vibration[0]);
    set(
        values,
        slot!(HOUSING1_VIBRATION_INSTANTANEOUS),
        out.housing_vibration_instantaneous[0],
    );
    set(values, slot!(HOUSING2_VIBRATION), out.housing_vibration[1]);
    set(
        values,
        slot!(HOUSING2_VIBRATION_INSTANTANEOUS),
        out.housing_vibration_instantaneous[1],
    );
    set(values, slot!(INPUT_SHAFT_SPEED), out.input_shaft_speed);
    set(values, slot!(OUTPUT_SHAFT_SPEED), out.output_shaft_speed);
    set(values, slot!(INPUT_SHAFT_TORQUE), out.input_shaft_torque);
    set(values, slot!(OUTPUT_SHAFT_TORQUE), out.output_shaft_torque);
    // Mesh order (dynamics::Outputs): stage 1 sun-planet meshes first, planet 1 first.
    set(
        values,
        slot!(SUN1_PLANET1_MESH_STIFFNESS),
        out.mesh_stiffness.first().copied().unwrap_or(0.0),
    );
    set(
        values,
        slot!(SUN1_PLANET1_MESH_FORCE),
        out.mesh_force.first().copied().unwrap_or(0.0),
    );
    set(
        values,
        slot!(CARRIER1_MEAN_ANGULAR_ACCELERATION),
        out.carrier_mean_angular_acceleration[0],
    );
    set(
        values,
        slot!(CARRIER2_MEAN_ANGULAR_ACCELERATION),
        out.carrier_mean_angular_acceleration[1],
    );
}

impl FmuModel for GearboxFmu {
    const MODEL_IDENTIFIER: &'static str = crate::model_description::MODEL_IDENTIFIER;
    const GUID: &'static str = crate::model_description::GUID;
    const VARIABLES: &'static [fmi2::variables::Variable] = crate::model_description::VARIABLES;
    const LOG_CATEGORIES: &'static [&'static str] = crate::model_description::LOG_CATEGORIES;
    type State = GearboxState;
    type Error = GearboxError;

    fn build(values: &Values, resources: &ResourceDir) -> Result<Self, GearboxError> {
        let desc = load_description(values.string(VARIABLES, vr::GEARBOX_FILE), resources)?;
        if desc.stages.len() < 2 {
            return Err(GearboxError::StageCount {
                stages: desc.stages.len(),
            });
        }
        let drive = match values.integer(VARIABLES, vr::DRIVE_MODE) {
            1 => Drive::Speed,
            2 => Drive::Torque,
            other => return Err(GearboxError::DriveMode(other)),
        };
        let fidelity = if values.boolean(VARIABLES, vr::FLEXIBLE_BODIES) {
            Fidelity::Flexible
        } else {
            Fidelity::Rigid
        };
        let load = match values.integer(VARIABLES, vr::LOAD_CONVENTION) {
            1 => LoadConvention::Brake,
            2 => LoadConvention::Signed,
            other => return Err(GearboxError::LoadConvention(other)),
        };
        let options = ModelOptions {
            fidelity,
            drive,
            load,
        };
        let mut model = Model::new(&desc, options, crack(values)).map_err(GearboxError::Build)?;
        model.set_housing_sensor_angle(0, values.real(VARIABLES, vr::HOUSING1_SENSOR_ANGLE));
        model.set_housing_sensor_angle(1, values.real(VARIABLES, vr::HOUSING2_SENSOR_ANGLE));
        let state = model.initial_state(&starting_inputs(values, drive));
        let outputs = model.new_outputs();
        Ok(GearboxFmu {
            model,
            state,
            outputs,
            logged_design: None,
            usage: Usage::default(),
            notices: Vec::new(),
        })
    }

    fn update_parameters(&mut self, values: &Values) -> Result<(), GearboxError> {
        let crack = crack(values);
        if crack != self.model.crack() {
            self.model.set_crack(crack).map_err(GearboxError::Crack)?;
        }
        Ok(())
    }

    fn initialize(&mut self, values: &mut Values, start_time: f64) -> Result<(), GearboxError> {
        let inputs = starting_inputs(values, self.model.options().drive);
        self.state = self.model.initial_state(&inputs);
        self.usage = Usage {
            initial_input_speed_input: values.real(VARIABLES, vr::INPUT_SPEED),
            ..Usage::default()
        };
        self.state.time = start_time;
        // The model reports outputs only from a step; the initial outputs are those one internal
        // step (below 1 us) after the start, computed on copies so the real run starts at t0.
        let mut model = self.model.clone();
        let mut state = self.state.clone();
        let h = model.internal_step();
        model
            .advance(&mut state, &inputs, h, &mut self.outputs)
            .map_err(|source| GearboxError::InitialOutputs {
                inputs: InputsAt::of(&inputs),
                source,
            })?;
        // The filter starts from a history holding the initial value (no step size is known
        // yet): the filtered outputs start at the point values, with no delay.
        let o = &mut self.outputs;
        o.carrier_antialiased_angular_acceleration
            .clone_from(&o.carrier_angular_acceleration);
        o.antialias_delay = 0.0;
        o.housing_vibration
            .clone_from(&o.housing_vibration_instantaneous);
        write_outputs(&self.outputs, values);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, time: f64, h: f64) -> Result<(), GearboxError> {
        let inputs = inputs(values);
        self.check_slopes(&inputs)?;
        self.watch_usage(&inputs, time, h);
        self.state.time = time;
        self.model
            .advance(&mut self.state, &inputs, h, &mut self.outputs)
            .map_err(|source| GearboxError::Step {
                inputs: InputsAt::of(&inputs),
                source,
            })?;
        write_outputs(&self.outputs, values);
        self.note_filter_design(h);
        Ok(())
    }

    fn check_step(&self, h: f64) -> Result<(), GearboxError> {
        let internal_step = self.model.internal_step();
        let substeps = (h / internal_step).ceil();
        if substeps > MAX_SUBSTEPS_PER_STEP {
            return Err(GearboxError::StepTooLong {
                h,
                substeps,
                internal_step,
            });
        }
        Ok(())
    }

    fn take_notices(&mut self) -> Vec<Notice> {
        std::mem::take(&mut self.notices)
    }

    fn state(&self) -> GearboxState {
        GearboxState {
            state: self.state.clone(),
            outputs: self.outputs.clone(),
        }
    }

    fn restore(&mut self, state: &GearboxState) {
        self.state.clone_from(&state.state);
        self.outputs.clone_from(&state.outputs);
    }

    fn check_state(&self, state: &GearboxState) -> Result<(), GearboxError> {
        let (s, mine) = (&state.state, &self.state);
        for (part, theirs, ours) in [
            ("q", &s.q, &mine.q),
            ("v", &s.v, &mine.v),
            ("a", &s.a, &mine.a),
        ] {
            if theirs.len() != ours.len() {
                return Err(GearboxError::StateSize {
                    part,
                    found: theirs.len(),
                    expected: ours.len(),
                });
            }
            if theirs.iter().any(|x| !x.is_finite()) {
                return Err(GearboxError::StateNotFinite { part });
            }
        }
        if !(s.time.is_finite() && s.drive_angle.is_finite()) {
            return Err(GearboxError::StateClockNotFinite);
        }
        self.model.check_sensor_state(&s.sensors)?;
        let o = &state.outputs;
        if o.carrier_angular_acceleration.len() != self.outputs.carrier_angular_acceleration.len()
            || o.carrier_mean_angular_acceleration.len()
                != self.outputs.carrier_mean_angular_acceleration.len()
            || o.carrier_antialiased_angular_acceleration.len()
                != self.outputs.carrier_antialiased_angular_acceleration.len()
            || o.carrier_angle.len() != self.outputs.carrier_angle.len()
            || o.mesh_force.len() != self.outputs.mesh_force.len()
            || o.mesh_stiffness.len() != self.outputs.mesh_stiffness.len()
        {
            return Err(GearboxError::StateOutputs);
        }
        Ok(())
    }
}

impl GearboxFmu {
    /// A logEvents notice when the last step of `h` seconds had the anti-alias filter designed
    /// for a substep count other than the one last reported.
    fn note_filter_design(&mut self, h: f64) {
        let Some(d) = self.model.antialias_design() else {
            return;
        };
        if self.logged_design != Some(d.substeps) {
            self.logged_design = Some(d.substeps);
            let boxed = if d.block == 1 {
                "at the internal step".to_string()
            } else {
                format!(
                    "after a box pre-integration over {} internal steps",
                    d.block
                )
            };
            self.notices.push(Notice::Event(format!(
                "anti-alias filter designed for a step of {h} s: {} internal steps, FIR stages \
                 {} {boxed}, group delay {} s",
                d.substeps,
                d.describe(),
                d.delay(h)
            )));
        }
    }

    /// The largest torque slope a port takes: J / h_internal, so that the slope's damping
    /// c / J stays within the explicit substep's stability (c h_internal / J < 2, here with a
    /// margin of 2). For the default gearbox: load 0.00585 kg.m^2 and drive 0.005 kg.m^2 over
    /// the internal step of about 6.4 us, some 900 and 780 N.m.s/rad.
    fn slope_limits(&self) -> (f64, f64) {
        let shafts = &self.model.description().shafts;
        let h = self.model.internal_step();
        (shafts.drive_inertia / h, shafts.load_inertia / h)
    }

    fn check_slopes(&self, inputs: &Inputs) -> Result<(), GearboxError> {
        let (drive_max, load_max) = self.slope_limits();
        let shafts = &self.model.description().shafts;
        if inputs.load_torque_slope > load_max {
            return Err(GearboxError::LoadSlope {
                slope: inputs.load_torque_slope,
                limit: load_max,
                load_inertia: shafts.load_inertia,
            });
        }
        if -inputs.input_torque_slope > drive_max {
            return Err(GearboxError::InputSlope {
                slope: inputs.input_torque_slope,
                limit: drive_max,
                drive_inertia: shafts.drive_inertia,
            });
        }
        Ok(())
    }

    /// Warnings about the wiring: a torque given in speed mode, a speed given in torque mode,
    /// and an exchanged torque that oscillates near the step rate with a growing amplitude.
    fn watch_usage(&mut self, inputs: &Inputs, time: f64, h: f64) {
        let drive = self.model.options().drive;
        let u = &mut self.usage;
        if drive == Drive::Speed && inputs.input_torque != 0.0 && !u.warned_torque_in_speed_mode {
            u.warned_torque_in_speed_mode = true;
            self.notices.push(Notice::Warning(format!(
                "input_torque = {:e} N.m at t = {time} s is ignored: drive_mode is 1, so the input shaft follows input_speed; set drive_mode = 2 to drive the gearbox by torque (docs/coupling.md)",
                inputs.input_torque
            )));
        }
        if drive == Drive::Torque
            && inputs.input_speed != u.initial_input_speed_input
            && !u.warned_speed_in_torque_mode
        {
            u.warned_speed_in_torque_mode = true;
            self.notices.push(Notice::Warning(format!(
                "input_speed = {:e} rad/s at t = {time} s is ignored: drive_mode is 2, so the drive rotor follows input_torque (and starts at initial_input_speed); feed input_torque instead (docs/coupling.md)",
                inputs.input_speed
            )));
        }
        let shafts = &self.model.description().shafts;
        // The drive port exchanges a torque only in drive_mode 2.
        let ports = [
            (
                true,
                &mut u.load,
                inputs.load_torque,
                self.outputs.output_shaft_speed,
                "load_torque",
                "load_torque_slope",
                inputs.load_torque_slope,
                "load_inertia",
                shafts.load_inertia,
            ),
            (
                drive == Drive::Torque,
                &mut u.drive,
                inputs.input_torque,
                self.outputs.input_shaft_speed,
                "input_torque",
                "input_torque_slope",
                -inputs.input_torque_slope,
                "drive_inertia",
                shafts.drive_inertia,
            ),
        ];
        for (active, watch, torque, speed, name, slope_name, slope_given, j_name, j) in ports {
            if !active {
                continue;
            }
            let Some(f) = watch.observe(torque, speed, j / h) else {
                continue;
            };
            let master = if f.delayed {
                "the one-step delay of a Jacobi master"
            } else {
                "the gearbox stepping before this port's model"
            };
            let limit = f.limit;
            let estimate = format!(
                "; the exchanged torques follow the speeds with {master} and a torque slope of about {:.3e} N.m.s/rad, above {:.3e} N.m.s/rad, the most explicit coupling takes at this step with {j_name} {j:e} kg.m^2 (stable steps: below {:.3e} s; this step: {h:e} s)",
                f.slope.abs(),
                limit,
                h * limit / f.slope.abs()
            );
            let fix = if slope_given != 0.0 {
                format!("{slope_name} is connected ({slope_given:e} N.m.s/rad): check that it is the model's dT/dw at the exchanged speed, or use a smaller communication step")
            } else {
                format!("connect the model's dT/dw to {slope_name}, use a smaller communication step, or a Gauss-Seidel master")
            };
            self.notices.push(Notice::Warning(format!(
                "{name} oscillates near the communication rate (its step-to-step change went from {:.3e} to {:.3e} N.m over {} steps up to t = {time} s, about a mean of {:.3e} N.m): the signature of an unstable explicit coupling with a stiff model at this port{estimate}. To fix it, {fix} (docs/coupling.md, \"Stiff loads and drives\")",
                f.earlier_amplitude, f.amplitude, f.steps, f.mean_torque
            )));
        }
    }
}
