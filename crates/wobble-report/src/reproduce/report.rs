//! The report's data model and its two renderings: `summary.json` and `index.html`.

pub use crate::compare::{Comparison, Table, Val};
use serde_json::{json, Value};

/// A value as HTML: numbers to six significant digits, words escaped; a verdict in
/// one spelling (`statically unstable`, as the thesis writes it, not the machine name
/// `statically-unstable` of `summary.json`).
fn val_html(v: &Val) -> String {
    match v {
        Val::Num(x) => fmt_num(*x),
        Val::Text(s) => esc(&verdict_words(s)),
    }
}

/// The machine names of verdicts in words; other text unchanged.
fn verdict_words(s: &str) -> String {
    const VERDICTS: [&str; 7] = [
        "asymptotically-stable",
        "marginally-stable",
        "statically-unstable",
        "dynamically-unstable",
        "essentially-unstable",
        "lyapunov-stable",
        "stable-focus",
    ];
    let mut out = s.to_string();
    for v in VERDICTS {
        out = out.replace(v, &v.replace('-', " "));
    }
    out
}

/// A parameter as the thesis prints it: at most six significant digits, trailing zeros
/// dropped (100, 0.05, 0.294; π/3 as 1.0472).
pub fn fmt_param(x: f64) -> String {
    fmt_sig(x, 6)
}

/// `x` rounded to `digits` significant digits, in the shortest decimal form of the
/// rounded value (no trailing zeros): for numbers in running text.
pub fn fmt_sig(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - e).max(0) as usize;
    let rounded: f64 = format!("{x:.decimals$}").parse().unwrap_or(x);
    format!("{rounded}")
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

/// One item of the thesis: a table or a figure, with what we computed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    /// "Table 2.1", "Figure A.1", …
    pub id: String,
    /// What it shows, in a few words.
    pub title: String,
    /// Paragraphs of plain text.
    pub text: Vec<String>,
    /// PNG files relative to the report folder (an SVG of the same stem sits beside each).
    pub figures: Vec<String>,
    /// CSV files relative to the report folder.
    pub data: Vec<String>,
    /// A table shown in the section.
    pub table: Option<Table>,
    /// Our numbers against the thesis's.
    pub comparisons: Vec<Comparison>,
}

/// The whole report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Report {
    /// Groups of sections (a heading and its sections), in order.
    pub groups: Vec<(String, Vec<Section>)>,
}

impl Report {
    /// Every comparison of every section, in order.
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

    /// The box at the top: how many quantities were compared, how many agree and
    /// disagree, and a table of every disagreement (quantity, ours, thesis, why, a link to
    /// its section); `summary.json` linked.
    fn verdict_box(&self, total: usize, agree: usize) -> String {
        let mut h = format!(
            "<div class=\"verdict\" id=\"verdict\"><p><strong>{total}</strong> quantities compared with the thesis: \
             <strong class=\"ok\">{agree} agree</strong>, <strong class=\"no\">{} disagree</strong>. \
             Every number is in <a href=\"summary.json\">summary.json</a>.</p>\n",
            total - agree
        );
        let bad: Vec<(&Section, &Comparison)> = self
            .groups
            .iter()
            .flat_map(|(_, secs)| secs.iter())
            .flat_map(|s| {
                s.comparisons
                    .iter()
                    .filter(|c| !c.agree)
                    .map(move |c| (s, c))
            })
            .collect();
        if !bad.is_empty() {
            h.push_str("<table class=\"cmp\"><tr><th>disagreement</th><th>ours</th><th>thesis</th><th>why</th><th>section</th></tr>");
            for (s, c) in bad {
                h.push_str(&format!(
                    "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td><a href=\"#{}\">{}</a></td></tr>",
                    esc(&c.quantity),
                    val_html(&c.ours),
                    val_html(&c.thesis),
                    c.why.as_deref().map(|w| cite(&esc(w))).unwrap_or_default(),
                    anchor(&s.id),
                    esc(&s.id)
                ));
            }
            h.push_str("</table>\n");
        }
        h.push_str("</div>\n");
        h
    }

    /// `index.html`, self-contained apart from the images beside it (no image sizes).
    pub fn html(&self, generated: &str, resolution: &str) -> String {
        self.html_sized(generated, resolution, &|_| None)
    }

