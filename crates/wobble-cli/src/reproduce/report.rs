//! The report's data model and its two renderings: `summary.json` and `index.html`.

use serde_json::{json, Value};

/// A value on either side of a comparison: a number or a word (a verdict).
#[derive(Debug, Clone, PartialEq)]
pub enum Val {
    Num(f64),
    Text(String),
}

impl Val {
    fn json(&self) -> Value {
        match self {
            Val::Num(x) if x.is_finite() => json!(x),
            Val::Text(s) => json!(s),
            _ => Value::Null,
        }
    }
    fn html(&self) -> String {
        match self {
            Val::Num(x) => fmt_num(*x),
            Val::Text(s) => esc(s),
        }
    }
}

/// A parameter as the thesis prints it: the shortest decimal that round-trips.
pub fn fmt_param(x: f64) -> String {
    format!("{x}")
}

/// Six significant digits, like the thesis's printed values.
pub fn fmt_num(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        let digits = (6 - 1 - x.abs().log10().floor().max(0.0) as i32).max(0) as usize;
        format!("{x:.digits$}")
    } else {
        format!("{x:.5e}")
    }
}

/// One compared quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    pub id: String,
    pub quantity: String,
    pub ours: Val,
    pub thesis: Val,
    pub rel_diff: Option<f64>,
    pub agree: bool,
    /// One sentence on why, where we disagree (or how the thesis's number is read).
    pub why: Option<String>,
}

impl Comparison {
    /// A numeric comparison; agrees within `tol` relative.
    pub fn number(id: &str, quantity: &str, ours: f64, thesis: f64, tol: f64) -> Self {
        let rel = if thesis == 0.0 {
            (ours - thesis).abs()
        } else {
            ((ours - thesis) / thesis).abs()
        };
        Comparison {
            id: id.into(),
            quantity: quantity.into(),
            ours: Val::Num(ours),
            thesis: Val::Num(thesis),
            rel_diff: Some(rel),
            agree: rel <= tol,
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
            rel_diff: None,
            agree,
            why: None,
        }
    }
    pub fn because(mut self, why: impl Into<String>) -> Self {
        self.why = Some(why.into());
        self
    }
    fn json(&self) -> Value {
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

/// A simple table (header + rows of cells).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

/// One item of the thesis: a table or a figure, with what we computed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    /// "Table 2.1", "Figure A.1", …
    pub id: String,
    pub title: String,
    /// Paragraphs of plain text.
    pub text: Vec<String>,
    /// PNG files relative to the report folder (an SVG of the same stem sits beside each).
    pub figures: Vec<String>,
    /// CSV files relative to the report folder.
    pub data: Vec<String>,
    pub table: Option<Table>,
    pub comparisons: Vec<Comparison>,
}

/// The whole report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    pub groups: Vec<(String, Vec<Section>)>,
}

impl Report {
    pub fn items(&self) -> impl Iterator<Item = &Comparison> {
        self.groups
            .iter()
            .flat_map(|(_, s)| s.iter())
            .flat_map(|s| s.comparisons.iter())
    }

    /// `summary.json`: every compared number.
    pub fn summary_json(&self, generated: &str, resolution: &str) -> Value {
        let items: Vec<Value> = self.items().map(|c| c.json()).collect();
        let agree = self.items().filter(|c| c.agree).count();
        json!({
            "generator": format!("wobble {}", env!("CARGO_PKG_VERSION")),
            "generated": generated,
            "resolution": resolution,
            "agree": agree,
            "disagree": items.len() - agree,
            "items": items,
        })
    }

