//! The cracked sun tooth: a parabolic crack path in the tooth's plane and its depth profile
//! across the face width.
//!
//! # Path (the paper, section 2.1, Fig. 2; Chen & Shao 2011)
//! The crack starts at Q, where the loaded flank meets the root circle, and follows a parabola
//! with vertex P. The paper gives two angles with the tooth centreline: beta = 30 deg and
//! nu = 75 deg (line PQ). Read literally ("the tangent at Q makes beta, the chord from the vertex
//! makes nu"), no parabola exists: for any parabola the angle between the chord from the vertex
//! and the tangent at the chord's other end is at most atan(1/sqrt(8)) = 19.47 deg
//! (tan(tangent angle) = 2 tan(chord angle), both from the vertex tangent), here it would be
//! 45 deg. This model therefore takes beta as the angle of the tangent *at the vertex P* with the
//! centreline, and nu as that of the chord PQ; the tangent at Q then makes
//! atan(2 tan(nu - beta)) + beta = 93.4 deg with the centreline: the crack enters the root
//! almost square to the centreline and bends down into the rim, as cracks in thin-rimmed gears do.
//!
//! Coordinates: d along the centreline from the root section (towards the tip), y across it
//! (loaded flank y > 0). Q = (0, h_root); P on the chord from Q at nu, on the centreline:
//! P = (-h_root cot nu, 0). With t = (cos beta, sin beta) the vertex tangent and a = (-sin beta,
//! cos beta) the axis, the path is P + v t + k v^2 a, v from v_Q = |PQ| cos(nu - beta) (at Q) down
//! to 0 (at P), k = |PQ| sin(nu - beta) / v_Q^2.
//!
//! # Maximal crack depth
//! q_max = the arc length of the path from Q to P, i.e. the crack length at which the path
//! reaches the tooth centreline (the usual limit of Tian 2004 / Wu et al. 2008 / Chen & Shao
//! 2011: beyond it the section model no longer holds). A crack of depth fraction f has length
//! q = f q_max along the path from Q.
//!
//! # Section rule
//! A section at distance d from the root keeps, on the loaded side, material up to the lowest
//! crack point at or below it (d_path <= d): y_lim(d) = min { y_path : d_path <= d }. For a
//! straight crack this is Tian's h_q for every section above the crack; along the parabola it
//! varies with the path, as it rises slightly above the root chord near Q before bending down.
//!
//! # Across the face width (Chen & Shao 2011, DOI 10.1016/j.engfailanal.2011.07.006)
//! Partial width W_c: q(z) = q_0 sqrt(1 - z/W_c) for z < W_c, 0 beyond (z from the face where the
//! crack starts). Through the width: q(z)^2 = q_0^2 - (q_0^2 - q_2^2) z / L with q_2 = q_0 / 2 at
//! the far face (this model's choice: the crack has run through the width but is still half as
//! deep at the far face). Slices act in parallel.

use super::cantilever::Shadow;
use crate::description::CrackLevel;

/// Number of points sampled along the crack path for the section rule.
const PATH_SAMPLES: usize = 24;

/// The parabolic crack path of one tooth, in the tooth's coordinates: the curve that the
/// description's `CrackPath` (its two angles) and the root half thickness give.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrackParabola {
    pub p: (f64, f64),
    pub t: (f64, f64),
    pub a: (f64, f64),
    pub v_q: f64,
    pub k: f64,
    /// Maximal crack depth q_max (arc length from Q to P), m.
    pub max_depth: f64,
}

impl CrackParabola {
    /// `h_root`: half thickness of the root section; angles in rad.
    pub fn new(h_root: f64, beta: f64, nu: f64) -> Self {
        let pq = h_root / nu.sin();
        let p = (-h_root / nu.tan(), 0.0);
        let v_q = pq * (nu - beta).cos();
        let w_q = pq * (nu - beta).sin();
        let k = w_q / (v_q * v_q);
        let mut path = CrackParabola {
            p,
            t: (beta.cos(), beta.sin()),
            a: (-beta.sin(), beta.cos()),
            v_q,
            k,
            max_depth: 0.0,
        };
        path.max_depth = path.arc(v_q) - path.arc(0.0);
        path
    }

    /// Antiderivative of the arc length sqrt(1 + 4 k^2 v^2) in v.
    fn arc(&self, v: f64) -> f64 {
        let u = 2.0 * self.k * v;
        0.5 * v * (1.0 + u * u).sqrt() + u.asinh() / (4.0 * self.k)
    }

    /// Point (d, y) of the path at parameter v.
    pub fn point(&self, v: f64) -> (f64, f64) {
        let w = self.k * v * v;
        (
            self.p.0 + v * self.t.0 + w * self.a.0,
            self.p.1 + v * self.t.1 + w * self.a.1,
        )
    }

    /// Parameter v of the crack tip for a crack of length `q` (0 <= q <= max_depth) from Q.
    pub fn tip_parameter(&self, q: f64) -> f64 {
        let target = self.arc(self.v_q) - q.clamp(0.0, self.max_depth);
        let (mut lo, mut hi) = (0.0, self.v_q);
        for _ in 0..60 {
            let m = 0.5 * (lo + hi);
            if self.arc(m) < target {
                lo = m;
            } else {
                hi = m;
            }
        }
        0.5 * (lo + hi)
    }

    /// The section rule of a crack of length `q`.
    pub fn shadow(&self, q: f64) -> CrackShadow {
        let v_tip = self.tip_parameter(q);
        let mut pts = [(0.0, 0.0); PATH_SAMPLES];
        for (i, pt) in pts.iter_mut().enumerate() {
            let f = i as f64 / (PATH_SAMPLES - 1) as f64;
            *pt = self.point(self.v_q + f * (v_tip - self.v_q));
        }
        let tip = pts[PATH_SAMPLES - 1].1;
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut run = f64::INFINITY;
        for pt in pts.iter_mut() {
            run = run.min(pt.1);
            pt.1 = run;
        }
        CrackShadow { steps: pts, tip }
    }
}

/// Step function y_lim(d) of one crack (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrackShadow {
    /// (d, running minimum of y over the path points with d_path <= d), sorted by d.
    steps: [(f64, f64); PATH_SAMPLES],
    tip: f64,
}

impl Shadow for CrackShadow {
    fn limit(&self, d: f64) -> f64 {
        let n = self.steps.partition_point(|s| s.0 <= d);
        if n == 0 {
            f64::INFINITY
        } else {
            self.steps[n - 1].1
        }
    }
    fn tip_height(&self) -> f64 {
        self.tip
    }
    fn steps(&self) -> &[(f64, f64)] {
        &self.steps
    }
}

/// Crack length q(z) at distance `z` from the starting face, for face width `width` and the
/// deepest length `q0` (Chen & Shao 2011 profiles, see the module documentation).
pub fn depth_at(level: &CrackLevel, q0: f64, z: f64, width: f64) -> f64 {
    if level.through {
        let q2 = 0.5 * q0;
        (q0 * q0 - (q0 * q0 - q2 * q2) * z / width).max(0.0).sqrt()
    } else if z < level.width {
        q0 * (1.0 - z / level.width).sqrt()
    } else {
        0.0
    }
}
