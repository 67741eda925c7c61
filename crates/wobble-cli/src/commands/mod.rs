//! One module per subcommand.

pub mod params;
