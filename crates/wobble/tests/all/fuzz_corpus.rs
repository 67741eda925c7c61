//! Replays the cargo-fuzz corpora (`fuzz/corpus/<target>`: the minimised inputs of the
//! fuzzing runs plus the regressions of every crash found) through the targets' bodies in
//! [`wobble::fuzz`], on stable: the TOML reader, `--set` values and sweep axes answer
//! `Ok` or a typed error on each and never panic (issue 12).

use std::path::Path;

fn replay(target: &str, body: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus")
        .join(target);
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = e.unwrap().path();
        body(&std::fs::read(&path).unwrap());
        n += 1;
    }
    // the hand-written seeds (README examples) at least
    assert!(n >= 2, "{n} inputs in {}", dir.display());
}

#[test]
fn params_toml_corpus() {
    replay("params_toml", wobble::fuzz::params_toml);
}

#[test]
fn set_values_corpus() {
    replay("set_values", wobble::fuzz::set_values);
}

#[test]
fn sweep_axis_corpus() {
    replay("sweep_axis", wobble::fuzz::sweep_axis);
}
