//! Exact simulation of a closed loop over a sampled road.
//!
//! The road is linear between samples, so zr' is constant over each step. We add zr to the state,
//! X = [z; zr], giving X' = [[A, b_disp], [0, 0]] X + [b_rate; 1]·zr', and discretise exactly with one
//! matrix exponential (zero-order hold on zr'). This is exact for any stiffness: no step-size limit,
//! no explicit integrator. After each step the zr entry is set to the road sample itself, so rounding
//! cannot drift the road.

use nalgebra::DMatrix;

use crate::closed_loop::{ClosedLoop, Output};
use crate::error::Result;
use crate::lti::discretise;

/// A closed loop discretised at one time step, stored flat for a tight loop.
#[derive(Debug, Clone, PartialEq)]
pub struct Discrete {
    /// States including the road state (the last one).
    pub n: usize,
    /// Φ, row-major n×n.
    pub phi: Vec<f64>,
    /// Γ, length n.
    pub gamma: Vec<f64>,
    /// Output rows over X, row-major 5×n.
    pub c: Vec<f64>,
    pub dt: f64,
}

/// The five output signals of one suspension, one value per sample.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    pub signals: [Vec<f64>; 5],
}

impl Trace {
    pub fn get(&self, o: Output) -> &[f64] {
        &self.signals[o.index()]
    }
}

impl Discrete {
    /// Discretises `cl` at step `dt`.
    pub fn new(cl: &ClosedLoop, dt: f64) -> Result<Discrete> {
        let nz = cl.order();
        let n = nz + 1;
        let mut a = DMatrix::<f64>::zeros(n, n);
        a.view_mut((0, 0), (nz, nz)).copy_from(&cl.a);
        a.view_mut((0, nz), (nz, 1)).copy_from(&cl.b_disp);
        let mut b = DMatrix::<f64>::zeros(n, 1);
        b.view_mut((0, 0), (nz, 1)).copy_from(&cl.b_rate);
        b[(nz, 0)] = 1.0;
        let (phi, gamma) = discretise(&a, &b, dt)?;
        let mut phi_flat = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                phi_flat.push(phi[(i, j)]);
            }
        }
        let mut c = Vec::with_capacity(5 * n);
        for o in Output::ALL {
            for j in 0..nz {
                c.push(cl.c[(o.index(), j)]);
            }
            c.push(cl.d_disp[o.index()]);
        }
        Ok(Discrete {
            n,
            phi: phi_flat,
            gamma: gamma.column(0).iter().cloned().collect(),
            c,
            dt,
        })
    }

    /// Simulates from rest over the road samples `zr` (one per time sample).
    pub fn run(&self, zr: &[f64]) -> Trace {
        let n = self.n;
        let len = zr.len();
        let mut out: [Vec<f64>; 5] = Default::default();
        for s in out.iter_mut() {
            s.resize(len, 0.0);
        }
        // Fixed-size scratch, no allocation per step.
        let mut x = vec![0.0; n];
        let mut next = vec![0.0; n];
        if let Some(&z0) = zr.first() {
            x[n - 1] = z0;
        }
        let inv_dt = 1.0 / self.dt;
        for k in 0..len {
            for (o, sig) in out.iter_mut().enumerate() {
                let row = &self.c[o * n..(o + 1) * n];
                sig[k] = row.iter().zip(&x).map(|(c, x)| c * x).sum();
            }
            if k + 1 == len {
                break;
            }
            let v = (zr[k + 1] - zr[k]) * inv_dt;
            for (i, nx) in next.iter_mut().enumerate() {
                let row = &self.phi[i * n..(i + 1) * n];
                *nx = row.iter().zip(&x).map(|(p, x)| p * x).sum::<f64>() + self.gamma[i] * v;
            }
            std::mem::swap(&mut x, &mut next);
            x[n - 1] = zr[k + 1];
        }
        Trace { signals: out }
    }
}
