//! The delayed PD skater of case E.1 started from a history that is not straight-line
//! motion: on [−τ, 0] it wobbles, φ(t) = 0.05 sin 3t, σ(t) = φ′(t) = 0.15 cos 3t, while the
//! board rolls straight on, X = V t, Y = ψ = 0. The state at t = 0 is the history's end
//! value (σ = 0.15 rad/s, everything else 0). Integrated to t = 20 s at rtol 1e-10.
//!
//! `cargo run -p wobble --example custom_history`

use wobble::simulate::{History, SimProblem, Simulation};
use wobble::{cases, ModelKind};

/// The run of this example (also checked by `tests/all/simulation_problem.rs`).
pub fn run() -> Result<Simulation, Box<dyn std::error::Error>> {
    let p = cases::get("E.1")?.params;
    let v = p.V;
    let history = History::function(move |t, x, dx| {
        // state (σ, φ, X, Y, ψ) and its derivative at t ∈ [−τ, 0]
        x.copy_from_slice(&[
            0.15 * (3.0 * t).cos(),
            0.05 * (3.0 * t).sin(),
            v * t,
            0.0,
            0.0,
        ]);
        dx.copy_from_slice(&[-0.45 * (3.0 * t).sin(), 0.15 * (3.0 * t).cos(), v, 0.0, 0.0]);
    });
    let sim = SimProblem::new(ModelKind::DelayedPd, &p)
        .history(history)
        .initial_state([0.15, 0.0, 0.0, 0.0, 0.0])
        .t_end(20.0)
        .tolerances(1e-10, 1e-12)
        .solve()?;
    Ok(sim)
}

pub fn main() -> Result<(), Box<dyn std::error::Error>> {
    let sim = run()?;
    println!(
        "case E.1 from φ(t) = 0.05 sin 3t on [−τ, 0]: {} at t = {} s ({} steps)",
        sim.outcome().label(),
        sim.t_final(),
        sim.stats().accepted
    );
    for (name, value) in sim.state_names().iter().zip(sim.solution.x_final()) {
        println!("  {name:>5} = {value:+.10e}");
    }
    Ok(())
}
