//! Generates PlanetaryGearbox's variable table and final modelDescription.xml from
//! `modelDescription/PlanetaryGearbox.xml`, the one source of truth for its variables.

fn main() {
    fmi2_build::generate("modelDescription/PlanetaryGearbox.xml");
}
