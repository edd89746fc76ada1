//! Static equilibrium of the nonlinear forces: damped Newton
//! (Levenberg–Marquardt) with a finite-difference Jacobian.
//!
//! The contact forces are piecewise smooth (balls and flanks entering and
//! leaving contact, Hertz's δ^{3/2} with a zero tangent at first touch), so
//! plain Newton can stall where a direction has no stiffness yet. The damped
//! step (JᵀJ + μ diag(JᵀJ) + μ ε I) Δ = −JᵀR moves along the residual's
//! descent where the Jacobian is singular and becomes Newton's step near the
//! solution; a step is kept only if it lowers |R|.

/// Iterations allowed.
const MAX_ITERATIONS: usize = 400;

/// Why the equilibrium was not found.
#[derive(Debug, Clone, PartialEq)]
pub struct NoEquilibrium {
    /// Largest force residual left [N].
    pub residual: f64,
    pub iterations: usize,
}

/// Solves R(q) = 0 from `guess`. `residual(q, r)` writes R(q) [N];
/// `step` is the finite-difference step [m]; the solution is accepted when
/// the largest residual is below `tolerance` [N].
pub fn solve(
    residual: impl Fn(&[f64], &mut [f64]),
    guess: Vec<f64>,
    step: f64,
    tolerance: f64,
) -> Result<Vec<f64>, NoEquilibrium> {
    use nalgebra::{DMatrix, DVector};
    let n = guess.len();
    let mut q = guess;
    let mut r = vec![0.0; n];
    residual(&q, &mut r);
    let norm = |r: &[f64]| r.iter().map(|x| x * x).sum::<f64>().sqrt();
    let worst = |r: &[f64]| r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let mut mu = 1e-6;
    let mut trial = vec![0.0; n];
    let mut r_trial = vec![0.0; n];
    for iteration in 0..MAX_ITERATIONS {
        if worst(&r) <= tolerance {
            return Ok(q);
        }
        let mut jac = DMatrix::zeros(n, n);
        for j in 0..n {
            trial.copy_from_slice(&q);
            trial[j] += step;
            residual(&trial, &mut r_trial);
            for i in 0..n {
                jac[(i, j)] = (r_trial[i] - r[i]) / step;
            }
        }
        let jtj = jac.transpose() * &jac;
        let jtr = jac.transpose() * DVector::from_column_slice(&r);
        let floor = jtj.diagonal().amax() * 1e-12;
        let mut improved = false;
        while mu < 1e12 {
            let mut a = jtj.clone();
            for i in 0..n {
                a[(i, i)] += mu * (jtj[(i, i)] + floor);
            }
            let Some(delta) = a.lu().solve(&jtr) else {
                mu *= 10.0;
                continue;
            };
            for i in 0..n {
                trial[i] = q[i] - delta[i];
            }
            residual(&trial, &mut r_trial);
            if norm(&r_trial) < norm(&r) && r_trial.iter().all(|x| x.is_finite()) {
                q.copy_from_slice(&trial);
                r.copy_from_slice(&r_trial);
                mu = (mu / 10.0).max(1e-12);
                improved = true;
                break;
            }
            mu *= 10.0;
        }
        if !improved {
            return Err(NoEquilibrium {
                residual: worst(&r),
                iterations: iteration,
            });
        }
    }
    Err(NoEquilibrium {
        residual: worst(&r),
        iterations: MAX_ITERATIONS,
    })
}
