//! One- and two-dimensional sweeps of a scene over Δx, Δy, Δz, h or α,
//! solved on both cores: the data behind the paper's Figs 2–6 and 9–15.
//! A sweep is refused before anything is allocated when its grid has more
//! than [`MAX_POINTS`] points or its table would take more than
//! [`MAX_TABLE_BYTES`] (`--steps 100000 --steps2 100000` once aborted the
//! process on allocation).

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::scene::Scene;
use crate::solve::solve;

/// What an axis varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Param {
    /// Streamwise offset of the moved aircraft's root quarter chord from
    /// the leader's.
    Dx,
    /// Spanwise offset, |Δy| with each aircraft's side kept (a symmetric V
    /// stays symmetric).
    Dy,
    /// Vertical offset.
    Dz,
    /// The ground height `h₁` of the first surface.
    H,
    /// The leader's incidence α₁, degrees.
    Alpha,
}

impl Param {
    /// Every parameter, in the order of [`Param::NAMES`].
    pub const ALL: [Param; 5] = [Param::Dx, Param::Dy, Param::Dz, Param::H, Param::Alpha];
    /// Their names, as scene files and the command line spell them.
    pub const NAMES: [&'static str; 5] = ["dx", "dy", "dz", "h", "alpha"];

    /// This parameter's name in [`Param::NAMES`] (`dx`, …, `alpha`).
    pub fn name(self) -> &'static str {
        Self::NAMES[Self::ALL.iter().position(|p| *p == self).unwrap_or_default()]
    }
}

impl std::str::FromStr for Param {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Self::NAMES
            .iter()
            .position(|n| *n == s)
            .map(|i| Self::ALL[i])
            .ok_or_else(|| format!("`{s}` is none of {}", Self::NAMES.join(", ")))
    }
}

/// One axis of a sweep: `steps` values from `from` to `to` inclusive,
/// applied to the aircraft `aircraft` (every trailer when empty; unused
/// for `h` and `alpha`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Axis {
    /// What the axis varies.
    pub param: Param,
    /// First value: a length in the scene's unit, or degrees for `alpha`.
    pub from: f64,
    /// Last value, in the same unit.
    pub to: f64,
    /// Number of values, at least 1 (1: `from` alone).
    pub steps: usize,
    /// Ids of the aircraft moved (empty: every trailer).
    pub aircraft: Vec<String>,
}

impl Axis {
    /// `steps` values of `param` from `from` to `to`, moving `aircraft`.
    pub fn new(param: Param, from: f64, to: f64, steps: usize, aircraft: &[&str]) -> Self {
        Axis {
            param,
            from,
            to,
            steps,
            aircraft: aircraft.iter().map(|s| s.to_string()).collect(),
        }
    }

    /// The axis's values, evenly spaced from `from` to `to` inclusive.
    pub fn values(&self) -> Vec<f64> {
        if self.steps <= 1 {
            return vec![self.from];
        }
        (0..self.steps)
            .map(|k| self.from + (self.to - self.from) * k as f64 / (self.steps - 1) as f64)
            .collect()
    }

    /// The scene's own value of this axis, as [`sweep`] would set it: the
    /// first aircraft it moves, its offset from the leader (`|Δy|` on its
    /// side), the ground height, or the leader's incidence; `None` when
    /// there is none (no ground, no aircraft moved).
    pub fn current(&self, scene: &Scene) -> Option<f64> {
        let pivot = |id: &str| scene.main_surface(id).map(|s| s.position);
        let Some(d) = component(self.param) else {
            return match self.param {
                Param::H => scene.ground_height,
                _ => scene.main_surface(scene.leader_id()).map(|s| s.alpha_deg),
            };
        };
        let id = scene
            .surfaces
            .iter()
            .map(|s| s.aircraft_id())
            .find(|id| moves(scene, &self.aircraft, id))?;
        let offset = pivot(id)?[d] - pivot(scene.leader_id())?[d];
        Some(if d == 1 { offset.abs() } else { offset })
    }
}

