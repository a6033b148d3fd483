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
    ///
    /// The only heap allocations are the five output signals. Orders 5 to 9 (every suspension of the
    /// paper, and PID loops with up to five controller states) take a loop specialised on the order, with
    /// the coefficients in fixed-size arrays; any other order takes the generic loop. Both sum each row
    /// in the same order, so they give the same bits. State entries smaller than 1e-280 are set
    /// to zero after each step, so that a response decaying towards zero never computes with subnormal
    /// numbers (which cost about 100× a normal operation on x86).
    pub fn run(&self, zr: &[f64]) -> Trace {
        match self.n {
            5 => self.run_fixed::<5>(zr),
            6 => self.run_fixed::<6>(zr),
            7 => self.run_fixed::<7>(zr),
            8 => self.run_fixed::<8>(zr),
            9 => self.run_fixed::<9>(zr),
            _ => self.run_generic(zr),
        }
    }

    /// The loop for any order (and the fallback when the stored lengths do not match `n`).
    fn run_generic(&self, zr: &[f64]) -> Trace {
        let n = self.n;
        let len = zr.len();
        let mut out: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; len]);
        if n == 0 || self.phi.len() != n * n || self.gamma.len() != n || self.c.len() != 5 * n {
            return Trace { signals: out };
        }
        // Scratch allocated once, not per step.
        let mut x = vec![0.0; n];
        let mut next = vec![0.0; n];
        if let Some(&z0) = zr.first() {
            x[n - 1] = z0;
        }
        let inv_dt = 1.0 / self.dt;
        for k in 0..len {
            for (sig, row) in out.iter_mut().zip(self.c.chunks_exact(n)) {
                sig[k] = row.iter().zip(&x).map(|(c, x)| c * x).sum();
            }
            if k + 1 == len {
                break;
            }
            let v = (zr[k + 1] - zr[k]) * inv_dt;
            for ((nx, row), g) in next
                .iter_mut()
                .zip(self.phi.chunks_exact(n))
                .zip(&self.gamma)
            {
                *nx = row.iter().zip(&x).map(|(p, x)| p * x).sum::<f64>() + g * v;
            }
            std::mem::swap(&mut x, &mut next);
            flush(&mut x[..n - 1]);
            x[n - 1] = zr[k + 1];
        }
        Trace { signals: out }
    }

    /// The loop for order `N`: Φ and C stored by column, so that one pass over x computes the next state
    /// and the five outputs together, every row summed over j = 0, 1, … as in [`Discrete::run_generic`].
    fn run_fixed<const N: usize>(&self, zr: &[f64]) -> Trace {
        if self.phi.len() != N * N || self.gamma.len() != N || self.c.len() != 5 * N {
            return self.run_generic(zr);
        }
        let len = zr.len();
        let [mut o0, mut o1, mut o2, mut o3, mut o4]: [Vec<f64>; 5] =
            std::array::from_fn(|_| vec![0.0; len]);
        // Column j of Φ (all N rows; the road row's result is replaced by the sample) and of C.
        let mut phi_t = [[0.0; N]; N];
        let mut c_t = [[0.0; 5]; N];
        for j in 0..N {
            for i in 0..N {
                phi_t[j][i] = self.phi[i * N + j];
            }
            for (o, c) in c_t[j].iter_mut().enumerate() {
                *c = self.c[o * N + j];
            }
        }
        let mut gamma = [0.0; N];
        gamma.copy_from_slice(&self.gamma);
        let mut x = [0.0; N];
        if let Some(&z0) = zr.first() {
            x[N - 1] = z0;
        }
        let inv_dt = 1.0 / self.dt;
        {
            let (o0, o1, o2, o3, o4) = (
                &mut o0[..len],
                &mut o1[..len],
                &mut o2[..len],
                &mut o3[..len],
                &mut o4[..len],
            );
            for k in 0..len {
                // -0.0 is the identity of addition, as in `Iterator::sum`.
                let mut s = [-0.0; N];
                let mut y = [-0.0; 5];
                for j in 0..N {
                    let xj = x[j];
                    for i in 0..N {
                        s[i] += phi_t[j][i] * xj;
                    }
                    for o in 0..5 {
                        y[o] += c_t[j][o] * xj;
                    }
                }
                o0[k] = y[0];
                o1[k] = y[1];
                o2[k] = y[2];
                o3[k] = y[3];
                o4[k] = y[4];
                let Some(&z_next) = zr.get(k + 1) else {
                    break;
                };
                let v = (z_next - zr[k]) * inv_dt;
                for i in 0..N {
                    x[i] = s[i] + gamma[i] * v;
                }
                flush(&mut x[..N - 1]);
                x[N - 1] = z_next;
            }
        }
        Trace {
            signals: [o0, o1, o2, o3, o4],
        }
    }
}

/// State entries below this magnitude are set to zero after each step (see `Discrete::run`). Far below
/// any physical value (the response is centimetres, the smallest coefficients of Φ and C are around
/// 1e-20), and large enough that products with those coefficients stay normal numbers.
const FLUSH_BELOW: f64 = 1e-280;

#[inline(always)]
fn flush(x: &mut [f64]) {
    for v in x {
        if v.abs() < FLUSH_BELOW {
            *v = 0.0;
        }
    }
}
