//! Formation advice: for the current geometry, each aircraft's trimmed
//! drag ratio, and for every trailer the offset (Δy, Δz) to the leader that
//! minimises the chosen objective, found by SQP ([`sqp`]) within the
//! bounds, the trust region around the current position, the minimum
//! separation and the roll limit.
//!
//! The optimiser flies the model with a vortex core
//! ([`settings::AdviceSettings::core_radius`]): with a singular vortex the
//! drag of a trailer whose lattice is cut by the leader's trailing legs does
//! not converge with the mesh, and its "optimum" would be an artefact.
//! Every number in an [`Advice`] is of that cored model.

pub mod settings;
pub mod sqp;

use serde::Serialize;

use crate::scene::Scene;
use crate::solve::model::Formation;
use crate::solve::trim::{Start, Trimmed, trim_from};
use crate::solve::{Solution, SolveError, solve, targets};
use settings::{AdviceSettings, Objective};
use sqp::{Problem, SqpResult, SqpSettings, SqpStatus, minimize};

/// Lift-coefficient error of the optimiser's trims: it moves the drag by
/// ~3e-11, far below what a 1e-6-span finite difference resolves (~1e-7),
/// and saves a full evaluation per trim. Reported numbers come from
/// [`solve`], trimmed to [`crate::solve::trim::TRIM_TOLERANCE`].
const INNER_TRIM_TOLERANCE: f64 = 1e-9;

/// Advice could not be given.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum AdviceError {
    #[error(transparent)]
    Solve(#[from] SolveError),
    #[error("`{key}` {why}")]
    Invalid { key: String, why: String },
}

/// Where a trailer's recommendation stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AdviceStatus {
    /// An optimum inside the allowed region.
    Converged,
    /// The optimum lies on a bound of `dy_range`/`dz_range`.
    AtBound,
    /// The optimum is further than the trust radius: fly to the
    /// recommendation, the next advice goes on from there.
    TrustRegion,
    /// No offset satisfies the separation and roll constraints.
    Infeasible,
    /// The optimiser stopped before converging; the recommendation is its
    /// best point.
    NotConverged,
}

/// The advice for one trailing aircraft. Offsets are to the leader's root
/// quarter chord, in the formation frame and the scene's length unit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrailerAdvice {
    pub id: String,
    /// Current (Δx, Δy, Δz).
    pub offset: [f64; 3],
    pub cd_ratio: f64,
    pub cl_roll: f64,
    /// Recommended (Δy, Δz); Δx is held.
    pub recommended: [f64; 2],
    /// Recommended minus current (Δy, Δz): the correction to fly.
    pub correction: [f64; 2],
    /// Predicted drag ratio and rolling moment at the recommendation.
    pub cd_ratio_recommended: f64,
    pub cl_roll_recommended: f64,
    pub status: AdviceStatus,
}

/// Advice for the whole formation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Advice {
    pub leader: String,
    pub objective: Objective,
    pub trailers: Vec<TrailerAdvice>,
    pub total_cd_ratio: f64,
    pub total_cd_ratio_recommended: f64,
    /// Trimmed solves the optimiser used.
    pub evaluations: usize,
    /// The cored model's trimmed solution where the aircraft are now: every
    /// aircraft's C_L, α, rolling moment and drag ratio, the leader's too.
    #[serde(skip)]
    pub now: Solution,
}

/// The formation as a function of the trailers' offsets.
struct Model<'a> {
    scene: &'a Scene,
    base: Formation,
    trailers: Vec<usize>,
    /// Leader's pivot, and each aircraft's pivot now.
    leader_at: [f64; 3],
    pivots: Vec<[f64; 3]>,
    /// Drag `D/(ρV²)` of each aircraft alone at the start's lift.
    solo_drag: Vec<f64>,
    /// Span of the leader, for the separation constraint.
    span: f64,
    settings: &'a AdviceSettings,
    /// The last trim, to start the next one from.
    last: Option<LastTrim>,
}

/// What a trim leaves for the next: rotations, circulations, Jacobian.
struct LastTrim {
    delta: Vec<f64>,
    gamma: Vec<f64>,
    jacobian: Option<nalgebra::DMatrix<f64>>,
}

/// An aircraft's drag and rolling moment in one trimmed state.
struct State {
    drag: Vec<f64>,
    roll: Vec<f64>,
}

