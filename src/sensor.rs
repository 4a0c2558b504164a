//! (sensor: filled in by its issue.)
