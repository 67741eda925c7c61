//! A small safe-push map of the delayed skater (case E.1) over speed V and reflex delay τ:
//! the largest σ(0) it survives at each point (3 × 3 points, so it runs in seconds).
//!
//! `cargo run -p wobble --example basin`

use wobble::basin::{basin_map, BasinOptions};
use wobble::sweep::SweepAxis;
use wobble::{cases, ModelKind};

pub fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = cases::get("E.1")?.params;
    let spec = BasinOptions::new(
        ModelKind::DelayedPd,
        p,
        SweepAxis::parse("V:1.5:2.5:3")?,
        SweepAxis::parse("tau:0.1:0.3:3")?,
    )?;
    let map = basin_map(&spec, &|_done, _total| {})?;
    println!("safe σ(0) [rad/s] by V (columns) and τ (rows):");
    for j in 0..spec.y.points {
        let row: Vec<String> = (0..spec.x.points)
            .map(|i| format!("{:.3}", map.cells[j * spec.x.points + i].push.safe))
            .collect();
        println!("  τ = {:.2}: {}", spec.y.value(j), row.join("  "));
    }
    Ok(())
}
