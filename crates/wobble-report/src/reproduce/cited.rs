//! The tests the report cites, each with what it checks (issue 20: "a test's name → what
//! it checks"): the doc comment of the test function, read from the test's source
//! compiled into the binary, so a renamed or undocumented test fails the report build.

use anyhow::{bail, Result};

/// `crates/wobble/tests/all/linear_stability.rs`.
const LINEAR_STABILITY: &str = include_str!("../../../wobble/tests/all/linear_stability.rs");

/// The source of a cited test file by its path in the report (`tests/NAME.rs`).
fn source(path: &str) -> Result<&'static str> {
    match path {
        "tests/all/linear_stability.rs" => Ok(LINEAR_STABILITY),
        _ => bail!("cited test file {path}: not compiled into the report (known: tests/all/linear_stability.rs)"),
    }
}

/// The doc comment of `fn name` in `src`, its lines joined by spaces.
fn doc_of(src: &str, name: &str) -> Option<String> {
    let lines: Vec<&str> = src.lines().collect();
    let at = lines
        .iter()
        .position(|l| l.trim_start().starts_with(&format!("fn {name}(")))?;
    let mut doc = Vec::new();
    for l in lines[..at].iter().rev() {
        let t = l.trim();
        if let Some(d) = t.strip_prefix("///") {
            doc.push(d.trim());
        } else if t.starts_with("#[") {
            continue;
        } else {
            break;
        }
    }
    doc.reverse();
    let s = doc.join(" ");
    (!s.is_empty()).then_some(s)
}

/// "tests/FILE.rs, NAME: what it checks" for the running text of a section.
pub fn cite(path: &str, name: &str) -> Result<String> {
    match doc_of(source(path)?, name) {
        Some(d) => Ok(format!("{path}, {name}: {d}")),
        None => bail!("cited test {path} › {name}: no such documented test function"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The doc comment of a real cited test is found (its first words, from the file),
    /// attributes between doc and fn are skipped, and a missing test is an error.
    #[test]
    fn cites_the_doc_comment_or_fails() {
        let c = cite(
            "tests/all/linear_stability.rs",
            "existence_condition_against_root_counting",
        )
        .unwrap();
        assert!(c.starts_with("tests/all/linear_stability.rs, existence_condition_against_root_counting: (3.4.28) against root counting"), "{c}");
        assert!(!c.contains("#[test]") && !c.contains("///"), "{c}");
        assert!(cite("tests/all/linear_stability.rs", "no_such_test").is_err());
        assert!(cite("tests/other.rs", "x").is_err());
        assert_eq!(
            doc_of("/// a\n/// b\n#[test]\nfn t() {}", "t").as_deref(),
            Some("a b")
        );
        assert_eq!(doc_of("fn t() {}", "t"), None);
    }
}
