//! (geometry: filled in by its issue.)
