//! The speed wobble of case E.4 as a periodic orbit: start from a simulation, correct it
//! by Fourier collocation, compute its Floquet multipliers and check it against a fresh
//! simulation from the orbit's own history.
//!
//! `cargo run -p wobble --example orbit`

use wobble::cases;
use wobble::orbits::{orbit_from_simulation, OrbitOptions};

pub fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = cases::get("E.4")?.params;
    let opts = OrbitOptions::default();
    let orbit = orbit_from_simulation(&p, 60.0, &opts)?;
    println!(
        "E.4 limit cycle: period T = {:.6} s, amplitude max|φ| = {:.6} rad",
        orbit.period, orbit.amplitude
    );
    let f = orbit.floquet(&opts)?;
    println!(
        "  Floquet: trivial multiplier {:.2e} from 1, largest other |μ| = {:.4} → {}",
        f.trivial_error,
        f.max_nontrivial,
        if f.stable { "stable" } else { "unstable" }
    );
    let dev = orbit.deviation_by_simulation(3)?;
    let dev: Vec<String> = dev.iter().map(|d| format!("{d:.2e}")).collect();
    println!("  |φ_sim − φ_orbit| per period: {}", dev.join(", "));
    Ok(())
}
