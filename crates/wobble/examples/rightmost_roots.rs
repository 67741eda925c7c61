//! The linear stability of the delayed skater's straight-line motion at case E.1 and at
//! E.4 (the speed wobble): the verdict, the rightmost characteristic roots of (3.4.8) and
//! the critical values of the thesis.
//!
//! `cargo run -p wobble --example rightmost_roots`

use wobble::linear::stability;
use wobble::{cases, ModelKind};

pub fn main() -> Result<(), Box<dyn std::error::Error>> {
    for name in ["E.1", "E.4"] {
        let p = cases::get(name)?.params;
        let s = stability(ModelKind::DelayedPd, &p)?;
        println!("case {name}: {:?}", s.verdict);
        for z in s.rightmost_roots.iter().take(4) {
            println!("  λ = {:+.6} {:+.6} i", z.re, z.im);
        }
        for c in &s.critical {
            if let Ok(v) = &c.value {
                println!("  {} = {v:.6}  ({})", c.key, c.meaning);
            }
        }
    }
    Ok(())
}
