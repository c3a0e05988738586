//! Conventions of the momentum exchange coefficient, and conversions.
//!
//! granflow's `beta` is MFIX's Model A `F_gs` (Syamlal, Rogers & O'Brien
//! 1993, the MFIX theory guide): per unit mixture volume, multiplying the
//! interstitial slip `u_g - v_p`, Reynolds numbers built on `eps rho_g`
//! where the law says so. The drag on one particle of volume `V` is
//! `V beta / (1 - eps) (u_g - v_p)`; the gas receives the opposite, summed
//! over the particles of a cell and divided by its volume.
//!
//! | convention | quantity | from granflow's `beta` |
//! |---|---|---|
//! | granflow, MFIX Model A, Zhou et al. (2010) sets I and II | `beta` (kg/(m3 s)) | `beta` |
//! | MFIX Model B, Zhou et al. (2010) set III (model B) | `beta_B` (kg/(m3 s)) | `beta / eps` |
//! | per particle, sets I and II | `K_p` (kg/s), force `K_p (u - v)` | `V beta / (1 - eps)` |
//! | OpenFOAM `ErgunWenYuDrag`/`WenYuDrag` (DPMFoam), CFDEM Model B drag | `K_p` per particle | `V beta / (eps (1 - eps))` |
//!
//! The factor `eps` between model A and B comes from where the pressure
//! gradient goes: model A gives each particle `-V grad p` and the gas
//! `-eps grad p`; model B keeps the whole `-grad p` in the gas and gives the
//! particle the drag divided by `eps` (Zhou, Kuang, Chu & Yu, J. Fluid Mech.
//! 661 (2010) 482). Use the conversion that matches the momentum equation
//! the coefficient enters.

/// A convention of the momentum exchange coefficient.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Convention {
    /// granflow / MFIX Model A: `beta` per unit mixture volume.
    ModelA,
    /// MFIX Model B: `beta / eps`.
    ModelB,
    /// Per particle, model A: `V beta / (1 - eps)`.
    PerParticleModelA,
    /// Per particle, model B (OpenFOAM DPMFoam, CFDEM model B):
    /// `V beta / (eps (1 - eps))`.
    PerParticleModelB,
}

impl Convention {
    /// Express granflow's `beta` in this convention (`volume` is the
    /// particle volume, used by the per-particle conventions).
    ///
    /// # Examples
    /// ```
    /// use granflow_drag::Convention;
    /// assert_eq!(Convention::ModelB.from_granflow(100.0, 0.5, 1.0), 200.0);
    /// ```
    pub fn from_granflow(&self, beta: f64, eps: f64, volume: f64) -> f64 {
        match self {
            Self::ModelA => beta,
            Self::ModelB => beta / eps,
            Self::PerParticleModelA => volume * beta / (1.0 - eps),
            Self::PerParticleModelB => volume * beta / (eps * (1.0 - eps)),
        }
    }

    /// granflow's `beta` from a value in this convention.
    pub fn to_granflow(&self, value: f64, eps: f64, volume: f64) -> f64 {
        match self {
            Self::ModelA => value,
            Self::ModelB => value * eps,
            Self::PerParticleModelA => value * (1.0 - eps) / volume,
            Self::PerParticleModelB => value * eps * (1.0 - eps) / volume,
        }
    }
}
