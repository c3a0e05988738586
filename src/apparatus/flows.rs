//! Gas properties at operating conditions and the flows and pressure drop
//! the outputs report.

use granflow_gas::{Boundary, Gas, Side};

use crate::error::SceneError;
use crate::scene::Scene;

/// Air density at the operating temperature and pressure, dry (ideal gas,
/// `granflow-psychro`).
pub fn gas_density(scene: &Scene) -> Result<f64, SceneError> {
    let air = granflow_psychro::Psychrometrics::new(scene.gas.pressure)
        .map_err(|e| SceneError::physics("gas properties", e))?;
    air.density(scene.gas.temperature, 0.0)
        .map_err(|e| SceneError::physics("gas properties", e))
}

/// Air viscosity at the operating temperature (Pa s).
pub fn gas_viscosity(scene: &Scene) -> Result<f64, SceneError> {
    granflow_psychro::properties::moist_air_viscosity(scene.gas.temperature, 0.0)
        .map_err(|e| SceneError::physics("gas properties", e))
}

/// The pressure drop over the bed (Pa): the mean pressure of the lowest
/// open cell layer, extrapolated to the plate, less the hydrostatic
/// pressure of the gas column above it.
pub fn bed_pressure_drop(gas: &Gas) -> f64 {
    let m = gas.mesh();
    let n = m.n();
    let (mut sum, mut count) = (0.0, 0usize);
    for j in 0..n[1] as isize {
        for i in 0..n[0] as isize {
            let (c0, c1) = (m.idx(i, j, 0), m.idx(i, j, 1));
            if m.is_solid(c0) || m.is_solid(c1) {
                continue;
            }
            sum += 1.5 * gas.p[c0] - 0.5 * gas.p[c1];
            count += 1;
        }
    }
    let top = m.hi().z - m.lo().z;
    let g = -gas.config().gravity.z;
    sum / count.max(1) as f64 - gas.config().density * g * top
}

/// Gas volume flow out of the top (m3/s): `eps u A` over the outlet faces.
pub fn outlet_flow(gas: &Gas) -> f64 {
    let m = gas.mesh();
    let n = m.n();
    let a = m.h().x * m.h().y;
    let k = n[2] as isize;
    let mut q = 0.0;
    for j in 0..n[1] as isize {
        for i in 0..n[0] as isize {
            let c = m.idx(i, j, k - 1);
            if m.is_solid(c) {
                continue;
            }
            q += gas.eps()[c] * gas.u[2][m.idx(i, j, k)] * a;
        }
    }
    q
}

/// Gas volume flow in through the plate (m3/s): the inlet faces' eps u A.
pub fn inlet_flow(gas: &Gas) -> f64 {
    let m = gas.mesh();
    let n = m.n();
    let a = m.h().x * m.h().y;
    let mut q = 0.0;
    if let Boundary::Inlet { velocity } = &gas.boundaries()[Side {
        axis: 2,
        high: false,
    }
    .index()]
    {
        for j in 0..n[1] {
            for i in 0..n[0] {
                q += velocity[i + n[0] * j] * a;
            }
        }
    }
    q
}
