//! The gearbox as an FMU model: `gearbox_model::dynamics::Model` behind the `FmuModel` trait.

use crate::model_description::{vr, VARIABLES};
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
    /// Substeps per step of the anti-alias design last reported to the logger.
    logged_design: Option<usize>,
}

/// What evolves in time (the outputs too, so a restored instance reports them at once).
#[derive(Clone, Serialize, Deserialize)]
pub struct GearboxState {
    state: State,
    outputs: Outputs,
}

/// Reads the gearbox: `gearbox_file` (a path or a file:// URI), or when it is empty the built-in
/// gearbox the FMU ships as `resources/gearbox.toml` (without a resource location: the same
/// description compiled in).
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
    GearboxDescription::from_file(&path).map_err(|e| format!("gearbox_file: {e}"))
}

fn crack(values: &Values) -> CrackLevel {
    CrackLevel {
        depth_fraction: values.real(VARIABLES, vr::CRACK_DEPTH),
        width: values.real(VARIABLES, vr::CRACK_WIDTH),
        through: values.boolean(VARIABLES, vr::CRACK_THROUGH),
    }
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
        out.carrier_antialiased_angular_acceleration[0],
    );
    set(
        values,
        vr::CARRIER2_ANGULAR_ACCELERATION,
        out.carrier_antialiased_angular_acceleration[1],
    );
    set(
        values,
        vr::CARRIER1_ANGULAR_ACCELERATION_INSTANTANEOUS,
        out.carrier_angular_acceleration[0],
    );
    set(
        values,
        vr::CARRIER2_ANGULAR_ACCELERATION_INSTANTANEOUS,
        out.carrier_angular_acceleration[1],
    );
    set(values, vr::ANTIALIAS_DELAY, out.antialias_delay);
    set(values, vr::INPUT_SHAFT_ANGLE, out.input_shaft_angle);
    set(values, vr::CARRIER1_ANGLE, out.carrier_angle[0]);
    set(values, vr::CARRIER2_ANGLE, out.carrier_angle[1]);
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
            logged_design: None,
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
            .map_err(|e| format!("initial outputs: {e}"))?;
        // The filter starts from a history holding the initial value (no step size is known
        // yet): the filtered outputs start at the point values, with no delay.
        let o = &mut self.outputs;
        o.carrier_antialiased_angular_acceleration
            .clone_from(&o.carrier_angular_acceleration);
        o.antialias_delay = 0.0;
        write_outputs(&self.outputs, values);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, time: f64, h: f64) -> Result<(), String> {
        let inputs = inputs(values);
        self.state.time = time;
        self.model
            .advance(&mut self.state, &inputs, h, &mut self.outputs)
            .map_err(|e| e.to_string())?;
        write_outputs(&self.outputs, values);
        Ok(())
    }

    fn drain_log(&mut self, log: &mut dyn FnMut(&str)) {
        let Some(d) = self.model.antialias_design() else {
            return;
        };
        if self.logged_design != Some(d.substeps) {
            self.logged_design = Some(d.substeps);
            let h = self.outputs.antialias_delay / d.delay_substeps() * d.substeps as f64;
            log(&format!(
                "anti-alias filter designed for a step of {h} s: {} internal steps, {} FIR taps \
                 (box pre-integration over {} internal steps), group delay {} s",
                d.substeps,
                d.taps.len(),
                d.block,
                self.outputs.antialias_delay
            ));
        }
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
            return Err("its outputs do not fit this gearbox".into());
        }
        Ok(())
    }
}
