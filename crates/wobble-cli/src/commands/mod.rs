//! One module per subcommand.

pub mod amplitude;
pub mod basin;
pub mod bifurcation;
pub mod capabilities;
pub mod chart;
pub mod design;
pub mod ensemble;
pub mod equilibria;
pub mod explore;
pub mod hopf;
pub mod orbits;
pub mod params;
pub mod portrait;
pub mod reproduce;
pub mod simulate;
pub mod stability;
