//! The gearbox as an FMU model: `gearbox_model::dynamics::Model` behind the `FmuModel` trait.

use crate::model_description::{vr, VARIABLES};
use fmi2::number::Num;
use fmi2::uri;
use fmi2::variables::Values;
use fmi2::{FmuModel, ResourceDir};
use gearbox_model::description::{CrackLevel, GearboxDescription};
use gearbox_model::dynamics::{Drive, Fidelity, Inputs, Model, ModelOptions, Outputs, State};
use serde::{Deserialize, Serialize};

/// The gearbox model with its state, inputs and outputs of the current step.
pub struct GearboxFmu {
    model: Model,
    state: State,
    outputs: Outputs,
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
fn load_description(file: &str, resources: &ResourceDir) -> Result<GearboxDescription, String> {
    if file.is_empty() {
        return match resources {
            Ok(Some(dir)) => {
                let path = dir.join("gearbox.toml");
                GearboxDescription::from_file(&path)
                    .map_err(|e| format!("the built-in gearbox (gearbox_file is empty): {e}"))
            }
            Ok(None) => Ok(GearboxDescription::paper()),
            Err(e) => Err(format!(
                "gearbox_file is empty, so the gearbox is read from resources/gearbox.toml, but {e}"
            )),
        };
    }
    let path = uri::path_or_uri(file).map_err(|e| format!("gearbox_file: {e}"))?;
    let path = if path.is_relative() {
        match resources {
            Ok(Some(dir)) => dir.join(path),
            Ok(None) => {
                return Err(format!(
                    "gearbox_file \"{file}\" is a relative path and no resource location was given to resolve it against (use an absolute path or a file:// URI)"
                ))
            }
            Err(e) => {
                return Err(format!(
                    "gearbox_file \"{file}\" is a relative path, resolved against resources/, but {e}"
                ))
            }
        }
    } else {
        path
    };
    GearboxDescription::from_file(&path).map_err(|e| format!("gearbox_file: {e}"))
}

fn crack(values: &Values) -> CrackLevel {
    CrackLevel {
        depth_fraction: values.real(VARIABLES, vr::CRACK_DEPTH),
        width: values.real(VARIABLES, vr::CRACK_WIDTH),
        through: values.boolean(VARIABLES, vr::CRACK_THROUGH),
    }
}

/// The inputs as a message names them: a divergence caused by an input names it (issue 14,
/// finding 8).
fn inputs_text(inputs: &Inputs) -> String {
    format!(
        "input_speed = {} rad/s, input_torque = {} N.m, load_torque = {} N.m",
        Num(inputs.input_speed),
        Num(inputs.input_torque),
        Num(inputs.load_torque)
    )
}

fn inputs(values: &Values) -> Inputs {
    Inputs {
        input_speed: values.real(VARIABLES, vr::INPUT_SPEED),
        input_torque: values.real(VARIABLES, vr::INPUT_TORQUE),
        load_torque: values.real(VARIABLES, vr::LOAD_TORQUE),
    }
}

fn write_outputs(out: &Outputs, values: &mut Values) {
    let set = |values: &mut Values, r, x| values.set_real(VARIABLES, r, x);
    set(
        values,
        vr::CARRIER1_ANGULAR_ACCELERATION,
        out.carrier_angular_acceleration[0],
    );
    set(
        values,
        vr::CARRIER2_ANGULAR_ACCELERATION,
        out.carrier_angular_acceleration[1],
    );
    set(values, vr::INPUT_SHAFT_SPEED, out.input_shaft_speed);
    set(values, vr::OUTPUT_SHAFT_SPEED, out.output_shaft_speed);
    set(values, vr::INPUT_SHAFT_TORQUE, out.input_shaft_torque);
    set(values, vr::OUTPUT_SHAFT_TORQUE, out.output_shaft_torque);
    // Mesh order (dynamics::Outputs): stage 1 sun-planet meshes first, planet 1 first.
    set(
        values,
        vr::SUN1_PLANET1_MESH_STIFFNESS,
        out.mesh_stiffness.first().copied().unwrap_or(0.0),
    );
    set(
        values,
        vr::SUN1_PLANET1_MESH_FORCE,
        out.mesh_force.first().copied().unwrap_or(0.0),
    );
    set(
        values,
        vr::CARRIER1_MEAN_ANGULAR_ACCELERATION,
        out.carrier_mean_angular_acceleration[0],
    );
    set(
        values,
        vr::CARRIER2_MEAN_ANGULAR_ACCELERATION,
        out.carrier_mean_angular_acceleration[1],
    );
}

impl FmuModel for GearboxFmu {
    const MODEL_IDENTIFIER: &'static str = crate::model_description::MODEL_IDENTIFIER;
    const GUID: &'static str = crate::model_description::GUID;
    const VARIABLES: &'static [fmi2::variables::Variable] = crate::model_description::VARIABLES;
    const LOG_CATEGORIES: &'static [&'static str] = crate::model_description::LOG_CATEGORIES;
    type State = GearboxState;

