//! (quadrature: filled in by its issue.)
