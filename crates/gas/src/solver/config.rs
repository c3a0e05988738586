//! The gas's settings: the form of the pressure term (Model A or B) and
//! the configuration (properties, gravity, step, solver tolerances and
//! limits), with the paper's air at 75 C.

use nalgebra::Vector3;

/// The form of the pressure term.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ModelForm {
    /// `-eps grad p` in the gas momentum equation (the paper's).
    #[default]
    A,
    /// `-grad p` in the gas momentum equation.
    B,
}

/// Settings of the gas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasConfig {
    /// Density (kg/m3).
    pub density: f64,
    /// Dynamic viscosity (Pa s).
    pub viscosity: f64,
    /// Gravity (m/s2).
    pub gravity: Vector3<f64>,
    /// Time step (s).
    pub dt: f64,
    /// Model form.
    pub model: ModelForm,
    /// Largest CFL number `dt sum_a |u_a| / h_a` accepted (an error above).
    pub max_cfl: f64,
    /// Relative tolerance of the pressure solve.
    pub pressure_tolerance: f64,
    /// Absolute tolerance of the pressure solve, as an RMS continuity
    /// residual (1/s).
    pub divergence_tolerance: f64,
    /// Over-relaxation factor `omega` of the multigrid's red-black
    /// smoother (`p + omega (p_GS - p)`), in (0, 2); 1 is Gauss-Seidel.
    pub pressure_relaxation: f64,
    /// How the pressure multigrid builds its coarse levels: by blocks (the
    /// default), or by their connected parts where thin walls split them
    /// (see [`crate::pressure::Coarsening`]).
    pub pressure_coarsening: crate::pressure::Coarsening,
    /// Sub-steps a step may split into when the CFL or viscous number of
    /// `dt` is beyond its limit (eps interpolated linearly across them);
    /// 1: a checked step, an error beyond the limit.
    pub max_substeps: u32,
}

impl GasConfig {
    /// Air at 75 C (the paper's inlet; incompressible at this density),
    /// no gravity, Model A.
    pub fn air_75c(dt: f64) -> Self {
        Self {
            density: 1.0134,
            viscosity: 2.08e-5,
            gravity: Vector3::zeros(),
            dt,
            model: ModelForm::A,
            max_cfl: 0.8,
            pressure_tolerance: 1e-9,
            divergence_tolerance: 1e-10,
            pressure_relaxation: 1.0,
            pressure_coarsening: crate::pressure::Coarsening::Blocks,
            max_substeps: 1,
        }
    }
}
