//! PlanetaryGearbox.fmu: the gearbox model (crate `gearbox_model`) behind the FMI model trait
//! (crate `fmi2`), its variable table generated from `modelDescription/PlanetaryGearbox.xml`, and
//! its C entry points. The `gearbox` command (src/bin) uses the model directly.

#![deny(unsafe_code)]

mod coupling_watch;
mod fmu;

pub use fmu::{GearboxError, GearboxFmu, GearboxState};

/// The tables build.rs generates from `modelDescription/PlanetaryGearbox.xml`.
pub mod model_description {
    use fmi2::variables::*;
    include!(concat!(env!("OUT_DIR"), "/PlanetaryGearbox.rs"));
}

/// The FMI 2.0 functions of PlanetaryGearbox.fmu (`fmi2Instantiate`, `fmi2DoStep`, ...).
pub mod c_api {
    fmi2::export_fmi2!(crate::GearboxFmu);
}
