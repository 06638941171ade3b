//! Derivatives of a trimmed formation's loads with respect to rigid
//! translations of its aircraft, for the optimiser of the advice.
//!
//! The state is the circulation Γ and the trim rotations δ of the trimmed
//! aircraft. It solves the boundary conditions `R = A(p, δ) Γ − b(δ) = 0`
//! and the trim `C(p, δ, Γ) = 0` (each trimmed aircraft's C_L at its
//! target). A functional `J` (an aircraft's drag, lift or rolling moment)
//! then has, along a translation `p` of one aircraft, the total derivative
//! (the direct method)
//!
//! ```text
//! dJ/dp = P + Σ_u T_u dδ_u/dp,   P = J_p − J_Γ A⁻¹ R_p,   T_u = J_δu − J_Γ A⁻¹ R_δu,
//! dδ/dp = −S⁻¹ C(P),             S_vu = C_v(T_u),
//! ```
//!
//! where `C(·)` takes the trim residuals' part of a change of the
//! functionals, and `S` is the exact trim Jacobian, the geometry's motion
//! included. What involves the linear system is exact: solves with the
//! factored blocks, and `J_Γ` through the station-velocity matrix. The
//! partial derivatives at fixed Γ of what the geometry changes are exact
//! too for a translation (`R_p`, `J_p`): a point that moves by `q`
//! relative to a sheet that moves by `s` sees its velocity change by
//! `∇u (q − s)`, so one pass of the velocity gradient `∇u` of every sheet
//! and image at every control point and station gives every direction of
//! every mover. For a trim rotation (`R_δ`, `J_δ`) they are central
//! differences of just the terms that change when one aircraft pitches: at
//! its own points, every sheet's velocity; at every other point, its own
//! sheets' and their images'. That is a third of an evaluation per side,
//! against the two or three evaluations of a re-trimmed solve that a
//! difference of the trimmed drag costs.

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use super::SolveError;
use super::assembly::Site;
use super::frame::Frame;
use super::model::{Evaluation, Formation};
use super::target::Target;
use super::trim::{Trimmed, Unknown, unknowns};
use crate::geometry::lattice::{Lattice, Wake};
use crate::util::{cross, dot};
use crate::vortex::core::Core;
use crate::vortex::sheet::Scratch;

/// Total derivatives with respect to the translations of the movers, two
/// columns per mover (`y`, then `z`), one row per aircraft.
#[derive(Clone, Debug, PartialEq)]
pub struct Sensitivity {
    /// Of each aircraft's drag `D/(ρV∞²)`.
    pub drag: DMatrix<f64>,
    /// Of each aircraft's rolling-moment coefficient (as
    /// [`Formation::aircraft_roll`]).
    pub roll: DMatrix<f64>,
    /// Of each trim variable (as [`Trimmed::delta`]: each aircraft's trim
    /// rotation, then, with a roll trim, its aileron), radians (zero for an
    /// untrimmed one).
    pub delta: DMatrix<f64>,
    /// The exact Jacobian of the trim residuals (each trimmed aircraft's
    /// `C_L − target`, then, with a roll trim, its rolling-moment
    /// coefficient) in the trim variables, with the geometry's motion, in
    /// that order (`None` when nothing is trimmed).
    pub trim_jacobian: Option<DMatrix<f64>>,
}

/// The terms that depend on an aircraft's geometry, at fixed Γ: the
/// boundary-condition residual and the functionals `[drag; lift; M_x]` per
/// aircraft (moment about each aircraft's pivot).
struct Partial {
    r: DVector<f64>,
    j: DVector<f64>,
}

/// The weights `c` of a strip's force `F` in its aircraft's functionals
/// `[drag; lift; M_x]`, each `c · F`, for the arm `arm` from the pivot:
/// drag is `F_x`, lift `F_z`, `M_x = (arm × F)_x`.
fn functional_weights(arm: [f64; 3]) -> [[f64; 3]; 3] {
    [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -arm[2], arm[1]]]
}

