//! The verification cases of `granflow verify`: those of `granflow-verify`
//! (one per physics crate and law) and the scene-level cases of the
//! granulator itself ([`crate::scene_cases`]), which live here because they
//! need the assembled simulation.

pub use granflow_verify::*;

/// Every case: the physics crates' first, then the scene-level ones.
pub fn cases() -> Vec<Case> {
    let mut v = granflow_verify::cases();
    v.extend(crate::scene_cases::cases());
    v
}

/// Look a case up by name.
pub fn find(name: &str) -> Option<Case> {
    cases().into_iter().find(|c| c.name == name)
}