impl Model<'_> {
    /// Every aircraft's pivot with the trailers at offsets `x`
    /// (`[Δy₀, Δz₀, Δy₁, …]`).
    fn pivots_at(&self, x: &[f64]) -> Vec<[f64; 3]> {
        let mut p = self.pivots.clone();
        for (k, &a) in self.trailers.iter().enumerate() {
            p[a][1] = self.leader_at[1] + x[2 * k];
            p[a][2] = self.leader_at[2] + x[2 * k + 1];
        }
        p
    }

    /// Every surface's root quarter chord with the trailers at offsets `x`:
    /// an aircraft's surfaces move together.
    fn positions_at(&self, x: &[f64]) -> Vec<[f64; 3]> {
        let pivots = self.pivots_at(x);
        let f = &self.base;
        (0..f.specs.len())
            .map(|s| {
                let a = f.aircraft_of[s];
                std::array::from_fn(|d| f.specs[s].position[d] + pivots[a][d] - self.pivots[a][d])
            })
            .collect()
    }

    fn state(&mut self, x: &[f64]) -> Result<State, SolveError> {
        let moved = self.base.with_positions(&self.positions_at(x));
        let start = self.last.as_ref().map(|l| Start {
            delta: &l.delta,
            gamma: &l.gamma,
            jacobian: l.jacobian.as_ref(),
        });
        let t: Trimmed = trim_from(&moved, &targets(self.scene, &moved), start, INNER_TRIM_TOLERANCE)?;
        let roll = moved.aircraft_roll(&t.eval);
        let drag = moved.aircraft_drag(&t.eval);
        self.last = Some(LastTrim {
            delta: t.delta,
            gamma: t.eval.gamma,
            jacobian: t.jacobian,
        });
        Ok(State { drag, roll })
    }

    fn ratio(&self, st: &State, who: Option<usize>) -> f64 {
        match who {
            Some(a) => st.drag[a] / self.solo_drag[a],
            None => st.drag.iter().sum::<f64>() / self.solo_drag.iter().sum::<f64>(),
        }
    }

    /// The ratio expected when every trailer's (Δy, Δz) errs by independent
    /// Gaussians of deviation `sigma` spans: the cubature
    /// `E f ≈ (1/2n) Σᵢ f(x ± σ√n eᵢ)` over the `n` coordinates, exact for
    /// polynomials of degree 3.
    fn expected_ratio(&mut self, x: &[f64], sigma: f64, who: Option<usize>) -> Result<f64, SolveError> {
        let n = x.len();
        let r = sigma * self.span * (n as f64).sqrt();
        let mut sum = 0.0;
        for i in 0..n {
            for sign in [-1.0, 1.0] {
                let mut p = x.to_vec();
                p[i] += sign * r;
                let st = self.state(&p)?;
                sum += self.ratio(&st, who);
            }
        }
        Ok(sum / (2 * n) as f64)
    }

    /// Constraints `g ≤ 0`: separation of every pair, then roll limits.
    fn constraints(&self, x: &[f64], st: &State, movers: &[usize]) -> Vec<f64> {
        let p = self.pivots_at(x);
        let mut g = Vec::new();
        let s2 = (self.settings.min_separation * self.span).powi(2);
        if s2 > 0.0 {
            for i in 0..p.len() {
                for j in i + 1..p.len() {
                    let d2: f64 = (0..3).map(|d| (p[i][d] - p[j][d]).powi(2)).sum();
                    g.push(1.0 - d2 / s2);
                }
            }
        }
        if let Some(m) = self.settings.max_roll {
            for &a in movers {
                g.push((st.roll[a] - m) / m);
                g.push((-st.roll[a] - m) / m);
            }
        }
        g
    }
}

/// One optimisation: the trailers `movers` (indices into the trailers)
/// vary, the rest of `x` is held.
struct Sub<'a, 'b> {
    model: &'a mut Model<'b>,
    x: Vec<f64>,
    movers: Vec<usize>,
    who: Option<usize>,
}

impl Sub<'_, '_> {
    fn full(&self, v: &[f64]) -> Vec<f64> {
        let mut x = self.x.clone();
        for (k, &t) in self.movers.iter().enumerate() {
            x[2 * t] = v[2 * k];
            x[2 * t + 1] = v[2 * k + 1];
        }
        x
    }
}

