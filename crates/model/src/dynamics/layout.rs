//! Where each coordinate sits in the state vectors `q`, `v`, `a`, and the names of the bodies,
//! coordinates and springs that messages use.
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

/// A body of the model. Fields count from 0 (indices into the description's `stage` list and
/// the stage's planets); the text counts from 1, as the FMU's variable names do
/// (`sun1_planet1_mesh_force`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Body {
    /// The drive rotor at the input shaft's free end.
    DriveRotor,
    Sun {
        stage: usize,
    },
    Ring {
        stage: usize,
    },
    Carrier {
        stage: usize,
    },
    Planet {
        stage: usize,
        planet: usize,
    },
    /// The load (brake) rotor at the output shaft's free end.
    LoadRotor,
}

impl std::fmt::Display for Body {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Body::DriveRotor => write!(f, "the drive rotor"),
            Body::Sun { stage } => write!(f, "the stage-{} sun", stage + 1),
            Body::Ring { stage } => write!(f, "the stage-{} ring", stage + 1),
            Body::Carrier { stage } => write!(f, "the stage-{} carrier", stage + 1),
            Body::Planet { stage, planet } => {
                write!(f, "planet {} of stage {}", planet + 1, stage + 1)
            }
            Body::LoadRotor => write!(f, "the load rotor"),
        }
    }
}

/// Which motion of a body a coordinate is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// Translation along the carrier frame's x axis (a planet's radial zeta).
    X,
    /// Translation along the carrier frame's y axis (a planet's tangential eta).
    Y,
    /// Absolute rotation.
    Rotation,
}

/// One coordinate of `State::q`: its index, body and motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Coordinate {
    pub index: usize,
    pub body: Body,
    pub motion: Motion,
}

impl std::fmt::Display for Coordinate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let planet = matches!(self.body, Body::Planet { .. });
        let motion = match (self.motion, planet) {
            (Motion::X, false) => "x translation",
            (Motion::Y, false) => "y translation",
            (Motion::X, true) => "radial translation",
            (Motion::Y, true) => "tangential translation",
            (Motion::Rotation, _) => "rotation",
        };
        write!(f, "{} ({motion})", self.body)
    }
}

/// What a spring of the model is, for messages (the divergence check names the spring that
/// deflects too far).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpringName {
    /// The sun-planet (`ring` false) or ring-planet mesh of a planet.
    Mesh {
        stage: usize,
        planet: usize,
        ring: bool,
    },
    /// A central member's bearing or support along one axis of the carrier frame (the sun's and
    /// carrier's bearings, the ring's support).
    Bearing { body: Body, motion: Motion },
    /// The ring's torsional support.
    RingTorsionalSupport { stage: usize },
    /// A planet's bearing (in series with its pin when the carrier is flexible), radial or
    /// tangential.
    PlanetBearing {
        stage: usize,
        planet: usize,
        motion: Motion,
    },
    /// From the drive rotor to the stage-1 sun.
    InputShaft,
    /// From the carrier of stage `to - 1` to the sun of stage `to`.
    InterstageShaft { to: usize },
    /// From the last carrier to the load rotor.
    OutputShaft,
}

impl SpringName {
    /// The unit of the spring's deflection: m along a line (meshes, bearings), rad for a twist
    /// (the ring's torsional support, the shafts).
    pub fn deflection_unit(&self) -> &'static str {
        match self {
            SpringName::Mesh { .. }
            | SpringName::Bearing { .. }
            | SpringName::PlanetBearing { .. } => "m",
            SpringName::RingTorsionalSupport { .. }
            | SpringName::InputShaft
            | SpringName::InterstageShaft { .. }
            | SpringName::OutputShaft => "rad",
        }
    }
}

