//! # granflow
//!
//! DEM-CFD simulation of fluidized-bed spray granulators, particle by
//! particle: the integration crate that assembles the physics crates
//! (`granflow-contact` so far) and the `granflow` command line.
//!
//! - [`report`]: markdown tables (for the book) from `verify --json` output;
//! - [`verify`]: the verification cases behind `granflow verify`, each
//!   quantity with its reference, error, tolerance and cost.

pub mod report;
pub mod verify;

/// Write `bytes` to `path` atomically: to a temporary file beside it, then a
/// rename, so that no reader ever sees a half-written file.
pub fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::other("output path has no file name"))?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