    /// `index.html`, self-contained apart from the images beside it.
    pub fn html(&self, generated: &str, resolution: &str) -> String {
        let mut h = String::new();
        let agree = self.items().filter(|c| c.agree).count();
        let total = self.items().count();
        h.push_str(&format!(
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>wobble — the thesis reproduced</title>\n<style>{CSS}</style></head><body>\n\
             <h1>The effect of time delay in skateboard balancing — reproduced</h1>\n\
             <p class=\"meta\">Generated by wobble {} on {generated} ({resolution} resolution). \
             {agree} of {total} compared quantities agree with the thesis; each disagreement says why.</p>\n",
            env!("CARGO_PKG_VERSION")
        ));
        h.push_str("<nav><ul>");
        for (g, secs) in &self.groups {
            h.push_str(&format!(
                "<li><a href=\"#{}\">{}</a><ul>",
                anchor(g),
                esc(g)
            ));
            for s in secs {
                h.push_str(&format!(
                    "<li><a href=\"#{}\">{}</a></li>",
                    anchor(&s.id),
                    esc(&s.id)
                ));
            }
            h.push_str("</ul></li>");
        }
        h.push_str("</ul></nav>\n<main>\n");
        for (g, secs) in &self.groups {
            h.push_str(&format!("<h2 id=\"{}\">{}</h2>\n", anchor(g), esc(g)));
            for s in secs {
                h.push_str(&format!(
                    "<section id=\"{}\"><h3>{} — {}</h3>\n",
                    anchor(&s.id),
                    esc(&s.id),
                    esc(&s.title)
                ));
                for p in &s.text {
                    h.push_str(&format!("<p>{}</p>\n", esc(p)));
                }
                if let Some(t) = &s.table {
                    h.push_str("<table class=\"data\"><tr>");
                    for c in &t.header {
                        h.push_str(&format!("<th>{}</th>", esc(c)));
                    }
                    h.push_str("</tr>");
                    for r in &t.rows {
                        h.push_str("<tr>");
                        for c in r {
                            h.push_str(&format!("<td>{}</td>", esc(c)));
                        }
                        h.push_str("</tr>");
                    }
                    h.push_str("</table>\n");
                }
                if !s.comparisons.is_empty() {
                    h.push_str("<table class=\"cmp\"><tr><th>quantity</th><th>ours</th><th>thesis</th><th>rel. diff.</th><th></th><th>why</th></tr>");
                    for c in &s.comparisons {
                        let mark = if c.agree {
                            "<td class=\"ok\">agree</td>"
                        } else {
                            "<td class=\"no\">disagree</td>"
                        };
                        h.push_str(&format!(
                            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td>{mark}<td>{}</td></tr>",
                            esc(&c.quantity),
                            c.ours.html(),
                            c.thesis.html(),
                            c.rel_diff.map(|r| format!("{r:.1e}")).unwrap_or_default(),
                            c.why.as_deref().map(esc).unwrap_or_default()
                        ));
                    }
                    h.push_str("</table>\n");
                }
                for f in &s.figures {
                    let svg = f.trim_end_matches(".png").to_string() + ".svg";
                    h.push_str(&format!(
                        "<figure><a href=\"{svg}\"><img src=\"{f}\" alt=\"{}\"></a></figure>\n",
                        esc(&s.id)
                    ));
                }
                if !s.data.is_empty() {
                    h.push_str("<p class=\"data-links\">data: ");
                    let links: Vec<String> = s
                        .data
                        .iter()
                        .map(|d| format!("<a href=\"{d}\">{d}</a>"))
                        .collect();
                    h.push_str(&links.join(", "));
                    h.push_str("</p>\n");
                }
                h.push_str("</section>\n");
            }
        }
        h.push_str("</main></body></html>\n");
        h
    }
}

const CSS: &str = "body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
h1{font-size:1.6em}h2{border-bottom:2px solid #0072B2;padding-bottom:.2em;margin-top:2em}h3{font-size:1.1em}\
.meta{color:#555}nav p{font-size:.9em;margin:.3em 0}\
table{border-collapse:collapse;margin:.8em 0;font-size:.9em}td,th{border:1px solid #ccc;padding:.25em .6em;text-align:left}\
th{background:#f2f2f2}.ok{color:#007a4d;font-weight:bold}.no{color:#c0392b;font-weight:bold}\
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #eee}.data-links{font-size:.85em;color:#555}";

/// HTML escaping.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn anchor(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect()
}
