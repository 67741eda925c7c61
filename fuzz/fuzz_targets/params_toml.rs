//! `wobble::fuzz::params_toml` under libFuzzer.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| wobble::fuzz::params_toml(data));
