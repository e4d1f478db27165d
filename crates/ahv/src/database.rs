//! Coefficient databases: the coupled vehicle's `C_L, C_D, C_M, C_T` and `C_N` (paper eq.
//! 38) over a tensor grid of flight states and controls — the paper's Table 3 by default —
//! or at scattered points (the held-out set that judges a fit).
//!
//! A database point is a steady state at one altitude: `V = M a(h)`, `Q = 0`, `θ = α`, one
//! bending mode at `η` moving at `η̇` (eq. 31), elevator `δe` and fuel equivalence ratio
//! `δT`. The airframe does not depend on `δT`, so each grid evaluates the panels once per
//! `(α, M, δe, η, η̇)` and the engine once per point. Rows come back in the grid's order
//! whatever the number of threads, and each row is computed serially: the result is
//! bit-identical for any `RAYON_NUM_THREADS`.
//!
//! The engine is evaluated with its operating limits lifted
//! ([`Engine::without_operating_limits`]): outside the dynamic-pressure or mass-flow
//! envelope the row is kept and flagged [`RowStatus::OutsideEnvelope`]. Where the engine
//! itself fails (thermal choking, inlet unstart, detached forebody shock) the row keeps its
//! airframe coefficients, has no `C_T`, and says why in its status.

use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::atmosphere::us76;
use crate::error::{Error, Limit, Result, check};
use crate::model::index;
use crate::propulsion::{Engine, EngineStatus};
use crate::vehicle::Vehicle;

/// Most points a grid may hold (its axes' product): each is a full evaluation of the vehicle,
/// and the study layer caps a database at 10⁵ rows.
pub const MAX_POINTS: f64 = 1e6;

/// The six database variables in Table 3's order.
pub const VARIABLES: [&str; 6] = ["alpha", "mach", "elevator", "fer", "eta", "eta_dot"];

/// The variables as quantities in error messages (SI units).
const QUANTITIES: [&str; 6] = [
    "database angle of attack (rad)",
    "database Mach number",
    "database elevator deflection (rad)",
    "database fuel equivalence ratio",
    "database modal displacement η",
    "database modal rate η̇ (1/s)",
];

/// One flight state and control setting (SI, radians).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Angle of attack α (rad).
    pub alpha: f64,
    /// Mach number.
    pub mach: f64,
    /// Elevator deflection δe (rad).
    pub elevator: f64,
    /// Fuel equivalence ratio δT.
    pub fer: f64,
    /// First-mode displacement η (mass-normalised modal coordinate).
    pub eta: f64,
    /// First-mode rate η̇ (1/s).
    pub eta_dot: f64,
}

impl Point {
    /// The variables in [`VARIABLES`] order.
    pub fn to_array(&self) -> [f64; 6] {
        [
            self.alpha,
            self.mach,
            self.elevator,
            self.fer,
            self.eta,
            self.eta_dot,
        ]
    }

    /// The point of an array in [`VARIABLES`] order.
    pub fn from_array(v: [f64; 6]) -> Point {
        Point {
            alpha: v[0],
            mach: v[1],
            elevator: v[2],
            fer: v[3],
            eta: v[4],
            eta_dot: v[5],
        }
    }
}

/// A tensor grid: the values of each variable (SI, radians), Table 3 by default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// α values (rad).
    pub alpha: Vec<f64>,
    /// Mach numbers.
    pub mach: Vec<f64>,
    /// δe values (rad).
    pub elevator: Vec<f64>,
    /// δT values.
    pub fer: Vec<f64>,
    /// η values.
    pub eta: Vec<f64>,
    /// η̇ values (1/s).
    pub eta_dot: Vec<f64>,
}

impl Grid {
    /// The paper's Table 3: α −5…10° by 5°, Ma 6…12 by 2, δe −10…15° by 5°, δT 0.3…0.9 by
    /// 0.3, η −0.2…0.4 by 0.2, η̇ −2…4 by 2 — 4 608 points.
    pub fn table3() -> Grid {
        let deg = |v: &[f64]| v.iter().map(|d| d.to_radians()).collect();
        Grid {
            alpha: deg(&[-5.0, 0.0, 5.0, 10.0]),
            mach: vec![6.0, 8.0, 10.0, 12.0],
            elevator: deg(&[-10.0, -5.0, 0.0, 5.0, 10.0, 15.0]),
            fer: vec![0.3, 0.6, 0.9],
            eta: vec![-0.2, 0.0, 0.2, 0.4],
            eta_dot: vec![-2.0, 0.0, 2.0, 4.0],
        }
    }

