//! wobble-ode (being built).
