//! The limits of a coarse-grained scene (`particles.coarse_grain = k > 1`):
//! a parcel of `k d` must fit the gas mesh and the apparatus's gaps as a
//! particle does, or the run resolves neither.
//!
//! - **Gas cells.** A parcel no larger than 2/3 of a cell, measured as the
//!   side of the cube of the cell's volume (a cell of at least 1.5^3 = 3.4
//!   parcel volumes): the gas fraction of a cell swings by a parcel's
//!   volume over the cell's as a parcel crosses, which the volume ratio
//!   sets, not the cell's shortest side. The paper's cells of 10 x 10 x
//!   7.5 mm are cubes of 9.09 mm: parcels of 6.06 mm at most, k = 2.02.
//! - **Gaps.** A parcel no larger than half the narrowest gap a particle
//!   must pass (a draft tube's gap over the plate): two parcels across, the
//!   least that lets the annulus feed the tube as a granular flow rather
//!   than a queue of single parcels. The Wurster's gap of 5 d is 2.5
//!   parcels at k = 2 and 1.7 at k = 3 (refused).
//!
//! Each refusal names `particles.coarse_grain` with the figures that bound
//! it. At `k = 1` nothing here applies (the checks of the real particles
//! stand as they are).

use super::*;

impl Scene {
    /// The largest coarse-graining factor the scene's cells and gaps
    /// allow, with the part that bounds it (`(k_max, what)`).
    pub fn coarse_grain_limit(&self) -> (f64, String) {
        let d = self.real_sizes().iter().map(|s| s[0]).fold(0.0, f64::max);
        let cell = self.equivalent_cell();
        let mut limit = (
            cell / (1.5 * d),
            format!(
                "the gas cells (a cube of their volume {cell:.5} m across: a parcel at most 2/3 of it)"
            ),
        );
        for t in &self.parts().tubes {
            let k = t.gap / (2.0 * d);
            if k < limit.0 {
                limit = (
                    k,
                    format!(
                        "{} {:?}'s gap over the plate ({} m: a parcel at most half of it)",
                        t.key, t.name, t.gap
                    ),
                );
            }
        }
        limit
    }

    /// The side of the cube of a gas cell's volume (m).
    pub fn equivalent_cell(&self) -> f64 {
        self.gas.cell_size.iter().product::<f64>().cbrt()
    }

    pub(super) fn validate_coarse_grain(&self) -> Result<(), SceneError> {
        let k = self.coarse_grain();
        if k == 1.0 {
            return Ok(());
        }
        let (k_max, what) = self.coarse_grain_limit();
        // A relative 1e-9 for the rounding of the figures (9 mm cells over
        // 1.5 x 3 mm is 2 less an ulp).
        if k > k_max * (1.0 + 1e-9) {
            return Err(SceneError::value(
                "particles.coarse_grain",
                k,
                format!(
                    "parcels of {:.4} m are too large for {what}: at most k = {k_max:.3} here",
                    k * self.real_sizes().iter().map(|s| s[0]).fold(0.0, f64::max)
                ),
            ));
        }
        Ok(())
    }
}
