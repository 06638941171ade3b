//! A surface's influence on itself, computed once and reused while only
//! its position changes.
//!
//! The block is computed in the surface's *local frame*: its lattice at the
//! same incidence but with the root quarter chord at the origin. It then
//! depends only on the surface's shape, incidence, wake and core, so the
//! answer is the same to the bit whether the block comes from the cache or
//! not (a block computed at the absolute position would differ in round-off
//! with the position).

use std::sync::{Arc, Mutex};

use rayon::prelude::*;

use crate::geometry::lattice::{Lattice, Pose, Wake};
use crate::geometry::planform::BodyStrips;
use crate::vortex::core::Core;
use crate::vortex::sheet::{Points, Scratch, Sheet};

/// Three output rows of one station.
type RowTriple<'a> = ((&'a mut [f64], &'a mut [f64]), &'a mut [f64]);

/// A cached block with the bits of the incidence it was computed at.
type Slot = Option<(u64, Arc<SelfBlock>)>;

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
    /// horseshoe `j`.
    pub velocity: [Vec<f64>; 3],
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

impl SelfBlock {
    /// Computes the block of a surface at total incidence `alpha` (rad).
    pub fn new(body: &BodyStrips, alpha: f64, wake: Wake, core: Core) -> Self {
        let local = Lattice::new(
            body,
            &Pose {
                position: [0.0; 3],
                alpha,
                pivot: [0.0; 3],
                delta: 0.0,
            },
        );
        let sheet = local.sheet(wake);
        let n = local.len();
        let control = velocity_matrices(&sheet, &local.control, core);
        let normal = (0..n * n)
            .map(|k| {
                let nrm = local.normals[k / n];
                (0..3).map(|d| nrm[d] * control[d][k]).sum()
            })
            .collect();
        let velocity = velocity_matrices(&sheet, &local.stations, core);
        SelfBlock {
            n,
            normal,
            control,
            velocity,
        }
    }
}

/// The latest self block of each surface, keyed by its incidence.
#[derive(Default)]
pub struct SelfBlockCache {
    slots: Mutex<Vec<Slot>>,
}

impl SelfBlockCache {
    /// The block of surface `s` at total incidence `alpha`, from the cache
    /// when the incidence is the same to the bit.
    pub fn get(&self, s: usize, body: &BodyStrips, alpha: f64, wake: Wake, core: Core) -> Arc<SelfBlock> {
        let key = alpha.to_bits();
        {
            let slots = self.slots.lock().unwrap_or_else(|e| e.into_inner());
            if let Some(Some((k, b))) = slots.get(s)
                && *k == key
            {
                return b.clone();
            }
        }
        let block = Arc::new(SelfBlock::new(body, alpha, wake, core));
        let mut slots = self.slots.lock().unwrap_or_else(|e| e.into_inner());
        if slots.len() <= s {
            slots.resize(s + 1, None);
        }
        slots[s] = Some((key, block.clone()));
        block
    }
}
