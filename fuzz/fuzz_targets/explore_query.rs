//! `wobble_explore::fuzz::query` under libFuzzer: arbitrary bytes as the query string of
//! the explorer's endpoints.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| wobble_explore::fuzz::query(data));
