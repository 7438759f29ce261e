//! Fuzz target `wide`: see `crates/harness` for what it runs and checks.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    sidenotch_harness::wide(data);
});
