//! Sensor outputs as a test rig records them: the carriers' angular accelerations through an
//! anti-alias low-pass run on the internal substeps and sampled at the communication points,
//! a housing sensor on each stage's ring, and tachometer angles.
//!
//! - `kaiser`: the Kaiser-window FIR design (window method) and its amplitude response;
//! - `antialias`: the filter for one communication step (its specification, the multistage
//!   chain, the box pre-integration of long steps, the group delay);
//! - `decimator`: the ring buffers of substep samples and the one FIR evaluation per
//!   communication point, with an undo for a diverged step;
//! - `bank`: the filtered coordinates of a model and the design for its current step, the
//!   interface the stepping loop calls;
//! - `housing`: a sensor on a stage's ring, the planet-pass window model of McFadden and Smith
//!   (1985), filtered like the carriers;
//! - `tachometer`: the input shaft's and the carriers' angles, wrapped.
//!
//! Design and measurements: `docs/sensors.md`.

pub mod antialias;
pub mod bank;
pub mod decimator;
pub mod housing;
pub mod kaiser;
pub mod tachometer;

pub use antialias::{Design, DesignError};
pub use bank::FilterBank;
pub use decimator::{Decimator, DecimatorState, HistoryError, Undo};
pub use housing::HousingSensor;
