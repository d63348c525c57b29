//! Validation rules. Each rule names the field it checks and says why the value is refused; the
//! tests in `tests/description.rs` break each rule once.

use super::*;
use std::f64::consts::PI;

type Check = Result<(), DescriptionError>;

fn err(field: impl Into<String>, reason: impl Into<String>) -> Check {
    Err(DescriptionError::new(field, reason))
}

/// A strictly positive, finite number.
fn positive(field: &str, value: f64) -> Check {
    if !value.is_finite() {
        return err(field, format!("must be a finite number, got {value}"));
    }
    if value <= 0.0 {
        return err(field, format!("must be positive, got {value}"));
    }
    Ok(())
}

/// A finite number in [lo, hi].
fn within(field: &str, value: f64, lo: f64, hi: f64) -> Check {
    if !value.is_finite() {
        return err(field, format!("must be a finite number, got {value}"));
    }
    if value < lo || value > hi {
        return err(field, format!("must lie in [{lo}, {hi}], got {value}"));
    }
    Ok(())
}

fn optional_positive(field: &str, value: Option<f64>) -> Check {
    value.map_or(Ok(()), |v| positive(field, v))
}

pub(super) fn file(path: &Path) -> Result<GearboxDescription, DescriptionError> {
    // Refuse what is not a plain, reasonably small file before reading it all.
    const MAX_BYTES: u64 = 1 << 20;
    let file = || path.to_owned();
    let meta = std::fs::metadata(path).map_err(|e| DescriptionError::unreadable(path, e))?;
    if meta.is_dir() {
        return Err(DescriptionError::NotAFile {
            file: file(),
            found: "a directory",
        });
    }
    // A device or a FIFO reports length 0 and would be read without end (/dev/zero) or block.
    if !meta.is_file() {
        return Err(DescriptionError::NotAFile {
            file: file(),
            found: "a device, FIFO or socket",
        });
    }
    let too_large = |size| DescriptionError::TooLarge {
        file: file(),
        size,
        limit: MAX_BYTES,
    };
    if meta.len() > MAX_BYTES {
        return Err(too_large(meta.len()));
    }
    // Read at most one byte past the limit, in case the file grew since the metadata was read.
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| {
            std::io::Read::read_to_end(&mut std::io::Read::take(f, MAX_BYTES + 1), &mut bytes)
        })
        .map_err(|e| DescriptionError::unreadable(path, e))?;
    if bytes.len() as u64 > MAX_BYTES {
        return Err(too_large(bytes.len() as u64));
    }
    let text = String::from_utf8(bytes).map_err(|_| DescriptionError::NotUtf8 { file: file() })?;
    GearboxDescription::from_toml_str(&text).map_err(|e| e.in_file(path))
}

pub(super) fn description(d: &GearboxDescription) -> Check {
    material(&d.material)?;
    if d.stages.is_empty() {
        return err("stage", "at least one stage is needed");
    }
    for (i, s) in d.stages.iter().enumerate() {
        stage(&format!("stage[{i}]"), s)?;
    }
    shafts(&d.shafts)?;
    within("damping.mesh_ratio", d.damping.mesh_ratio, 0.0, 1.0)?;
    within("damping.bearing_ratio", d.damping.bearing_ratio, 0.0, 1.0)?;
    crack_path(&d.crack, &d.stages)
}

fn material(m: &Material) -> Check {
    positive("material.youngs_modulus", m.youngs_modulus)?;
    within("material.poisson_ratio", m.poisson_ratio, 0.0, 0.499)?;
    positive("material.density", m.density)
}