/// Whether an axis moving `movers` moves aircraft `id` (no movers: every
/// aircraft but the leader).
fn moves(scene: &Scene, movers: &[String], id: &str) -> bool {
    if movers.is_empty() {
        id != scene.leader_id()
    } else {
        movers.iter().any(|m| m == id)
    }
}

/// The position component an offset parameter sets (`None`: not an
/// offset).
fn component(param: Param) -> Option<usize> {
    match param {
        Param::Dx => Some(0),
        Param::Dy => Some(1),
        Param::Dz => Some(2),
        Param::H | Param::Alpha => None,
    }
}

/// A sweep's results: one row per grid point, the axis values first, then
/// each aircraft's drag ratio, then the formation total.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table {
    /// Column names: each axis's parameter (`dx`, or `dx_<ids>` joined by
    /// `+` when it moves named aircraft), `<id>_cd_ratio` of each aircraft,
    /// `total_cd_ratio`.
    pub columns: Vec<String>,
    /// The values, one row per grid point (the second axis varying
    /// fastest), as many as the columns.
    pub rows: Vec<Vec<f64>>,
    /// Points that could not be solved (their ratios are NaN), with why.
    pub failures: Vec<String>,
}

impl Table {
    /// Comma-separated values with a header line.
    pub fn csv(&self) -> String {
        let mut out = self.columns.join(",") + "\n";
        for r in &self.rows {
            out += &r.iter().map(|v| format!("{v}")).collect::<Vec<_>>().join(",");
            out += "\n";
        }
        out
    }
}

/// The most points a sweep solves: 100 000 solves are hours of a
/// formation's lattice.
pub const MAX_POINTS: usize = 100_000;

/// The most memory a sweep's grid and table may take, bytes.
pub const MAX_TABLE_BYTES: usize = 1 << 30;

/// A sweep that cannot run as asked.
#[derive(Debug, thiserror::Error, PartialEq)]
#[non_exhaustive]
pub enum SweepError {
    /// Not one or two axes, an axis without finite bounds or steps, or an
    /// aircraft the scene does not have; the message says which.
    #[error("{0}")]
    Invalid(String),
}

/// The scene with `param = value` applied to the aircraft `movers` (all
/// but the leader when empty).
fn apply(scene: &Scene, movers: &[String], param: Param, value: f64) -> Scene {
    let mut s = scene.clone();
    match param {
        Param::H => s.ground_height = Some(value),
        Param::Alpha => {
            let leader = scene.leader_id().to_owned();
            s.surfaces
                .iter_mut()
                .filter(|x| x.aircraft_id() == leader)
                .for_each(|x| x.alpha_deg = value);
        }
        Param::Dx | Param::Dy | Param::Dz => {
            let d = component(param).unwrap_or_default();
            let pivot_of = |id: &str| scene.main_surface(id).map_or([0.0; 3], |x| x.position);
            let lead = pivot_of(scene.leader_id());
            for spec in s.surfaces.iter_mut() {
                let id = spec.aircraft_id().to_owned();
                if !moves(scene, movers, &id) {
                    continue;
                }
                let pivot = pivot_of(&id);
                let side = if d == 1 && pivot[1] < lead[1] { -1.0 } else { 1.0 };
                let target = lead[d] + side * value;
                spec.position[d] += target - pivot[d];
            }
        }
    }
    s
}

