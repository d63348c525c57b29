//! Fillet-foundation compliance (Sainsot, Velex & Duverger 2004, J. Mech. Des. 126:748,
//! DOI 10.1115/1.1758252): the body's deflection under the tooth, from Muskhelishvili's
//! half-plane solution fitted to FE results of gear bodies:
//!
//!   1/k_f = cos^2(g) / (E L) [L* (u_f/S_f)^2 + M* (u_f/S_f) + P* (1 + Q* tan^2 g)],
//!   X* = A/theta_f^2 + B h_f^2 + C h_f/theta_f + D/theta_f + E h_f + F,
//!
//! with g the load angle (to the normal of the centreline), theta_f the half tooth angle on the
//! root circle, S_f = 2 r_f theta_f the root arc thickness, h_f = r_f / r_int (r_int the bore),
//! and u_f the distance, along the centreline, from the root circle to where the load line meets
//! the centreline (this module's definition; codes differ).
//!
//! Fit range: the formula was fitted to a family of FE gear bodies; later uses of it quote a
//! validity of about 1.4 <= h_f <= 7 and 0.01 <= theta_f <= 0.12 rad (not checked against the
//! original paper here). Outside it the polynomials extrapolate badly (X* has 1/theta_f^2
//! terms), so the arguments of X* are clamped to that box and `FoundationFit::clamped` says so;
//! u_f / S_f is not clamped. The default stage-1 sun (h_f = 8.75/5 = 1.75, theta_f = 0.100 rad)
//! lies inside; the ring (h_f taken as r_outer / r_f, see `ring_rim_ratio`) falls below 1.4 and
//! is clamped.

/// Coefficients A..F of L*, M*, P*, Q* (Sainsot et al. 2004, Table 1, as in equations.md).
const COEFFS: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// The fit box (see the module documentation).
pub const H_F_RANGE: (f64, f64) = (1.4, 7.0);
pub const THETA_F_RANGE: (f64, f64) = (0.01, 0.12);

/// The foundation of one gear body, its polynomials evaluated once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoundationFit {
    pub l: f64,
    pub m: f64,
    pub p: f64,
    pub q: f64,
    /// Root arc thickness S_f = 2 r_f theta_f, m.
    pub root_thickness: f64,
    /// True when h_f or theta_f was outside the fit box and clamped.
    pub clamped: bool,
}

impl FoundationFit {
    pub fn new(root_radius: f64, theta_f: f64, h_f: f64) -> Self {
        let hc = h_f.clamp(H_F_RANGE.0, H_F_RANGE.1);
        let tc = theta_f.clamp(THETA_F_RANGE.0, THETA_F_RANGE.1);
        let x = |c: &[f64; 6]| {
            c[0] / (tc * tc) + c[1] * hc * hc + c[2] * hc / tc + c[3] / tc + c[4] * hc + c[5]
        };
        FoundationFit {
            l: x(&COEFFS[0]),
            m: x(&COEFFS[1]),
            p: x(&COEFFS[2]),
            q: x(&COEFFS[3]),
            root_thickness: 2.0 * root_radius * theta_f,
            clamped: hc != h_f || tc != theta_f,
        }
    }

    /// Compliance (m/N) per unit face width for load angle `gamma` and lever `u_f`, with the
    /// root thickness `s_f` (S_f, or less where a crack weakens the root).
    pub fn compliance(&self, gamma: f64, u_f: f64, s_f: f64, youngs: f64) -> f64 {
        let (s, c) = gamma.sin_cos();
        let t = s / c;
        let r = u_f / s_f;
        c * c / youngs * (self.l * r * r + self.m * r + self.p * (1.0 + self.q * t * t))
    }
}

/// h_f of the ring: Sainsot's h_f = r_f / r_int is the ratio of the rim's outer to inner radius
/// of an external body; for the ring the toothed side is the inner one, so the same rim ratio is
/// r_outer / r_f (assumed analogy; the ring rim is thin, h_f ~ 1.17 for the default gearbox).
pub fn ring_rim_ratio(root_radius: f64, outer_radius: f64) -> f64 {
    outer_radius / root_radius
}