/// Adds a strip's force and its moment about `pivot` to aircraft `a`'s
/// functionals.
fn add_strip(j: &mut DVector<f64>, na: usize, a: usize, force: [f64; 3], station: [f64; 3], pivot: [f64; 3]) {
    let arm = std::array::from_fn(|d| station[d] - pivot[d]);
    for (k, c) in functional_weights(arm).iter().enumerate() {
        j[k * na + a] += (0..3).map(|d| c[d] * force[d]).sum::<f64>();
    }
}

/// [`Partial`] with aircraft `m`'s trim rotation changed by `amount`
/// radians.
fn partial(f: &Formation, e: &Evaluation, delta: &[f64], m: usize, amount: f64) -> Result<Partial, SolveError> {
    let mut delta = delta.to_vec();
    delta[m] += amount;
    let moved: Vec<usize> = f.surfaces_of(m).collect();
    let poses = f.poses(&delta);
    let mut lattices = e.lattices.clone();
    let mut self_blocks = e.system.self_blocks.clone();
    let alphas: Vec<f64> = poses.iter().map(|p| p.alpha + p.delta).collect();
    let eta = f.aileron(&delta, m);
    for &s in &moved {
        lattices[s] = Lattice::new(&f.bodies[s], &poses[s]);
        if eta != 0.0 && s == f.aircraft_main[m] {
            lattices[s] = lattices[s].with_aileron(eta);
        }
        // Not through the cache: it keeps one incidence per surface, the
        // evaluation's.
        self_blocks[s] = f.self_block(s, &alphas, &lattices[s], false)?;
    }
    let system = f.system(&lattices, self_blocks);
    let (gamma, na) = (&e.gamma, f.aircraft_count());
    let mut r = DVector::zeros(system.unknowns());
    let mut j = DVector::zeros(3 * na);
    let mut s = Scratch::default();
    for (t, l) in lattices.iter().enumerate() {
        let (a, off) = (f.aircraft_of[t], system.offsets[t]);
        for i in 0..l.len() {
            // The free stream's share is the same on both sides of a
            // difference for a point that does not move.
            let (normal_flow, w, free) = if a == m {
                // A deflected aileron's normals are not its self block's.
                let v = match eta != 0.0 && l.aileron[i] != 0.0 && t == f.aircraft_main[m] {
                    true => {
                        let v = system.site_velocity(&lattices, (t, i), gamma, Site::Control, &mut s);
                        (0..3).map(|d| l.normals[i][d] * v[d]).sum()
                    }
                    false => system.control_velocity(&lattices, t, i, gamma, &mut s),
                };
                let w = system.station_velocity(&lattices, t, i, gamma, &mut s);
                (l.normals[i][0] + v, w, 1.0)
            } else {
                let v = system.velocity_from(l.control.get(i), gamma, &moved, &mut s);
                let w = system.velocity_from(l.stations.get(i), gamma, &moved, &mut s);
                ((0..3).map(|d| l.normals[i][d] * v[d]).sum(), w, 0.0)
            };
            r[off + i] = normal_flow;
            let force = cross([free + w[0], w[1], w[2]], l.bound[i]).map(|c| c * gamma[off + i]);
            add_strip(&mut j, na, a, force, l.stations.get(i), f.pivot(a));
        }
    }
    Ok(Partial { r, j })
}

