//! One module per subcommand.

pub mod amplitude;
pub mod basin;
pub mod chart;
pub mod params;
pub mod simulate;
pub mod stability;
