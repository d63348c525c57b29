//! Where each coordinate sits in the state vectors `q`, `v`, `a`.
//!
//! Order: the drive rotor (0), then per stage the sun (x, y, theta), ring (x, y, theta),
//! carrier (x, y, theta) and each planet (zeta, eta, theta), then the load (last).
//! Rotations are absolute angles; translations are in the frame turning with the actual carrier
//! angle of their stage (see `docs/dynamics.md`).

/// Indices of one stage's coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct StageDofs {
    /// First index of the stage.
    pub start: usize,
    pub planets: usize,
}

impl StageDofs {
    pub fn sun(&self) -> [usize; 3] {
        [self.start, self.start + 1, self.start + 2]
    }
    pub fn ring(&self) -> [usize; 3] {
        [self.start + 3, self.start + 4, self.start + 5]
    }
    pub fn carrier(&self) -> [usize; 3] {
        [self.start + 6, self.start + 7, self.start + 8]
    }
    /// (zeta, eta, theta) of planet `n`.
    pub fn planet(&self, n: usize) -> [usize; 3] {
        let p = self.start + 9 + 3 * n;
        [p, p + 1, p + 2]
    }
    /// Number of coordinates of the stage.
    pub fn count(&self) -> usize {
        9 + 3 * self.planets
    }
}

/// The whole layout.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    pub stages: Vec<StageDofs>,
    pub drive: usize,
    pub load: usize,
    pub len: usize,
}

impl Layout {
    pub fn new(planets: impl IntoIterator<Item = usize>) -> Self {
        let mut start = 1;
        let stages = planets
            .into_iter()
            .map(|n| {
                let s = StageDofs { start, planets: n };
                start += s.count();
                s
            })
            .collect();
        Layout {
            stages,
            drive: 0,
            load: start,
            len: start + 1,
        }
    }
}
