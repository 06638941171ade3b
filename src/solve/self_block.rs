//! A surface's influence on itself, computed once and reused while only
//! its position changes.
//!
//! The block is computed in the surface's *local frame*: its lattice at the
//! same incidence but with the root quarter chord at the origin. It then
//! depends only on the surface's shape, incidence, wake and core (and, for
//! a `rollup` wake over a ground, its height: the legs converge on a path
//! the ground bends), so the answer is the same to the bit whether the
//! block comes from the cache or not (a block computed at the absolute
//! position would differ in round-off with the position).

use std::sync::Arc;

use rayon::prelude::*;

use super::linear::LinearError;
use crate::geometry::lattice::{Lattice, Pose, Wake};
use crate::geometry::planform::BodyStrips;
use crate::scene::NearField;
use crate::util::Slots;
use crate::vortex::core::Core;
use crate::vortex::rollup::{Design, Merge, RollupSettings};
use crate::vortex::sheet::{Legs, Points, Scratch, Sheet};

/// Three output rows of one station.
type RowTriple<'a> = ((&'a mut [f64], &'a mut [f64]), &'a mut [f64]);

/// Surfaces with at least this many strips build their block on both cores.
const PARALLEL_STRIPS: usize = 200;

/// The velocity a surface's own horseshoes (no ground image) induce on it.
pub struct SelfBlock {
    /// Strips.
    pub n: usize,
    /// Row-major `n × n`: normal velocity at control point `i` from unit
    /// horseshoe `j`.
    pub normal: Vec<f64>,
    /// Row-major `n × n` per component: velocity at control point `i` from
    /// unit horseshoe `j` (what a trim that turns only the normals dots
    /// with its turned normals).
    pub control: [Vec<f64>; 3],
    /// Row-major `n × n` per component: velocity at station `i` from unit
    /// horseshoe `j`, what the near-field forces take: with
    /// [`NearField::LiftingLine`] on a kinked surface, without the
    /// chordwise wash of its bound vortices.
    pub velocity: [Vec<f64>; 3],
    /// With a `rollup` wake, how the legs roll up (the pair beyond the
    /// merge points is not in the block: it depends on the ground).
    pub rolled: Option<Rolled>,
}

/// The velocity rows of a sheet at `points`, one `n × n` matrix per
/// component, on both cores for large surfaces.
fn velocity_matrices(sheet: &Sheet, points: &Points, core: Core) -> [Vec<f64>; 3] {
    let n = sheet.len();
    let mut out = [
        vec![0.0; points.len() * n],
        vec![0.0; points.len() * n],
        vec![0.0; points.len() * n],
    ];
    let [vx, vy, vz] = &mut out;
    let rows =
        |s: &mut Scratch, (i, ((x, y), z)): (usize, RowTriple)| sheet.velocity_rows(points.get(i), core, s, [x, y, z]);
    if n >= PARALLEL_STRIPS {
        vx.par_chunks_mut(n)
            .zip(vy.par_chunks_mut(n))
            .zip(vz.par_chunks_mut(n))
            .enumerate()
            .for_each_init(Scratch::default, rows);
    } else {
        let mut s = Scratch::default();
        let triples = vx.chunks_mut(n).zip(vy.chunks_mut(n)).zip(vz.chunks_mut(n)).enumerate();
        triples.for_each(|x| rows(&mut s, x));
    }
    out
}

/// A surface's lattice in its local frame: at incidence `alpha` (rad) with
/// its root quarter chord at the origin.
fn local_lattice(body: &BodyStrips, alpha: f64) -> Lattice {
    Lattice::new(
        body,
        &Pose {
            position: [0.0; 3],
            alpha,
            pivot: [0.0; 3],
            delta: 0.0,
        },
    )
}

/// A rolled-up wake's part of a self block: the design it rolls up by
/// (scaled to its aircraft's lift), and where its legs converge, in the
/// local frame.
#[derive(Clone, Debug)]
pub struct Rolled {
    pub design: Design,
    pub merge: Merge,
}

impl SelfBlock {
    /// The block of `sheet` on the lattice `local`, its station velocities
    /// as `near_field` says.
    fn build(local: &Lattice, sheet: &Sheet, core: Core, near_field: NearField) -> Self {
        let n = local.len();
        let control = velocity_matrices(sheet, &local.control, core);
        let normal = (0..n * n)
            .map(|k| {
                let nrm = local.normals[k / n];
                (0..3).map(|d| nrm[d] * control[d][k]).sum()
            })
            .collect();
        let mut velocity = velocity_matrices(sheet, &local.stations, core);
        if near_field == NearField::LiftingLine && local.is_kinked() {
            // The bound segments alone, as a sheet without legs: their wash
            // along the chord taken out.
            let bound = Sheet::new(sheet.nodes().clone(), Legs::Bare, 1.0);
            let own = velocity_matrices(&bound, &local.stations, core);
            let c = local.chord_dir;
            for k in 0..n * n {
                let along = (0..3).map(|d| c[d] * own[d][k]).sum::<f64>();
                (0..3).for_each(|d| velocity[d][k] -= c[d] * along);
            }
        }
        SelfBlock {
            n,
            normal,
            control,
            velocity,
            rolled: None,
        }
    }

