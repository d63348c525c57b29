//! Hertzian contact stiffness of a tooth pair: k_h = pi E L / (4 (1 - nu^2)) (Yang & Sun 1985,
//! J. Mech. Transm. Autom. Des. 107:306, the form used by Tian 2004 and Wu, Zuo & Parey 2008):
//! independent of the contact position and of the flank curvatures, so the same expression serves
//! the external sun-planet and the internal ring-planet pair.

/// Hertzian compliance 1/k_h (m/N) of a pair of equal materials over face width `width`.
pub fn hertz_compliance(youngs: f64, poisson: f64, width: f64) -> f64 {
    4.0 * (1.0 - poisson * poisson) / (std::f64::consts::PI * youngs * width)
}
