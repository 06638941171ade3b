//! The sweet spot: how precisely a trailer must hold its recommendation to
//! keep a given share of its saving.
//!
//! A trailer's saving is `1 − C_D/C_D,s`. Around the recommendation, the
//! region of (Δy, Δz) where it keeps at least a fraction `keep` of the
//! saving there is `r(x) ≤ r₀ + (1 − keep)(1 − r₀)`, `r` its drag ratio
//! with the other trailers at their recommendations. Two answers, side by
//! side: the ellipse of the local quadratic model (the Hessian of `r` by
//! central differences of trimmed solves, `½ dxᵀ H dx = (1 − keep)(1 − r₀)`,
//! semi-axes along its eigenvectors), and the distance along each of those
//! axes, both ways, at which trimmed solves find the level crossed. Close
//! to the optimum the two agree; at a half-saving contour the landscape of
//! a trailer in a tip vortex is far from quadratic, and the scan is the
//! answer (the ellipse says how far off the quadratic model is).
//!
//! Every ratio is of the advice's model (its core and trim rotation).

use serde::Serialize;

use super::settings::ValidSettings;
use super::{Advice, AdviceError, TrailerAdvice, advice_model};
use crate::scene::Scene;
use crate::solve::model::Formation;
use crate::solve::trim::{Start, TRIM_TOLERANCE, Trimmed, trim, trim_from};
use crate::solve::{SolveError, targets};

/// Hessian step, leader spans.
const HESSIAN_STEP: f64 = 0.01;
/// The scan stops looking beyond this distance, leader spans.
const MAX_REACH: f64 = 2.0;
/// Bisection steps of the scan (the crossing to 2⁻²⁴ of its bracket).
const BISECTIONS: usize = 24;

/// The region around one trailer's recommendation that keeps one share of
/// its saving. Lengths in the scene's unit, directions in (Δy, Δz).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpotLevel {
    /// The share of the saving at the recommendation kept (0.9: 90 %).
    pub keep: f64,
    /// The principal axes of the local Hessian, unit vectors in (Δy, Δz),
    /// the stiffer first.
    pub axes: [[f64; 2]; 2],
    /// Semi-axes of the quadratic model's ellipse along `axes` (NaN where
    /// the Hessian is not positive there: at a bound, say).
    pub ellipse: [f64; 2],
    /// Where trimmed solves find the level crossed from the recommendation:
    /// along `+axes[0]`, `−axes[0]`, `+axes[1]`, `−axes[1]` (infinite when
    /// not within two leader spans); absent when the scan was not asked for
    /// ([`Check::Ellipse`]).
    pub scanned: Option<[f64; 4]>,
}

/// How far [`sweet_spots`] goes beyond the quadratic model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Check {
    /// The Hessian's ellipses only: nine trimmed solves a trailer (what the
    /// node publishes each time a recommendation settles).
    Ellipse,
    /// The ellipses and the scan along their axes: a few hundred trimmed
    /// solves a trailer (what `formation-drag optimize --sweet-spot`
    /// prints).
    Scan,
}

/// A trailer's sweet spot at each share asked for.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweetSpot {
    /// The trailer's aircraft id.
    pub id: String,
    /// Its drag ratio at the recommendation, in this computation.
    pub cd_ratio: f64,
    /// One region per share, in the order asked.
    pub levels: Vec<SpotLevel>,
}

/// The trailers of `advice` (of `scene` under `settings`), all at their
/// recommendations, and the drag ratio of one of them moved from there.
struct Landscape {
    base: Formation,
    scene: Scene,
    positions: Vec<[f64; 3]>,
    /// The trim where every trailer is advised, which each scan point's
    /// trim starts from (a step of a few per cent of the span away).
    trimmed: Trimmed,
}

impl Landscape {
    fn new(scene: &Scene, settings: &ValidSettings, advice: &Advice) -> Result<Self, AdviceError> {
        let mut cored = advice_model(scene, settings);
        let lead = scene.main_surface(scene.leader_id()).map_or([0.0; 3], |s| s.position);
        for t in &advice.trailers {
            let main = cored.main_surface(&t.id).map(|s| s.position);
            let Some(at) = main else { continue };
            let shift = [
                0.0,
                lead[1] + t.recommended[0] - at[1],
                lead[2] + t.recommended[1] - at[2],
            ];
            for s in cored.surfaces.iter_mut().filter(|s| s.aircraft_id() == t.id) {
                (0..3).for_each(|d| s.position[d] += shift[d]);
            }
        }
        let cored = cored.validated().map_err(SolveError::from)?;
        let base = Formation::new(&cored);
        let positions = base.specs.iter().map(|s| s.position).collect();
        let scene = cored.into_inner();
        // Trimmed first, the placement where every trailer is advised has
        // its frame (with the normals trim), which each scan point keeps
        // but for the one trailer it moves.
        let trimmed = trim(&base, &targets(&scene, &base))?;
        Ok(Landscape {
            base,
            scene,
            positions,
            trimmed,
        })
    }

    /// Aircraft `a`'s drag `D/(ρV∞²)` and lift coefficient moved by `(dy,
    /// dz)`.
    fn drag_and_lift(&self, a: usize, d: [f64; 2]) -> Result<(f64, f64), SolveError> {
        let mut p = self.positions.clone();
        for s in self.base.surfaces_of(a) {
            p[s][1] += d[0];
            p[s][2] += d[1];
        }
        let f = self.base.with_positions(&p);
        let start = Start {
            delta: &self.trimmed.delta,
            gamma: &self.trimmed.eval.gamma,
            jacobian: self.trimmed.jacobian.as_ref(),
        };
        let t = trim_from(&f, &targets(&self.scene, &f), Some(start), TRIM_TOLERANCE)?;
        Ok((f.aircraft_drag(&t.eval)[a], f.aircraft_cl(&t.eval)[a]))
    }
}

