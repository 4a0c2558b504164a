//! (pitting: filled in by its issue.)
