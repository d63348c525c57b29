//! Tachometer signals: the input shaft's and the carriers' angles at the communication points,
//! wrapped to [0, 2 pi), as a rig's once-per-revolution encoders give them, so that a user can
//! resample a vibration signal on a shaft's angle and average over revolutions
//! (time-synchronous averaging; `examples/synchronous_average.py`).
//!
//! The angles are point values (they are smooth: no anti-alias filter is needed), at the same
//! instant as the point accelerations; the filtered accelerations lag them by `antialias_delay`.

use crate::dynamics::{Layout, Outputs};
use std::f64::consts::TAU;

/// `angle` wrapped to [0, 2 pi).
pub fn wrap(angle: f64) -> f64 {
    let r = angle.rem_euclid(TAU);
    // rem_euclid of a tiny negative angle rounds to 2 pi itself.
    if r < TAU {
        r
    } else {
        0.0
    }
}

/// Writes the wrapped angles of the drive end of the input shaft and of each carrier.
pub fn read(layout: &Layout, q: &[f64], out: &mut Outputs) {
    out.input_shaft_angle = wrap(q[layout.drive]);
    for (o, st) in out.carrier_angle.iter_mut().zip(&layout.stages) {
        *o = wrap(q[st.carrier()[2]]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_wrap_into_one_turn() {
        assert_eq!(wrap(0.0), 0.0);
        assert_eq!(wrap(TAU), 0.0);
        assert_eq!(wrap(-1e-300), 0.0);
        assert!((wrap(-0.5) - (TAU - 0.5)).abs() < 1e-15);
        assert!((wrap(1000.0 * TAU + 1.0) - 1.0).abs() < 1e-10);
    }
}
