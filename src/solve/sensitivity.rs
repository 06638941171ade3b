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
//! partial derivatives at fixed Γ of what the geometry changes (`R_p`,
//! `J_p`, `R_δ`, `J_δ`) are central differences of just the terms that
//! change when one aircraft moves: at its own points, every sheet's
//! velocity; at every other point, its own sheets' and their images'.
//! That is a third of an evaluation per side and direction, against the
//! two or three evaluations of a re-trimmed solve that a difference of the
//! trimmed drag costs.

use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

use super::SolveError;
use super::assembly::VortexSystem;
use super::linear::dot;
use super::model::{Evaluation, Formation};
use super::self_block::SelfBlock;
use super::trim::{Target, Trimmed};
use crate::geometry::lattice::Lattice;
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
    /// Of each aircraft's trim rotation, radians (zero for an untrimmed one).
    pub delta: DMatrix<f64>,
    /// `∂(C_L − target)/∂δ` of the trimmed aircraft, with the geometry's
    /// motion, in [`Trimmed::jacobian`]'s layout (`None` when nothing is
    /// trimmed).
    pub trim_jacobian: Option<DMatrix<f64>>,
}

/// A rigid motion of one aircraft.
#[derive(Clone, Copy, Debug)]
enum Motion {
    /// Along axis 1 (`y`) or 2 (`z`).
    Translate(usize),
    /// Its trim rotation.
    Pitch,
}

