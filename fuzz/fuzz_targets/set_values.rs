//! `wobble::fuzz::set_values` under libFuzzer.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| wobble::fuzz::set_values(data));
