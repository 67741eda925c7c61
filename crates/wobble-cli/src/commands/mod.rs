//! One module per subcommand.

pub mod params;
pub mod simulate;
pub mod stability;
