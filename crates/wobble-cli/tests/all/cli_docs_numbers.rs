//! A sentence of the docs is a claim too (issue 26): the numbers the docs print where the
//! code can say them, read from the docs' text and compared with `wobble stability
//! --json`. A doc that drifts from the code (docs/noise.md once called 1.9 m/s "V_c")
//! fails here, naming the file and the sentence.

use crate::common::wobble;

fn doc(name: &str) -> String {
    let path = format!("{}/../../docs/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The number printed right after `prefix` in `text` (the first occurrence).
fn number_after(text: &str, prefix: &str, file: &str) -> f64 {
    let at = text
        .find(prefix)
        .unwrap_or_else(|| panic!("{file}: no sentence with `{prefix}`"));
    let rest = &text[at + prefix.len()..];
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-'))
        .unwrap_or(rest.len());
    rest[..end]
        .parse()
        .unwrap_or_else(|_| panic!("{file}: `{prefix}` is not followed by a number"))
}

/// `wobble stability ARGS --json`.
fn stability(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = wobble(&[&["stability", "--json"][..], args].concat());
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

/// `claimed` as printed with `decimals` decimals equals `actual` rounded the same way.
fn same_printed(claimed: f64, actual: f64, decimals: i32, what: &str) {
    let half_ulp = 0.5 * 10f64.powi(-decimals) + 1e-12;
    assert!(
        (claimed - actual).abs() <= half_ulp,
        "{what}: the doc says {claimed}, the code gives {actual}"
    );
}

#[test]
fn noise_md_critical_speed_and_gain() {
    let text = doc("noise.md");
    // "the critical speed V_c = 1.286 m/s of (2.1.47b)" at the defaults (case E.1's board)
    let v_c = number_after(&text, "speed V_c = ", "noise.md");
    let c = &stability(&[])["critical"];
    same_printed(v_c, c["V_c"].as_f64().unwrap(), 3, "noise.md V_c");
    // "P_c = 50 N m at V ≈ 1.9 m/s": the saddle-node gain (3.3.14) at 1.9 m/s is the
    // rider's P = 50 N m to within the 2 % that "≈ 1.9" (two digits) leaves
    let v = number_after(&text, "P_c = 50 N m at V ≈ ", "noise.md");
    let p_c = stability(&["--set", &format!("V={v}")])["critical"]["P_c"]
        .as_f64()
        .unwrap();
    assert!(
        (p_c - 50.0).abs() < 1.0,
        "noise.md: P_c({v} m/s) = {p_c}, not ≈ 50"
    );
}

#[test]
fn errata_md_case_e2_saddle_node_gain() {
    // "P = 46 N m is 0.9 % above P_SN = 45.61 N m (3.4.11)"
    let text = doc("ERRATA.md");
    let p_sn = number_after(&text, "above P_SN = ", "ERRATA.md");
    let c = &stability(&["--case", "E.2"])["critical"];
    let actual = c["P_sn"].as_f64().unwrap();
    same_printed(p_sn, actual, 2, "ERRATA.md P_SN of E.2");
    let pct = number_after(&text, "P = 46 N m is ", "ERRATA.md");
    same_printed(
        pct,
        100.0 * (46.0 / actual - 1.0),
        1,
        "ERRATA.md E.2's excess",
    );
}

#[test]
fn controllers_md_table_of_stiffnesses() {
    // the table "s_t | r (3.4.14) | bound (3.4.28) | … | verdict (P < P_c = …)" at V = 2
    let text = doc("controllers.md");
    let mut rows = 0;
    for line in text.lines() {
        let cells: Vec<&str> = line
            .trim()
            .trim_matches('|')
            .split('|')
            .map(str::trim)
            .collect();
        if cells.len() != 8 || !["50", "100", "200", "400"].contains(&cells[0]) {
            continue;
        }
        let s_t = cells[0];
        let c = &stability(&["--set", "V=2", "--set", &format!("s_t={s_t}")])["critical"];
        let r: f64 = cells[1].parse().unwrap();
        same_printed(
            r,
            c["r"].as_f64().unwrap(),
            2,
            &format!("controllers.md r at s_t = {s_t}"),
        );
        let bound: f64 = cells[2].parse().unwrap();
        same_printed(
            bound,
            c["tau_max"].as_f64().unwrap(),
            4,
            &format!("controllers.md bound (3.4.28) at s_t = {s_t}"),
        );
        if let Some(at) = cells[7].find("P_c = ") {
            let p_c: f64 = cells[7][at + 6..].trim_end_matches(')').parse().unwrap();
            same_printed(
                p_c,
                c["P_c"].as_f64().unwrap(),
                2,
                &format!("controllers.md P_c at s_t = {s_t}"),
            );
        }
        rows += 1;
    }
    assert_eq!(
        rows, 4,
        "controllers.md: the table of four stiffnesses was not found"
    );
}

/// docs/controllers-distributed.md, "Design with a distributed delay": every row of the
/// table of Table E.1's best gains is what `wobble design --case E.1 --speeds 2:3:2` gives at
/// V = 2 m/s with that kernel (P, D, margin, margin/τ, area, to the printed digits), and its
/// last column the `delay_margin` of `wobble stability` at E.1's own gains.
#[test]
fn controllers_distributed_md_design_table() {
    let file = "controllers-distributed.md";
    let text = doc(file);
    let at = text
        .find("| reflex delay | best P (N m) |")
        .unwrap_or_else(|| panic!("{file}: the design table was not found"));
    let mut rows = 0;
    for line in text[at..].lines().skip(2) {
        if !line.starts_with('|') {
            break;
        }
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        let sets: Vec<String> = match cells[0] {
            "fixed τ" => vec![],
            k if k.starts_with("gamma n = ") => vec![
                "kernel=gamma".into(),
                format!("kernel_order={}", &k["gamma n = ".len()..]),
            ],
            k if k.starts_with("window w = ") => vec![
                "kernel=window".into(),
                format!("window={}", k["window w = ".len()..].trim_end_matches(" s")),
            ],
            k => panic!("{file}: a row {k:?}"),
        };
        let mut args: Vec<&str> = vec!["design", "--json", "--case", "E.1", "--speeds", "2:3:2"];
        let mut st: Vec<&str> = vec!["--case", "E.1"];
        for s in &sets {
            args.extend(["--set", s]);
            st.extend(["--set", s]);
        }
        let (code, out, err) = wobble(&args);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let row = &v["speeds"][0];
        let num = |c: &str| -> (f64, i32) {
            let c = c.split_whitespace().next().unwrap();
            let d = c.find('.').map_or(0, |i| (c.len() - i - 1) as i32);
            (c.parse().unwrap(), d)
        };
        for (col, key) in [
            (1, "P"),
            (2, "D"),
            (3, "delay_margin"),
            (4, "margin_ratio"),
            (5, "region_area"),
        ] {
            let (claimed, decimals) = num(cells[col]);
            let actual = row[key].as_f64().unwrap();
            same_printed(
                claimed,
                actual,
                decimals,
                &format!("{file} {} {key}", cells[0]),
            );
        }
        let (claimed, decimals) = num(cells[6]);
        let m = stability(&st)["critical"]["delay_margin"].as_f64().unwrap();
        same_printed(
            claimed,
            m,
            decimals,
            &format!("{file} {} margin at E.1", cells[0]),
        );
        rows += 1;
    }
    assert_eq!(rows, 7, "{file}: the design table's rows");
}
