//! Stepping: each communication step is cut into n = ceil(h / h_max) equal substeps of
//! velocity Verlet (kick-drift-kick); the velocity-dependent forces (damping, Coriolis) of the
//! end-of-substep evaluation use the half-step velocity, so there is one force evaluation per
//! substep and the scheme stays explicit. Inside a communication step the closing half kick of
//! a substep and the opening one of the next are applied as one full kick (the same scheme,
//! leapfrog form).

use super::ports::Exchange;
use super::{Drive, Inputs, Model, Outputs, State, StepError};

/// Largest plausible angular speed of any body, rad/s (about 95 000 rpm).
const ABSURD_SPEED: f64 = 1e4;

impl Model {
    /// Advances `state` by `h` seconds with `inputs` held, writing `out`. No allocation.
    /// On divergence the state is left as it was before the call.
    pub fn advance(
        &mut self,
        state: &mut State,
        inputs: &Inputs,
        h: f64,
        out: &mut Outputs,
    ) -> Result<(), StepError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(StepError::BadStep(format!(
                "step must be positive and finite, got {h}"
            )));
        }
        let n = self.core.asm.layout.len;
        if state.q.len() != n || state.v.len() != n || state.a.len() != n {
            return Err(StepError::BadStep(format!(
                "the state has {} coordinates, this model {n}",
                state.q.len()
            )));
        }
        let subs = (h / self.h_max).ceil().max(1.0);
        if subs > 1e9 {
            return Err(StepError::BadStep(format!(
                "step {h} s needs more than 1e9 internal steps"
            )));
        }
        self.saved.0.copy_from_slice(&state.q);
        self.saved.1.copy_from_slice(&state.v);
        self.saved.2.copy_from_slice(&state.a);
        let drive = self.core.asm.layout.drive;
        if self.options.drive == Drive::Speed {
            state.v[drive] = inputs.input_speed;
        }
        // The speeds the master passed on to the drive and the load at the start of the step.
        let exchange = Exchange::of(&self.core.asm.layout, &state.v);
        let dt = h / subs;
        let half = 0.5 * dt;
        let sc = &mut self.scratch;
        sc.load(&state.q, &state.v, &state.a);
        // Kick-drift-kick with the closing half kick of each substep fused with the opening one
        // of the next (a full kick), and that kick with the next drift: one pass over the
        // coordinates per substep. Each evaluation stands for one substep (its window).
        let steps = subs as u64;
        for ((qi, vi), ai) in sc.q[..n].iter_mut().zip(&mut sc.v[..n]).zip(&sc.a[..n]) {
            *vi += half * ai;
            *qi += dt * *vi;
        }
        for i in 1..=steps {
            self.core.accelerations(inputs, &exchange, dt, sc);
            if i == steps {
                for (vi, ai) in sc.v[..n].iter_mut().zip(&sc.a[..n]) {
                    *vi += half * ai;
                }
            } else {
                for ((qi, vi), ai) in sc.q[..n].iter_mut().zip(&mut sc.v[..n]).zip(&sc.a[..n]) {
                    *vi += dt * ai;
                    *qi += dt * *vi;
                }
            }
        }
        sc.store(&mut state.q, &mut state.v, &mut state.a);
        let (q, v) = (&state.q, &state.v);
        if let Err(what) = self.check(q, v) {
            let time = state.time + h;
            state.q.copy_from_slice(&self.saved.0);
            state.v.copy_from_slice(&self.saved.1);
            state.a.copy_from_slice(&self.saved.2);
            return Err(StepError::Diverged { time, what });
        }
        state.time += h;
        state.drive_angle = state.q[drive];
        self.write_outputs(state, h, out);
        Ok(())
    }

    /// Recomputes `state.a` (and the outputs' scratch) after `state.q` or `state.v` were edited,
    /// so that the next `advance` starts from consistent accelerations.
    pub fn refresh(&mut self, state: &mut State, inputs: &Inputs) {
        if self.options.drive == Drive::Speed {
            state.v[self.core.asm.layout.drive] = inputs.input_speed;
        }
        self.scratch.load(&state.q, &state.v, &state.a);
        let exchange = Exchange::of(&self.core.asm.layout, &state.v);
        // The state's own instant: stiffnesses at the point (no substep to average over).
        self.core
            .accelerations(inputs, &exchange, 0.0, &mut self.scratch);
        self.scratch.store(&mut state.q, &mut state.v, &mut state.a);
    }

    /// Finds non-finite numbers and absurd deflections or speeds.
    fn check(&self, q: &[f64], v: &[f64]) -> Result<(), String> {
        if let Some(i) = q.iter().chain(v).position(|x| !x.is_finite()) {
            return Err(format!("coordinate {} is not finite", i % q.len()));
        }
        // The scratch still holds the q just stored into the state.
        let asm = &self.core.asm;
        if let Some((s, d)) = asm
            .springs
            .first_over(&self.scratch.q, &asm.deflection_limit)
        {
            return Err(format!(
                "spring {s} deflects by {d:e} (more than the plausible {:e})",
                asm.deflection_limit[s]
            ));
        }
        if let Some(i) = v.iter().position(|x| x.abs() > ABSURD_SPEED) {
            return Err(format!(
                "coordinate {i} moves at {:e} (more than {ABSURD_SPEED} rad/s or m/s)",
                v[i]
            ));
        }
        Ok(())
    }

    /// Outputs after a step of `h` seconds; `self.saved.1` still holds the speeds before it.
    fn write_outputs(&self, state: &State, h: f64, out: &mut Outputs) {
        let asm = &self.core.asm;
        let l = &asm.layout;
        for (o, st) in out.carrier_angular_acceleration.iter_mut().zip(&l.stages) {
            *o = state.a[st.carrier()[2]];
        }
        for (o, st) in out
            .carrier_mean_angular_acceleration
            .iter_mut()
            .zip(&l.stages)
        {
            let c = st.carrier()[2];
            *o = (state.v[c] - self.saved.1[c]) / h;
        }
        out.input_shaft_speed = state.v[l.drive];
        out.output_shaft_speed = state.v[l.load];
        out.input_shaft_torque = self.scratch.spring_force[asm.input_shaft];
        out.output_shaft_torque = self.scratch.spring_force[asm.output_shaft];
        for (i, m) in asm.meshes.iter().enumerate() {
            out.mesh_force[i] = self.scratch.spring_force[m.spring];
            out.mesh_stiffness[i] = self.scratch.k[m.spring];
        }
    }
}