    fn build(values: &Values, resources: &ResourceDir) -> Result<Self, String> {
        let desc = load_description(values.string(VARIABLES, vr::GEARBOX_FILE), resources)?;
        if desc.stages.len() < 2 {
            return Err(format!(
                "the gearbox has {} stage(s); this FMU's outputs name two carriers",
                desc.stages.len()
            ));
        }
        let drive = match values.integer(VARIABLES, vr::DRIVE_MODE) {
            1 => Drive::Speed,
            2 => Drive::Torque,
            other => return Err(format!("drive_mode must be 1 or 2, got {other}")),
        };
        let fidelity = if values.boolean(VARIABLES, vr::FLEXIBLE_BODIES) {
            Fidelity::Flexible
        } else {
            Fidelity::Rigid
        };
        let model = Model::new(&desc, ModelOptions { fidelity, drive }, crack(values))
            .map_err(|e| format!("cannot build the gearbox model: {e}"))?;
        let state = model.initial_state(&inputs(values));
        let outputs = model.new_outputs();
        Ok(GearboxFmu {
            model,
            state,
            outputs,
        })
    }

    fn update_parameters(&mut self, values: &Values) -> Result<(), String> {
        let crack = crack(values);
        if crack != self.model.crack() {
            self.model
                .set_crack(crack)
                .map_err(|e| format!("crack: {e}"))?;
        }
        Ok(())
    }

    fn initialize(&mut self, values: &mut Values, start_time: f64) -> Result<(), String> {
        let inputs = inputs(values);
        self.state = self.model.initial_state(&inputs);
        self.state.time = start_time;
        // The model reports outputs only from a step; the initial outputs are those one internal
        // step (below 1 us) after the start, computed on copies so the real run starts at t0.
        let mut model = self.model.clone();
        let mut state = self.state.clone();
        let h = model.internal_step();
        model
            .advance(&mut state, &inputs, h, &mut self.outputs)
            .map_err(|e| format!("initial outputs with {}: {e}", inputs_text(&inputs)))?;
        write_outputs(&self.outputs, values);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, time: f64, h: f64) -> Result<(), String> {
        let inputs = inputs(values);
        self.state.time = time;
        self.model
            .advance(&mut self.state, &inputs, h, &mut self.outputs)
            .map_err(|e| format!("{e} (with {})", inputs_text(&inputs)))?;
        write_outputs(&self.outputs, values);
        Ok(())
    }

    fn check_step(&self, h: f64) -> Result<(), String> {
        let substeps = (h / self.model.internal_step()).ceil();
        if substeps > MAX_SUBSTEPS_PER_STEP {
            return Err(format!(
                "communicationStepSize {} s needs {} internal steps of {} s; one fmi2DoStep takes at most {} (a step of at most {} s with this gearbox): split the step",
                Num(h),
                Num(substeps),
                Num(self.model.internal_step()),
                Num(MAX_SUBSTEPS_PER_STEP),
                Num(MAX_SUBSTEPS_PER_STEP * self.model.internal_step())
            ));
        }
        Ok(())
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

    fn check_state(&self, state: &GearboxState) -> Result<(), String> {
        let (s, mine) = (&state.state, &self.state);
        for (name, theirs, ours) in [
            ("q", &s.q, &mine.q),
            ("v", &s.v, &mine.v),
            ("a", &s.a, &mine.a),
        ] {
            if theirs.len() != ours.len() {
                return Err(format!(
                    "its model state {name} has {} coordinates, this gearbox has {}",
                    theirs.len(),
                    ours.len()
                ));
            }
            if theirs.iter().any(|x| !x.is_finite()) {
                return Err(format!("its model state {name} holds a non-finite number"));
            }
        }
        if !(s.time.is_finite() && s.drive_angle.is_finite()) {
            return Err("its model time or drive angle is not finite".into());
        }
        let o = &state.outputs;
        if o.carrier_angular_acceleration.len() != self.outputs.carrier_angular_acceleration.len()
            || o.carrier_mean_angular_acceleration.len()
                != self.outputs.carrier_mean_angular_acceleration.len()
            || o.mesh_force.len() != self.outputs.mesh_force.len()
            || o.mesh_stiffness.len() != self.outputs.mesh_stiffness.len()
        {
            return Err("its outputs do not fit this gearbox".into());
        }
        Ok(())
    }
}
