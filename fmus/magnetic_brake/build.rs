//! Generates MagneticBrake's variable table from its model description, the one source of truth.

fn main() {
    fmi2_build::generate("modelDescription/MagneticBrake.xml");
}