    /// Computes the block of a surface at total incidence `alpha` (rad); a
    /// `rollup` wake's without its roll-up (see [`SelfBlock::rolled`]).
    pub fn new(body: &BodyStrips, alpha: f64, wake: Wake, core: Core, near_field: NearField) -> Self {
        let local = local_lattice(body, alpha);
        Self::build(&local, &local.sheet(wake, None), core, near_field)
    }

    /// The block of a surface whose legs roll up by `design`, the ground at
    /// `ground` in its local frame.
    pub fn rolled(
        body: &BodyStrips,
        alpha: f64,
        core: Core,
        near_field: NearField,
        design: Design,
        ground: Option<f64>,
    ) -> Self {
        let local = local_lattice(body, alpha);
        let merge = Merge {
            split: design.split,
            points: design.merge([0.0; 3], ground),
        };
        let mut block = Self::build(&local, &local.sheet(Wake::Rollup, Some(&merge)), core, near_field);
        block.rolled = Some(Rolled { design, merge });
        block
    }

    /// [`SelfBlock::rolled`] when `rolled` gives a design and the local
    /// ground, else [`SelfBlock::new`].
    pub fn of(
        body: &BodyStrips,
        alpha: f64,
        (wake, core, near_field): (Wake, Core, NearField),
        rolled: Option<(&Design, Option<f64>)>,
    ) -> Self {
        match rolled {
            Some((d, ground)) => Self::rolled(body, alpha, core, near_field, d.clone(), ground),
            None => Self::new(body, alpha, wake, core, near_field),
        }
    }
}

/// The design loading of a surface alone in free air at incidence `alpha`
/// (its `freestream` self block solved) and how its wake rolls up by it.
pub fn design(
    body: &BodyStrips,
    alpha: f64,
    settings: &RollupSettings,
    span: f64,
    area: f64,
) -> Result<Design, LinearError> {
    let local = local_lattice(body, alpha);
    let free = SelfBlock::build(
        &local,
        &local.sheet(Wake::Freestream, None),
        Core::Singular,
        NearField::AllVortices,
    );
    let n = free.n;
    let a = nalgebra::DMatrix::from_row_slice(n, n, &free.normal);
    let b = nalgebra::DVector::from_iterator(n, local.normals.iter().map(|nrm| -nrm[0]));
    let gamma = a.lu().solve(&b).ok_or(LinearError::Singular {
        residual: f64::INFINITY,
    })?;
    // The strip nearest the root, the lower of two as near.
    let split = (0..n)
        .min_by(|&a, &b| body.stations[a][1].abs().total_cmp(&body.stations[b][1].abs()))
        .unwrap_or(0);
    Ok(Design::new(&local.te, gamma.as_slice(), split, span, area, settings))
}

/// The latest self block of each surface, keyed by its incidence (and,
/// for a `rollup` wake, its design and local ground height).
#[derive(Default)]
pub struct SelfBlockCache(Slots<[u64; 4], SelfBlock>);

impl SelfBlockCache {
    /// The block of surface `s` at total incidence `alpha`, rolling up by
    /// `rolled` (a design and the ground's `z` in the local frame), from the
    /// cache when all of it is the same to the bit.
    pub fn get(
        &self,
        s: usize,
        body: &BodyStrips,
        alpha: f64,
        model: (Wake, Core, NearField),
        rolled: Option<(&Design, Option<f64>)>,
    ) -> Arc<SelfBlock> {
        let key = match rolled {
            None => [alpha.to_bits(), 0, 0, 0],
            Some((d, ground)) => [
                alpha.to_bits(),
                ground.map_or(u64::MAX, f64::to_bits),
                d.strength.to_bits(),
                d.distance().to_bits(),
            ],
        };
        self.0.get(s, key, || SelfBlock::of(body, alpha, model, rolled))
    }
}

/// The latest design of each surface's rolled-up wake, keyed by its
/// incidence.
#[derive(Default)]
pub struct DesignCache(Slots<u64, Design>);

impl DesignCache {
    /// Surface `s`'s design at total incidence `alpha` (see [`design`]).
    pub fn get(
        &self,
        s: usize,
        body: &BodyStrips,
        alpha: f64,
        settings: &RollupSettings,
        span: f64,
        area: f64,
    ) -> Result<Arc<Design>, LinearError> {
        self.0
            .try_get(s, alpha.to_bits(), || design(body, alpha, settings, span, area))
    }
}
