//! Stepping: each communication step is cut into n = ceil(h / h_max) equal substeps of
//! velocity Verlet (kick-drift-kick); the velocity-dependent forces (damping, Coriolis) of the
//! end-of-substep evaluation use the half-step velocity, so there is one force evaluation per
//! substep and the scheme stays explicit. Inside a communication step the closing half kick of
//! a substep and the opening one of the next are applied as one full kick (the same scheme,
//! leapfrog form).

use super::error::{Divergence, StepError};
use super::interface::{Drive, Inputs, Outputs, State};
use super::model::Model;
use super::ports::Exchange;
use crate::sensors::{tachometer, FilterBank};

/// Largest plausible angular speed of any body, rad/s (about 95 000 rpm).
const ABSURD_SPEED: f64 = 1e4;

/// Most internal steps one communication step may take (a longer step is refused rather than
/// run for hours).
const MAX_SUBSTEPS: f64 = 1e9;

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
            return Err(StepError::BadStep { step: h });
        }
        let n = self.rhs.asm.layout.len;
        if state.q.len() != n || state.v.len() != n || state.a.len() != n {
            let got = [state.q.len(), state.v.len(), state.a.len()];
            return Err(StepError::StateSize {
                got: got.into_iter().find(|&len| len != n).unwrap_or(n),
                expected: n,
            });
        }
        let subs = (h / self.h_max).ceil().max(1.0);
        if subs > MAX_SUBSTEPS {
            return Err(StepError::TooManySubsteps {
                step: h,
                internal_step: self.h_max,
                substeps: subs,
                max: MAX_SUBSTEPS,
            });
        }
        // Long steps round the count up so the filter's blocks end on the step (sensors).
        let subs = FilterBank::substeps_for(subs as usize);
        let held = (&state.a[..], &state.q[..], &self.scratch.spring_force[..]);
        self.sensors
            .begin(&mut state.sensors, subs, held)
            .map_err(|source| StepError::Filter { step: h, source })?;
        let subs = subs as f64;
        self.saved.save(state);
        let drive = self.rhs.asm.layout.drive;
        if self.options.drive == Drive::Speed {
            state.v[drive] = inputs.input_speed;
        }
        // The speeds the master passed on to the drive and the load at the start of the step.
        let exchange = Exchange::of(&self.rhs.asm.layout, &state.v);
        let dt = h / subs;
        let half = 0.5 * dt;
        let sc = &mut self.scratch;
        sc.load(&state.q, &state.v, &state.a);
        let mut b = sc.buffers();
        // Kick-drift-kick with the closing half kick of each substep fused with the opening one
        // of the next (a full kick), and that kick with the next drift: one pass over the
        // coordinates per substep.
        let steps = subs as u64;
        for ((qi, vi), ai) in b.q[..n].iter_mut().zip(&mut b.v[..n]).zip(&b.a[..n]) {
            *vi += half * ai;
            *qi += dt * *vi;
        }
        for i in 1..=steps {
            // The last evaluation of the step also records the meshes' stiffness (outputs).
            if i == steps {
                self.rhs
                    .accelerations::<true>(inputs, &exchange, b.reborrow());
            } else {
                self.rhs
                    .accelerations::<false>(inputs, &exchange, b.reborrow());
            }
            self.sensors
                .push(&mut state.sensors, &b.a[..], &b.q[..], &b.spring_force[..]);
            if i == steps {
                for (vi, ai) in b.v[..n].iter_mut().zip(&b.a[..n]) {
                    *vi += half * ai;
                }
            } else {
                for ((qi, vi), ai) in b.q[..n].iter_mut().zip(&mut b.v[..n]).zip(&b.a[..n]) {
                    *vi += dt * ai;
                    *qi += dt * *vi;
                }
            }
        }
        sc.store(&mut state.q, &mut state.v, &mut state.a);
        let (q, v) = (&state.q, &state.v);
        if let Err(cause) = self.check(q, v) {
            let time = state.time + h;
            self.saved.restore(state);
            self.sensors.abort(&mut state.sensors);
            let undamped =
                !self.rhs.modal.damps_any() && self.rhs.asm.springs.c.iter().all(|&c| c == 0.0);
            return Err(StepError::Diverged {
                time,
                cause,
                undamped,
            });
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
            state.v[self.rhs.asm.layout.drive] = inputs.input_speed;
        }
        self.scratch.load(&state.q, &state.v, &state.a);
        let exchange = Exchange::of(&self.rhs.asm.layout, &state.v);
        self.rhs
            .accelerations::<true>(inputs, &exchange, self.scratch.buffers());
        self.scratch.store(&mut state.q, &mut state.v, &mut state.a);
    }

    /// Finds non-finite numbers and absurd deflections or speeds; names the body or spring.
    fn check(&self, q: &[f64], v: &[f64]) -> Result<(), Divergence> {
        let asm = &self.rhs.asm;
        let coordinate = |i: usize| {
            asm.layout
                .coordinate(i)
                .expect("an index of the state is a coordinate of its layout")
        };
        // Whether anything is wrong first, in passes without an early exit (which the compiler
        // vectorises); where it is, found only then.
        let not_finite = |x: &[f64]| x.iter().fold(false, |bad, x| bad | !x.is_finite());
        let not_finite = not_finite(q) | not_finite(v);
        if not_finite {
            if let Some(i) = q.iter().chain(v).position(|x| !x.is_finite()) {
                return Err(Divergence::NotFinite {
                    coordinate: coordinate(i % q.len()),
                    quantity: if i < q.len() { "position" } else { "speed" },
                });
            }
        }
        // The scratch still holds the q just stored into the state.
        if let Some((s, d)) = asm
            .springs
            .first_over(&self.scratch.q, &asm.deflection_limit)
        {
            return Err(Divergence::Deflection {
                spring: asm.springs.name[s],
                deflection: d,
                limit: asm.deflection_limit[s],
            });
        }
        let absurd = v
            .iter()
            .fold(false, |bad, x| bad | (x.abs() > ABSURD_SPEED));
        if absurd {
            if let Some(i) = v.iter().position(|x| x.abs() > ABSURD_SPEED) {
                return Err(Divergence::Speed {
                    coordinate: coordinate(i),
                    speed: v[i],
                    limit: ABSURD_SPEED,
                });
            }
        }
        Ok(())
    }

    /// Outputs after a step of `h` seconds; `self.saved.v` still holds the speeds before it.
    fn write_outputs(&mut self, state: &State, h: f64, out: &mut Outputs) {
        let asm = &self.rhs.asm;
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
            *o = (state.v[c] - self.saved.v[c]) / h;
        }
        self.sensors.outputs(
            &state.sensors,
            &mut out.carrier_antialiased_angular_acceleration,
            &mut out.housing_vibration,
        );
        self.sensors.housing_samples(
            &self.scratch.q[..],
            &self.scratch.spring_force[..],
            &mut out.housing_vibration_instantaneous,
        );
        out.antialias_delay = self.sensors.design().map_or(0.0, |d| d.delay(h));
        tachometer::read(l, &state.q, out);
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
