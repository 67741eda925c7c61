//! wobble-ode: adaptive explicit Runge–Kutta integrators with dense output and events, and a
//! neutral delay differential equation solver built on them. Domain-agnostic, no I/O.

mod dde;
mod error;
mod event;
mod ode;
mod options;
mod rk;
mod solution;
mod tableau;

pub use dde::{solve_neutral, History, NeutralDdeSystem};
pub use error::{Error, RhsError};
pub use event::{Direction, Event};
pub use ode::{solve_ode, OdeSystem};
pub use options::{Method, Options, Tolerance};
pub use solution::{EventHit, Solution, Stats};
pub use tableau::Tableau;
