//! `wobble_spectrum::fuzz::quasi_polynomial` under libFuzzer.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| wobble_spectrum::fuzz::quasi_polynomial(data));
