//! Time integration of a [`Model`]: classical fixed-step RK4 and adaptive Dormand–Prince
//! 5(4) (Dormand & Prince, J. Comput. Appl. Math. 6, 1980; Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, §II.5), output on a fixed time grid.

use crate::error::{Error, Limit, Result, check};
use crate::model::Model;

/// Integration method.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Method {
    /// Classical RK4 with this step (s); output every `k` steps.
    Rk4 {
        /// Step (s).
        step: f64,
    },
    /// Dormand–Prince 5(4) with these tolerances.
    DormandPrince {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
    },
}

/// Most output samples one integration may hold: work and memory bounded before it starts.
pub const MAX_SAMPLES: f64 = 1e6;
/// Most fixed steps one integration may take (about an hour of the full model).
pub const MAX_STEPS: f64 = 1e7;

/// A simulated trajectory on the output grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Times (s).
    pub time: Vec<f64>,
    /// States, one per time.
    pub states: Vec<Vec<f64>>,
    /// Derivative evaluations spent.
    pub evaluations: usize,
}

type Rhs<'a> = dyn FnMut(f64, &[f64]) -> Result<Vec<f64>> + 'a;

fn axpy(x: &[f64], h: f64, ks: &[(&[f64], f64)]) -> Vec<f64> {
    x.iter()
        .enumerate()
        .map(|(i, &xi)| xi + h * ks.iter().map(|(k, c)| c * k[i]).sum::<f64>())
        .collect()
}

/// One classical RK4 step of `f` from (t, x) by h.
///
/// # Errors
/// Whatever `f` returns; a derivative of the wrong length or not finite; a state that
/// overflows.
pub fn rk4_step(f: &mut Rhs<'_>, t: f64, x: &[f64], h: f64) -> Result<Vec<f64>> {
    let mut g = |t: f64, x: &[f64]| -> Result<Vec<f64>> {
        let k = f(t, x)?;
        crate::error::check_len("derivatives (as many as the states)", k.len(), x.len())?;
        for &v in &k {
            check("state derivative", v, Limit::Finite)?;
        }
        Ok(k)
    };
    let k1 = g(t, x)?;
    let k2 = g(t + 0.5 * h, &axpy(x, 0.5 * h, &[(&k1, 1.0)]))?;
    let k3 = g(t + 0.5 * h, &axpy(x, 0.5 * h, &[(&k2, 1.0)]))?;
    let k4 = g(t + h, &axpy(x, h, &[(&k3, 1.0)]))?;
    let next = axpy(
        x,
        h / 6.0,
        &[(&k1, 1.0), (&k2, 2.0), (&k3, 2.0), (&k4, 1.0)],
    );
    for &v in &next {
        check("state after an RK4 step", v, Limit::Finite)?;
    }
    Ok(next)
}

/// Dormand–Prince 5(4) tableau.
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// 5th-order minus 4th-order weights (the error estimate).
const E: [f64; 7] = [
    35.0 / 384.0 - 5179.0 / 57600.0,
    0.0,
    500.0 / 1113.0 - 7571.0 / 16695.0,
    125.0 / 192.0 - 393.0 / 640.0,
    -2187.0 / 6784.0 + 92097.0 / 339_200.0,
    11.0 / 84.0 - 187.0 / 2100.0,
    -1.0 / 40.0,
];

/// The number of output samples after t = 0, with the work bounded before it starts:
/// at most [`MAX_SAMPLES`] samples and, for RK4, [`MAX_STEPS`] steps.
fn samples(duration: f64, output_step: f64, method: Method) -> Result<usize> {
    check("duration (s)", duration, Limit::Above(0.0))?;
    check(
        "output step (s)",
        output_step,
        Limit::Within(1e-9, duration),
    )?;
    check(
        "output samples (duration / output step)",
        duration / output_step,
        Limit::AtMost(MAX_SAMPLES),
    )?;
    if let Method::Rk4 { step } = method {
        check(
            "RK4 steps (duration / step)",
            duration / step,
            Limit::AtMost(MAX_STEPS),
        )?;
    }
    Ok((duration / output_step + 1e-9).floor() as usize)
}

