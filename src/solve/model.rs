//! A formation built from a scene, and one evaluation of it at given trim
//! rotations: lattices, circulations and loads.

use crate::geometry::lattice::{Lattice, Pose, Wake};
use crate::geometry::planform::BodyStrips;
use crate::geometry::spec::SurfaceSpec;
use crate::scene::{NearField, Trim, ValidScene};
use crate::solve::trim_rotation::TrimRotation;
use crate::util::Slots;
use crate::vortex::core::{Core, CoreKind};
use crate::vortex::rollup::{Design, FarPair, Merge, RollupSettings};

use std::sync::{Arc, Mutex, OnceLock};

use rayon::prelude::*;

use super::SolveError;
use super::assembly::VortexSystem;
use super::forces::{SurfaceLoads, loads, loads_at};
use super::frame::Frame;
use super::linear::BlockSolver;
use super::self_block::{DesignCache, SelfBlock, SelfBlockCache};
use super::target::{self, Target};

/// The rolled-up pairs of each surface, keyed by the bits of their merge
/// points, strength and ground (NaN: none).
type FarPairs = Arc<Slots<[u64; 8], FarPair>>;

/// What a copy of a formation shares: the self blocks, the rolled-up pairs,
/// the frame, and the earlier frame to keep blocks of.
type Caches = (Arc<SelfBlockCache>, FarPairs, OnceLock<Arc<Frame>>, Option<Arc<Frame>>);

/// The surfaces of a scene, discretised, grouped into aircraft. Surfaces
/// are indexed in the scene's order, aircraft in the order of their first
/// surfaces; every per-aircraft vector below and every one its methods
/// return is in that order.
pub struct Formation {
    /// The scene's surfaces, positions included (the only thing
    /// [`Formation::with_positions`] changes).
    pub specs: Vec<SurfaceSpec>,
    /// Each surface's strips in its body frame.
    pub(crate) bodies: Vec<BodyStrips>,
    /// Aircraft index of each surface.
    pub aircraft_of: Vec<usize>,
    /// Aircraft ids, in order of first appearance.
    pub aircraft_ids: Vec<String>,
    /// First surface of each aircraft (its main wing: reference area, span
    /// and trim pivot).
    pub aircraft_main: Vec<usize>,
    /// Index of the leading aircraft.
    pub leader: usize,
    /// Where the trailing legs run (the scene's `wake`).
    pub(crate) wake: Wake,
    /// The vortex core of every sheet seen from the other surfaces and of
    /// every ground image (a surface's own lattice on itself stays
    /// singular).
    pub(crate) core: Core,
    /// The core model of the scene (for the rolled-up pairs' cores).
    pub(crate) core_model: CoreKind,
    /// How a `rollup` wake rolls up.
    pub(crate) rollup: RollupSettings,
    /// The lift coefficient each aircraft is trimmed to, where the scene
    /// fixes it (its own `cl_target`, or the leader's for a trailer that
    /// matches the leader): a rolled-up wake's design loading is scaled to
    /// it.
    pub(crate) lift_targets: Vec<Option<f64>>,
    /// The designs of rolled-up wakes, shared as the self blocks are.
    designs: Arc<DesignCache>,
    /// The rolled-up pairs, keyed by their merge points, strength and
    /// ground (the leader's stays while the advice moves the trailers).
    far_pairs: FarPairs,
    /// `z` of the ground plane, if any.
    pub(crate) ground_z: Option<f64>,
    /// What a trim rotation turns.
    pub(crate) trim_rotation: TrimRotation,
    /// Which vortices' wash the near-field forces take.
    pub(crate) near_field: NearField,
    /// Whether the trim holds the trimmed aircraft level with their
    /// ailerons (`trim: lift_and_roll`).
    pub(crate) roll_trim: bool,
    /// Self-influence blocks, shared with formations made by
    /// [`Formation::with_positions`].
    self_cache: Arc<SelfBlockCache>,
    /// With [`TrimRotation::Normals`], the influence of this placement,
    /// built by the first evaluation and shared by every later one.
    frame: OnceLock<Arc<Frame>>,
    /// The frame of the placement this one was moved from, whose blocks
    /// between unmoved surfaces the first build keeps (and then lets go).
    earlier: Mutex<Option<Arc<Frame>>>,
}

