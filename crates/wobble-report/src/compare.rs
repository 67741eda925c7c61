//! The one comparison type and the one table type of the figure builders and the report.
//!
//! A builder that checks a number of ours against the thesis, a closed form or an
//! independent method returns a [`Comparison`]; a table of numbers or words (a CSV behind a
//! figure, a table of the report) is a [`Table`].

use crate::output::csv_num;
use anyhow::Result;
use serde_json::{json, Value};

/// A value on either side of a comparison, or a cell of a [`Table`]: a number or a word.
#[derive(Debug, Clone, PartialEq)]
pub enum Val {
    /// A number.
    Num(f64),
    /// A word or phrase (a verdict, a domain, a count as printed).
    Text(String),
}

impl Val {
    /// As JSON: a number (`null` when not finite) or a string.
    pub fn json(&self) -> Value {
        match self {
            Val::Num(x) if x.is_finite() => json!(x),
            Val::Text(s) => json!(s),
            _ => Value::Null,
        }
    }

    /// As a CSV field: numbers by [`csv_num`], words as they are.
    pub fn csv(&self) -> String {
        match self {
            Val::Num(x) => csv_num(*x),
            Val::Text(s) => s.clone(),
        }
    }

    /// The number, if it is one.
    pub fn num(&self) -> Option<f64> {
        match self {
            Val::Num(x) => Some(*x),
            Val::Text(_) => None,
        }
    }
}

/// Numbers as `f64` displays them (precision and width apply), words as they are.
impl std::fmt::Display for Val {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Val::Num(x) => std::fmt::Display::fmt(x, f),
            Val::Text(s) => f.write_str(s),
        }
    }
}

impl From<f64> for Val {
    fn from(x: f64) -> Self {
        Val::Num(x)
    }
}

impl From<&str> for Val {
    fn from(s: &str) -> Self {
        Val::Text(s.into())
    }
}

impl From<String> for Val {
    fn from(s: String) -> Self {
        Val::Text(s)
    }
}

/// One quantity of ours next to a reference (the thesis's printed value, a closed form or
/// an independent method), with whether they agree and, where it matters, why.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// A stable identifier (`fig3.10_4`, `table_2_2_I_0`); empty until the report assigns
    /// one.
    pub id: String,
    /// What is compared, with the equation or figure.
    pub quantity: String,
    /// Our value.
    pub ours: Val,
    /// The reference value.
    pub thesis: Val,
    /// Where the reference comes from (`thesis (3.4.29)`, `closed form (2.1.47b)`); empty
    /// when it is the thesis's printed value named in `quantity`.
    pub source: String,
    /// |ours − reference|/|reference| (absolute difference when the reference is 0), for
    /// numbers.
    pub rel_diff: Option<f64>,
    /// Whether ours agrees with the reference.
    pub agree: bool,
    /// One sentence on why, where we disagree (or how the reference is read).
    pub why: Option<String>,
}

impl Comparison {
    /// A numeric comparison; agrees within `tol` relative (absolute when `thesis` is 0).
    pub fn number(id: &str, quantity: &str, ours: f64, thesis: f64, tol: f64) -> Self {
        let mut c = Self::reference(quantity, ours, thesis, "");
        c.id = id.into();
        c.judge(tol);
        c
    }

    /// A numeric comparison with `reference` from `source`, not yet judged (`agree` is
    /// false until [`Comparison::judge`]).
    pub fn reference(
        quantity: impl Into<String>,
        ours: f64,
        reference: f64,
        source: impl Into<String>,
    ) -> Self {
        let rel = if reference == 0.0 {
            (ours - reference).abs()
        } else {
            ((ours - reference) / reference).abs()
        };
        Comparison {
            id: String::new(),
            quantity: quantity.into(),
            ours: Val::Num(ours),
            thesis: Val::Num(reference),
            source: source.into(),
            rel_diff: Some(rel),
            agree: false,
            why: None,
        }
    }

    /// A comparison of words (verdicts), judged by the caller.
    pub fn words(id: &str, quantity: &str, ours: &str, thesis: &str, agree: bool) -> Self {
        Comparison {
            id: id.into(),
            quantity: quantity.into(),
            ours: Val::Text(ours.into()),
            thesis: Val::Text(thesis.into()),
            source: String::new(),
            rel_diff: None,
            agree,
            why: None,
        }
    }