    /// A grid over the region where the vehicle cruises, for a fitted model that trims
    /// where the full physics does: centred on the trim `t` (its first mode), α ±3°,
    /// Mach ±1, δe ±4°, δT ±0.12 (floored at 0.02), η ± max(2, |η|), η̇ ±1 — `levels` values
    /// per axis (2 for η̇), `levels ≥ 2`. Table 3's box misses this region for the default
    /// vehicle (its δT 0.3–0.9 lies above the cruise δT, its η ±0.4 well inside the static
    /// η; docs/fit.md).
    pub fn around_trim(t: &crate::trim::Trim, levels: usize) -> Grid {
        let levels = levels.max(2);
        let span = |c: f64, half: f64, floor: f64| -> Vec<f64> {
            let lo = (c - half).max(floor);
            let hi = c + half;
            (0..levels)
                .map(|k| lo + (hi - lo) * k as f64 / (levels - 1) as f64)
                .collect()
        };
        let eta = t.eta.first().copied().unwrap_or(0.0);
        let d = |x: f64| x.to_radians();
        Grid {
            alpha: span(t.alpha, d(3.0), f64::NEG_INFINITY),
            mach: span(t.mach, 1.0, 1.5),
            elevator: span(t.elevator, d(4.0), f64::NEG_INFINITY),
            fer: span(t.fer, 0.12, 0.02),
            eta: span(eta, eta.abs().max(2.0), f64::NEG_INFINITY),
            eta_dot: vec![-1.0, 1.0],
        }
    }

    /// The axes in [`VARIABLES`] order.
    pub fn axes(&self) -> [&[f64]; 6] {
        [
            &self.alpha,
            &self.mach,
            &self.elevator,
            &self.fer,
            &self.eta,
            &self.eta_dot,
        ]
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        // Saturating: axes that multiply past usize (a hostile grid file) count as
        // usize::MAX, which every cap refuses, instead of wrapping to a small number.
        self.axes()
            .iter()
            .fold(1usize, |n, a| n.saturating_mul(a.len()))
    }

    /// Whether the grid has no point.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The smallest box holding the grid, `(low, high)` per variable.
    pub fn bounds(&self) -> [(f64, f64); 6] {
        self.axes().map(|a| {
            a.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                })
        })
    }

    /// Every axis non-empty, finite and strictly increasing; Mach above 1; at most
    /// [`MAX_POINTS`] points in all.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] naming the axis and the offending value, or the product.
    pub fn validate(&self) -> Result<()> {
        for (name, axis) in QUANTITIES.iter().zip(self.axes()) {
            check(
                "number of grid values",
                axis.len() as f64,
                Limit::AtLeast(1.0),
            )?;
            for (k, &v) in axis.iter().enumerate() {
                // A grid axis must increase: each value above the one before.
                let limit = if k > 0 {
                    Limit::Above(axis[k - 1])
                } else {
                    Limit::Finite
                };
                check(name, v, limit)?;
            }
        }
        self.mach
            .iter()
            .try_for_each(|&m| check(QUANTITIES[1], m, Limit::Above(1.0)))?;
        check(
            "grid points (the axes' product)",
            self.len() as f64,
            Limit::AtMost(MAX_POINTS),
        )
    }

    /// Point `i` in row order: α slowest, then Ma, δe, δT, η, and η̇ fastest (Table 3's
    /// order).
    pub fn point(&self, mut i: usize) -> Point {
        let axes = self.axes();
        let mut v = [0.0; 6];
        for k in (0..6).rev() {
            let n = axes[k].len();
            v[k] = axes[k][i % n];
            i /= n;
        }
        Point::from_array(v)
    }

    /// `n` points drawn uniformly inside [`Grid::bounds`] from a ChaCha8 stream seeded by
    /// `seed` (the same points on every machine).
    pub fn random_points(&self, n: usize, seed: u64) -> Vec<Point> {
        let b = self.bounds();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                Point::from_array(b.map(|(lo, hi)| {
                    if hi > lo {
                        rng.random_range(lo..=hi)
                    } else {
                        lo
                    }
                }))
            })
            .collect()
    }
}

