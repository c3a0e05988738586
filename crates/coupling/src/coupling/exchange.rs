//! Stage 4 of the coupled step, at an interval's end: the eps from the
//! particles' new positions and the interval's exchange impulses as the
//! gas's momentum source.

use super::*;

impl Coupling {
    /// Stage 4, at the end of an interval: eps from the particles' new
    /// positions, and the interval's exchange impulses as the gas's
    /// explicit momentum source (time-averaged over the gas step, spread
    /// with the same weights as the eps).
    pub fn end_interval(&mut self) -> Result<(), CouplingError> {
        let t3 = Instant::now();
        let cfg = self.cfg;
        if self.fused {
            self.fused_impulses();
        }
        let p = &self.dem.particles;
        let tv = Instant::now();
        self.field = compute(
            cfg.void_rule(),
            self.gas.mesh(),
            &p.position,
            &p.radius,
            &mut self.weights,
            &mut self.offsets,
        )?;
        self.timing.void_fraction_s += tv.elapsed().as_secs_f64();
        let len = self.gas.mesh().len();
        let mut particle_impulse = Vector3::zeros();
        for i in 0..p.len() {
            particle_impulse += self.impulse[i];
        }
        self.particle_impulse = particle_impulse;
        let vc = self.gas.mesh().cell_volume();
        let t = self.gas.config().dt;
        if cfg.implicit_drag {
            for snk in &mut self.sink {
                snk.clear();
                snk.resize(len, 0.0);
            }
            // -sum c_i (u - v_i) per cell: K = sum c_i / V implicit, sum
            // c_i v_i / V explicit (c_i the particle's exchange coefficient
            // at the start, v_i its mean velocity over the interval).
            self.gas.drag.iter_mut().for_each(|k| *k = 0.0);
            for i in 0..p.len() {
                let FrozenGas { eps, k, .. } = self.frozen[i];
                let c = if k.is_finite() {
                    match cfg.model {
                        ModelForm::A => k,
                        ModelForm::B => k / eps,
                    }
                } else {
                    0.0
                };
                let vbar = self.velocity_sum[i] / t;
                for &(cell, f) in
                    &self.weights[self.offsets[i] as usize..self.offsets[i + 1] as usize]
                {
                    self.gas.drag[cell as usize] += f * c / vc;
                    for a in 0..3 {
                        self.sink[a][cell as usize] += f * c * vbar[a] / vc;
                    }
                }
            }
            for (src, snk) in self.gas.source.iter_mut().zip(&self.sink) {
                src.copy_from_slice(snk);
            }
        } else {
            // The impulses summed into the source arrays themselves, then
            // scaled in place (the same operations as summing apart and
            // scaling into them).
            let src = &mut self.gas.source;
            src.par_iter_mut().for_each(|s| {
                s.resize(len, 0.0);
                s.par_iter_mut().for_each(|v| *v = 0.0);
            });
            for i in 0..p.len() {
                let imp = self.impulse[i];
                for &(c, f) in &self.weights[self.offsets[i] as usize..self.offsets[i + 1] as usize]
                {
                    for a in 0..3 {
                        src[a][c as usize] -= f * imp[a];
                    }
                }
            }
            let scale = 1.0 / (vc * t);
            src.par_iter_mut()
                .for_each(|s| s.par_iter_mut().for_each(|v| *v *= scale));
        }
        self.gas.set_eps_next(&self.field.eps)?;
        self.timing.coupling_s += t3.elapsed().as_secs_f64();
        Ok(())
    }

    /// With the engine's linear external force: each particle's exchange
    /// impulse `c (u_g T - sum v dt)` over the interval's `T` and its
    /// velocity integral, as the per-step pass would have summed them.
    fn fused_impulses(&mut self) {
        let t = self.steps_in_interval as f64 * self.dem.config().dt;
        let p = &self.dem.particles;
        let (c, vint) = (&p.external_damping, &p.velocity_integral);
        let frozen = &self.frozen;
        self.impulse
            .par_iter_mut()
            .zip(self.velocity_sum.par_iter_mut())
            .enumerate()
            .for_each(|(i, (imp, vs))| {
                *imp = (frozen[i].velocity * t - vint[i]) * c[i];
                *vs = vint[i];
            });
    }
}
