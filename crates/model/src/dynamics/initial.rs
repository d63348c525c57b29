//! The state at t = 0: rigid-body rotation at the kinematic speeds of the input speed, plus the
//! static deflection under the load torque and the centrifugal loads, so that the start-up
//! transient is small.

use super::interface::{Inputs, State};
use super::linearised::linearise;
use super::model::Model;
use nalgebra::DVector;

impl Model {
    /// The state at t = 0: every body turns at the kinematic speed of `inputs.input_speed`
    /// (ring held), and the elastic coordinates sit at the static equilibrium under
    /// `inputs.load_torque` (at the mesh stiffnesses of the starting angles). The drive end is
    /// held during that solve, so in `Drive::Torque` the start is balanced only when
    /// `input_torque` equals the load torque times the speed ratio.
    pub fn initial_state(&self, inputs: &Inputs) -> State {
        let rhs = &self.rhs;
        let asm = &rhs.asm;
        let l = &asm.layout;
        let n = l.len;
        let mut q = vec![0.0; n];
        let mut v = vec![0.0; n];
        // Rigid kinematics.
        let mut w_sun = inputs.input_speed;
        v[l.drive] = w_sun;
        for (st, b) in l.stages.iter().zip(&asm.bodies) {
            let w_c = w_sun * b.carrier_over_sun();
            v[st.sun()[2]] = w_sun;
            v[st.carrier()[2]] = w_c;
            for p in 0..st.planets {
                v[st.planet(p)[2]] = b.planet_speed(w_sun, w_c);
            }
            w_sun = w_c;
        }
        v[l.load] = w_sun;
        let speeds = self.carrier_speeds(inputs.input_speed);

        // Static deflection: K(q0, w) dq = f_ext over the free coordinates with the drive held.
        let k = rhs.stiffnesses(&q);
        let lin = linearise(asm, &k, &speeds);
        let free: Vec<usize> = lin.free.iter().copied().filter(|&i| i != l.drive).collect();
        let pos: Vec<usize> = free
            .iter()
            .map(|i| lin.free.iter().position(|j| j == i).expect("free index"))
            .collect();
        let kk = lin.stiffness.select_rows(&pos).select_columns(&pos);
        let mut f = vec![0.0; n];
        f[l.load] += rhs.load.on_load_rotor(inputs.load_torque, v[l.load]);
        for (fr, &w) in asm.frames.iter().zip(&speeds) {
            for b in &fr.bodies {
                f[b.x] += b.mass * w * w * b.radius;
            }
        }
        let f_free = DVector::from_iterator(free.len(), free.iter().map(|&i| f[i]));
        if let Some(dq) = kk.lu().solve(&f_free) {
            if dq.iter().all(|x| x.is_finite()) {
                for (&i, &x) in free.iter().zip(dq.iter()) {
                    q[i] = x;
                }
            }
        }
        let mut a = vec![0.0; n];
        rhs.accelerations_of(inputs, &q, &v, &mut a);
        State {
            time: 0.0,
            drive_angle: q[l.drive],
            q,
            v,
            a,
            sensors: Default::default(),
        }
    }
}