/// The exact derivatives of [`Partial`] in each trimmed aircraft's trim
/// rotation (`unknowns`) when the rotation turns only the normals (see
/// [`Frame`]): the boundary condition of each of its control points changes
/// by `t · (x̂ + v)`, `t = ∂n/∂δ = (n_z, 0, −n_x)`, and the loads, whose
/// geometry does not move, not at all.
fn turned_normals(
    f: &Formation,
    e: &Evaluation,
    frame: &Frame,
    unknowns: &[usize],
) -> Vec<(DVector<f64>, DVector<f64>)> {
    let v = frame.control_velocities(&e.gamma);
    let n = e.system.unknowns();
    unknowns
        .iter()
        .map(|&u| {
            let mut r = DVector::zeros(n);
            for s in f.surfaces_of(u) {
                let off = e.system.offsets[s];
                for (i, nrm) in e.lattices[s].normals.iter().enumerate() {
                    let w = v[off + i];
                    r[off + i] = nrm[2] * (1.0 + w[0]) - nrm[0] * w[2];
                }
            }
            (r, DVector::zeros(3 * f.aircraft_count()))
        })
        .collect()
}

/// The exact derivatives of [`Partial`] in aircraft `a`'s aileron
/// deflection: the boundary condition of each of its aileron strips changes
/// by `t · (x̂ + v)`, `t = ∂n/∂η`, and the loads, whose geometry does not
/// move, not at all. `v` is the induced velocity at every control point.
fn turned_aileron(
    f: &Formation,
    e: &Evaluation,
    delta: &[f64],
    v: &[[f64; 3]],
    a: usize,
) -> (DVector<f64>, DVector<f64>) {
    let mut r = DVector::zeros(e.system.unknowns());
    let s = f.aircraft_main[a];
    let off = e.system.offsets[s];
    for (i, t) in f.aileron_rates(&e.lattices[s], delta, a).iter().enumerate() {
        let w = v[off + i];
        r[off + i] = t[0] * (1.0 + w[0]) + t[1] * w[1] + t[2] * w[2];
    }
    (r, DVector::zeros(3 * f.aircraft_count()))
}

/// Velocity gradients of every sheet and image at a point (as
/// [`VortexSystem::velocity_gradients`]).
type Gradients = Vec<[[[f64; 2]; 3]; 2]>;

/// The derivatives of [`Partial`] along a translation of aircraft `m`
/// along `axis` (1 or 2), from the velocity gradients at every control
/// point and station (`grads`, per unknown). An image moves by its sheet's
/// motion mirrored in the ground.
fn translation(
    f: &Formation,
    e: &Evaluation,
    grads: &[(Gradients, Gradients)],
    ground: &GroundTerms,
    m: usize,
    axis: usize,
) -> (DVector<f64>, DVector<f64>) {
    let na = f.aircraft_count();
    let mirror = if axis == 2 { -1.0 } else { 1.0 };
    let mut r = DVector::zeros(e.system.unknowns());
    let mut j = DVector::zeros(3 * na);
    for (t, l) in e.lattices.iter().enumerate() {
        let (a, off) = (f.aircraft_of[t], e.system.offsets[t]);
        let q = if a == m { 1.0 } else { 0.0 };
        let change = |g: &Gradients, point: usize, site: usize| {
            let mut dv = [0.0; 3];
            for (k, [sheet, image]) in g.iter().enumerate() {
                let s = if f.aircraft_of[k] == m { 1.0 } else { 0.0 };
                let shaped = ground[k].as_ref().filter(|_| axis == 2 && s != 0.0);
                for d in 0..3 {
                    dv[d] += match shaped {
                        // Moving the sheet up is moving the point and the
                        // ground down: the sheet's shape follows the ground.
                        Some(gk) => (q - s) * (sheet[d][1] + image[d][1]) - s * gk[point][site][d],
                        None => sheet[d][axis - 1] * (q - s) + image[d][axis - 1] * (q - mirror * s),
                    };
                }
            }
            dv
        };
        for i in 0..l.len() {
            let (control, station) = &grads[off + i];
            let v = change(control, off + i, 0);
            r[off + i] = (0..3).map(|d| l.normals[i][d] * v[d]).sum();
            let force = cross(change(station, off + i, 1), l.bound[i]).map(|c| c * e.gamma[off + i]);
            add_strip(&mut j, na, a, force, l.stations.get(i), f.pivot(a));
        }
    }
    (r, j)
}

