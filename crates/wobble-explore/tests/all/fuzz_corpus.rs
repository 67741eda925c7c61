//! Replays the cargo-fuzz corpus of the explorer's query parser (`fuzz/corpus/explore_query`:
//! hand-written seeds plus what fuzzing runs add) through the target's body,
//! [`wobble_explore::fuzz::query`], on stable: every input answers with validated
//! parameters or a 400/413 JSON error and never panics (issue 26).

use std::path::Path;

#[test]
fn explore_query_corpus() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/explore_query");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = e.unwrap().path();
        wobble_explore::fuzz::query(&std::fs::read(&path).unwrap());
        n += 1;
    }
    assert!(n >= 5, "{n} inputs in {}", dir.display());
}

/// The seeds that must be refused are refused: the body checks what it accepts, this
/// checks that the duplicate spellings of issue 26 are not accepted.
#[test]
fn duplicate_spellings_are_refused() {
    use wobble_explore::query::pairs;
    for q in [
        "tau=0.3&%CF%84=0.4",
        "tau=0.3&tau=0.4",
        "sigma=0.1&initial.sigma=0.2",
        "%CF%83=1&sigma=2",
    ] {
        let e = pairs(Some(q)).unwrap_err().to_string();
        assert!(
            e.contains("twice") || e.contains("same parameter"),
            "{q}: {e}"
        );
    }
    assert_eq!(pairs(Some("tau=0.3&V=2")).unwrap().len(), 2);
}
