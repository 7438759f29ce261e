//! Fuzz target `config`: see `crates/harness` for what it runs and checks.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    sidenotch_harness::config(data);
});
