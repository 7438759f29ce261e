//! Fuzz target `calibrate`: see `crates/harness` for what it runs and checks.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    sidenotch_harness::calibrate(data);
});