/// Eigenvectors (unit, the larger eigenvalue's first) and eigenvalues of
/// a symmetric 2 × 2 matrix.
fn eigen(h: [[f64; 2]; 2]) -> ([[f64; 2]; 2], [f64; 2]) {
    let (a, b, c) = (h[0][0], h[0][1], h[1][1]);
    let mean = 0.5 * (a + c);
    let r = (0.25 * (a - c).powi(2) + b * b).sqrt();
    let (l0, l1) = (mean + r, mean - r);
    let theta = 0.5 * (2.0 * b).atan2(a - c);
    let (s, co) = theta.sin_cos();
    ([[co, s], [-s, co]], [l0, l1])
}

/// The sweet spots of the trailers of `advice` (given for `scene` under
/// `settings`) named in `only` (`None`: every trailer), in `advice`'s
/// order, for each share of the saving in `keep` (each in (0, 1)), scanned
/// or not as `check` says. A trailer's spot does not depend on which others
/// are asked for: every scan point moves it alone from where every trailer
/// is advised.
pub fn sweet_spots(
    scene: &Scene,
    settings: &ValidSettings,
    advice: &Advice,
    only: Option<&[&str]>,
    keep: &[f64],
    check: Check,
) -> Result<Vec<SweetSpot>, AdviceError> {
    let land = Landscape::new(scene, settings, advice)?;
    let f = &land.base;
    let span = f.span(f.aircraft_main[f.leader]);
    let h = HESSIAN_STEP * span;
    let mut out = Vec::new();
    let asked = |t: &&TrailerAdvice| only.is_none_or(|ids| ids.contains(&t.id.as_str()));
    for t in advice.trailers.iter().filter(asked) {
        let Some(a) = f.aircraft_ids.iter().position(|id| *id == t.id) else {
            continue;
        };
        // The solo flight at the lift where the aircraft is now; moved, a
        // trailer holds the leader's lift, which its motion changes a
        // little, and a linear lattice's solo drag goes as C_L².
        let now = &advice.now.aircraft[a];
        let solo = now.cd_solo.filter(|d| *d > 0.0);
        let Some(solo) = solo.map(|c| 0.5 * c * f.area(f.aircraft_main[a])) else {
            continue;
        };
        let r = |d: [f64; 2]| {
            land.drag_and_lift(a, d)
                .map(|(x, cl)| x / (solo * (cl / now.cl).powi(2)))
        };
        let r0 = r([0.0, 0.0])?;
        let (yp, ym, zp, zm) = (r([h, 0.0])?, r([-h, 0.0])?, r([0.0, h])?, r([0.0, -h])?);
        let cross = (r([h, h])? - r([h, -h])? - r([-h, h])? + r([-h, -h])?) / (4.0 * h * h);
        let hess = [
            [(yp - 2.0 * r0 + ym) / (h * h), cross],
            [cross, (zp - 2.0 * r0 + zm) / (h * h)],
        ];
        let (axes, lambda) = eigen(hess);
        let saving = 1.0 - r0;
        let mut levels = Vec::new();
        for &k in keep {
            let rise = (1.0 - k) * saving;
            let ellipse = lambda.map(|l| if l > 0.0 { (2.0 * rise / l).sqrt() } else { f64::NAN });
            let scanned = match check {
                Check::Ellipse => None,
                Check::Scan => {
                    let mut scanned = [f64::INFINITY; 4];
                    for (j, slot) in scanned.iter_mut().enumerate() {
                        let dir = axes[j / 2].map(|c| if j % 2 == 0 { c } else { -c });
                        *slot = crossing(&r, r0 + rise, dir, ellipse[j / 2], MAX_REACH * span)?;
                    }
                    Some(scanned)
                }
            };
            levels.push(SpotLevel {
                keep: k,
                axes,
                ellipse,
                scanned,
            });
        }
        out.push(SweetSpot {
            id: t.id.clone(),
            cd_ratio: r0,
            levels,
        });
    }
    Ok(out)
}

/// The distance along `dir` at which `r` first reaches `level`: steps out
/// from a quarter of `guess` (or a hundredth of `reach`) growing by 1.5
/// until it does, then bisects. Infinite if not within `reach`.
fn crossing<R>(r: &R, level: f64, dir: [f64; 2], guess: f64, reach: f64) -> Result<f64, SolveError>
where
    R: Fn([f64; 2]) -> Result<f64, SolveError>,
{
    let at = |t: f64| r([t * dir[0], t * dir[1]]);
    let mut lo = 0.0;
    let mut hi = if guess.is_finite() && guess > 0.0 {
        0.25 * guess
    } else {
        0.01 * reach
    };
    while at(hi)? < level {
        lo = hi;
        hi *= 1.5;
        if hi > reach {
            return Ok(f64::INFINITY);
        }
    }
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if at(mid)? < level {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigen_of_a_rotated_ellipse() {
        // diag(4, 1) turned by 30°.
        let (s, c) = 30f64.to_radians().sin_cos();
        let h = [[4.0 * c * c + s * s, 3.0 * s * c], [3.0 * s * c, 4.0 * s * s + c * c]];
        let (axes, l) = eigen(h);
        assert!((l[0] - 4.0).abs() < 1e-12 && (l[1] - 1.0).abs() < 1e-12, "{l:?}");
        assert!(
            (axes[0][0] - c).abs() < 1e-12 && (axes[0][1] - s).abs() < 1e-12,
            "{axes:?}"
        );
    }
}
