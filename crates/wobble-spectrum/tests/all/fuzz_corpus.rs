//! Replays the cargo-fuzz corpus of the `spectrum` target (`fuzz/corpus/spectrum`, the
//! minimised inputs of the fuzzing runs plus the regressions of every crash found) through
//! the target's body, [`wobble_spectrum::fuzz::quasi_polynomial`], on stable: the routines
//! return `Ok` or an error on each, never panic (issue 12).

#[test]
fn spectrum_corpus_replays_without_panics() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/spectrum");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = e.unwrap().path();
        wobble_spectrum::fuzz::quasi_polynomial(&std::fs::read(&path).unwrap());
        n += 1;
    }
    // the seeds (thesis eq. 3.4.8 and a moderate retarded case) at least
    assert!(n >= 2, "{n} inputs in {}", dir.display());
}
