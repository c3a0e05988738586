//! The gas's evolving state for a checkpoint, and its restore.

use super::*;

impl Gas {
    /// Everything of the gas that evolves, to checkpoint it: restored with
    /// [`Gas::restore`] on a gas built the same way, the run continues bit
    /// for bit (the pressure solve is warm-started from `p` alone).
    pub fn state(&self) -> GasState {
        GasState {
            u: self.u.clone(),
            p: self.p.clone(),
            eps: self.eps.clone(),
            eps_next: self.eps_next.clone(),
            scalars: self.scalars.iter().map(|s| s.values.clone()).collect(),
            steps: self.step,
            time: self.time,
        }
    }

    /// Continue from `state` (see [`Gas::state`]); the arrays must have the
    /// mesh's length and the scalars be those of this gas.
    pub fn restore(&mut self, state: GasState) -> Result<(), GasError> {
        let len = self.mesh.len();
        let ok = state.u.iter().all(|u| u.len() == len)
            && state.p.len() == len
            && state.eps.len() == len
            && state.eps_next.len() == len
            && state.scalars.len() == self.scalars.len()
            && state.scalars.iter().all(|s| s.len() == len);
        if !ok {
            return Err(GasError::InvalidParameter {
                name: "state",
                value: state.p.len() as f64,
                expected: "arrays of the mesh's length and one per scalar of this gas",
            });
        }
        self.u = state.u;
        self.p = state.p;
        self.eps = state.eps;
        self.eps_next = state.eps_next;
        for (sc, v) in self.scalars.iter_mut().zip(state.scalars) {
            sc.values = v;
        }
        self.step = state.steps;
        self.time = state.time;
        Ok(())
    }
}
