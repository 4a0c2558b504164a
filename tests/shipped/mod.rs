//! Which FMI 2.0 binary the C-API tests drive: the shipped FMU binary named by `$PGP_CDYLIB`
//! (the cross-linked linux64 build that goes into the archive; `scripts/test.sh` sets it after
//! packing), or this build's own functions in-process when it is unset (plain `cargo test`).
//! Included with `#[path]` after `support`, like it. (`tests/fmi3_support/` does the same for
//! FMI 3.0 with `$PGP_CDYLIB_FMI3`.)
#![allow(dead_code)]

#[path = "library.rs"]
mod library;

use crate::support::host::Api;
use std::sync::OnceLock;

pub use library::Library;

impl Library {
    /// The 34 FMI 2.0 functions; panics naming the first one not exported.
    pub fn api(&self) -> Api {
        // SAFETY: an FMU binary exports the FMI 2.0 functions with their standard signatures.
        unsafe { Api::from_lookup(|name| self.symbol(name)) }
            .unwrap_or_else(|missing| panic!("{missing} is not exported"))
    }
}

/// `in_process`, or the API of `$PGP_CDYLIB` when that is set.
///
/// # Panics
/// If `$PGP_CDYLIB` names a file that does not load or lacks an FMI 2.0 function: the tests
/// must not silently fall back to the in-process build.
pub fn api_or_shipped(in_process: Api) -> Api {
    static SHIPPED: OnceLock<Option<(Library, Api)>> = OnceLock::new();
    library::shipped(&SHIPPED, "PGP_CDYLIB", Library::api).map_or(in_process, |api| *api)
}