fn stage(at: &str, s: &Stage) -> Check {
    let f = |name: &str| format!("{at}.{name}");
    // Fewer than 8 teeth undercut badly even with full-depth teeth; the potential-energy model
    // assumes an involute from the base circle on.
    for (name, z) in [("sun_teeth", s.sun_teeth), ("planet_teeth", s.planet_teeth)] {
        if z < 8 {
            return err(f(name), format!("must be at least 8, got {z}"));
        }
    }
    if s.ring_teeth != s.sun_teeth + 2 * s.planet_teeth {
        return err(
            f("ring_teeth"),
            format!(
                "the gears cannot assemble without profile shift: ring_teeth must equal \
                 sun_teeth + 2 planet_teeth = {}, got {}",
                s.sun_teeth + 2 * s.planet_teeth,
                s.ring_teeth
            ),
        );
    }
    if s.planets == 0 {
        return err(f("planets"), "at least one planet is needed");
    }
    if (s.sun_teeth + s.ring_teeth) % s.planets != 0 {
        return err(
            f("planets"),
            format!(
                "{} planets cannot be equally spaced: (sun_teeth + ring_teeth) = {} is not a \
                 multiple of the planet count",
                s.planets,
                s.sun_teeth + s.ring_teeth
            ),
        );
    }
    positive(&f("module"), s.module)?;
    positive(&f("face_width"), s.face_width)?;
    within(&f("pressure_angle_deg"), s.pressure_angle_deg, 10.0, 35.0)?;
    within(&f("addendum_coefficient"), s.addendum_coefficient, 0.5, 1.5)?;
    within(&f("dedendum_coefficient"), s.dedendum_coefficient, 0.5, 2.0)?;
    if s.dedendum_coefficient <= s.addendum_coefficient {
        return err(
            f("dedendum_coefficient"),
            "must exceed addendum_coefficient, or the tips of the mating gear hit the root",
        );
    }
    // Neighbouring planets must not touch: centre spacing above the tip diameter.
    if s.planets > 1 {
        let centre = 0.5 * s.module * f64::from(s.sun_teeth + s.planet_teeth);
        let spacing = 2.0 * centre * (PI / f64::from(s.planets)).sin();
        let tip = s.module * (f64::from(s.planet_teeth) + 2.0 * s.addendum_coefficient);
        if spacing <= tip {
            return err(
                f("planets"),
                format!(
                    "{} planets collide: centre spacing {:.4} m is not above the planet tip \
                     diameter {:.4} m",
                    s.planets, spacing, tip
                ),
            );
        }
    }
    bores(at, s)?;
    let sp = &s.supports;
    positive(&f("supports.sun_bearing"), sp.sun_bearing)?;
    positive(&f("supports.planet_bearing"), sp.planet_bearing)?;
    positive(&f("supports.carrier_bearing"), sp.carrier_bearing)?;
    positive(&f("supports.ring_support"), sp.ring_support)?;
    positive(&f("supports.ring_torsional"), sp.ring_torsional)?;
    lumped(at, &s.lumped)?;
    if let Some(fl) = &s.flexible {
        optional_positive(&f("flexible.sun_hub_torsional"), fl.sun_hub_torsional)?;
        optional_positive(&f("flexible.sun_body"), fl.sun_body)?;
        if let Some(x) = fl.sun_rim_inertia_fraction {
            within(&f("flexible.sun_rim_inertia_fraction"), x, 0.0, 1.0)?;
        }
        optional_positive(&f("flexible.carrier_pin_radial"), fl.carrier_pin_radial)?;
        optional_positive(
            &f("flexible.carrier_pin_tangential"),
            fl.carrier_pin_tangential,
        )?;
    }
    Ok(())
}

fn bores(at: &str, s: &Stage) -> Check {
    let f = |name: &str| format!("{at}.bores.{name}");
    let b = &s.bores;
    let root = |z: u32| s.module * (0.5 * f64::from(z) - s.dedendum_coefficient);
    positive(&f("sun"), b.sun)?;
    if b.sun >= root(s.sun_teeth) {
        return err(
            f("sun"),
            format!(
                "must be below the sun root radius {:.5} m, got {}",
                root(s.sun_teeth),
                b.sun
            ),
        );
    }
    positive(&f("planet"), b.planet)?;
    if b.planet >= root(s.planet_teeth) {
        return err(
            f("planet"),
            format!(
                "must be below the planet root radius {:.5} m, got {}",
                root(s.planet_teeth),
                b.planet
            ),
        );
    }
    let ring_root = s.module * (0.5 * f64::from(s.ring_teeth) + s.dedendum_coefficient);
    positive(&f("ring_outer"), b.ring_outer)?;
    if b.ring_outer <= ring_root {
        return err(
            f("ring_outer"),
            format!(
                "must exceed the ring root radius {ring_root:.5} m, got {}",
                b.ring_outer
            ),
        );
    }
    let centre = 0.5 * s.module * f64::from(s.sun_teeth + s.planet_teeth);
    positive(&f("carrier_radius"), b.carrier_radius)?;
    if b.carrier_radius <= centre {
        return err(
            f("carrier_radius"),
            format!(
                "must exceed the planet centre radius {centre:.5} m, got {}",
                b.carrier_radius
            ),
        );
    }
    positive(&f("carrier_thickness"), b.carrier_thickness)
}