/// Runs a sweep over one or two axes. `tick` is called after each point.
pub fn sweep(scene: &Scene, axes: &[Axis], tick: &(dyn Fn() + Sync)) -> Result<Table, SweepError> {
    if axes.is_empty() || axes.len() > 2 {
        return Err(SweepError::Invalid(format!(
            "a sweep takes one or two axes, got {}",
            axes.len()
        )));
    }
    for a in axes {
        if a.steps == 0 || !a.from.is_finite() || !a.to.is_finite() {
            return Err(SweepError::Invalid(format!(
                "axis {:?}: need finite bounds and at least one step",
                a.param
            )));
        }
    }
    let points = axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.steps));
    let points = match points {
        Some(n) if n <= MAX_POINTS => n,
        _ => {
            let asked: Vec<String> = axes.iter().map(|a| a.steps.to_string()).collect();
            return Err(SweepError::Invalid(format!(
                "{} steps make more than the {MAX_POINTS} points a sweep may solve",
                asked.join(" × ")
            )));
        }
    };
    // Per point: its row (the axes, a ratio per aircraft, the total) and
    // its grid coordinates, f64s with a vector's header each.
    let width = axes.len() + scene.surfaces.len() + 1;
    let bytes = points.saturating_mul((width + axes.len()) * 8 + 2 * std::mem::size_of::<Vec<f64>>());
    if bytes > MAX_TABLE_BYTES {
        return Err(SweepError::Invalid(format!(
            "{points} points of {width} columns would take {:.1} GiB, more than the {} GiB a sweep may",
            bytes as f64 / (1u64 << 30) as f64,
            MAX_TABLE_BYTES >> 30
        )));
    }
    for m in axes.iter().flat_map(|a| &a.aircraft) {
        if !scene.surfaces.iter().any(|s| s.aircraft_id() == m) {
            return Err(SweepError::Invalid(format!("no aircraft `{m}` in the scene")));
        }
    }
    let grid: Vec<Vec<f64>> = match axes {
        [a] => a.values().into_iter().map(|v| vec![v]).collect(),
        [a, b] => a
            .values()
            .into_iter()
            .flat_map(|u| b.values().into_iter().map(move |v| vec![u, v]))
            .collect(),
        _ => unreachable!("checked above"),
    };
    let rows = grid
        .par_iter()
        .map(|point| {
            let mut s = scene.clone();
            for (a, v) in axes.iter().zip(point) {
                s = apply(&s, &a.aircraft, a.param, *v);
            }
            let r = solve(&s);
            tick();
            let mut row = point.clone();
            match r {
                Ok(r) => {
                    row.extend(r.aircraft.iter().map(|a| a.cd_ratio.unwrap_or(f64::NAN)));
                    row.push(r.total_cd_ratio.unwrap_or(f64::NAN));
                    (row, None)
                }
                // One impossible point (wings overlapping, say) leaves a hole,
                // not a failed sweep.
                Err(e) => (row, Some(format!("at {point:?}: {e}"))),
            }
        })
        .collect::<Vec<_>>();
    let failures: Vec<String> = rows.iter().filter_map(|(_, f)| f.clone()).collect();
    let mut columns: Vec<String> = axes
        .iter()
        .map(|a| {
            let name = format!("{:?}", a.param).to_lowercase();
            if a.aircraft.is_empty() {
                name
            } else {
                format!("{name}_{}", a.aircraft.join("+"))
            }
        })
        .collect();
    let mut ids: Vec<String> = Vec::new();
    for s in &scene.surfaces {
        if !ids.iter().any(|i| i == s.aircraft_id()) {
            ids.push(s.aircraft_id().to_owned());
        }
    }
    columns.extend(ids.into_iter().map(|i| format!("{i}_cd_ratio")));
    columns.push("total_cd_ratio".into());
    let width = columns.len();
    let rows = rows
        .into_iter()
        .map(|(mut r, _)| {
            r.resize(width, f64::NAN);
            r
        })
        .collect();
    Ok(Table {
        columns,
        rows,
        failures,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The command line's names are the scene format's (serde's).
    #[test]
    fn param_names_are_the_serde_names() {
        for (p, name) in Param::ALL.iter().zip(Param::NAMES) {
            assert_eq!(serde_norway::from_str::<Param>(name).unwrap(), *p);
            assert_eq!(name.parse::<Param>(), Ok(*p));
            assert_eq!(p.name(), name);
        }
        assert!("dq".parse::<Param>().unwrap_err().contains("dx, dy, dz, h, alpha"));
    }
}