impl std::fmt::Display for SpringName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let axis = |m: Motion| match m {
            Motion::X => "x",
            Motion::Y => "y",
            Motion::Rotation => "torsional",
        };
        match *self {
            SpringName::Mesh {
                stage,
                planet,
                ring,
            } => write!(
                f,
                "the {}-planet mesh of planet {} of stage {}",
                if ring { "ring" } else { "sun" },
                planet + 1,
                stage + 1
            ),
            SpringName::Bearing { body, motion } => {
                let kind = if matches!(body, Body::Ring { .. }) {
                    "support"
                } else {
                    "bearing"
                };
                write!(f, "the {} {kind} of {body}", axis(motion))
            }
            SpringName::RingTorsionalSupport { stage } => {
                write!(f, "the torsional support of the stage-{} ring", stage + 1)
            }
            SpringName::PlanetBearing {
                stage,
                planet,
                motion,
            } => write!(
                f,
                "the {} bearing of planet {} of stage {}",
                if motion == Motion::X {
                    "radial"
                } else {
                    "tangential"
                },
                planet + 1,
                stage + 1
            ),
            SpringName::InputShaft => write!(f, "the input shaft"),
            SpringName::InterstageShaft { to } => {
                write!(f, "the shaft from stage {to} to stage {}", to + 1)
            }
            SpringName::OutputShaft => write!(f, "the output shaft"),
        }
    }
}

impl Layout {
    /// Names coordinate `index` (a body and its motion); `None` past the last coordinate.
    pub fn coordinate(&self, index: usize) -> Option<Coordinate> {
        let at = |body, motion| {
            Some(Coordinate {
                index,
                body,
                motion,
            })
        };
        if index == self.drive {
            return at(Body::DriveRotor, Motion::Rotation);
        }
        if index == self.load {
            return at(Body::LoadRotor, Motion::Rotation);
        }
        let (stage, st) = self
            .stages
            .iter()
            .enumerate()
            .find(|(_, st)| (st.start..st.start + st.count()).contains(&index))?;
        let local = index - st.start;
        let motion = [Motion::X, Motion::Y, Motion::Rotation][local % 3];
        let body = match local / 3 {
            0 => Body::Sun { stage },
            1 => Body::Ring { stage },
            2 => Body::Carrier { stage },
            p => Body::Planet {
                stage,
                planet: p - 3,
            },
        };
        at(body, motion)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_coordinate_is_named_by_its_own_accessor() {
        let l = Layout::new([3, 4]);
        assert_eq!(l.coordinate(l.drive).unwrap().body, Body::DriveRotor);
        assert_eq!(l.coordinate(l.load).unwrap().body, Body::LoadRotor);
        assert_eq!(l.coordinate(l.len), None);
        for (stage, st) in l.stages.iter().enumerate() {
            let mut bodies = vec![
                (st.sun(), Body::Sun { stage }),
                (st.ring(), Body::Ring { stage }),
                (st.carrier(), Body::Carrier { stage }),
            ];
            bodies.extend(
                (0..st.planets).map(|planet| (st.planet(planet), Body::Planet { stage, planet })),
            );
            for (indices, body) in bodies {
                for (index, motion) in
                    indices
                        .into_iter()
                        .zip([Motion::X, Motion::Y, Motion::Rotation])
                {
                    assert_eq!(
                        l.coordinate(index),
                        Some(Coordinate {
                            index,
                            body,
                            motion
                        })
                    );
                }
            }
        }
        let c = l.coordinate(l.stages[1].planet(2)[0]).unwrap();
        assert_eq!(c.to_string(), "planet 3 of stage 2 (radial translation)");
    }

    #[test]
    fn springs_are_named_with_their_unit() {
        let mesh = SpringName::Mesh {
            stage: 0,
            planet: 2,
            ring: true,
        };
        assert_eq!(
            mesh.to_string(),
            "the ring-planet mesh of planet 3 of stage 1"
        );
        assert_eq!(mesh.deflection_unit(), "m");
        let bearing = SpringName::PlanetBearing {
            stage: 1,
            planet: 0,
            motion: Motion::Y,
        };
        assert_eq!(
            bearing.to_string(),
            "the tangential bearing of planet 1 of stage 2"
        );
        let support = SpringName::Bearing {
            body: Body::Ring { stage: 0 },
            motion: Motion::X,
        };
        assert_eq!(support.to_string(), "the x support of the stage-1 ring");
        let shaft = SpringName::InterstageShaft { to: 1 };
        assert_eq!(shaft.to_string(), "the shaft from stage 1 to stage 2");
        assert_eq!(shaft.deflection_unit(), "rad");
    }
}