/// Per surface, `∂v/∂z_g` at every control point and station (`[control,
/// station]` per unknown) of the velocity its sheet, its rolled-up pair
/// and their images induce, when the pair's path depends on the ground (a
/// `rollup` wake over a ground; else `None`).
type GroundTerms = Vec<Option<Vec<[[f64; 3]; 2]>>>;

/// [`GroundTerms`] of the surfaces of `movers`, by central differences of
/// the ground's height by `step` (a length): over a ground a rolled-up
/// wake's path bends with its surface's height, so a translation in `z` is
/// not rigid.
fn ground_terms(
    f: &Formation,
    e: &Evaluation,
    delta: &[f64],
    movers: &[usize],
    step: f64,
) -> Result<GroundTerms, SolveError> {
    let mut out: GroundTerms = vec![None; f.specs.len()];
    let (Some(zg), Wake::Rollup) = (f.ground_z, f.wake) else {
        return Ok(out);
    };
    let (_, plus) = f.with_ground(zg + step).geometry(delta)?;
    let (_, minus) = f.with_ground(zg - step).geometry(delta)?;
    let points: Vec<(usize, [[f64; 3]; 2])> = (e.lattices.iter().enumerate())
        .flat_map(|(t, l)| (0..l.len()).map(move |i| (t, [l.control.get(i), l.stations.get(i)])))
        .collect();
    for (k, slot) in out.iter_mut().enumerate() {
        if !movers.contains(&f.aircraft_of[k]) || e.system.far[k].is_none() {
            continue;
        }
        let terms = points
            .par_iter()
            .map_init(Scratch::default, |s, (t, pts)| {
                // A surface's own sheet is singular on itself (its self block).
                let core = if *t == k { Core::Singular } else { f.core };
                pts.map(|p| {
                    let a = plus.surface_velocity(k, p, &e.gamma, core, s);
                    let b = minus.surface_velocity(k, p, &e.gamma, core, s);
                    std::array::from_fn(|d| (a[d] - b[d]) / (2.0 * step))
                })
            })
            .collect();
        *slot = Some(terms);
    }
    Ok(out)
}

/// The derivatives of the functionals `[drag; lift; M_x]` (rows) in the
/// circulations (columns), the geometry fixed: `W` holds the
/// station-velocity matrices and `w` the velocities at the stations. A
/// strip's force `Γₖ (V∞ + wₖ) × bₖ` changes with its own circulation, and
/// with every circulation through `wₖ`; an aircraft's functionals weigh
/// only its own strips' forces (see [`functional_weights`]), and
/// `c · (dw × b) = dw · (b × c)`.
fn functional_jacobian(f: &Formation, e: &Evaluation, w_mat: &[Vec<f64>; 3], w: &[[f64; 3]]) -> DMatrix<f64> {
    let (n, na) = (w.len(), f.aircraft_count());
    let rows: Vec<[Vec<f64>; 3]> = (0..na)
        .into_par_iter()
        .map(|a| {
            let mut out = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
            let pivot = f.pivot(a);
            for t in f.surfaces_of(a) {
                let (l, off) = (&e.lattices[t], e.system.offsets[t]);
                for i in 0..l.len() {
                    let k = off + i;
                    let s = l.stations.get(i);
                    let arm: [f64; 3] = std::array::from_fn(|d| s[d] - pivot[d]);
                    let own = cross([1.0 + w[k][0], w[k][1], w[k][2]], l.bound[i]);
                    for (row, c) in out.iter_mut().zip(functional_weights(arm)) {
                        row[k] += (0..3).map(|d| c[d] * own[d]).sum::<f64>();
                        let g = cross(l.bound[i], c).map(|v| v * e.gamma[k]);
                        for (d, wd) in w_mat.iter().enumerate() {
                            if g[d] != 0.0 {
                                let src = &wd[k * n..(k + 1) * n];
                                row.iter_mut().zip(src).for_each(|(r, x)| *r += g[d] * x);
                            }
                        }
                    }
                }
            }
            out
        })
        .collect();
    DMatrix::from_fn(3 * na, n, |r, j| rows[r % na][r / na][j])
}

