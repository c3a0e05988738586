//! The forces the gas exerts on one particle besides the drag.
//!
//! In Model A (Zhou et al. 2010, sets I and II; the seed paper's Eq. 1 and 3)
//! a particle of volume `V` feels `-V grad p` and the drag
//! `V beta / (1 - eps)(u - v)`; the gas momentum equation carries
//! `-eps grad p` and minus the summed drag per cell volume. In Model B
//! (set III) the gas carries `-grad p`, and the particle feels the drag
//! divided by eps and the buoyancy `-V rho_g g` instead of `-V grad p`.

use nalgebra::Vector3;

/// The pressure-gradient (generalised buoyancy) force `-V grad p` (N).
///
/// # Examples
/// Hydrostatic gas, `grad p = rho_g g`: the buoyancy of the paper's particle.
/// ```
/// use granflow_drag::force::pressure_gradient;
/// use nalgebra::Vector3;
/// let v = std::f64::consts::PI / 6.0 * 27e-9;
/// let f = pressure_gradient(v, &Vector3::new(0.0, 0.0, -1.0139 * 9.81));
/// assert!((f.z - v * 1.0139 * 9.81).abs() < 1e-15);
/// ```
pub fn pressure_gradient(volume: f64, grad_p: &Vector3<f64>) -> Vector3<f64> {
    -grad_p * volume
}

/// The Model B particle force: drag (Model A form) divided by eps, plus the
/// buoyancy `-V rho_g g`.
pub fn model_b_particle_force(
    drag_model_a: &Vector3<f64>,
    eps: f64,
    volume: f64,
    gas_density: f64,
    gravity: &Vector3<f64>,
) -> Vector3<f64> {
    drag_model_a / eps - gravity * (volume * gas_density)
}
