//! A surface's horseshoe lattice placed in the formation frame (`x`
//! downstream along the free stream, `y` starboard, `z` up).

use serde::{Deserialize, Serialize};

use super::planform::BodyStrips;
use crate::util::{cross, dot};
use crate::vortex::rollup::Merge;
use crate::vortex::sheet::{Legs, Points, Sheet};

/// Where the trailing legs of the horseshoes run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Wake {
    /// Straight along each surface's own (root) chord line to infinity: the
    /// paper's and AVL's convention. Behind a surface at incidence α the
    /// legs descend at α, so that a trailer's optimum lies near
    /// Δz = −(Δx + 1)·tan α₁. Over a ground plane they reach the ground
    /// `h/tan α` downstream and go on *through* it, while their images rise
    /// through it from below: the image system stays mirror-antisymmetric,
    /// so the ground is still a stream surface, but past the crossing the
    /// real vortices are below the ground, which is unphysical. A solution
    /// warns when that happens upstream of another surface.
    Chord,
    /// Along the chord to the trailing edge, then along the free stream to
    /// infinity: the physical wake of a planar lifting line.
    #[default]
    Freestream,
    /// Along the chord to the trailing edge, then converging over the
    /// roll-up distance onto two concentrated vortices that sink (and
    /// spread over a ground) under their own induction: see
    /// [`crate::vortex::RollupSettings`] and the scene's `rollup` settings.
    Rollup,
}

/// The placement of a surface: its incidence about its own root quarter
/// chord, then the trim rotation of its aircraft about the aircraft's pivot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Pose {
    /// Root quarter-chord point in the formation frame.
    pub position: [f64; 3],
    /// Incidence, radians, positive nose up.
    pub alpha: f64,
    /// Point the trim rotation turns about (the aircraft's first surface's
    /// root quarter chord).
    pub pivot: [f64; 3],
    /// Trim rotation, radians, positive nose up.
    pub delta: f64,
}

/// Rotation about `+y` by `θ` (nose up for a surface whose `x` points aft).
fn pitch(v: [f64; 3], theta: f64) -> [f64; 3] {
    let (s, c) = theta.sin_cos();
    [v[0] * c + v[2] * s, v[1], -v[0] * s + v[2] * c]
}

impl Pose {
    /// The formation-frame position of a body-frame point.
    pub fn point(&self, body: [f64; 3]) -> [f64; 3] {
        let r = pitch(body, self.alpha);
        let p = [
            self.position[0] + r[0] - self.pivot[0],
            self.position[1] + r[1] - self.pivot[1],
            self.position[2] + r[2] - self.pivot[2],
        ];
        let q = pitch(p, self.delta);
        [self.pivot[0] + q[0], self.pivot[1] + q[1], self.pivot[2] + q[2]]
    }
    /// The formation-frame direction of a body-frame vector.
    pub fn vector(&self, body: [f64; 3]) -> [f64; 3] {
        pitch(body, self.alpha + self.delta)
    }
}

/// A surface's lattice in the formation frame.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Lattice {
    /// Quarter-chord nodes, `N + 1`.
    pub nodes: Points,
    /// Trailing-edge points behind the nodes, `N + 1`.
    pub te: Points,
    /// Force points (quarter chord at each station), `N`.
    pub stations: Points,
    /// Control points (three-quarter chord at each station), `N`.
    pub control: Points,
    /// Unit normals at the control points, incidence and camber included.
    pub normals: Vec<[f64; 3]>,
    /// Bound-vortex vectors, node `i` to node `i + 1`.
    pub bound: Vec<[f64; 3]>,
    /// Chord at each station.
    pub chords: Vec<f64>,
    /// The root chord's direction, leading edge to trailing edge (unit).
    pub chord_dir: [f64; 3],
    /// The root quarter-chord point.
    pub root: [f64; 3],
    /// Each strip's aileron side (see [`BodyStrips::aileron`]).
    pub aileron: Vec<f64>,
}

