//! PittedGearPair: a spur gear pair whose pinion has one pitted tooth.
//!
//! Pure physics lives in plain modules with no FFI:
//! [`geometry`] (involute pair, contact mapping) → [`compliance`] (potential-energy terms per tooth)
//! with [`pitting`] (elliptic-cylinder pits) → [`tvms`] (mesh stiffness over a pinion revolution)
//! → [`dynamics`] (4-DOF model and its integrator) with [`sensor`] (anti-aliasing accelerometer).
//! [`fmu`] is the thin FMI 2.0 binding of that model onto the generic `fmi-glue` crate.
//! See `ARCHITECTURE.md`.

pub mod compliance;
pub mod dynamics;
pub mod fmu;
pub mod geometry;
pub mod modal;
pub mod pitting;
pub mod quadrature;
pub mod sensor;
pub mod spectrum;
pub mod tvms;
