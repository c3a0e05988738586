//! The particle store: structure of arrays, with extra per-particle columns
//! that other crates attach (moisture, spray residence, external force...)
//! without the core knowing them.

use nalgebra::Vector3;

use crate::error::{DemError, positive};

/// Handle of an extra `f64` column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FieldId(usize);

/// Spheres, one entry per particle in every array.
#[derive(Debug, Clone, Default)]
pub struct Particles {
    /// Centres (m).
    pub position: Vec<Vector3<f64>>,
    /// Velocities (m/s).
    pub velocity: Vec<Vector3<f64>>,
    /// Angular velocities (rad/s).
    pub omega: Vec<Vector3<f64>>,
    /// Forces of the last evaluation (N).
    pub force: Vec<Vector3<f64>>,
    /// Torques of the last evaluation (N m).
    pub torque: Vec<Vector3<f64>>,
    /// External force added by a caller each step (N): drag, buoyancy.
    pub external_force: Vec<Vector3<f64>>,
    /// External torque added by a caller each step (N m).
    pub external_torque: Vec<Vector3<f64>>,
    /// Linear damping `c` of the external force (kg/s): with
    /// [`crate::Dem::set_linear_external`] on, each force evaluation adds
    /// `-c v`, `v` the velocity the contacts see (predicted to the full
    /// step), so that a force linear in the velocity (a frozen drag
    /// coefficient, Stokes drag) follows the particle inside the engine's
    /// own pass instead of a caller's pass per step.
    pub external_damping: Vec<f64>,
    /// With [`crate::Dem::set_linear_external`] on: the sum of `v dt` over
    /// the force evaluations since a caller last zeroed it (m), `v` as for
    /// [`Particles::external_damping`]; the impulse of the linear force
    /// over those evaluations is `F_0 T - c` times this.
    pub velocity_integral: Vec<Vector3<f64>>,
    /// Radii (m).
    pub radius: Vec<f64>,
    /// Masses (kg).
    pub mass: Vec<f64>,
    /// Moments of inertia, 2/5 m R^2 (kg m2).
    pub inertia: Vec<f64>,
    /// A particle's identity: the order it was pushed in, kept when the
    /// engine re-sorts or removes particles.
    pub id: Vec<u64>,
    next_id: u64,
    names: Vec<String>,
    fields: Vec<Vec<f64>>,
}

impl Particles {
    /// An empty store.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Add a sphere of `radius` (m) and `density` (kg/m3) at rest; its index.
    pub fn push(
        &mut self,
        position: Vector3<f64>,
        radius: f64,
        density: f64,
    ) -> Result<usize, DemError> {
        let r = positive("radius", radius)?;
        let rho = positive("density", density)?;
        if !position.iter().all(|x| x.is_finite()) {
            return Err(DemError::InvalidParameter {
                name: "position",
                value: position.norm(),
                expected: "finite",
            });
        }
        let m = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * rho;
        self.position.push(position);
        self.velocity.push(Vector3::zeros());
        self.omega.push(Vector3::zeros());
        self.force.push(Vector3::zeros());
        self.torque.push(Vector3::zeros());
        self.external_force.push(Vector3::zeros());
        self.external_torque.push(Vector3::zeros());
        self.external_damping.push(0.0);
        self.velocity_integral.push(Vector3::zeros());
        self.radius.push(r);
        self.mass.push(m);
        self.inertia.push(0.4 * m * r * r);
        self.id.push(self.next_id);
        self.next_id += 1;
        for f in &mut self.fields {
            f.push(0.0);
        }
        Ok(self.len() - 1)
    }

    /// Attach (or find) an extra column named `name`, zero-filled.
    pub fn field(&mut self, name: &str) -> FieldId {
        if let Some(k) = self.names.iter().position(|n| n == name) {
            return FieldId(k);
        }
        self.names.push(name.to_string());
        self.fields.push(vec![0.0; self.len()]);
        FieldId(self.fields.len() - 1)
    }

    /// Names of the extra columns, in the order they were attached (a
    /// column's [`FieldId`] is its position here).
    pub fn field_names(&self) -> &[String] {
        &self.names
    }

    /// The id the next pushed particle gets.
    pub fn next_id(&self) -> u64 {
        self.next_id
    }

    /// Set the id the next pushed particle gets (restoring a checkpoint);
    /// refused if it would repeat an id in use.
    pub fn set_next_id(&mut self, next: u64) -> Result<(), DemError> {
        if self.id.iter().any(|&i| i >= next) {
            return Err(DemError::InvalidParameter {
                name: "next_id",
                value: next as f64,
                expected: "above every particle id in use",
            });
        }
        self.next_id = next;
        Ok(())
    }

    /// Set the ids (restoring a checkpoint): one per particle, distinct;
    /// the next id becomes one above the largest.
    pub fn set_ids(&mut self, ids: Vec<u64>) -> Result<(), DemError> {
        let mut sorted = ids.clone();
        sorted.sort_unstable();
        if ids.len() != self.len() || sorted.windows(2).any(|w| w[0] == w[1]) {
            return Err(DemError::InvalidParameter {
                name: "ids",
                value: ids.len() as f64,
                expected: "one distinct id per particle",
            });
        }
        self.next_id = sorted.last().map_or(0, |m| m + 1);
        self.id = ids;
        Ok(())
    }

    /// The column's values.
    pub fn values(&self, id: FieldId) -> &[f64] {
        &self.fields[id.0]
    }

    /// The values of the extra column at position `k` of
    /// [`Particles::field_names`].
    pub fn column(&self, k: usize) -> &[f64] {
        &self.fields[k]
    }

    /// The column's values, mutable.
    pub fn values_mut(&mut self, id: FieldId) -> &mut [f64] {
        &mut self.fields[id.0]
    }

    /// The positions, radii and masses, and the column's values mutable
    /// (a pass over a column that reads where and what the particles are).
    #[allow(clippy::type_complexity)]
    pub fn geometry_and_values_mut(
        &mut self,
        id: FieldId,
    ) -> (&[Vector3<f64>], &[f64], &[f64], &mut [f64]) {
        (
            &self.position,
            &self.radius,
            &self.mass,
            &mut self.fields[id.0],
        )
    }

    /// Keep the particles `order` names, in that order (`order[new] = old`;
    /// every array and extra column follows). Indices must be in range and
    /// distinct: the engine's re-sorting and removal call it so.
    pub fn gather(&mut self, order: &[usize]) {
        fn pick<T: Copy>(v: &mut Vec<T>, order: &[usize]) {
            *v = order.iter().map(|&o| v[o]).collect();
        }
        pick(&mut self.position, order);
        pick(&mut self.velocity, order);
        pick(&mut self.omega, order);
        pick(&mut self.force, order);
        pick(&mut self.torque, order);
        pick(&mut self.external_force, order);
        pick(&mut self.external_torque, order);
        pick(&mut self.external_damping, order);
        pick(&mut self.velocity_integral, order);
        pick(&mut self.radius, order);
        pick(&mut self.mass, order);
        pick(&mut self.inertia, order);
        pick(&mut self.id, order);
        for f in &mut self.fields {
            pick(f, order);
        }
    }

    /// Kinetic energy, translational and rotational (J).
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .map(|i| {
                0.5 * self.mass[i] * self.velocity[i].norm_squared()
                    + 0.5 * self.inertia[i] * self.omega[i].norm_squared()
            })
            .sum()
    }
}
