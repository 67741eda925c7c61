//! `wobble::fuzz::sweep_axis` under libFuzzer.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| wobble::fuzz::sweep_axis(data));
