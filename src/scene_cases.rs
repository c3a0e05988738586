//! Scene-level verification cases: they need the assembled granulator, so
//! they live here rather than in `granflow-verify` (which the physics
//! crates' cases use and which must not depend on this crate).

use granflow_verify::Case;

/// The scene-level cases.
pub fn cases() -> Vec<Case> {
    Vec::new()
}