/// How a row's engine evaluation went.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum RowStatus {
    /// Inside the engine's operating limits, shock on or ahead of the lip.
    Ok,
    /// Inside the limits; the forebody shock enters the inlet.
    ShockIngestion,
    /// Dynamic pressure or captured mass flow outside the operating limits (`C_T` kept).
    OutsideEnvelope,
    /// Heat addition chokes the combustor: no `C_T`.
    ThermalChoking,
    /// The inlet unstarts: no `C_T`.
    InletUnstart,
    /// The forebody shock detaches: no `C_T`.
    DetachedShock,
}

/// The five fit targets `[C_L, C_D, C_M, C_T, C_N]` of a row: each holds the engine's share,
/// so all are present only where the engine ran (`ct` is `Some`).
pub fn fit_outputs(cl: f64, cd: f64, cm: f64, ct: Option<f64>, cn: f64) -> [Option<f64>; 5] {
    let with_engine = |v: f64| ct.map(|_| v);
    [
        with_engine(cl),
        with_engine(cd),
        with_engine(cm),
        ct,
        with_engine(cn),
    ]
}

impl Row {
    /// [`fit_outputs`] of this row.
    pub fn outputs(&self) -> [Option<f64>; 5] {
        fit_outputs(self.cl, self.cd, self.cm, self.ct, self.cn)
    }
}

impl RowStatus {
    /// The kebab-case name used in files.
    pub fn name(self) -> &'static str {
        match self {
            RowStatus::Ok => "ok",
            RowStatus::ShockIngestion => "shock-ingestion",
            RowStatus::OutsideEnvelope => "outside-envelope",
            RowStatus::ThermalChoking => "thermal-choking",
            RowStatus::InletUnstart => "inlet-unstart",
            RowStatus::DetachedShock => "detached-shock",
        }
    }
}

/// One database row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The state and controls.
    pub point: Point,
    /// Lift coefficient, airframe and the external nozzle's normal force; the engine's
    /// share is missing where `ct` is.
    pub cl: f64,
    /// Drag coefficient (pressure and friction, and the nozzle's normal force), as `cl`.
    pub cd: f64,
    /// Pitching-moment coefficient about the c.g., airframe and engine, as `cl`.
    pub cm: f64,
    /// Thrust coefficient, absent where the engine fails.
    pub ct: Option<f64>,
    /// Generalised-force coefficient of the first mode (airframe and nozzle), as `cl`.
    pub cn: f64,
    /// Skin-friction share of the drag.
    pub viscous_share: f64,
    /// Engine status.
    pub status: RowStatus,
}

/// A model the database can tabulate: the coefficients of a [`Row`] at a [`Point`], the
/// part that does not depend on δT (the airframe: the expensive part of the coupled
/// vehicle) computed once per group of rows and shared by every δT of the group.
/// Implemented by [`Evaluator`] (the coupled vehicle) and by the fitted model, so that
/// [`grid`] and [`points`] know no concrete vehicle.
pub trait Coefficients: Sync {
    /// The δT-independent part.
    type Shared: Send;

    /// The δT-independent part at `p` (its `fer` is ignored).
    ///
    /// # Errors
    /// The model's validity errors at `p`.
    fn shared(&self, p: &Point) -> Result<Self::Shared>;

    /// The row at `p` from its shared part.
    ///
    /// # Errors
    /// The model's validity errors at `p`, other than the engine failures a row records.
    fn row(&self, p: &Point, shared: &Self::Shared) -> Result<Row>;
}