/// `Cᵀ w`: the functionals' weights of the combination `Σ_u w_u C_u` of the
/// trim residuals (the transpose of [`trim_part`]).
fn trim_part_transposed(f: &Formation, targets: &[Target], unknowns: &[Unknown], w: &DVector<f64>) -> DVector<f64> {
    let na = f.aircraft_count();
    let mut out = DVector::zeros(3 * na);
    for (&u, &wu) in unknowns.iter().zip(w.iter()) {
        match u {
            Unknown::Pitch(a) => {
                out[na + a] += 2.0 * wu / f.area(f.aircraft_main[a]);
                if targets[a] == Target::Leader {
                    out[na + f.leader] -= 2.0 * wu / f.area(f.aircraft_main[f.leader]);
                }
            }
            Unknown::Aileron(a) => out[2 * na + a] += f.roll_coefficient(f.aircraft_main[a], wu),
        }
    }
    out
}

/// The trim residuals' change (`C_L − target` of each trimmed aircraft,
/// then, with a roll trim, its rolling-moment coefficient) for a change `j`
/// of the functionals.
fn trim_part(f: &Formation, targets: &[Target], unknowns: &[Unknown], j: &DVector<f64>) -> DVector<f64> {
    let na = f.aircraft_count();
    let cl = |a: usize| 2.0 * j[na + a] / f.area(f.aircraft_main[a]);
    DVector::from_iterator(
        unknowns.len(),
        unknowns.iter().map(|&u| match u {
            Unknown::Pitch(a) => targets[a].residual(a, f.leader, cl, true),
            Unknown::Aileron(a) => f.roll_coefficient(f.aircraft_main[a], j[2 * na + a]),
        }),
    )
}

/// The partial derivatives both methods start from, at a trimmed state:
/// `(R_p, J_p)` of each mover's `y` and `z` translation, `(R_δ, J_δ)` of
/// each trim variable (a trimmed aircraft's rotation or aileron), and `J_Γ`.
struct Partials {
    unknowns: Vec<Unknown>,
    translations: Vec<(DVector<f64>, DVector<f64>)>,
    pitches: Vec<(DVector<f64>, DVector<f64>)>,
    j_gamma: DMatrix<f64>,
}

