//! # wobble
//!
//! Dynamics and stability of a skateboard under human control, after B. Várszegi,
//! *The effect of time delay in skateboard balancing* (MSc thesis, BME, 2013).
//!
//! Data flows one way: [`params`] → [`model`] → analysis → results. Nothing in this crate
//! reads files or prints; the `wobble` binary does.
//!
//! - [`params`]: the thesis's symbols, their sources (TOML, overrides) and validation;
//! - [`groups`]: the dimensionless groups (2.1.35), (2.2.25), (3.3.3), (3.4.14);
//! - [`cases`]: every parameter table of the thesis as a preset;
//! - [`model`]: the equations of motion of every model behind [`model::EquationsOfMotion`];
//! - [`mechanics`]: a first-principles Appell–Gibbs derivation that checks the closed forms;
//! - [`energy`]: total energy (A.0.1) and the conserved quantity (2.2.18).

pub mod amplitude;
pub mod basin;
pub mod cases;
pub mod energy;
pub mod error;
pub mod groups;
pub mod linear;
pub mod mechanics;
pub mod model;
pub mod nonlinear;
pub mod orbits;
pub mod params;
pub mod report_json;
pub mod simulate;
pub mod sweep;

pub use error::{ModelError, ParamError};
pub use groups::Groups;
pub use model::{AnyModel, EquationsOfMotion, ModelKind};
pub use params::{Params, SpringLaw};
