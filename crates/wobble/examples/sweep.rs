//! A stability chart of the delayed skater over the gains (P, D) at V = 3 m/s: the share
//! of stable points and, along one row, where the verdict changes.
//!
//! `cargo run -p wobble --example sweep`

use wobble::sweep::{row_transitions, sweep, SweepAxis, SweepOptions};
use wobble::{ModelKind, Params};

pub fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut base = Params::default();
    base.set("V", 3.0)?;
    let spec = SweepOptions::new(
        ModelKind::DelayedPd,
        base,
        SweepAxis::parse("P:0:400:80")?,
        SweepAxis::parse("D:0:60:40")?,
    )?;
    let grid = sweep(&spec, &|_done, _total| {})?;
    let stable = grid.cells.iter().filter(|c| c.is_stable()).count();
    println!(
        "{} of {} points of the (P, D) chart at V = 3 m/s are asymptotically stable",
        stable,
        grid.cells.len()
    );
    let j = 20;
    println!(
        "at D = {:.2}: the verdict changes at P ≈ {:?}",
        spec.y.value(j),
        row_transitions(&grid, j)
    );
    Ok(())
}