/// One evaluation: geometry at the trim rotations, circulations, loads.
#[derive(Clone)]
pub struct Evaluation {
    /// Each surface's lattice as placed (at rest, normals turned, with
    /// [`TrimRotation::Normals`]).
    pub(crate) lattices: Vec<Lattice>,
    /// Their sheets, images and self blocks.
    pub(crate) system: Arc<VortexSystem>,
    /// The factored boundary-condition system, for more right-hand sides.
    pub(crate) solver: BlockSolver,
    /// Circulation of every horseshoe (length units, V∞ = 1), concatenated
    /// per surface in the scene's order, each in its strips' order (port
    /// tip to starboard tip; root to tip for an unsymmetric surface).
    pub gamma: Vec<f64>,
    /// Each surface's forces and moment, in the scene's order (moments
    /// about its aircraft's pivot).
    pub loads: Vec<SurfaceLoads>,
    /// The fixed-geometry influence it was computed from
    /// ([`TrimRotation::Normals`]); `None` when the lattices turn.
    pub(crate) frame: Option<Arc<Frame>>,
}

/// Surfaces grouped for the block solver, upstream group first. Two
/// surfaces share a group when they come within one chord of each other
/// (wings side by side with touching tips, a winglet and its wing): such
/// pairs interact strongly both ways, which would slow Gauss–Seidel down,
/// while surfaces further apart couple weakly, or only downstream.
fn proximity_groups(lattices: &[Lattice]) -> Vec<Vec<usize>> {
    let n = lattices.len();
    let reach: Vec<f64> = lattices
        .iter()
        .map(|l| l.chords.iter().fold(0.0f64, |a, &b| a.max(b)))
        .collect();
    let bounds = |l: &Lattice| {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for k in 0..l.nodes.len() {
            for p in [l.nodes.get(k), l.te.get(k)] {
                for d in 0..3 {
                    lo[d] = lo[d].min(p[d]);
                    hi[d] = hi[d].max(p[d]);
                }
            }
        }
        (lo, hi)
    };
    let boxes: Vec<_> = lattices.iter().map(bounds).collect();
    let near = |p: usize, q: usize, gap: f64| {
        let ((lp, hp), (lq, hq)) = (boxes[p], boxes[q]);
        let box_gap2: f64 = (0..3)
            .map(|d| (lq[d] - hp[d]).max(lp[d] - hq[d]).max(0.0).powi(2))
            .sum();
        if box_gap2 >= gap * gap {
            return false;
        }
        let (p, q) = (&lattices[p], &lattices[q]);
        let pts = |l: &Lattice| {
            (0..l.nodes.len())
                .flat_map(|k| [l.nodes.get(k), l.te.get(k)])
                .collect::<Vec<_>>()
        };
        let (a, b) = (pts(p), pts(q));
        a.iter().any(|u| {
            b.iter()
                .any(|v| (0..3).map(|d| (u[d] - v[d]).powi(2)).sum::<f64>() < gap * gap)
        })
    };
    // Union–find over near pairs.
    let mut root: Vec<usize> = (0..n).collect();
    fn find(root: &mut [usize], i: usize) -> usize {
        let mut i = i;
        while root[i] != i {
            root[i] = root[root[i]];
            i = root[i];
        }
        i
    }
    for p in 0..n {
        for q in p + 1..n {
            if near(p, q, reach[p].max(reach[q])) {
                let (a, b) = (find(&mut root, p), find(&mut root, q));
                root[a] = b;
            }
        }
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for s in 0..n {
        let r = find(&mut root, s);
        match groups.iter_mut().find(|g| find(&mut root, g[0]) == r) {
            Some(g) => g.push(s),
            None => groups.push(vec![s]),
        }
    }
    let front = |g: &Vec<usize>| {
        g.iter()
            .map(|&s| lattices[s].nodes.x.iter().fold(f64::INFINITY, |a, &b| a.min(b)))
            .fold(f64::INFINITY, f64::min)
    };
    groups.sort_by(|a, b| front(a).total_cmp(&front(b)));
    groups
}

impl Formation {
    /// Builds a validated scene's formation.
    pub fn new(scene: &ValidScene) -> Self {
        let mut aircraft_ids: Vec<String> = Vec::new();
        let mut aircraft_main = Vec::new();
        let aircraft_of = scene
            .surfaces
            .iter()
            .enumerate()
            .map(|(i, s)| match aircraft_ids.iter().position(|a| a == s.aircraft_id()) {
                Some(a) => a,
                None => {
                    aircraft_ids.push(s.aircraft_id().to_owned());
                    aircraft_main.push(i);
                    aircraft_ids.len() - 1
                }
            })
            .collect();
        let leader = aircraft_ids.iter().position(|a| a == scene.leader_id()).unwrap_or(0);
        let mut f = Formation {
            bodies: scene.surfaces.iter().map(BodyStrips::new).collect(),
            specs: scene.surfaces.clone(),
            aircraft_of,
            aircraft_ids,
            aircraft_main,
            leader,
            wake: scene.wake,
            core: Core::new(scene.core_model, scene.core_radius),
            core_model: scene.core_model,
            rollup: scene.rollup,
            lift_targets: Vec::new(),
            designs: Arc::default(),
            far_pairs: Arc::default(),
            ground_z: scene.ground_z(),
            trim_rotation: scene.trim_rotation,
            near_field: scene.near_field,
            roll_trim: scene.trim == Trim::LiftAndRoll,
            self_cache: Arc::default(),
            frame: OnceLock::new(),
            earlier: Mutex::new(None),
        };
        let targets = target::of(scene.trim, &f.main_cl_targets(), f.leader);
        let fixed = |t: Target| match t {
            Target::Fixed(cl) => Some(cl),
            _ => None,
        };
        f.lift_targets = (targets.iter())
            .map(|&t| match t {
                Target::Leader => fixed(targets[f.leader]),
                t => fixed(t),
            })
            .collect();
        f
    }

    /// The same formation with its surfaces' root quarter chords moved to
    /// `positions` (the ground stays where it was). Self-influence blocks
    /// already computed are reused: a surface that has only moved costs no
    /// new self block, the same positions share the frame, and other
    /// positions keep this frame's blocks between the surfaces that stayed.
    pub fn with_positions(&self, positions: &[[f64; 3]]) -> Formation {
        let mut specs = self.specs.clone();
        specs.iter_mut().zip(positions).for_each(|(s, p)| s.position = *p);
        let same = self.specs.iter().zip(positions).all(|(s, p)| s.position == *p);
        let (frame, earlier) = match same {
            true => (self.frame.clone(), None),
            false => (OnceLock::new(), self.frame.get().cloned()),
        };
        let caches = (self.self_cache.clone(), self.far_pairs.clone(), frame, earlier);
        self.copy_with(specs, self.ground_z, caches)
    }

    /// The same formation at the same positions, sharing every cache with
    /// this one, the frame included.
    pub(crate) fn shared_copy(&self) -> Formation {
        let positions: Vec<[f64; 3]> = self.specs.iter().map(|s| s.position).collect();
        self.with_positions(&positions)
    }

    /// The same formation over the ground `z = zg`, with caches of its own
    /// (but the designs, which no ground changes).
    pub(crate) fn with_ground(&self, zg: f64) -> Formation {
        let caches = (Arc::default(), Arc::default(), OnceLock::new(), None);
        self.copy_with(self.specs.clone(), Some(zg), caches)
    }

    /// This formation with `specs` over `ground_z`, with the caches of self
    /// blocks, rolled-up pairs and the frame given, and the earlier frame
    /// to keep blocks of.
    fn copy_with(
        &self,
        specs: Vec<SurfaceSpec>,
        ground_z: Option<f64>,
        (self_cache, far_pairs, frame, earlier): Caches,
    ) -> Formation {
        Formation {
            specs,
            bodies: self.bodies.clone(),
            aircraft_of: self.aircraft_of.clone(),
            aircraft_ids: self.aircraft_ids.clone(),
            aircraft_main: self.aircraft_main.clone(),
            leader: self.leader,
            wake: self.wake,
            core: self.core,
            core_model: self.core_model,
            rollup: self.rollup,
            lift_targets: self.lift_targets.clone(),
            designs: self.designs.clone(),
            far_pairs,
            ground_z,
            trim_rotation: self.trim_rotation,
            near_field: self.near_field,
            roll_trim: self.roll_trim,
            self_cache,
            frame,
            earlier: Mutex::new(earlier),
        }
    }

    /// Number of aircraft.
    pub fn aircraft_count(&self) -> usize {
        self.aircraft_ids.len()
    }

    /// Each aircraft's own lift-coefficient target (its main surface's
    /// `cl_target`), in aircraft order.
    pub(crate) fn main_cl_targets(&self) -> Vec<Option<f64>> {
        self.aircraft_main.iter().map(|&s| self.specs[s].cl_target).collect()
    }

    /// Surfaces of aircraft `a`.
    pub fn surfaces_of(&self, a: usize) -> impl Iterator<Item = usize> + '_ {
        (0..self.specs.len()).filter(move |&s| self.aircraft_of[s] == a)
    }

    /// Reference area of surface `s`: its `reference_area`, or its
    /// planform area (scene length unit squared).
    pub fn area(&self, s: usize) -> f64 {
        self.specs[s].reference_area.unwrap_or(self.bodies[s].area)
    }

    /// Reference span of surface `s`: its `reference_span`, or the `y`
    /// extent of its nodes.
    pub fn span(&self, s: usize) -> f64 {
        self.specs[s].reference_span.unwrap_or(self.bodies[s].y_extent)
    }

    /// Trim pivot of aircraft `a`: its main surface's root quarter chord.
    pub fn pivot(&self, a: usize) -> [f64; 3] {
        self.specs[self.aircraft_main[a]].position
    }

    /// Pose of every surface's lattice for per-aircraft trim rotations
    /// `delta` (rad): with [`TrimRotation::Normals`] the lattices stay at
    /// zero rotation.
    pub(crate) fn poses(&self, delta: &[f64]) -> Vec<Pose> {
        self.specs
            .iter()
            .enumerate()
            .map(|(s, spec)| {
                let a = self.aircraft_of[s];
                Pose {
                    position: spec.position,
                    alpha: spec.alpha_deg.to_radians(),
                    pivot: self.pivot(a),
                    delta: match self.trim_rotation {
                        TrimRotation::Geometry => delta[a],
                        TrimRotation::Normals => 0.0,
                    },
                }
            })
            .collect()
    }

    /// The lattices and vortex system at trim rotations `delta`, checked
    /// against the ground; with [`TrimRotation::Normals`], the lattices at
    /// rest with their normals turned.
    pub(crate) fn geometry(&self, delta: &[f64]) -> Result<(Vec<Lattice>, VortexSystem), SolveError> {
        let poses = self.poses(delta);
        let lattices: Vec<Lattice> = self
            .bodies
            .iter()
            .zip(&poses)
            .map(|(b, p)| Lattice::new(b, p))
            .collect();
        let lattices = match self.trim_rotation {
            TrimRotation::Geometry => self.with_ailerons(lattices, delta),
            TrimRotation::Normals => self.turned(&lattices, delta),
        };
        if let Some(zg) = self.ground_z {
            for (s, l) in lattices.iter().enumerate() {
                let low = l.lowest_z();
                if low <= zg {
                    return Err(SolveError::BelowGround {
                        surface: self.specs[s].id.clone(),
                        depth: zg - low,
                    });
                }
                // Closer, the images' influence is that of the surface
                // itself and the system's condition is lost (a height of
                // 1e-12 chord once gave C_L = -1.8e10).
                if low - zg < 1e-3 * self.specs[s].root_chord {
                    return Err(SolveError::AtTheGround {
                        surface: self.specs[s].id.clone(),
                        gap: low - zg,
                    });
                }
            }
        }
        let alphas: Vec<f64> = poses.iter().map(|p| p.alpha + p.delta).collect();
        let self_blocks = (0..poses.len())
            .into_par_iter()
            .map(|s| self.self_block(s, &alphas, &lattices[s], true))
            .collect::<Result<Vec<_>, _>>()?;
        let system = self.system(&lattices, self_blocks);
        Ok((lattices, system))
    }

    /// Surface `s`'s rolled-up design with every surface at the total
    /// incidences `alphas` (rad): its own loading alone, scaled by its
    /// aircraft's lift target over its main surface's design `C_L`
    /// (signed: an aircraft trimmed to push down sheds its pair reversed).
    fn rolled_design(&self, s: usize, alphas: &[f64]) -> Result<Design, SolveError> {
        let design = |k: usize| {
            let (span, area) = (self.span(k), self.area(k));
            self.designs
                .get(k, &self.bodies[k], alphas[k], &self.rollup, span, area)
        };
        let main = self.aircraft_main[self.aircraft_of[s]];
        let factor = match self.lift_targets.get(self.aircraft_of[s]).copied().flatten() {
            Some(cl) => {
                // A surface that lifts too little (a fin) keeps its own.
                let m = design(main)?;
                if m.lift.abs() > 1e-9 { cl / m.lift } else { 1.0 }
            }
            None => 1.0,
        };
        Ok(design(s)?.scaled(factor))
    }

    /// Surface `s`'s self block at the total incidences `alphas` (rad),
    /// placed as `lattice`: from the cache (`cached`), or computed apart
    /// (the cache keeps one incidence per surface, the evaluation's). A
    /// surface's own lattice stays singular (see `Scene::core_radius`).
    pub(crate) fn self_block(
        &self,
        s: usize,
        alphas: &[f64],
        lattice: &Lattice,
        cached: bool,
    ) -> Result<Arc<SelfBlock>, SolveError> {
        let (body, alpha) = (&self.bodies[s], alphas[s]);
        let design = match self.wake {
            Wake::Rollup => Some(self.rolled_design(s, alphas)?),
            _ => None,
        };
        let ground = self.ground_z.map(|zg| zg - lattice.root[2]);
        let rolled = design.as_ref().map(|d| (d, ground));
        let model = (self.wake, Core::Singular, self.near_field);
        Ok(if cached {
            self.self_cache.get(s, body, alpha, model, rolled)
        } else {
            Arc::new(SelfBlock::of(body, alpha, model, rolled))
        })
    }

    /// The vortex system of `lattices` with their self blocks: each
    /// surface's sheet, and, where its wake rolls up, its pair beyond the
    /// merge points.
    pub(crate) fn system(&self, lattices: &[Lattice], self_blocks: Vec<Arc<SelfBlock>>) -> VortexSystem {
        let mut sheets = Vec::with_capacity(lattices.len());
        let mut far = Vec::with_capacity(lattices.len());
        for (s, (l, b)) in lattices.iter().zip(&self_blocks).enumerate() {
            let merge = b.rolled.as_ref().map(|r| Merge {
                split: r.merge.split,
                points: r.merge.points.map(|p| std::array::from_fn(|d| p[d] + l.root[d])),
            });
            sheets.push(l.sheet(self.wake, merge.as_ref()));
            far.push(b.rolled.as_ref().zip(merge).map(|(r, m)| {
                let ([p, q], ground) = (m.points, self.ground_z.unwrap_or(f64::NAN));
                let key = [p[0], p[1], p[2], q[0], q[1], q[2], r.design.strength, ground].map(f64::to_bits);
                let core = Core::new(self.core_model, r.design.core_radius);
                (self.far_pairs).get(s, key, || r.design.far_pair(m.points, self.ground_z, core))
            }));
        }
        VortexSystem::new(sheets, far, self_blocks, self.ground_z, self.core)
    }

    /// Where surface `s`'s rolled-up vortices are at `x` (formation frame,
    /// the aircraft at rest), with a `rollup` wake: before the merge points
    /// the centroids of its two sides' legs, on their straight way there
    /// from the trailing edge; beyond them the pair's lines. `None` for
    /// another wake.
    pub fn rolled_vortices(&self, s: usize, x: f64) -> Result<Option<[[f64; 3]; 2]>, SolveError> {
        let (lattices, system) = self.geometry(&vec![0.0; self.aircraft_count()])?;
        let (Some(r), Some(far)) = (&system.self_blocks[s].rolled, &system.far[s]) else {
            return Ok(None);
        };
        let root = lattices[s].root;
        let placed = |p: [f64; 3]| -> [f64; 3] { std::array::from_fn(|d| p[d] + root[d]) };
        let (start, merge) = (r.design.centroids.map(placed), r.merge.points.map(placed));
        Ok(Some(std::array::from_fn(|i| {
            if x >= merge[i][0] {
                far.at(x)[i]
            } else {
                let t = ((x - start[i][0]) / (merge[i][0] - start[i][0])).max(0.0);
                std::array::from_fn(|d| start[i][d] + t * (merge[i][d] - start[i][d]))
            }
        })))
    }

    /// `lattices` with their ailerons turned by their trim deflection, then
    /// each surface's normals by its aircraft's trim rotation (the pitch
    /// last, as a geometric pitch turns the deflected wing).
    fn turned(&self, lattices: &[Lattice], delta: &[f64]) -> Vec<Lattice> {
        (lattices.iter().enumerate())
            .map(|(s, l)| {
                let pitch = delta[self.aircraft_of[s]];
                match self.deflection(s, delta) {
                    Some(eta) => l.with_aileron(eta).with_normals_turned(pitch),
                    None => l.with_normals_turned(pitch),
                }
            })
            .collect()
    }

    /// The aileron deflection the trim variables `delta` give surface `s`:
    /// its aircraft's, if it is that aircraft's main surface and the
    /// deflection is not nil.
    fn deflection(&self, s: usize, delta: &[f64]) -> Option<f64> {
        let a = self.aircraft_of[s];
        let eta = self.aileron(delta, a);
        (s == self.aircraft_main[a] && eta != 0.0).then_some(eta)
    }

    /// `∂n/∂η` of each strip of aircraft `a`'s main surface, placed as
    /// `lattice` at the trim variables `delta`: the aileron turns about the
    /// bound vortex, pitched with the normals when the trim turns only them.
    pub(crate) fn aileron_rates(&self, lattice: &Lattice, delta: &[f64], a: usize) -> Vec<[f64; 3]> {
        let pitch = match self.trim_rotation {
            TrimRotation::Normals => delta[a],
            TrimRotation::Geometry => 0.0,
        };
        lattice.aileron_normal_rates(pitch)
    }

    /// Trim variables of an evaluation: each aircraft's trim rotation, then,
    /// when the trim holds the wings level, each aircraft's aileron
    /// deflection (radians, starboard trailing edge down).
    pub fn trim_variables(&self) -> usize {
        self.aircraft_count() * if self.roll_trim { 2 } else { 1 }
    }

    /// The aileron deflection of aircraft `a` in the trim variables
    /// `delta`, radians (0 when the trim does not hold it level).
    pub fn aileron(&self, delta: &[f64], a: usize) -> f64 {
        delta.get(self.aircraft_count() + a).copied().unwrap_or(0.0)
    }

    /// The strips `(surface, strip)` whose normals an aileron deflection
    /// of aircraft `a` turns: its main surface's aileron strips.
    pub(crate) fn aileron_strips(&self, a: usize) -> Vec<(usize, usize)> {
        let s = self.aircraft_main[a];
        (self.bodies[s].aileron.iter().enumerate())
            .filter(|(_, side)| **side != 0.0)
            .map(|(i, _)| (s, i))
            .collect()
    }

    /// `lattices` with each aircraft's main surface's ailerons deflected as
    /// the trim variables `delta` say.
    fn with_ailerons(&self, mut lattices: Vec<Lattice>, delta: &[f64]) -> Vec<Lattice> {
        for (s, lattice) in lattices.iter_mut().enumerate() {
            if let Some(eta) = self.deflection(s, delta) {
                *lattice = lattice.with_aileron(eta);
            }
        }
        lattices
    }

    /// The fixed-geometry influence of this placement, built once.
    pub(crate) fn frame(&self) -> Result<Arc<Frame>, SolveError> {
        if let Some(f) = self.frame.get() {
            return Ok(f.clone());
        }
        let (lattices, system) = self.geometry(&vec![0.0; self.aircraft_count()])?;
        let blocks = self.solver_blocks(&lattices, &system);
        let earlier = self.earlier.lock().map_or(None, |mut e| e.take());
        let frame = Arc::new(Frame::new(lattices, system, blocks, earlier.as_deref()));
        Ok(self.frame.get_or_init(|| frame).clone())
    }

    /// The unknowns of each group of surfaces near each other, upstream
    /// group first: the block solver's diagonal blocks.
    fn solver_blocks(&self, lattices: &[Lattice], system: &VortexSystem) -> Vec<Vec<usize>> {
        proximity_groups(lattices)
            .into_iter()
            .map(|g| {
                g.into_iter()
                    .flat_map(|s| system.offsets[s]..system.offsets[s + 1])
                    .collect()
            })
            .collect()
    }

    /// Moment reference of each surface: its aircraft's pivot.
    fn moment_points(&self) -> Vec<[f64; 3]> {
        (0..self.specs.len()).map(|s| self.pivot(self.aircraft_of[s])).collect()
    }

    /// Loads for given circulations (not solved for) at trim rotations
    /// `delta`: what Munk's stagger theorem speaks of.
    pub fn loads_with(&self, delta: &[f64], gamma: &[f64]) -> Result<Vec<SurfaceLoads>, SolveError> {
        let (lattices, system) = self.geometry(delta)?;
        Ok(loads(&system, &lattices, gamma, &self.moment_points()))
    }

    /// The influence matrix as placed, at no trim rotation (row-major,
    /// ground images and far wakes included), and where each surface's
    /// unknowns start in it (one more entry: their count): what a study of
    /// its blocks between surfaces reads (`examples/block_ranks.rs`).
    pub(crate) fn influence_at_rest(&self) -> Result<(Vec<f64>, Vec<usize>), SolveError> {
        let (lattices, system) = self.geometry(&vec![0.0; self.aircraft_count()])?;
        Ok((system.influence_matrix(&lattices), system.offsets.clone()))
    }

    /// Solves the boundary conditions and the loads at trim rotations
    /// `delta` (radians, nose up, one per aircraft).
    pub fn evaluate(&self, delta: &[f64]) -> Result<Evaluation, SolveError> {
        self.evaluate_from(delta, None)
    }

    /// As [`Formation::evaluate`], the iterative solver starting from the
    /// circulations `guess` of a nearby evaluation. With
    /// [`TrimRotation::Normals`] the kernels run once per placement (its
    /// frame of velocity matrices, shared by the formations of
    /// [`Formation::with_positions`] at the same positions), and an
    /// evaluation is linear algebra on their values.
    pub fn evaluate_from(&self, delta: &[f64], guess: Option<&[f64]>) -> Result<Evaluation, SolveError> {
        let (lattices, system, a, blocks, frame) = match self.trim_rotation {
            TrimRotation::Geometry => {
                let (lattices, system) = self.geometry(delta)?;
                let mut a = system.influence_matrix(&lattices);
                let turned: Vec<(usize, usize)> = (0..self.aircraft_count())
                    .filter(|&k| self.aileron(delta, k) != 0.0)
                    .flat_map(|k| self.aileron_strips(k))
                    .collect();
                system.renormal_own_rows(&mut a, &lattices, &turned);
                let blocks = self.solver_blocks(&lattices, &system);
                (lattices, Arc::new(system), a, blocks, None)
            }
            TrimRotation::Normals => {
                let frame = self.frame()?;
                let lattices = self.turned(&frame.lattices, delta);
                let a = frame.influence(&lattices);
                (lattices, frame.system.clone(), a, frame.blocks.clone(), Some(frame))
            }
        };
        let mut solver = BlockSolver::new(a, blocks);
        let rhs: Vec<f64> = lattices.iter().flat_map(|l| l.normals.iter().map(|n| -n[0])).collect();
        let gamma = solver.solve_from(&rhs, guess)?;
        let loads = match &frame {
            None => loads(&system, &lattices, &gamma, &self.moment_points()),
            Some(fr) => loads_at(
                &system.offsets,
                &lattices,
                &gamma,
                &fr.station_velocities(&gamma),
                &self.moment_points(),
            ),
        };
        Ok(Evaluation {
            lattices,
            system,
            solver,
            gamma,
            loads,
            frame,
        })
    }

    /// Lift coefficient of each aircraft in an evaluation (on the main
    /// surface's reference area).
    pub fn aircraft_cl(&self, e: &Evaluation) -> Vec<f64> {
        (0..self.aircraft_count())
            .map(|a| {
                let lift: f64 = self.surfaces_of(a).map(|s| e.loads[s].force[2]).sum();
                2.0 * lift / self.area(self.aircraft_main[a])
            })
            .collect()
    }

    /// Rolling-moment coefficient of each aircraft about its pivot, on its
    /// main surface's area and span, positive starboard wing down.
    pub fn aircraft_roll(&self, e: &Evaluation) -> Vec<f64> {
        (0..self.aircraft_count())
            .map(|a| {
                let m: f64 = self.surfaces_of(a).map(|s| e.loads[s].moment[0]).sum();
                self.roll_coefficient(self.aircraft_main[a], m)
            })
            .collect()
    }

    /// The rolling-moment coefficient of the moment `moment_x` about `x`
    /// (`M/(ρV∞²)`), on surface `s`'s area and span: positive starboard
    /// wing down, so the sign is the opposite of `M_x`'s.
    pub fn roll_coefficient(&self, s: usize, moment_x: f64) -> f64 {
        -2.0 * moment_x / (self.area(s) * self.span(s))
    }

    /// Induced drag `D/(ρV∞²)` of each aircraft.
    pub fn aircraft_drag(&self, e: &Evaluation) -> Vec<f64> {
        (0..self.aircraft_count())
            .map(|a| self.surfaces_of(a).map(|s| e.loads[s].force[0]).sum())
            .collect()
    }
}