fn normalize(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

/// Rodrigues rotation of `v` by `theta` about the unit axis `k`.
fn rotate(v: [f64; 3], k: [f64; 3], theta: f64) -> [f64; 3] {
    let (s, c) = theta.sin_cos();
    let kxv = cross(k, v);
    let kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    std::array::from_fn(|i| v[i] * c + kxv[i] * s + k[i] * kv * (1.0 - c))
}

/// Below this angle (rad) between two neighbouring bound vortices a
/// quarter-chord line counts as straight.
const STRAIGHT: f64 = 1e-6;

impl Lattice {
    /// Whether the quarter-chord line bends anywhere (dihedral, a V, sweep,
    /// winglets, `sections`): where the near field's kink artefact can
    /// arise (`solve::kink`).
    pub(crate) fn is_kinked(&self) -> bool {
        self.bound.windows(2).any(|w| {
            let (a, b) = (w[0], w[1]);
            let sin = dot(&cross(a, b), &cross(a, b)).sqrt();
            sin.atan2(dot(&a, &b)) > STRAIGHT
        })
    }

    /// Places the body-frame strips at a pose.
    pub fn new(body: &BodyStrips, pose: &Pose) -> Self {
        let x_body = [1.0, 0.0, 0.0];
        let mut nodes = Points::with_capacity(body.nodes.len());
        let mut te = Points::with_capacity(body.nodes.len());
        for (n, c) in body.nodes.iter().zip(&body.node_chords) {
            nodes.push(pose.point(*n));
            te.push(pose.point([n[0] + 0.75 * c, n[1], n[2]]));
        }
        let mut stations = Points::with_capacity(body.len());
        let mut control = Points::with_capacity(body.len());
        let mut normals = Vec::with_capacity(body.len());
        let mut bound = Vec::with_capacity(body.len());
        for i in 0..body.len() {
            let s = body.stations[i];
            stations.push(pose.point(s));
            control.push(pose.point([s[0] + 0.5 * body.chords[i], s[1], s[2]]));
            let (a, b) = (body.nodes[i], body.nodes[i + 1]);
            let l = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let n0 = normalize(cross(x_body, l));
            let n = rotate(n0, normalize(l), body.incidence[i]);
            normals.push(pose.vector(n));
            bound.push(pose.vector(l));
        }
        Lattice {
            nodes,
            te,
            stations,
            control,
            normals,
            bound,
            chords: body.chords.clone(),
            chord_dir: pose.vector(x_body),
            root: pose.point([0.0; 3]),
            aileron: body.aileron.clone(),
        }
    }

    /// The same lattice with its normals pitched nose-up by `delta`
    /// radians and nothing else moved: a trim rotation that turns only the
    /// boundary condition (see `TrimRotation::Normals` in the scene).
    pub fn with_normals_turned(&self, delta: f64) -> Lattice {
        Lattice {
            normals: self.normals.iter().map(|&n| pitch(n, delta)).collect(),
            ..self.clone()
        }
    }

    /// The same lattice with its ailerons deflected by `eta` radians
    /// (starboard trailing edge down for `eta > 0`): each aileron strip's
    /// normal turned about its bound vortex, nothing else moved.
    pub fn with_aileron(&self, eta: f64) -> Lattice {
        let normals = (self.normals.iter().zip(&self.bound).zip(&self.aileron))
            .map(|((&n, &b), &side)| {
                if side == 0.0 {
                    n
                } else {
                    rotate(n, normalize(b), side * eta)
                }
            })
            .collect();
        Lattice {
            normals,
            ..self.clone()
        }
    }

    /// `∂n/∂η` of each strip's normal for an aileron deflection `η`, when
    /// the normals were pitched by `pitch` after the deflection (the bound
    /// vortices not: a trim that turns only the normals).
    pub fn aileron_normal_rates(&self, pitch_after: f64) -> Vec<[f64; 3]> {
        (self.normals.iter().zip(&self.bound).zip(&self.aileron))
            .map(|((&n, &b), &side)| cross(normalize(pitch(b, pitch_after)), n).map(|c| c * side))
            .collect()
    }

    /// Number of strips.
    pub fn len(&self) -> usize {
        self.normals.len()
    }

    /// The horseshoe sheet of this lattice for a wake convention. A
    /// `rollup` wake's legs converge on `merge` (the first side's nodes,
    /// `0..=split`, on its first point); without it they are the
    /// `freestream` wake's, the sheet before it rolls up.
    pub fn sheet(&self, wake: Wake, merge: Option<&Merge>) -> Sheet {
        let kinked = || Legs::Kinked {
            te: self.te.clone(),
            dir: [1.0, 0.0, 0.0],
        };
        let legs = match (wake, merge) {
            (Wake::Chord, _) => Legs::Straight { dir: self.chord_dir },
            (Wake::Freestream, _) | (Wake::Rollup, None) => kinked(),
            (Wake::Rollup, Some(m)) => {
                let mut points = Points::with_capacity(self.nodes.len());
                (0..self.nodes.len()).for_each(|k| points.push(m.points[usize::from(k > m.split)]));
                Legs::Rolled {
                    te: self.te.clone(),
                    merge: points,
                }
            }
        };
        Sheet::new(self.nodes.clone(), legs, 1.0)
    }

    /// Lowest `z` of any node, trailing-edge point or control point.
    pub fn lowest_z(&self) -> f64 {
        self.nodes
            .z
            .iter()
            .chain(&self.te.z)
            .chain(&self.control.z)
            .fold(f64::INFINITY, |a, b| a.min(*b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::spec::SurfaceSpec;

    #[test]
    fn pitch_is_nose_up_about_the_root_quarter_chord() {
        let body = BodyStrips::new(&SurfaceSpec::rectangular("w", 2.0, 1.0, 2));
        let pose = Pose {
            position: [1.0, 0.0, 2.0],
            alpha: 10f64.to_radians(),
            pivot: [1.0, 0.0, 2.0],
            delta: 0.0,
        };
        let l = Lattice::new(&body, &pose);
        // The quarter-chord line stays; the trailing edge goes down.
        assert!((l.nodes.z[0] - 2.0).abs() < 1e-15);
        assert!(l.te.z[0] < 2.0 && l.control.z[0] < 2.0);
        assert!((l.chord_dir[2] + 10f64.to_radians().sin()).abs() < 1e-15);
        // The normal leans forward by −α… i.e. tilts towards +x: V∞·n = sin α.
        assert!((l.normals[0][0] - 10f64.to_radians().sin()).abs() < 1e-15);
    }
}
