//! wobble-spectrum (being built).