/// [`Partials`] of `f` trimmed to `t`; a geometric trim rotation's terms
/// are differenced by `step` (a length) over the aircraft's root chord.
fn partials(
    f: &Formation,
    t: &Trimmed,
    targets: &[Target],
    movers: &[usize],
    step: f64,
) -> Result<Partials, SolveError> {
    let unknowns = unknowns(f, targets);
    let (e, delta) = (&t.eval, &t.delta);
    let pitched: Vec<usize> = (unknowns.iter())
        .filter(|u| matches!(u, Unknown::Pitch(_)))
        .map(|u| u.aircraft())
        .collect();
    let mut pitches = match &e.frame {
        Some(frame) => turned_normals(f, e, frame, &pitched),
        None => {
            let pitches: Vec<(usize, f64)> = pitched
                .iter()
                .map(|&u| (u, step / f.specs[f.aircraft_main[u]].root_chord))
                .collect();
            let jobs: Vec<(usize, f64)> = pitches.iter().flat_map(|&(u, h)| [(u, h), (u, -h)]).collect();
            let sides = (jobs.par_iter().map(|&(u, h)| partial(f, e, delta, u, h))).collect::<Result<Vec<_>, _>>()?;
            (pitches.iter().enumerate())
                .map(|(k, &(_, h))| {
                    let (plus, minus) = (&sides[2 * k], &sides[2 * k + 1]);
                    ((&plus.r - &minus.r) / (2.0 * h), (&plus.j - &minus.j) / (2.0 * h))
                })
                .collect()
        }
    };
    if f.roll_trim {
        let v = match &e.frame {
            Some(frame) => frame.control_velocities(&e.gamma),
            None => e.system.site_velocities(&e.lattices, &e.gamma, Site::Control),
        };
        let ailerons = (unknowns.iter()).filter(|u| matches!(u, Unknown::Aileron(_)));
        pitches.extend(ailerons.map(|u| turned_aileron(f, e, delta, &v, u.aircraft())));
    }
    let owner: Vec<(usize, usize)> = e
        .lattices
        .iter()
        .enumerate()
        .flat_map(|(t, l)| (0..l.len()).map(move |i| (t, i)))
        .collect();
    let grads: Vec<(Gradients, Gradients)> = owner
        .par_iter()
        .map_init(Scratch::default, |s, &(t, i)| {
            let l = &e.lattices[t];
            let mut at = |p| e.system.velocity_gradients(p, &e.gamma, t, s);
            (at(l.control.get(i)), at(l.stations.get(i)))
        })
        .collect();
    let ground = ground_terms(f, e, delta, movers, step)?;
    let translations = movers
        .iter()
        .flat_map(|&m| [1, 2].map(|axis| translation(f, e, &grads, &ground, m, axis)))
        .collect();
    let computed;
    let w_mat = match &e.frame {
        Some(frame) => &frame.station,
        None => {
            computed = e.system.velocity_matrices(&e.lattices, Site::Station, None);
            &computed
        }
    };
    let n = e.system.unknowns();
    let w: Vec<[f64; 3]> = (0..n)
        .map(|k| std::array::from_fn(|d| dot(&w_mat[d][k * n..(k + 1) * n], &e.gamma)))
        .collect();
    Ok(Partials {
        unknowns,
        translations,
        pitches,
        j_gamma: functional_jacobian(f, e, w_mat, &w),
    })
}

/// `J − J_Γ A⁻¹ R` of each `(R, J)`: the functionals' change with the
/// circulations re-solved, the trim rotations held (one solve each).
fn resolved(
    t: &mut Trimmed,
    j_gamma: &DMatrix<f64>,
    terms: &[(DVector<f64>, DVector<f64>)],
) -> Result<Vec<DVector<f64>>, SolveError> {
    let rhs: Vec<&[f64]> = terms.iter().map(|(r, _)| r.as_slice()).collect();
    let z = t.eval.solver.solve_many(&rhs)?;
    Ok(terms
        .iter()
        .zip(z)
        .map(|((_, j), z)| j - j_gamma * DVector::from_vec(z))
        .collect())
}

/// The exact trim Jacobian `S_vu = C_v(T_u)` from the re-solved rotation
/// terms `tr`.
fn trim_jacobian(f: &Formation, targets: &[Target], unknowns: &[Unknown], tr: &[DVector<f64>]) -> DMatrix<f64> {
    let ku = unknowns.len();
    DMatrix::from_fn(ku, ku, |v, u| trim_part(f, targets, unknowns, &tr[u])[v])
}