/// Integrates ẋ = f(t, x) from `x0` over [0, `duration`], reporting every `output_step`.
///
/// # Errors
/// Non-positive steps or tolerances; the first error of `f`; [`Error::NoConvergence`] if the
/// adaptive step collapses.
pub fn integrate(
    f: &mut Rhs<'_>,
    x0: &[f64],
    duration: f64,
    output_step: f64,
    method: Method,
) -> Result<Trajectory> {
    let outputs = samples(duration, output_step, method)?;
    let mut traj = Trajectory {
        time: vec![0.0],
        states: vec![x0.to_vec()],
        evaluations: 0,
    };
    let mut x = x0.to_vec();
    let mut t = 0.0;
    let mut evals = 0usize;
    let mut counting = |t: f64, x: &[f64]| -> Result<Vec<f64>> {
        evals += 1;
        f(t, x)
    };
    match method {
        Method::Rk4 { step } => {
            check(
                "integration step (s)",
                step,
                Limit::Within(1e-9, output_step),
            )?;

            let per = (output_step / step).round().max(1.0) as usize;
            let h = output_step / per as f64;
            for k in 1..=outputs {
                for _ in 0..per {
                    x = rk4_step(&mut counting, t, &x, h)?;
                    t += h;
                }
                t = k as f64 * output_step;
                traj.time.push(t);
                traj.states.push(x.clone());
            }
        }
        Method::DormandPrince { rtol, atol } => {
            check("relative tolerance", rtol, Limit::Within(1e-14, 1.0))?;
            check("absolute tolerance", atol, Limit::Within(0.0, 1.0))?;
            let mut h = output_step;
            let mut taken = 0usize;
            let mut k1 = counting(t, &x)?;
            for k in 1..=outputs {
                let t_out = k as f64 * output_step;
                let mut guard = 0;
                while t < t_out - 1e-12 * t_out.max(1.0) {
                    guard += 1;
                    taken += 1;
                    if guard > 1_000_000 || h < 1e-12 || taken as f64 > MAX_STEPS {
                        return Err(Error::NoConvergence {
                            solver: "Dormand–Prince step size",
                            iterations: guard,
                        });
                    }
                    let step = h.min(t_out - t);
                    let mut ks: Vec<Vec<f64>> = vec![k1.clone()];
                    for s in 1..7 {
                        let terms: Vec<(&[f64], f64)> =
                            (0..s).map(|j| (ks[j].as_slice(), A[s][j])).collect();
                        let xs = axpy(&x, step, &terms);
                        ks.push(counting(t + C[s] * step, &xs)?);
                    }
                    let weights: Vec<(&[f64], f64)> =
                        (0..6).map(|j| (ks[j].as_slice(), A[6][j])).collect();
                    let x_new = axpy(&x, step, &weights);
                    let err = (0..x.len())
                        .map(|i| {
                            let e = step * (0..7).map(|j| E[j] * ks[j][i]).sum::<f64>();
                            let sc = atol + rtol * x[i].abs().max(x_new[i].abs());
                            (e / sc).powi(2)
                        })
                        .sum::<f64>()
                        / x.len() as f64;
                    let err = err.sqrt();
                    if err <= 1.0 {
                        t += step;
                        x = x_new;
                        k1 = ks.swap_remove(6); // FSAL: the last stage is the next first
                    }
                    let factor = if err == 0.0 {
                        5.0
                    } else {
                        (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
                    };
                    h = step * factor;
                }
                t = t_out;
                traj.time.push(t);
                traj.states.push(x.clone());
            }
        }
    }
    traj.evaluations = evals;
    Ok(traj)
}

/// Simulates `model` from `x0` with controls `u(t)`.
///
/// # Errors
/// As [`integrate`] and the model's derivatives.
pub fn simulate<M: Model>(
    model: &M,
    x0: &[f64],
    mut controls: impl FnMut(f64) -> [f64; 2],
    duration: f64,
    output_step: f64,
    method: Method,
) -> Result<Trajectory> {
    check(
        "initial state length",
        x0.len() as f64,
        Limit::Within(model.states() as f64, model.states() as f64),
    )?;
    let mut f = |t: f64, x: &[f64]| {
        model
            .derivatives_f64(x, &controls(t))
            .map_err(|e| Error::AtTime {
                time: t,
                error: Box::new(e),
            })
    };
    integrate(&mut f, x0, duration, output_step, method)
}

/// Simulates `model` from `x0` under a sampled-data controller: at every output time
/// `t_k = k·output_step` the controls `u_k = controller(t_k, x(t_k))` are computed and held
/// over `[t_k, t_k+1)` (zero-order hold, as a digital flight computer applies them; Franklin,
/// Powell & Workman, *Digital Control of Dynamic Systems*, 3rd ed., §4.3), so the controller
/// runs once per sample, whatever the integrator's stages. Returns the trajectory and the
/// controls of each sample (the last one held at the final time).
///
/// # Errors
/// As [`simulate`]; the controller's own error (with its time); a control that is not
/// finite.
pub fn simulate_sampled<M: Model>(
    model: &M,
    x0: &[f64],
    mut controller: impl FnMut(f64, &[f64]) -> Result<[f64; 2]>,
    duration: f64,
    output_step: f64,
    method: Method,
) -> Result<(Trajectory, Vec<[f64; 2]>)> {
    check(
        "initial state length",
        x0.len() as f64,
        Limit::Within(model.states() as f64, model.states() as f64),
    )?;
    let samples = samples(duration, output_step, method)?;
    let at = |time: f64| {
        move |e: Error| Error::AtTime {
            time,
            error: Box::new(e),
        }
    };
    let mut traj = Trajectory {
        time: vec![0.0],
        states: vec![x0.to_vec()],
        evaluations: 0,
    };
    let mut controls = Vec::with_capacity(samples + 1);
    let mut x = x0.to_vec();
    for k in 0..samples {
        let t = k as f64 * output_step;
        let u = controller(t, &x).map_err(at(t))?;
        for (i, v) in u.iter().enumerate() {
            check(
                if i == 0 {
                    "controller's elevator (rad)"
                } else {
                    "controller's fuel equivalence ratio"
                },
                *v,
                Limit::Finite,
            )
            .map_err(at(t))?;
        }
        controls.push(u);
        let mut f = |s: f64, x: &[f64]| model.derivatives_f64(x, &u).map_err(at(t + s));
        let piece = integrate(&mut f, &x, output_step, output_step, method)?;
        traj.evaluations += piece.evaluations;
        x = piece.states.last().cloned().unwrap_or(x);
        traj.time.push((k + 1) as f64 * output_step);
        traj.states.push(x.clone());
    }
    let t = samples as f64 * output_step;
    controls.push(controller(t, &x).map_err(at(t))?);
    Ok((traj, controls))
}

/// Poles of the flexible subsystem at state `x` and controls `u` with the rigid states
/// frozen: the eigenvalues of ∂(η̇, η̈)/∂(η, η̇) (2n × 2n, exact derivatives by dual numbers).
/// A pole with positive real part is a structural (aeroelastic) divergence or flutter.
///
/// # Errors
/// The model's errors at `x`.
pub fn flexible_poles<M: Model>(model: &M, x: &[f64], u: &[f64; 2]) -> Result<Vec<(f64, f64)>> {
    use crate::model::index::RIGID;
    let m = 2 * model.modes();
    let jac = crate::linalg::jacobian(
        |z| {
            let mut xd: Vec<num_dual::Dual64> = x.iter().map(|&v| v.into()).collect();
            xd[RIGID..RIGID + m].copy_from_slice(z);
            let dx = model.derivatives(&xd, &[u[0].into(), u[1].into()])?;
            Ok(dx[RIGID..RIGID + m].to_vec())
        },
        &x[RIGID..RIGID + m],
    )?;
    Ok(jac
        .complex_eigenvalues()
        .iter()
        .map(|c| (c.re, c.im))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Forces, Gravity, equations_of_motion};

    /// y″ = −y: y = cos t.
    fn oscillator(_: f64, x: &[f64]) -> Result<Vec<f64>> {
        Ok(vec![x[1], -x[0]])
    }

    /// A right-hand side that gives NaN, too few entries or an overflowing state is a
    /// typed error, not an `Ok` full of NaN.
    #[test]
    fn rk4_refuses_what_is_not_finite() {
        let x = [1.0, 0.0];
        let mut nan = |_: f64, _: &[f64]| Ok(vec![f64::NAN, 0.0]);
        assert!(rk4_step(&mut nan, 0.0, &x, 0.1).is_err());
        let mut short = |_: f64, _: &[f64]| Ok(vec![0.0]);
        assert!(rk4_step(&mut short, 0.0, &x, 0.1).is_err());
        let mut huge = |_: f64, _: &[f64]| Ok(vec![f64::MAX, 0.0]);
        assert!(rk4_step(&mut huge, 0.0, &x, 10.0).is_err());
        let mut ok = |t: f64, x: &[f64]| oscillator(t, x);
        assert!(rk4_step(&mut ok, 0.0, &x, 0.1).is_ok());
    }

    #[test]
    fn rk4_converges_at_fourth_order() {
        let err = |h: f64| {
            let tr = integrate(
                &mut oscillator,
                &[1.0, 0.0],
                2.0,
                2.0,
                Method::Rk4 { step: h },
            )
            .unwrap();
            (tr.states[1][0] - 2f64.cos()).abs()
        };
        let order = (err(0.1) / err(0.05)).log2();
        assert!((order - 4.0).abs() < 0.1, "order {order}");
    }

    #[test]
    fn dormand_prince_meets_its_tolerance_and_converges_at_fifth_order() {
        for tol in [1e-6, 1e-9] {
            let tr = integrate(
                &mut oscillator,
                &[1.0, 0.0],
                10.0,
                0.5,
                Method::DormandPrince {
                    rtol: tol,
                    atol: tol,
                },
            )
            .unwrap();
            for (t, x) in tr.time.iter().zip(&tr.states) {
                assert!((x[0] - t.cos()).abs() < 100.0 * tol, "t {t}");
            }
        }
        // Order: one fixed step of the 5th-order solution (tolerances never reject).
        let one = |h: f64| {
            let mut f = oscillator;
            let tr = integrate(
                &mut f,
                &[1.0, 0.0],
                h,
                h,
                Method::DormandPrince {
                    rtol: 1.0,
                    atol: 1.0,
                },
            )
            .unwrap();
            (tr.states[1][0] - h.cos()).abs()
        };
        let order = (one(0.2) / one(0.1)).log2() - 1.0; // local error ~ h^6
        assert!((order - 5.0).abs() < 0.3, "order {order}");
    }

    #[test]
    fn an_uncoupled_mode_vibrates_with_exactly_its_frequency_and_damping() {
        // The modal equation of eq. 37 with no forces: η = e^{−ζωt} cos(ω_d t) (+ the
        // matching sine term for η̇(0) = 0).
        let (omega, zeta) = (19.6, 0.02);
        let mut f = |_: f64, x: &[f64]| {
            let forces = Forces {
                thrust: 0.0,
                lift: 0.0,
                drag: 0.0,
                moment: 0.0,
                generalized: vec![0.0],
            };
            let mut full = vec![1.0, 0.0, 0.0, 0.0, 0.0, x[0], x[1]];
            full[0] = 1.0;
            let dx =
                equations_of_motion(&full, &forces, 1.0, 1.0, Gravity::FlatEarth, &[omega], zeta);
            Ok(vec![dx[5], dx[6]])
        };
        let tr = integrate(
            &mut f,
            &[0.1, 0.0],
            2.0,
            0.01,
            Method::DormandPrince {
                rtol: 1e-12,
                atol: 1e-14,
            },
        )
        .unwrap();
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        for (t, x) in tr.time.iter().zip(&tr.states) {
            let exact = 0.1
                * (-zeta * omega * t).exp()
                * ((wd * t).cos() + zeta * omega / wd * (wd * t).sin());
            assert!((x[0] - exact).abs() < 1e-9, "t {t}");
        }
    }

    #[test]
    fn flexible_poles_of_a_free_mode_are_its_damped_frequency() {
        // A model with one undamped-by-air mode: poles −ζω ± iω√(1 − ζ²).
        struct Free;
        impl Model for Free {
            fn modes(&self) -> usize {
                1
            }
            fn derivatives<T: crate::scalar::Scalar>(&self, x: &[T], _: &[T; 2]) -> Result<Vec<T>> {
                let forces = Forces {
                    thrust: T::cst(0.0),
                    lift: T::cst(0.0),
                    drag: T::cst(0.0),
                    moment: T::cst(0.0),
                    generalized: vec![T::cst(0.0)],
                };
                Ok(equations_of_motion(
                    x,
                    &forces,
                    1.0,
                    1.0,
                    Gravity::FlatEarth,
                    &[19.6],
                    0.02,
                ))
            }
        }
        let x = [100.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let poles = flexible_poles(&Free, &x, &[0.0, 0.0]).unwrap();
        for (re, im) in poles {
            assert!((re + 0.02 * 19.6).abs() < 1e-12);
            assert!((im.abs() - 19.6 * (1.0f64 - 0.0004).sqrt()).abs() < 1e-12);
        }
    }

    /// One mode forced by the elevator: η̈ + 2ζωη̇ + ω²η = δe (the rigid states free).
    struct Forced;
    impl Model for Forced {
        fn modes(&self) -> usize {
            1
        }
        fn derivatives<T: crate::scalar::Scalar>(&self, x: &[T], u: &[T; 2]) -> Result<Vec<T>> {
            let forces = Forces {
                thrust: T::cst(0.0),
                lift: T::cst(0.0),
                drag: T::cst(0.0),
                moment: T::cst(0.0),
                generalized: vec![u[0]],
            };
            Ok(equations_of_motion(
                x,
                &forces,
                1.0,
                1.0,
                Gravity::FlatEarth,
                &[19.6],
                0.02,
            ))
        }
    }

    #[test]
    fn a_constant_controller_flies_the_open_loop_trajectory_bit_for_bit() {
        let x0 = [100.0, 0.0, 0.0, 0.0, 1000.0, 0.1, 0.0];
        let method = Method::Rk4 { step: 0.01 };
        let open = simulate(&Forced, &x0, |_| [0.3, 0.0], 1.0, 0.01, method).unwrap();
        let mut calls = 0;
        let (closed, u) = simulate_sampled(
            &Forced,
            &x0,
            |_, _| {
                calls += 1;
                Ok([0.3, 0.0])
            },
            1.0,
            0.01,
            method,
        )
        .unwrap();
        assert_eq!(closed.states, open.states);
        assert_eq!(closed.time.len(), open.time.len());
        // Once per sample and once at the end.
        assert_eq!((calls, u.len()), (101, 101));
    }

    #[test]
    fn sampled_rate_feedback_adds_its_damping() {
        // δe = −k η̇ gives ζ' = ζ + k/(2ω): the envelope decays as e^{−ζ'ωt}. Sampled at
        // 1 ms (ω·T = 0.02) the hold's half-sample delay changes ζ' by about ωT/2·k/(2ω)·…,
        // well under a per cent over 2 s.
        let (omega, zeta, k) = (19.6, 0.02, 2.0);
        let x0 = [100.0, 0.0, 0.0, 0.0, 1000.0, 0.1, 0.0];
        let (tr, _) = simulate_sampled(
            &Forced,
            &x0,
            |_, x| Ok([-k * x[6], 0.0]),
            2.0,
            1e-3,
            Method::Rk4 { step: 1e-3 },
        )
        .unwrap();
        let zeta_closed = zeta + k / (2.0 * omega);
        // Energy-like amplitude √(η² + (η̇/ω)²) follows the envelope.
        let amp = |x: &[f64]| (x[5] * x[5] + (x[6] / omega).powi(2)).sqrt();
        let end = amp(tr.states.last().unwrap());
        let expect = 0.1 * (-zeta_closed * omega * 2.0).exp();
        assert!((end / expect - 1.0).abs() < 0.03, "{end} vs {expect}");
        let open_expect = 0.1 * (-zeta * omega * 2.0).exp();
        assert!(end < 0.5 * open_expect);
    }

    #[test]
    fn unbounded_work_is_refused_before_it_starts() {
        let x0 = [100.0, 0.0, 0.0, 0.0, 1000.0, 0.0, 0.0];
        let refused = |duration: f64, dt: f64, method: Method| {
            let open = simulate(&Forced, &x0, |_| [0.0, 0.0], duration, dt, method);
            let closed =
                simulate_sampled(&Forced, &x0, |_, _| Ok([0.0, 0.0]), duration, dt, method);
            matches!(open, Err(Error::OutOfRange { .. }))
                && matches!(closed, Err(Error::OutOfRange { .. }))
        };
        // 1e14 samples, 1e10 samples, 1e8 RK4 steps.
        assert!(refused(1e12, 0.01, Method::Rk4 { step: 0.01 }));
        assert!(refused(10.0, 1e-9, Method::Rk4 { step: 1e-9 }));
        assert!(refused(0.1, 0.01, Method::Rk4 { step: 1e-9 }));
    }

    #[test]
    fn a_controller_error_or_nan_is_typed_with_its_time() {
        let x0 = [100.0, 0.0, 0.0, 0.0, 1000.0, 0.0, 0.0];
        let method = Method::Rk4 { step: 0.1 };
        let e = simulate_sampled(
            &Forced,
            &x0,
            |t, _| Ok([if t > 0.25 { f64::NAN } else { 0.0 }, 0.0]),
            1.0,
            0.1,
            method,
        )
        .unwrap_err();
        assert!(
            matches!(e, Error::AtTime { time, .. } if (time - 0.3).abs() < 1e-12),
            "{e}"
        );
    }

    #[test]
    fn with_no_forces_the_vehicle_flies_a_ballistic_parabola() {
        let g = crate::atmosphere::G0;
        let zero = Forces {
            thrust: 0.0,
            lift: 0.0,
            drag: 0.0,
            moment: 0.0,
            generalized: vec![],
        };
        let mut f = |_: f64, x: &[f64]| {
            Ok(equations_of_motion(
                x,
                &zero,
                1.0,
                1.0,
                Gravity::FlatEarth,
                &[],
                0.0,
            ))
        };
        // Launched at 30° with 100 m/s, α = 0: h(t) = 50t − g t²/2, V_x = 86.6 m/s.
        let x0 = [100.0, 0.0, 0.0, 30f64.to_radians(), 0.0];
        let tr = integrate(
            &mut f,
            &x0,
            5.0,
            0.5,
            Method::DormandPrince {
                rtol: 1e-10,
                atol: 1e-10,
            },
        )
        .unwrap();
        for (t, x) in tr.time.iter().zip(&tr.states) {
            let h = 50.0 * t - 0.5 * g * t * t;
            let vx = 100.0 * 30f64.to_radians().cos();
            let vz = 50.0 - g * t;
            assert!((x[4] - h).abs() < 1e-6, "h at {t}");
            assert!((x[0] - (vx * vx + vz * vz).sqrt()).abs() < 1e-6, "V at {t}");
        }
    }
}