impl Problem for Sub<'_, '_> {
    type Error = SolveError;
    fn dim(&self) -> usize {
        2 * self.movers.len()
    }
    fn constraints(&self) -> usize {
        let n = self.model.pivots.len();
        let sep = if self.model.settings.min_separation > 0.0 {
            n * (n - 1) / 2
        } else {
            0
        };
        sep + if self.model.settings.max_roll.is_some() {
            2 * self.movers.len()
        } else {
            0
        }
    }
    fn evaluate(&mut self, v: &[f64]) -> Result<(f64, Vec<f64>), SolveError> {
        let x = self.full(v);
        let st = self.model.state(&x)?;
        let aircraft: Vec<usize> = self.movers.iter().map(|&t| self.model.trailers[t]).collect();
        let g = self.model.constraints(&x, &st, &aircraft);
        let f = match self.model.settings.robust_sigma {
            None => self.model.ratio(&st, self.who),
            Some(sigma) => self.model.expected_ratio(&x, sigma, self.who)?,
        };
        Ok((f, g))
    }
}

/// Advice for a scene: its surfaces where they are now, and its
/// `advice` settings.
pub fn advise(scene: &Scene, settings: &AdviceSettings) -> Result<Advice, AdviceError> {
    settings
        .validate()
        .map_err(|(key, why)| AdviceError::Invalid { key, why })?;
    // The scene is validated by the first solve.
    let lead_chord = scene.main_surface(scene.leader_id()).map_or(1.0, |s| s.root_chord);
    let cored = Scene {
        core_radius: settings.core_radius * lead_chord,
        ..scene.clone()
    };
    let now = solve(&cored)?;
    let base = Formation::new(&cored);
    let lead_main = base.aircraft_main[base.leader];
    let span = base.span(lead_main);
    let trailers: Vec<usize> = (0..base.aircraft_count()).filter(|&a| a != base.leader).collect();
    let pivots: Vec<[f64; 3]> = (0..base.aircraft_count()).map(|a| base.pivot(a)).collect();
    let leader_at = pivots[base.leader];
    let solo_drag: Vec<f64> = now
        .aircraft
        .iter()
        .enumerate()
        .map(|(a, r)| r.cd_solo.unwrap_or(f64::NAN) * base.area(base.aircraft_main[a]) / 2.0)
        .collect();
    if solo_drag.iter().any(|d| !d.is_finite() || *d <= 0.0) {
        return Err(AdviceError::Invalid {
            key: "surfaces".into(),
            why: "every aircraft must carry lift for a drag ratio to be minimised".into(),
        });
    }
    let x0: Vec<f64> = trailers
        .iter()
        .flat_map(|&a| [pivots[a][1] - leader_at[1], pivots[a][2] - leader_at[2]])
        .collect();
    let mut model = Model {
        scene: &cored,
        base,
        trailers: trailers.clone(),
        leader_at,
        pivots,
        solo_drag,
        span,
        settings,
        last: None,
    };
    // Bounds: the ranges, intersected with the trust region.
    let (mut lower, mut upper) = (Vec::new(), Vec::new());
    for k in 0..trailers.len() {
        for (d, range) in [(0, settings.dy_range), (1, settings.dz_range)] {
            let here = x0[2 * k + d];
            if d == 0 && settings.hold_dy {
                lower.push(here);
                upper.push(here);
            } else {
                lower.push((range[0] * span).max(here - settings.trust_radius * span));
                upper.push((range[1] * span).min(here + settings.trust_radius * span));
            }
        }
    }
    let sqp = SqpSettings {
        max_iterations: settings.max_iterations,
        step_tolerance: settings.tolerance * span,
        // One-sided differences halve the cost of a gradient; the trim's
        // 1e-11 leaves them 1e-5-accurate at this step.
        forward_differences: true,
        fd_step: 1e-6 * span,
        ..SqpSettings::default()
    };
    let mut evaluations = 0;
    let mut x = x0.clone();
    let mut statuses = vec![SqpStatus::Converged; trailers.len()];
    let all: Vec<usize> = (0..trailers.len()).collect();
    match settings.objective {
        Objective::Formation => {
            let r = run(&mut model, &x, &all, None, &lower, &upper, &sqp)?;
            evaluations += r.evaluations;
            statuses.iter_mut().for_each(|s| *s = r.status);
            x = r.x_full;
        }
        Objective::Own => {
            for _round in 0..settings.max_iterations {
                let before = x.clone();
                for k in 0..trailers.len() {
                    let r = run(&mut model, &x, &[k], Some(trailers[k]), &lower, &upper, &sqp)?;
                    evaluations += r.evaluations;
                    statuses[k] = r.status;
                    x = r.x_full;
                }
                let moved = x.iter().zip(&before).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                if moved <= sqp.step_tolerance {
                    break;
                }
            }
        }
    }
    // Report at the recommendation with the exact solo references.
    let mut at = cored.clone();
    at.surfaces
        .iter_mut()
        .zip(model.positions_at(&x))
        .for_each(|(spec, p)| spec.position = p);
    let rec = solve(&at)?;
    let ids = &model.base.aircraft_ids;
    let out = trailers
        .iter()
        .enumerate()
        .map(|(k, &a)| {
            let (dy, dz) = (x[2 * k], x[2 * k + 1]);
            let bounds = [(lower[2 * k], upper[2 * k], 0), (lower[2 * k + 1], upper[2 * k + 1], 1)];
            let tol = 10.0 * sqp.step_tolerance;
            // Held variables (lower = upper) are not limits the optimum met.
            let pinned = bounds.iter().filter(|(lo, hi, d)| {
                let v = x[2 * k + d];
                lo < hi && ((v - lo).abs() < tol || (v - hi).abs() < tol)
            });
            let on_range = pinned.clone().any(|(lo, hi, d)| {
                let r = if *d == 0 { settings.dy_range } else { settings.dz_range };
                let v = x[2 * k + d];
                ((v - lo).abs() < tol && (lo - r[0] * span).abs() < 1e-12)
                    || ((v - hi).abs() < tol && (hi - r[1] * span).abs() < 1e-12)
            });
            let status = match statuses[k] {
                SqpStatus::Infeasible => AdviceStatus::Infeasible,
                SqpStatus::MaxIterations | SqpStatus::LineSearchFailed => AdviceStatus::NotConverged,
                SqpStatus::Converged if on_range => AdviceStatus::AtBound,
                SqpStatus::Converged if pinned.count() > 0 => AdviceStatus::TrustRegion,
                SqpStatus::Converged => AdviceStatus::Converged,
            };
            TrailerAdvice {
                id: ids[a].clone(),
                offset: [model.pivots[a][0] - leader_at[0], x0[2 * k], x0[2 * k + 1]],
                cd_ratio: now.aircraft[a].cd_ratio.unwrap_or(f64::NAN),
                cl_roll: now.aircraft[a].cl_roll,
                recommended: [dy, dz],
                correction: [dy - x0[2 * k], dz - x0[2 * k + 1]],
                cd_ratio_recommended: rec.aircraft[a].cd_ratio.unwrap_or(f64::NAN),
                cl_roll_recommended: rec.aircraft[a].cl_roll,
                status,
            }
        })
        .collect();
    Ok(Advice {
        leader: ids[model.base.leader].clone(),
        objective: settings.objective,
        trailers: out,
        total_cd_ratio: now.total_cd_ratio.unwrap_or(f64::NAN),
        total_cd_ratio_recommended: rec.total_cd_ratio.unwrap_or(f64::NAN),
        evaluations,
        now,
    })
}

/// An SQP result with the full offset vector.
struct Run {
    x_full: Vec<f64>,
    status: SqpStatus,
    evaluations: usize,
}

fn run(
    model: &mut Model,
    x: &[f64],
    movers: &[usize],
    who: Option<usize>,
    lower: &[f64],
    upper: &[f64],
    s: &SqpSettings,
) -> Result<Run, SolveError> {
    let pick = |v: &[f64]| {
        movers
            .iter()
            .flat_map(|&t| [v[2 * t], v[2 * t + 1]])
            .collect::<Vec<f64>>()
    };
    let mut sub = Sub {
        model,
        x: x.to_vec(),
        movers: movers.to_vec(),
        who,
    };
    let r: SqpResult = minimize(&mut sub, &pick(x), &pick(lower), &pick(upper), s)?;
    Ok(Run {
        x_full: sub.full(&r.x),
        status: r.status,
        evaluations: r.evaluations,
    })
}
