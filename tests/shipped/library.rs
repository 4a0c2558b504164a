//! A built FMU binary loaded as a foreign host loads it (`dlopen`, `dlsym`), for both the
//! FMI 2.0 and the FMI 3.0 tests, and the binary an environment variable names (the tests
//! drive it instead of the in-process functions). Included with `#[path]`.
#![allow(dead_code)]

use std::ffi::{CStr, CString, c_void};
use std::path::Path;
use std::sync::OnceLock;

/// A `dlopen`ed FMU binary; closed (and checked to close) on drop.
pub struct Library(*mut c_void);

// SAFETY: a dlopen handle may be used from any thread.
unsafe impl Send for Library {}
unsafe impl Sync for Library {}

impl Library {
    /// # Panics
    /// If the file does not load.
    pub fn open(path: &Path) -> Library {
        let c_path = CString::new(path.to_str().expect("library path is UTF-8")).unwrap();
        let h = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        assert!(!h.is_null(), "dlopen {} failed", path.display());
        Library(h)
    }

    /// The address of the exported symbol `name`, NULL if it is not exported.
    pub fn symbol(&self, name: &CStr) -> *mut c_void {
        unsafe { libc::dlsym(self.0, name.as_ptr()) }
    }
}

impl Drop for Library {
    fn drop(&mut self) {
        assert_eq!(unsafe { libc::dlclose(self.0) }, 0);
    }
}

/// The binary `$var` names, loaded once and kept open for the whole process (instances and
/// logger callbacks may outlive any one test), with `api` built from it; `None` when `$var`
/// is unset.
///
/// # Panics
/// If `$var` names a file that does not load or `api` refuses it: the tests must not silently
/// fall back to the in-process build.
pub fn shipped<A: Send + Sync>(
    cell: &'static OnceLock<Option<(Library, A)>>,
    var: &str,
    api: impl FnOnce(&Library) -> A,
) -> Option<&'static A> {
    cell.get_or_init(|| {
        let path = std::env::var_os(var)?;
        let library = Library::open(Path::new(&path));
        let api = api(&library);
        eprintln!(
            "C-API tests drive the shipped binary {} (${var})",
            Path::new(&path).display()
        );
        Some((library, api))
    })
    .as_ref()
    .map(|(_, api)| api)
}
