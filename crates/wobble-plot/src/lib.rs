//! wobble-plot (being built).