    /// Judge a numeric comparison: agree when the relative difference is at most `tol`
    /// (a NaN difference never agrees).
    pub fn judge(&mut self, tol: f64) {
        self.agree = self.rel_diff.is_some_and(|r| r <= tol);
    }

    /// With the reason.
    pub fn because(mut self, why: impl Into<String>) -> Self {
        self.why = Some(why.into());
        self
    }

    /// The signed relative difference (ours − reference)/|reference|, NaN when the
    /// reference is 0 or a side is not a number.
    pub fn signed_rel_diff(&self) -> f64 {
        match (self.ours.num(), self.thesis.num()) {
            (Some(o), Some(r)) if r != 0.0 => (o - r) / r.abs(),
            _ => f64::NAN,
        }
    }

    /// The item of `summary.json`.
    pub fn json(&self) -> Value {
        json!({
            "id": self.id,
            "quantity": self.quantity,
            "ours": self.ours.json(),
            "thesis": self.thesis.json(),
            "rel_diff": self.rel_diff,
            "agree": self.agree,
            "why": self.why,
        })
    }
}

/// A table of numbers or words: the CSV behind a figure, or a table of the report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// File stem of its CSV (`fig2.4_s_t_c`); empty for a table only shown in the report.
    pub name: String,
    /// Column names.
    pub header: Vec<String>,
    /// Rows of cells.
    pub rows: Vec<Vec<Val>>,
}

impl Table {
    /// An empty table with these columns.
    pub fn new(name: impl Into<String>, header: &[&str]) -> Self {
        Table {
            name: name.into(),
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// A table of numbers.
    pub fn numbers(name: impl Into<String>, header: &[&str], rows: Vec<Vec<f64>>) -> Self {
        Table {
            rows: rows
                .into_iter()
                .map(|r| r.into_iter().map(Val::Num).collect())
                .collect(),
            ..Table::new(name, header)
        }
    }

    /// A table of words, shown in the report only (no CSV name).
    pub fn text(header: Vec<String>, rows: Vec<Vec<String>>) -> Self {
        Table {
            name: String::new(),
            header,
            rows: rows
                .into_iter()
                .map(|r| r.into_iter().map(Val::Text).collect())
                .collect(),
        }
    }

    /// Append a row.
    pub fn push(&mut self, row: Vec<Val>) {
        self.rows.push(row);
    }

    /// The table as CSV (quoted where a field needs it).
    pub fn csv(&self) -> Result<Vec<u8>> {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(&self.header)?;
        for r in &self.rows {
            w.write_record(r.iter().map(Val::csv))?;
        }
        w.into_inner().map_err(|e| anyhow::anyhow!("csv: {e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_agree_within_the_tolerance_relative_or_absolute_at_zero() {
        // 1.0005 against 1: relative difference 5e-4
        let c = Comparison::number("a", "q", 1.0005, 1.0, 1e-3);
        assert!(c.agree);
        assert!((c.rel_diff.unwrap() - 5e-4).abs() < 1e-12);
        assert!(!Comparison::number("a", "q", 1.0005, 1.0, 1e-4).agree);
        // a reference of 0: the absolute difference
        let z = Comparison::number("z", "q", -0.25, 0.0, 0.3);
        assert_eq!(z.rel_diff, Some(0.25));
        assert!(z.agree);
        assert!(z.signed_rel_diff().is_nan());
        // NaN never agrees, and is null in JSON
        let n = Comparison::number("n", "q", f64::NAN, 1.0, 1.0);
        assert!(!n.agree);
        assert_eq!(n.json()["ours"], Value::Null);
        assert!((Comparison::reference("q", 0.9, 1.0, "s").signed_rel_diff() + 0.1).abs() < 1e-15);
    }

    #[test]
    fn a_table_writes_numbers_in_shortest_round_trip_form() {
        let mut t = Table::numbers("t", &["x", "y"], vec![vec![0.1, 1e-7], vec![f64::NAN, 2.0]]);
        t.push(vec!["a, b".into(), f64::INFINITY.into()]);
        let s = String::from_utf8(t.csv().unwrap()).unwrap();
        assert_eq!(s, "x,y\n0.1,0.0000001\n,2\n\"a, b\",inf\n");
        for line in s.lines().skip(1).take(1) {
            for f in line.split(',') {
                let x: f64 = f.parse().unwrap();
                assert_eq!(csv_num(x), f);
            }
        }
    }
}
