//! One module per subcommand.

pub mod chart;
pub mod params;
pub mod simulate;
pub mod stability;
