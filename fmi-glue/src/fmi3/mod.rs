//! FMI 3.0 co-simulation beside FMI 2.0, over the same [`Model`](crate::Model) and the same
//! variable table: [`Fmi3Model`] adds what only FMI 3.0 expresses (the independent variable,
//! structural parameters, arrays), [`export_fmi3!`](crate::export_fmi3) emits the 75 `fmi3*`
//! symbols, [`capi`] holds their guarded bodies, [`state`] the state machine.
//!
//! Where the standards agree the code is shared: settability per state, bounds, the step
//! checks, the snapshot of the shared variables and dynamics, the log categories. Where they
//! differ it is FMI 3.0's own: `nValues` and arrays, 1-byte Booleans, Enumerations through
//! Int64, a non-variadic `logMessage`, a plain resource path, Error → Terminated.

pub mod capi;
mod export;
pub mod instance;
pub mod state;
pub mod variable;

pub use export::FMI3_FUNCTIONS;
pub use instance::{Instance3, Type3, recorded_state};
pub use state::{Function3, State3};
pub use variable::{
    Fmi3Model, Kind3, Var3, Variable3, instantiation_token, lookup, value_reference,
};