    /// `index.html` with each image's width and height from `size` (pixels, by its path
    /// relative to the report), so the page does not reflow as lazily loaded images
    /// arrive.
    pub fn html_sized(
        &self,
        generated: &str,
        resolution: &str,
        size: &dyn Fn(&str) -> Option<(u32, u32)>,
    ) -> String {
        let mut h = String::new();
        let agree = self.items().filter(|c| c.agree).count();
        let total = self.items().count();
        h.push_str(&format!(
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>wobble — the thesis reproduced</title>\n<style>{CSS}</style></head><body>\n\
             <h1>The effect of time delay in skateboard balancing — reproduced</h1>\n\
             <p class=\"meta\">Generated by wobble {} on {generated} ({resolution} resolution). \
             {agree} of {total} compared quantities agree with the thesis; each disagreement says why.</p>\n",
            env!("CARGO_PKG_VERSION")
        ));
        h.push_str(&self.verdict_box(total, agree));
        h.push_str("<nav id=\"contents\"><ul>");
        for (g, secs) in &self.groups {
            h.push_str(&format!(
                "<li><a href=\"#{}\">{}</a><ul>",
                anchor(g),
                esc(g)
            ));
            for s in secs {
                let n = s.comparisons.iter().filter(|c| !c.agree).count();
                let mark = if n > 0 {
                    format!(" <span class=\"no\">({n} disagree)</span>")
                } else {
                    String::new()
                };
                h.push_str(&format!(
                    "<li><a href=\"#{}\">{}</a>{mark}</li>",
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
                    h.push_str(&format!("<p>{}</p>\n", cite(&esc(&verdict_words(p)))));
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
                            h.push_str(&format!("<td>{}</td>", val_html(c)));
                        }
                        h.push_str("</tr>");
                    }
                    h.push_str("</table>\n");
                }
                if !s.comparisons.is_empty() {
                    // a why column only where some row has a reason
                    let why = s.comparisons.iter().any(|c| c.why.is_some());
                    h.push_str(&format!(
                        "<table class=\"cmp\"><tr><th>quantity</th><th>ours</th><th>thesis</th><th>difference</th><th></th>{}</tr>",
                        if why { "<th>why</th>" } else { "" }
                    ));
                    for c in &s.comparisons {
                        let mark = if c.agree {
                            "<td class=\"ok\">agree</td>"
                        } else {
                            "<td class=\"no\">disagree</td>"
                        };
                        let reason = if why {
                            format!(
                                "<td>{}</td>",
                                c.why.as_deref().map(|w| cite(&esc(w))).unwrap_or_default()
                            )
                        } else {
                            String::new()
                        };
                        h.push_str(&format!(
                            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td>{mark}{reason}</tr>",
                            esc(&c.quantity),
                            val_html(&c.ours),
                            val_html(&c.thesis),
                            rel_diff_html(c),
                        ));
                    }
                    h.push_str("</table>\n");
                }
                for f in &s.figures {
                    let svg = f.trim_end_matches(".png").to_string() + ".svg";
                    let dims = size(f)
                        .map(|(w, h)| format!(" width=\"{w}\" height=\"{h}\""))
                        .unwrap_or_default();
                    let what = if s.figures.len() > 1 {
                        format!("{} — {} ({})", s.id, s.title, figure_name(f, &s.figures))
                    } else {
                        format!("{} — {}", s.id, s.title)
                    };
                    h.push_str(&format!(
                        "<figure><a href=\"{svg}\"><img src=\"{f}\"{dims} alt=\"{}\" loading=\"lazy\"></a>\
                         <figcaption>{} <a href=\"{svg}\">(SVG for print)</a></figcaption></figure>\n",
                        esc(&what),
                        esc(&what)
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
                h.push_str("<p class=\"back\"><a href=\"#contents\">↑ contents</a> · <a href=\"#verdict\">↑ verdict</a></p>\n</section>\n");
            }
        }
        h.push_str("</main></body></html>\n");
        h
    }
}

const CSS: &str = "body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
h1{font-size:1.6em}h2{border-bottom:2px solid #0072B2;padding-bottom:.2em;margin-top:2em}h3{font-size:1.1em}\
.meta{color:#555}.verdict{border:2px solid #0072B2;border-radius:6px;padding:.2em 1em;margin:1em 0;background:#f5f9fc}.verdict p{font-size:1.05em}nav p{font-size:.9em;margin:.3em 0}\
table{border-collapse:collapse;margin:.8em 0;font-size:.9em}td,th{border:1px solid #ccc;padding:.25em .6em;text-align:left}\
th{background:#f2f2f2}.ok{color:#007a4d;font-weight:bold}.no{color:#c0392b;font-weight:bold}\
figure{margin:1em 0}figure img{max-width:100%;height:auto;border:1px solid #eee}table{max-width:100%;overflow-x:auto;display:block}.data-links{font-size:.85em;color:#555}figcaption{font-size:.85em;color:#444;margin-top:.3em}.back{font-size:.8em;text-align:right;margin:.2em 0 1.5em}";

/// What tells figure `f` apart from the other `figures` of its section: its file stem
/// (`fig3.11_V1`), or its folder where another figure has the same stem
/// (`beyond/basin_v_p_unlimited/basin.png` → `basin_v_p_unlimited`).
fn figure_name<'a>(f: &'a str, figures: &[String]) -> &'a str {
    fn stem(f: &str) -> &str {
        f.rsplit('/').next().unwrap_or(f).trim_end_matches(".png")
    }
    let own = stem(f);
    let shared = figures.iter().filter(|g| stem(g) == own).count() > 1;
    match (shared, f.rsplit('/').nth(1)) {
        (true, Some(folder)) => folder,
        _ => own,
    }
}

/// Width and height of a PNG from its header (IHDR), if `path` is one.
pub fn png_size(path: &std::path::Path) -> Option<(u32, u32)> {
    use std::io::Read;
    let mut head = [0u8; 24];
    std::fs::File::open(path).ok()?.read_exact(&mut head).ok()?;
    if &head[..8] != b"\x89PNG\r\n\x1a\n" || &head[12..16] != b"IHDR" {
        return None;
    }
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    Some((be(&head[16..20]), be(&head[20..24])))
}

/// The difference column: relative where the thesis's value is not 0, else absolute
/// (marked), empty for words.
fn rel_diff_html(c: &Comparison) -> String {
    match (c.rel_diff, &c.thesis) {
        (Some(r), Val::Num(t)) if *t == 0.0 => format!("{r:.1e} (abs.)"),
        (Some(r), _) => format!("{r:.1e}"),
        (None, _) => String::new(),
    }
}

/// Links to the cited documents (copied into the report's `docs/`) in escaped text.
fn cite(escaped: &str) -> String {
    let mut out = escaped.to_string();
    for (name, _) in super::CITED_DOCS {
        out = out.replace(name, &format!("<a href=\"{name}\">{name}</a>"));
    }
    out
}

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