/// The terms that depend on aircraft `aircraft`'s geometry, at fixed Γ: the
/// boundary-condition residual and the functionals `[drag; lift; M_x]` per
/// aircraft (moment about each aircraft's pivot).
struct Partial {
    r: DVector<f64>,
    j: DVector<f64>,
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Adds a strip's force and its moment about `pivot` to aircraft `a`'s
/// functionals.
fn add_strip(j: &mut DVector<f64>, na: usize, a: usize, force: [f64; 3], station: [f64; 3], pivot: [f64; 3]) {
    let arm = std::array::from_fn(|d| station[d] - pivot[d]);
    j[a] += force[0];
    j[na + a] += force[2];
    j[2 * na + a] += cross(arm, force)[0];
}

/// [`Partial`] with aircraft `m` moved by `amount` (a length, or radians
/// for [`Motion::Pitch`]).
fn partial(f: &Formation, e: &Evaluation, delta: &[f64], m: usize, motion: Motion, amount: f64) -> Partial {
    let mut delta = delta.to_vec();
    let translated;
    let fm = match motion {
        Motion::Translate(axis) => {
            let mut p: Vec<[f64; 3]> = f.specs.iter().map(|s| s.position).collect();
            f.surfaces_of(m).for_each(|s| p[s][axis] += amount);
            translated = f.with_positions(&p);
            &translated
        }
        Motion::Pitch => {
            delta[m] += amount;
            f
        }
    };
    let moved: Vec<usize> = fm.surfaces_of(m).collect();
    let poses = fm.poses(&delta);
    let mut lattices = e.lattices.clone();
    let mut self_blocks = e.system.self_blocks.clone();
    for &s in &moved {
        lattices[s] = Lattice::new(&fm.bodies[s], &poses[s]);
        if let Motion::Pitch = motion {
            // Not through the cache: it keeps one incidence per surface, the
            // evaluation's.
            let alpha = poses[s].alpha + poses[s].delta;
            self_blocks[s] = Arc::new(SelfBlock::new(&fm.bodies[s], alpha, fm.wake, Core::Singular));
        }
    }
    let sheets = lattices.iter().map(|l| l.sheet(fm.wake)).collect();
    let system = VortexSystem::new(sheets, self_blocks, fm.ground_z, fm.core);
    let (gamma, na) = (&e.gamma, fm.aircraft_count());
    let mut r = DVector::zeros(system.unknowns());
    let mut j = DVector::zeros(3 * na);
    let mut s = Scratch::default();
    for (t, l) in lattices.iter().enumerate() {
        let (a, off) = (fm.aircraft_of[t], system.offsets[t]);
        for i in 0..l.len() {
            // The free stream's share is the same on both sides of a
            // difference for a point that does not move.
            let (normal_flow, w, free) = if a == m {
                let v = system.control_velocity(&lattices, t, i, gamma, &mut s);
                let w = system.station_velocity(&lattices, t, i, gamma, &mut s);
                (l.normals[i][0] + v, w, 1.0)
            } else {
                let v = system.velocity_from(l.control.get(i), gamma, &moved, &mut s);
                let w = system.velocity_from(l.stations.get(i), gamma, &moved, &mut s);
                ((0..3).map(|d| l.normals[i][d] * v[d]).sum(), w, 0.0)
            };
            r[off + i] = normal_flow;
            let force = cross([free + w[0], w[1], w[2]], l.bound[i]).map(|c| c * gamma[off + i]);
            add_strip(&mut j, na, a, force, l.stations.get(i), fm.pivot(a));
        }
    }
    Partial { r, j }
}

/// The change of the functionals `[drag; lift; M_x]` for a change `v` of
/// the circulations, the geometry fixed: `W` holds the station-velocity
/// matrices and `w` the velocities at the stations.
fn linearised(f: &Formation, e: &Evaluation, w_mat: &[Vec<f64>; 3], w: &[[f64; 3]], v: &[f64]) -> DVector<f64> {
    let (n, na) = (v.len(), f.aircraft_count());
    let mut j = DVector::zeros(3 * na);
    for (t, l) in e.lattices.iter().enumerate() {
        let (a, off) = (f.aircraft_of[t], e.system.offsets[t]);
        for i in 0..l.len() {
            let k = off + i;
            let dw: [f64; 3] = std::array::from_fn(|d| dot(&w_mat[d][k * n..(k + 1) * n], v));
            let own = cross([1.0 + w[k][0], w[k][1], w[k][2]], l.bound[i]);
            let induced = cross(dw, l.bound[i]);
            let force = std::array::from_fn(|d| v[k] * own[d] + e.gamma[k] * induced[d]);
            add_strip(&mut j, na, a, force, l.stations.get(i), f.pivot(a));
        }
    }
    j
}

/// The trim residuals' change (`C_L − target` of each trimmed aircraft)
/// for a change `j` of the functionals.
fn trim_part(f: &Formation, targets: &[Target], unknowns: &[usize], j: &DVector<f64>) -> DVector<f64> {
    let na = f.aircraft_count();
    let cl = |a: usize| 2.0 * j[na + a] / f.area(f.aircraft_main[a]);
    DVector::from_iterator(
        unknowns.len(),
        unknowns.iter().map(|&a| match targets[a] {
            Target::Leader => cl(a) - cl(f.leader),
            _ => cl(a),
        }),
    )
}

/// The total derivatives of every aircraft's drag, roll and trim rotation
/// with respect to the `y` and `z` translations of each aircraft of
/// `movers`, at the trimmed state `t` of `f` (trimmed to `targets`).
/// `step` is the length of the central differences of the geometric terms;
/// a trim rotation is differenced by `step` over the aircraft's root chord.
pub fn sensitivities(
    f: &Formation,
    t: &mut Trimmed,
    targets: &[Target],
    movers: &[usize],
    step: f64,
) -> Result<Sensitivity, SolveError> {
    let na = f.aircraft_count();
    let unknowns: Vec<usize> = (0..na).filter(|&a| targets[a] != Target::Free).collect();
    let motions: Vec<(usize, Motion, f64)> = movers
        .iter()
        .flat_map(|&m| [(m, Motion::Translate(1), step), (m, Motion::Translate(2), step)])
        .chain(unknowns.iter().map(|&u| {
            let chord = f.specs[f.aircraft_main[u]].root_chord;
            (u, Motion::Pitch, step / chord)
        }))
        .collect();
    let (e, delta) = (&t.eval, &t.delta);
    let jobs: Vec<(usize, f64)> = (0..motions.len()).flat_map(|k| [(k, 1.0), (k, -1.0)]).collect();
    let sides: Vec<Partial> = jobs
        .par_iter()
        .map(|&(k, sign)| {
            let (m, motion, h) = motions[k];
            partial(f, e, delta, m, motion, sign * h)
        })
        .collect();
    let derivative = |k: usize| {
        let (plus, minus, h) = (&sides[2 * k], &sides[2 * k + 1], motions[k].2);
        ((&plus.r - &minus.r) / (2.0 * h), (&plus.j - &minus.j) / (2.0 * h))
    };
    let w_mat = e.system.station_velocity_matrix(&e.lattices);
    let n = e.system.unknowns();
    let w: Vec<[f64; 3]> = (0..n)
        .map(|k| std::array::from_fn(|d| dot(&w_mat[d][k * n..(k + 1) * n], &e.gamma)))
        .collect();
    // P (translations) and T (trim rotations): the functionals' change with
    // the circulations re-solved, the trim rotations held.
    let mut resolved = Vec::with_capacity(motions.len());
    for k in 0..motions.len() {
        let (r, j) = derivative(k);
        let z = t.eval.solver.solve(r.as_slice())?;
        resolved.push(j - linearised(f, &t.eval, &w_mat, &w, &z));
    }
    let (p, tr) = resolved.split_at(2 * movers.len());
    let ku = unknowns.len();
    let s = DMatrix::from_fn(ku, ku, |v, u| trim_part(f, targets, &unknowns, &tr[u])[v]);
    let lu = s.clone().lu();
    let mut out = Sensitivity {
        drag: DMatrix::zeros(na, p.len()),
        roll: DMatrix::zeros(na, p.len()),
        delta: DMatrix::zeros(na, p.len()),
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
            let main = f.aircraft_main[a];
            out.drag[(a, col)] = total[a];
            out.roll[(a, col)] = -2.0 * total[2 * na + a] / (f.area(main) * f.span(main));
        }
        for (u, &a) in unknowns.iter().enumerate() {
            out.delta[(a, col)] = d_delta[u];
        }
    }
    Ok(out)
}
