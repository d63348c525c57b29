//! Lin & Parker's mode types, decided from the mass-weighted share of each group of coordinates.

use crate::dynamics::Model;
use serde::{Deserialize, Serialize};

/// Lin & Parker's (1999) mode types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ModeKind {
    Rotational,
    Translational,
    Planet,
    /// None of the three (cannot happen with identical, equally spaced planets).
    Mixed,
}

impl std::fmt::Display for ModeKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ModeKind::Rotational => "rotational",
            ModeKind::Translational => "translational",
            ModeKind::Planet => "planet",
            ModeKind::Mixed => "mixed",
        })
    }
}

/// Share of the mass-weighted shape below which a group "does not move": the eigenvectors are
/// accurate to about 1e-12, so 1e-8 separates numerical noise from motion.
const STILL: f64 = 1e-8;

/// Classifies a shape over all coordinates of `model`.
pub fn classify(model: &Model, shape: &[f64]) -> ModeKind {
    let l = model.layout();
    let bodies = model.bodies();
    let (mut rot, mut trans, mut planet) = (0.0, 0.0, 0.0);
    let w = |m: f64, x: f64| m * x * x;
    // The shafts' end rotors belong to the central rotations (they are on the same torsional
    // line as the central members).
    let d = model.description();
    rot += w(d.shafts.load_inertia, shape[l.load]);
    rot += w(d.shafts.drive_inertia, shape[l.drive]);
    for (st, b) in l.stages.iter().zip(bodies) {
        let [sx, sy, s] = st.sun();
        let [rx, ry, r] = st.ring();
        let [cx, cy, c] = st.carrier();
        rot += w(b.sun_inertia, shape[s]) + w(b.ring_inertia, shape[r]);
        rot += w(b.carrier_inertia, shape[c]);
        trans += w(b.sun_mass, shape[sx]) + w(b.sun_mass, shape[sy]);
        trans += w(b.ring_mass, shape[rx]) + w(b.ring_mass, shape[ry]);
        trans += w(b.carrier_mass, shape[cx]) + w(b.carrier_mass, shape[cy]);
        for p in 0..st.planets {
            let [z, e, t] = st.planet(p);
            planet += w(b.planet_mass, shape[z]) + w(b.planet_mass, shape[e]);
            planet += w(b.planet_inertia, shape[t]);
        }
    }
    let total = rot + trans + planet;
    if total == 0.0 {
        return ModeKind::Mixed;
    }
    let (rot, trans) = (rot / total, trans / total);

    if rot < STILL && trans < STILL {
        ModeKind::Planet
    } else if trans < STILL {
        ModeKind::Rotational
    } else if rot < STILL {
        ModeKind::Translational
    } else {
        ModeKind::Mixed
    }
}
