//! (compliance: filled in by its issue.)
