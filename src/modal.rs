//! (modal: filled in by its issue.)
