//! The binder liquid of a wet contact, range-checked.

use crate::error::{ContactError, checked};

/// The liquid of the films and bridges.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Binder {
    /// Surface tension `gamma` (N/m).
    pub surface_tension: f64,
    /// Contact angle `theta` on the particles (rad).
    pub contact_angle: f64,
    /// Dynamic viscosity `mu` (Pa s).
    pub viscosity: f64,
    /// The smallest gap the lubrication forces see (m): the height of the
    /// surface's asperities, below which the liquid no longer thins
    /// (Reynolds' forces diverge as `1/s` and `ln s` otherwise).
    pub min_gap: f64,
}

impl Binder {
    /// A binder, refused with the parameter's name outside the range the
    /// laws hold in: surface tension in (0, 1] N/m (water 0.072, mercury
    /// 0.49), contact angle in [0, pi/2) (a bridge that wets, its cosine
    /// positive: the range of Willett's closed form), viscosity in (0,
    /// 1e4] Pa s (from water at 1e-3 to concentrated sugar syrups),
    /// cut-off gap in (0, 1e-3] m.
    pub fn new(
        surface_tension: f64,
        contact_angle: f64,
        viscosity: f64,
        min_gap: f64,
    ) -> Result<Self, ContactError> {
        Ok(Self {
            surface_tension: checked(
                "surface_tension",
                surface_tension,
                surface_tension > 0.0 && surface_tension <= 1.0,
                "in (0, 1] N/m",
            )?,
            contact_angle: checked(
                "contact_angle",
                contact_angle,
                (0.0..std::f64::consts::FRAC_PI_2).contains(&contact_angle),
                "in [0, pi/2) rad (a wetting bridge)",
            )?,
            viscosity: checked(
                "viscosity",
                viscosity,
                viscosity > 0.0 && viscosity <= 1e4,
                "in (0, 1e4] Pa s",
            )?,
            min_gap: checked(
                "min_gap",
                min_gap,
                min_gap > 0.0 && min_gap <= 1e-3,
                "in (0, 1e-3] m",
            )?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_values_are_refused_by_name() {
        let name = |r: Result<Binder, ContactError>| match r {
            Err(ContactError::InvalidParameter { name, .. }) => name,
            other => panic!("expected a refusal, got {other:?}"),
        };
        assert_eq!(name(Binder::new(0.0, 0.1, 1e-3, 1e-6)), "surface_tension");
        assert_eq!(
            name(Binder::new(f64::NAN, 0.1, 1e-3, 1e-6)),
            "surface_tension"
        );
        assert_eq!(name(Binder::new(0.07, 1.6, 1e-3, 1e-6)), "contact_angle");
        assert_eq!(name(Binder::new(0.07, -0.1, 1e-3, 1e-6)), "contact_angle");
        assert_eq!(name(Binder::new(0.07, 0.1, 0.0, 1e-6)), "viscosity");
        assert_eq!(name(Binder::new(0.07, 0.1, 1e-3, 0.0)), "min_gap");
        assert!(Binder::new(0.07, 0.0, 1e-3, 1e-6).is_ok());
    }
}