/// The total derivatives of every aircraft's drag, roll and trim rotation
/// with respect to the `y` and `z` translations of each aircraft of
/// `movers`, at the trimmed state `t` of `f` (trimmed to `targets`), by the
/// direct method: one solve per translation and per trim rotation.
/// A geometric trim rotation's terms are differenced by `step` (a length)
/// over the aircraft's root chord.
pub fn sensitivities(
    f: &Formation,
    t: &mut Trimmed,
    targets: &[Target],
    movers: &[usize],
    step: f64,
) -> Result<Sensitivity, SolveError> {
    let na = f.aircraft_count();
    let Partials {
        unknowns,
        translations,
        pitches,
        j_gamma,
    } = partials(f, t, targets, movers, step)?;
    let p = resolved(t, &j_gamma, &translations)?;
    let tr = resolved(t, &j_gamma, &pitches)?;
    let ku = unknowns.len();
    let s = trim_jacobian(f, targets, &unknowns, &tr);
    let lu = s.clone().lu();
    let mut out = Sensitivity {
        drag: DMatrix::zeros(na, p.len()),
        roll: DMatrix::zeros(na, p.len()),
        delta: DMatrix::zeros(f.trim_variables(), p.len()),
        trim_jacobian: (ku > 0).then_some(s),
    };
    for (col, pk) in p.iter().enumerate() {
        let d_delta = if ku > 0 {
            -lu.solve(&trim_part(f, targets, &unknowns, pk))
                .ok_or(SolveError::TrimSingular)?
        } else {
            DVector::zeros(0)
        };
        let total = tr
            .iter()
            .zip(d_delta.iter())
            .fold(pk.clone(), |acc, (tu, du)| acc + tu * *du);
        for a in 0..na {
            out.drag[(a, col)] = total[a];
            out.roll[(a, col)] = f.roll_coefficient(f.aircraft_main[a], total[2 * na + a]);
        }
        for (k, &u) in unknowns.iter().enumerate() {
            out.delta[(u.slot(na), col)] = d_delta[k];
        }
    }
    Ok(out)
}

/// The gradient of one weighted drag `φ = Σ_a weights[a] · D_a` with
/// respect to the movers' translations ([`ObjectiveGradient`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectiveGradient {
    /// `dφ/d(y, z)` of each mover, in the order of the movers.
    pub gradient: Vec<f64>,
    /// As [`Sensitivity::trim_jacobian`].
    pub trim_jacobian: Option<DMatrix<f64>>,
}

/// The gradient of `φ = Σ_a weights[a] · D_a` (drags `D/(ρV∞²)`) in the
/// `y` and `z` translations of `movers`, by the adjoint method: one
/// transposed solve for `φ` and one solve per trim rotation, whatever the
/// number of movers (the direct method of [`sensitivities`] solves once
/// per translation as well). With the trim's rotation terms `T̃ = J_δ − J_Γ
/// A⁻¹ R_δ`, the exact trim Jacobian `S = C(T̃)` and `c` the weights of
/// `φ` over the functionals,
///
/// ```text
/// q = c − Cᵀ S⁻ᵀ T̃ᵀ c,   Aᵀ λ = J_Γᵀ q,   dφ/dp = q · J_p − λ · R_p.
/// ```
pub fn objective_gradient(
    f: &Formation,
    t: &mut Trimmed,
    targets: &[Target],
    movers: &[usize],
    weights: &[f64],
    step: f64,
) -> Result<ObjectiveGradient, SolveError> {
    let na = f.aircraft_count();
    let Partials {
        unknowns,
        translations,
        pitches,
        j_gamma,
    } = partials(f, t, targets, movers, step)?;
    let mut q = DVector::zeros(3 * na);
    q.rows_mut(0, na).copy_from_slice(weights);
    let trim_jacobian = if unknowns.is_empty() {
        None
    } else {
        let tr = resolved(t, &j_gamma, &pitches)?;
        let s = trim_jacobian(f, targets, &unknowns, &tr);
        let v = DVector::from_iterator(tr.len(), tr.iter().map(|tu| tu.dot(&q)));
        let w = s.transpose().lu().solve(&v).ok_or(SolveError::TrimSingular)?;
        q -= trim_part_transposed(f, targets, &unknowns, &w);
        Some(s)
    };
    let lambda = t.eval.solver.solve_transpose((j_gamma.transpose() * &q).as_slice())?;
    let lambda = DVector::from_vec(lambda);
    let gradient = translations.iter().map(|(r, j)| q.dot(j) - lambda.dot(r)).collect();
    Ok(ObjectiveGradient {
        gradient,
        trim_jacobian,
    })
}
