//! A drag law with validated inputs and a stated policy below its range.

use nalgebra::Vector3;

use crate::error::{DragError, non_negative, positive};
use crate::laws::{DragLaw, Slip};

/// What to do with a gas fraction below the law's validity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum BelowValidity {
    /// Evaluate the law at its smallest valid gas fraction (documented clamp;
    /// a DEM bed can locally pack below a law's data).
    #[default]
    Clamp,
    /// Return [`DragError::BelowValidity`].
    Error,
}

/// A chosen law and its policy.
///
/// # Examples
/// The paper's law (Gidaspow) on one of its particles in the draft tube,
/// eps = 0.9, 11 m/s gas, particle at 2 m/s:
/// ```
/// use granflow_drag::{DragLaw, DragModel};
/// use nalgebra::Vector3;
/// let m = DragModel::new(DragLaw::Gidaspow);
/// let v = std::f64::consts::PI / 6.0 * 27e-9;
/// let f = m.force(v, 0.9, &Vector3::new(0.0, 0.0, 11.0 / 0.9),
///                 &Vector3::new(0.0, 0.0, 2.0), 3e-3, 1.0139, 2.0656e-5).unwrap();
/// assert!(f.z > 0.0 && f.x == 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct DragModel {
    /// The law.
    pub law: DragLaw,
    /// The policy below its range.
    pub below: BelowValidity,
}

impl DragModel {
    /// The law with the clamp policy.
    pub fn new(law: DragLaw) -> Self {
        Self {
            law,
            below: BelowValidity::Clamp,
        }
    }

    /// Validate and assemble the [`Slip`] state, applying the policy.
    pub fn slip(
        &self,
        eps: f64,
        slip: f64,
        diameter: f64,
        density: f64,
        viscosity: f64,
    ) -> Result<Slip, DragError> {
        if !(eps > 0.0 && eps <= 1.0) {
            return Err(DragError::InvalidParameter {
                name: "eps",
                value: eps,
                expected: "in (0, 1]",
            });
        }
        let min = self.law.eps_min();
        let eps = if eps < min {
            match self.below {
                BelowValidity::Clamp => min,
                BelowValidity::Error => {
                    return Err(DragError::BelowValidity {
                        law: self.law.name(),
                        eps,
                        min,
                    });
                }
            }
        } else {
            eps
        };
        Ok(Slip {
            eps,
            slip: non_negative("slip", slip)?,
            diameter: positive("diameter", diameter)?,
            density: positive("density", density)?,
            viscosity: positive("viscosity", viscosity)?,
        })
    }

    /// `beta` (kg/(m3 s)) per unit mixture volume. The clamp changes the eps
    /// the law sees, not the solids fraction that multiplies it.
    pub fn beta(
        &self,
        eps: f64,
        slip: f64,
        diameter: f64,
        density: f64,
        viscosity: f64,
    ) -> Result<f64, DragError> {
        let s = self.slip(eps, slip, diameter, density, viscosity)?;
        Ok((1.0 - eps) * self.law.k(&s))
    }

    /// Drag force (N) on one particle of volume `volume` (m3) with velocity
    /// `v_p` in gas of interstitial velocity `u_g`:
    /// `V beta / (1 - eps) (u_g - v_p)` (the paper's Eq. 1).
    #[allow(clippy::too_many_arguments)]
    pub fn force(
        &self,
        volume: f64,
        eps: f64,
        u_g: &Vector3<f64>,
        v_p: &Vector3<f64>,
        diameter: f64,
        density: f64,
        viscosity: f64,
    ) -> Result<Vector3<f64>, DragError> {
        let volume = positive("volume", volume)?;
        let rel = u_g - v_p;
        if !rel.iter().all(|x| x.is_finite()) {
            return Err(DragError::InvalidParameter {
                name: "velocity",
                value: rel.norm(),
                expected: "finite (u_g and v_p without NaN or infinity)",
            });
        }
        let s = self.slip(eps, rel.norm(), diameter, density, viscosity)?;
        Ok(rel * (volume * self.law.k(&s)))
    }
}
