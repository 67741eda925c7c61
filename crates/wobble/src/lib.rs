//! wobble (being built).
