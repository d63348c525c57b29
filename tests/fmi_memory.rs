//! 1000 instantiate / initialize / step / free cycles do not grow the resident memory (its own
//! test binary, so no other test allocates in parallel).

mod fmi_common;

use fmi_common::*;

fn resident_pages() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap();
    statm.split_whitespace().nth(1).unwrap().parse().unwrap()
}

#[test]
fn a_thousand_instantiate_free_cycles_do_not_leak() {
    let page = 4096u64;
    let cycle = |k: usize| {
        let fmu = Fmu::new(&format!("cycle {k}"));
        if std::env::var_os("FMI_MEMORY_TEST_LEAK").is_some() {
            // Self-check of this test: leak the instance on purpose.
            let leaked = Fmu::new("leaked");
            leaked.init();
            std::mem::forget(leaked);
        }
        fmu.init();
        assert_eq!(fmu.step(0.0, H), OK);
        let mut state = std::ptr::null_mut();
        assert_eq!(
            unsafe { planetary_gearbox::c_api::fmi2GetFMUstate(fmu.c, &mut state) },
            OK
        );
        assert_eq!(
            unsafe { planetary_gearbox::c_api::fmi2FreeFMUstate(fmu.c, &mut state) },
            OK
        );
    };
    // Warm up the allocator, then measure.
    let threads = || std::fs::read_dir("/proc/self/task").unwrap().count();
    let threads_before = threads();
    (0..50).for_each(cycle);
    // No thread pools inside the FMU: instances and steps start no threads.
    assert_eq!(threads(), threads_before);
    let before = resident_pages();
    (0..1000).for_each(cycle);
    let after = resident_pages();
    let grown = after.saturating_sub(before) * page;
    // One instance of the paper gearbox holds well under 1 MB; a leak of it per cycle would
    // show as hundreds of MB. 8 MB leaves room for allocator noise.
    eprintln!("resident memory grew by {grown} bytes over 1000 cycles");
    assert!(
        grown < 8 << 20,
        "resident memory grew by {grown} bytes over 1000 cycles"
    );
}