/// Every point of `grid` in [`Grid::point`] order, in parallel; `progress` is called once
/// per shared evaluation (`grid.len() / grid.fer.len()` calls).
///
/// # Errors
/// An invalid grid; the model's first error.
pub fn grid<M: Coefficients>(
    model: &M,
    grid: &Grid,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Row>> {
    grid.validate()?;
    let nf = grid.fer.len();
    let ne = grid.eta.len() * grid.eta_dot.len();
    // Groups: every point with the fer index set to 0.
    let groups: Vec<Point> = (0..grid.len() / nf)
        .map(|g| {
            let (outer, inner) = (g / ne, g % ne);
            grid.point(outer * nf * ne + inner)
        })
        .collect();
    let blocks: Vec<Vec<(usize, Row)>> = groups
        .par_iter()
        .enumerate()
        .map(|(g, p)| {
            let a = model.shared(p)?;
            progress();
            let (outer, inner) = (g / ne, g % ne);
            grid.fer
                .iter()
                .enumerate()
                .map(|(k, &fer)| {
                    let i = (outer * nf + k) * ne + inner;
                    Ok((i, model.row(&Point { fer, ..*p }, &a)?))
                })
                .collect()
        })
        .collect::<Result<_>>()?;
    let mut rows: Vec<Option<Row>> = vec![None; grid.len()];
    for (i, r) in blocks.into_iter().flatten() {
        rows[i] = Some(r);
    }
    Ok(rows.into_iter().flatten().collect())
}

/// Rows at scattered points, in their order, in parallel; `progress` once per point.
///
/// # Errors
/// A non-finite point; the model's first error.
pub fn points<M: Coefficients>(
    model: &M,
    points: &[Point],
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Row>> {
    points
        .par_iter()
        .map(|p| {
            for (name, v) in QUANTITIES.iter().zip(p.to_array()) {
                check(name, v, Limit::Finite)?;
            }
            let a = model.shared(p)?;
            progress();
            model.row(p, &a)
        })
        .collect()
}

/// The airframe part of a row of the coupled vehicle, shared by every δT.
#[derive(Debug, Clone, Copy)]
pub struct Airframe {
    cl: f64,
    cd: f64,
    cm: f64,
    cn: f64,
    viscous_share: f64,
}

/// Database evaluation over one vehicle (one mode, as Table 3 has one η) at one altitude.
#[derive(Debug)]
pub struct Evaluator<'a> {
    vehicle: &'a Vehicle,
    engine: Engine,
    altitude: f64,
    speed_of_sound: f64,
    density: f64,
}

impl<'a> Evaluator<'a> {
    /// An evaluator of `vehicle` (which must have at least one mode) at `altitude` (m).
    ///
    /// # Errors
    /// An altitude outside the atmosphere, or a vehicle without a mode.
    pub fn new(vehicle: &'a Vehicle, altitude: f64) -> Result<Evaluator<'a>> {
        let air = us76(altitude)?;
        check(
            "vehicle modes for a database",
            vehicle.options().modes as f64,
            Limit::AtLeast(1.0),
        )?;
        Ok(Evaluator {
            vehicle,
            engine: vehicle.engine().without_operating_limits(),
            altitude,
            speed_of_sound: air.speed_of_sound,
            density: air.density,
        })
    }

    fn state(&self, p: &Point) -> Vec<f64> {
        let n = self.vehicle.options().modes;
        let mut x = vec![0.0; index::RIGID + 2 * n];
        x[index::V] = p.mach * self.speed_of_sound;
        x[index::ALPHA] = p.alpha;
        x[index::THETA] = p.alpha;
        x[index::H] = self.altitude;
        x[index::RIGID] = p.eta;
        x[index::RIGID + n] = p.eta_dot;
        x
    }

    /// [`grid`] of this evaluator.
    ///
    /// # Errors
    /// As [`grid`].
    pub fn grid(&self, g: &Grid, progress: &(dyn Fn() + Sync)) -> Result<Vec<Row>> {
        grid(self, g, progress)
    }

    /// [`points`] of this evaluator.
    ///
    /// # Errors
    /// As [`points`].
    pub fn points(&self, p: &[Point], progress: &(dyn Fn() + Sync)) -> Result<Vec<Row>> {
        points(self, p, progress)
    }
}

impl Coefficients for Evaluator<'_> {
    type Shared = Airframe;

    fn shared(&self, p: &Point) -> Result<Airframe> {
        let a = self
            .vehicle
            .airframe_coefficients(&self.state(p), p.elevator)?;
        Ok(Airframe {
            cl: a.cl,
            cd: a.cd,
            cm: a.cm,
            cn: a.cn[0],
            viscous_share: if a.cd != 0.0 {
                a.cd_viscous / a.cd
            } else {
                0.0
            },
        })
    }

    fn row(&self, p: &Point, a: &Airframe) -> Result<Row> {
        let x = self.state(p);
        // The engine's share: C_T, its moment, and the external nozzle's normal force and
        // generalised force (the vehicle adds them to C_L, C_D and C_N the same way).
        let (sa, ca) = p.alpha.sin_cos();
        let (ct, engine, status) = match self.vehicle.engine_with_modes(&self.engine, &x, p.fer) {
            Ok((e, modal)) => {
                let q = 0.5 * self.density * x[index::V] * x[index::V];
                let status = if !self
                    .vehicle
                    .engine()
                    .within_operating_limits(q, e.mass_flow)
                {
                    RowStatus::OutsideEnvelope
                } else if e.status == EngineStatus::ShockIngestion {
                    RowStatus::ShockIngestion
                } else {
                    RowStatus::Ok
                };
                let cz = e.force_coefficients[1];
                (Some(e.ct), [cz * ca, cz * sa, e.cm, modal[0]], status)
            }
            Err(Error::ThermalChoking { .. }) => (None, [0.0; 4], RowStatus::ThermalChoking),
            Err(Error::InletUnstart { .. }) => (None, [0.0; 4], RowStatus::InletUnstart),
            Err(Error::DetachedShock { .. }) => (None, [0.0; 4], RowStatus::DetachedShock),
            Err(e) => return Err(e),
        };
        Ok(Row {
            point: *p,
            cl: a.cl + engine[0],
            cd: a.cd + engine[1],
            cm: a.cm + engine[2],
            ct,
            cn: a.cn + engine[3],
            viscous_share: a.viscous_share,
            status,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::description::Description;
    use crate::vehicle::Options;

    #[test]
    fn table3_has_4608_points_in_row_order() {
        let g = Grid::table3();
        assert_eq!(g.len(), 4608);
        let first = g.point(0);
        assert!((first.alpha.to_degrees() + 5.0).abs() < 1e-12 && first.eta_dot == -2.0);
        // η̇ fastest, α slowest.
        assert_eq!(g.point(1).eta_dot, 0.0);
        assert!((g.point(4608 / 4).alpha.to_degrees()).abs() < 1e-12);
        let last = g.point(4607);
        assert!((last.elevator.to_degrees() - 15.0).abs() < 1e-9 && last.fer == 0.9);
    }

    #[test]
    fn grid_rows_equal_pointwise_rows() {
        let d = Description::default_vehicle();
        let v = Vehicle::new(
            &d,
            Options {
                viscous: false,
                ..Options::default()
            },
        )
        .unwrap();
        let e = Evaluator::new(&v, 25_000.0).unwrap();
        let g = Grid {
            alpha: vec![0.0, 0.05],
            mach: vec![8.0],
            elevator: vec![0.0],
            fer: vec![0.2, 0.4],
            eta: vec![0.0, 0.2],
            eta_dot: vec![0.0],
        };
        let rows = e.grid(&g, &|| {}).unwrap();
        let points: Vec<Point> = (0..g.len()).map(|i| g.point(i)).collect();
        assert_eq!(rows, e.points(&points, &|| {}).unwrap());
        // δT drives thrust, and lift through the external nozzle's pressure.
        assert!(rows[2].ct.unwrap() > rows[0].ct.unwrap());
        assert!(rows[2].cl > rows[0].cl);
    }

    #[test]
    fn random_points_are_reproducible_and_inside() {
        let g = Grid::table3();
        let a = g.random_points(100, 7);
        assert_eq!(a, g.random_points(100, 7));
        let b = g.bounds();
        assert!(a.iter().all(|p| {
            p.to_array()
                .iter()
                .zip(b)
                .all(|(v, (lo, hi))| (lo..=hi).contains(v))
        }));
    }

    #[test]
    fn bad_grids_are_refused() {
        let mut g = Grid::table3();
        g.mach = vec![8.0, 6.0];
        assert!(g.validate().is_err());
        g.mach = vec![];
        assert!(g.validate().is_err());
        g.mach = vec![0.5];
        assert!(g.validate().is_err());
    }
}
