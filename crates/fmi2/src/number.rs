//! Numbers as messages print them: Rust's `{}` for ordinary magnitudes (so `0`, `2`, `0.005`
//! read as typed), exponent form for extreme ones (`1e300`, not 301 digits; issue 14).

use std::fmt;

/// `{}` of an f64, in exponent form when |x| >= 1e15 or 0 < |x| < 1e-5.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = x.abs();
        if x.is_finite() && x != 0.0 && !(1e-5..1e15).contains(&a) {
            write!(f, "{x:e}")
        } else {
            write!(f, "{x}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Num;

    #[test]
    fn ordinary_as_typed_extremes_in_exponent_form() {
        let s = |x| Num(x).to_string();
        assert_eq!(s(0.0), "0");
        assert_eq!(s(2.0), "2");
        assert_eq!(s(-0.001), "-0.001");
        assert_eq!(s(1.0 / 10240.0), "0.00009765625");
        assert_eq!(s(1e300), "1e300");
        assert_eq!(s(-1e-300), "-1e-300");
        assert_eq!(s(6500.0), "6500");
        assert_eq!(s(f64::NAN), "NaN");
        assert_eq!(s(f64::INFINITY), "inf");
    }
}
