//! (spectrum: filled in by its issue.)
