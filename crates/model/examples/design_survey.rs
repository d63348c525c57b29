//! Designs the anti-alias filter for every substep count n from 1 to N (default 1024) and
//! prints how long each design took, the slowest, the total, and a digest of every design's
//! taps (FNV-1a over their bits), so that two builds can be compared design for design:
//!
//!     cargo run --release -p gearbox_model --example design_survey [N] > survey.txt
//!
//! A benchmark, not a test: the times are wall clock (docs/performance.md, "The filter
//! design"; docs/sensors.md, "Design time").

use gearbox_model::sensors::antialias::Design;
use std::time::Instant;

fn main() {
    let last: usize = match std::env::args().nth(1).map(|a| a.parse()) {
        None => 1024,
        Some(Ok(n)) if n >= 1 => n,
        Some(_) => {
            eprintln!("usage: design_survey [N >= 1]");
            std::process::exit(2);
        }
    };
    let start = Instant::now();
    let mut slowest = (0.0_f64, 0_usize);
    println!("n,delay_steps,stage_taps,seconds,digest");
    for n in 1..=last {
        let t = Instant::now();
        let design = match Design::for_substeps(n) {
            Ok(d) => d,
            Err(e) => {
                eprintln!("n = {n}: {e}");
                std::process::exit(1);
            }
        };
        let seconds = t.elapsed().as_secs_f64();
        if seconds > slowest.0 {
            slowest = (seconds, n);
        }
        let mut digest: u64 = 0xcbf2_9ce4_8422_2325;
        for stage in &design.stages {
            for tap in &stage.taps {
                digest = (digest ^ tap.to_bits()).wrapping_mul(0x0100_0000_01b3);
            }
        }
        let taps: Vec<String> = design
            .stages
            .iter()
            .map(|s| s.taps.len().to_string())
            .collect();
        println!(
            "{n},{},{},{seconds:.6},{digest:016x}",
            design.delay_steps,
            taps.join("+")
        );
    }
    eprintln!(
        "n = 1..={last}: {:.2} s in all, slowest n = {} ({:.2} ms)",
        start.elapsed().as_secs_f64(),
        slowest.1,
        1e3 * slowest.0
    );
}