fn lumped(at: &str, l: &Lumped) -> Check {
    let f = |name: &str| format!("{at}.lumped.{name}");
    for (name, v) in [
        ("sun_mass", l.sun_mass),
        ("sun_inertia", l.sun_inertia),
        ("planet_mass", l.planet_mass),
        ("planet_inertia", l.planet_inertia),
        ("ring_mass", l.ring_mass),
        ("ring_inertia", l.ring_inertia),
        ("carrier_mass", l.carrier_mass),
        ("carrier_inertia", l.carrier_inertia),
        ("sun_planet_mesh_stiffness", l.sun_planet_mesh_stiffness),
        ("ring_planet_mesh_stiffness", l.ring_planet_mesh_stiffness),
        ("sun_base_radius", l.sun_base_radius),
        ("ring_base_radius", l.ring_base_radius),
        ("planet_base_radius", l.planet_base_radius),
        ("carrier_radius", l.carrier_radius),
    ] {
        optional_positive(&f(name), v)?;
    }
    for (name, v) in [
        ("sun_pressure_angle_deg", l.sun_pressure_angle_deg),
        ("ring_pressure_angle_deg", l.ring_pressure_angle_deg),
    ] {
        if let Some(v) = v {
            within(&f(name), v, 5.0, 45.0)?;
        }
    }
    Ok(())
}

/// A finite number, zero or above.
fn non_negative(field: &str, value: f64) -> Check {
    if !value.is_finite() {
        return err(field, format!("must be a finite number, got {value}"));
    }
    if value < 0.0 {
        return err(field, format!("must be zero or positive, got {value}"));
    }
    Ok(())
}

fn shafts(s: &Shafts) -> Check {
    // 0 is allowed at the two ends: no shaft, the stage-1 sun or the last carrier turns freely
    // (Lin & Parker's 1999 example has k_su = k_cu = 0). Between stages a shaft is required.
    non_negative("shafts.input_stiffness", s.input_stiffness)?;
    positive("shafts.drive_inertia", s.drive_inertia)?;
    positive("shafts.interstage_stiffness", s.interstage_stiffness)?;
    non_negative("shafts.output_stiffness", s.output_stiffness)?;
    positive("shafts.load_inertia", s.load_inertia)?;
    within("shafts.damping_ratio", s.damping_ratio, 0.0, 1.0)
}

fn crack_path(c: &CrackPath, stages: &[Stage]) -> Check {
    if c.stage >= stages.len() {
        return err(
            "crack.stage",
            format!(
                "there is no stage {} (stages are numbered from 0 to {})",
                c.stage,
                stages.len() - 1
            ),
        );
    }
    let z = stages[c.stage].sun_teeth;
    if c.tooth >= z {
        return err(
            "crack.tooth",
            format!(
                "the sun has {z} teeth numbered from 0, got tooth {}",
                c.tooth
            ),
        );
    }
    within("crack.beta_deg", c.beta_deg, 1.0, 89.0)?;
    within("crack.nu_deg", c.nu_deg, 1.0, 89.0)
}

pub(super) fn crack_level(c: &CrackLevel, face_width: f64) -> Check {
    within("crack_depth", c.depth_fraction, 0.0, 1.0)?;
    if !c.through {
        within("crack_width", c.width, 0.0, face_width)?;
    } else if !c.width.is_finite() {
        return err(
            "crack_width",
            format!("must be a finite number, got {}", c.width),
        );
    }
    Ok(())
}
