//! Spanwise discretisation of a surface in its body frame: the nodes of the
//! horseshoes on the quarter-chord line, the strips' stations (where the
//! control point and the force point lie), chords and twists.

use std::f64::consts::{FRAC_PI_2, PI};

use super::spec::{Planform, Spacing, SurfaceSpec};

/// The strips of one surface in its body frame (origin at the root quarter
/// chord, `x` aft along the root chord, `y` to starboard, `z` up).
#[derive(Clone, Debug, PartialEq)]
pub struct BodyStrips {
    /// Quarter-chord nodes, `N + 1`, from the port tip to the starboard tip
    /// (root to tip for an unsymmetric surface).
    pub nodes: Vec<[f64; 3]>,
    /// Chord at each node.
    pub node_chords: Vec<f64>,
    /// Quarter-chord point of each strip's station, `N`: the force point.
    pub stations: Vec<[f64; 3]>,
    /// Chord at each station.
    pub chords: Vec<f64>,
    /// Local incidence of each station relative to the root chord (twist
    /// minus zero-lift angle, plus a fixed aileron's deflection), radians,
    /// positive nose up.
    pub incidence: Vec<f64>,
    /// Aileron of each strip: +1 on the starboard aileron, −1 on the port
    /// one (a deflection turns them by ± its angle), 0 elsewhere.
    pub aileron: Vec<f64>,
    /// Exact planform area (both sides), measured along the surface.
    pub area: f64,
    /// Extent of the nodes along `y`.
    pub y_extent: f64,
}

/// A point of the quarter-chord line with its chord and twist.
#[derive(Clone, Copy)]
struct Station {
    point: [f64; 3],
    chord: f64,
    twist: f64,
}

/// How the fractions along a piece are mapped.
#[derive(Clone, Copy)]
enum Map {
    Uniform,
    /// Dense at both ends.
    Cosine,
    /// Dense at the outer end only (one half of a full-span cosine).
    Sine,
}

/// A node distribution and where, within a strip, its station lies.
#[derive(Clone, Copy)]
struct Rule {
    map: Map,
    /// Station at the middle of the strip in the mapped coordinate (true)
    /// or in the angle of the map (false: AVL's rule).
    midspan: bool,
}

impl Rule {
    fn new(spacing: Spacing, half_of_full_span: bool) -> Self {
        let curved = if half_of_full_span { Map::Sine } else { Map::Cosine };
        match spacing {
            Spacing::Uniform => Rule {
                map: Map::Uniform,
                midspan: true,
            },
            Spacing::Cosine => Rule {
                map: curved,
                midspan: false,
            },
            Spacing::CosineMidspan => Rule {
                map: curved,
                midspan: true,
            },
        }
    }

    fn map(self, u: f64) -> f64 {
        match self.map {
            Map::Uniform => u,
            Map::Cosine => 0.5 * (1.0 - (PI * u).cos()),
            Map::Sine => (FRAC_PI_2 * u).sin(),
        }
    }

    /// Fraction of node `k` of `n`.
    fn node(self, k: usize, n: usize) -> f64 {
        self.map(k as f64 / n as f64)
    }

    /// Fraction of the station of strip `k` of `n`.
    fn station(self, k: usize, n: usize) -> f64 {
        if self.midspan {
            0.5 * (self.node(k, n) + self.node(k + 1, n))
        } else {
            self.map((k as f64 + 0.5) / n as f64)
        }
    }
}

/// One straight piece of the quarter-chord line, parametrised by `t ∈ [0, 1]`.
struct Piece<'a> {
    at: Box<dyn Fn(f64) -> Station + 'a>,
    panels: usize,
    rule: Rule,
}

fn direction(sweep_deg: f64, dihedral_deg: f64) -> [f64; 3] {
    let (s, d) = (sweep_deg.to_radians(), dihedral_deg.to_radians());
    [s.tan(), d.cos(), d.sin()]
}

fn add(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [a[0] + t * b[0], a[1] + t * b[1], a[2] + t * b[2]]
}

/// The chord of the main section at the fraction `e ∈ [0, 1]` of its half span.
fn main_chord(spec: &SurfaceSpec, e: f64) -> f64 {
    match spec.planform {
        Planform::Trapezoidal => spec.root_chord * (1.0 - (1.0 - spec.taper) * e),
        Planform::Elliptic => spec.root_chord * (1.0 - e * e).max(0.0).sqrt(),
    }
}

impl BodyStrips {
    /// Discretises a validated surface.
    pub fn new(spec: &SurfaceSpec) -> Self {
        let half = 0.5 * spec.span;
        let tw = spec.twist_deg.to_radians();
        let mut area = match spec.planform {
            Planform::Trapezoidal => half * spec.root_chord * (1.0 + spec.taper) / 2.0,
            Planform::Elliptic => 0.25 * PI * spec.root_chord * half,
        };
        let full_span = spec.symmetric && !spec.root_is_kink();
        let mut pieces: Vec<Piece> = Vec::new();
        if full_span {
            // One straight line from the port tip to the starboard tip.
            pieces.push(Piece {
                at: Box::new(move |t| {
                    let eta = 2.0 * t - 1.0;
                    Station {
                        point: [0.0, eta * half, 0.0],
                        chord: main_chord(spec, eta.abs()),
                        twist: tw * eta.abs(),
                    }
                }),
                panels: spec.panels,
                rule: Rule::new(spec.spacing, false),
            });
        } else {
            let dir = direction(spec.sweep_deg, spec.dihedral_deg);
            let per_side = if spec.symmetric { spec.panels / 2 } else { spec.panels };
            pieces.push(Piece {
                at: Box::new(move |t| Station {
                    point: add([0.0; 3], dir, t * half),
                    chord: main_chord(spec, t),
                    twist: tw * t,
                }),
                panels: per_side,
                rule: Rule::new(spec.spacing, true),
            });
            let mut start = add([0.0; 3], dir, half);
            let mut chord = main_chord(spec, 1.0);
            let mut twist = tw;
            for s in &spec.sections {
                let d = direction(s.sweep_deg, s.dihedral_deg);
                let (p0, c0, c1, t0, t1, len) =
                    (start, chord, chord * s.taper, twist, s.twist_deg.to_radians(), s.length);
                area += len * (c0 + c1) / 2.0;
                pieces.push(Piece {
                    at: Box::new(move |t| Station {
                        point: add(p0, d, t * len),
                        chord: c0 + t * (c1 - c0),
                        twist: t0 + t * (t1 - t0),
                    }),
                    panels: s.panels,
                    rule: Rule::new(s.spacing, false),
                });
                start = add(p0, d, len);
                chord = c1;
                twist = t1;
            }
        }
        if spec.symmetric {
            area *= 2.0;
        }

        // Nodes and stations of the pieces, in order along the span.
        let mut nodes: Vec<Station> = Vec::new();
        let mut stations: Vec<Station> = Vec::new();
        for p in &pieces {
            let first = if nodes.is_empty() { 0 } else { 1 };
            for k in first..=p.panels {
                nodes.push((p.at)(p.rule.node(k, p.panels)));
            }
            for k in 0..p.panels {
                stations.push((p.at)(p.rule.station(k, p.panels)));
            }
        }
        if !full_span && spec.symmetric {
            // Port side: the mirror image of the starboard side, tip first.
            let mirror = |s: &Station| Station {
                point: [s.point[0], -s.point[1], s.point[2]],
                ..*s
            };
            let port_nodes: Vec<Station> = nodes.iter().skip(1).rev().map(mirror).collect();
            let port_stations: Vec<Station> = stations.iter().rev().map(mirror).collect();
            nodes = port_nodes.into_iter().chain(nodes).collect();
            stations = port_stations.into_iter().chain(stations).collect();
        }
        let alpha0 = spec.zero_lift_alpha_deg.to_radians();
        let ys = nodes.iter().map(|s| s.point[1]);
        let y_extent = ys.clone().fold(f64::MIN, f64::max) - ys.fold(f64::MAX, f64::min);
        let inner = (1.0 - spec.aileron_span) * 0.5 * y_extent;
        let aileron: Vec<f64> = stations
            .iter()
            .map(
                |s| match spec.symmetric && spec.aileron_span > 0.0 && s.point[1].abs() >= inner {
                    true => s.point[1].signum(),
                    false => 0.0,
                },
            )
            .collect();
        let deflection = spec.aileron_deg.to_radians();
        BodyStrips {
            node_chords: nodes.iter().map(|s| s.chord).collect(),
            nodes: nodes.iter().map(|s| s.point).collect(),
            chords: stations.iter().map(|s| s.chord).collect(),
            incidence: (stations.iter().zip(&aileron))
                .map(|(s, side)| s.twist - alpha0 + side * deflection)
                .collect(),
            aileron,
            stations: stations.iter().map(|s| s.point).collect(),
            area,
            y_extent,
        }
    }

    /// Number of strips.
    pub fn len(&self) -> usize {
        self.stations.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_span_cosine_is_glauert_with_avl_control_points() {
        let mut s = SurfaceSpec::rectangular("w", 10.0, 1.0, 8);
        s.spacing = Spacing::Cosine;
        let b = BodyStrips::new(&s);
        for (k, n) in b.nodes.iter().enumerate() {
            assert!((n[1] + 5.0 * (PI * k as f64 / 8.0).cos()).abs() < 1e-12);
        }
        for (k, st) in b.stations.iter().enumerate() {
            assert!((st[1] + 5.0 * (PI * (k as f64 + 0.5) / 8.0).cos()).abs() < 1e-12);
        }
        assert!((b.area - 10.0).abs() < 1e-12);
    }

    /// A swept wing is built per half; its nodes match the full-span rule.
    #[test]
    fn kinked_root_halves_match_full_span_rule() {
        let mut s = SurfaceSpec::rectangular("w", 10.0, 1.0, 8);
        s.spacing = Spacing::Cosine;
        let flat = BodyStrips::new(&s);
        s.dihedral_deg = 1e-9;
        let kinked = BodyStrips::new(&s);
        for (a, b) in flat.nodes.iter().zip(&kinked.nodes) {
            assert!((a[1] - b[1]).abs() < 1e-9);
        }
        for (a, b) in flat.stations.iter().zip(&kinked.stations) {
            assert!((a[1] - b[1]).abs() < 1e-9);
        }
    }

    #[test]
    fn winglet_adds_area_and_height() {
        let mut s = SurfaceSpec::rectangular("w", 10.0, 1.0, 20);
        s.taper = 0.5;
        s.sections.push(crate::geometry::spec::SectionSpec {
            length: 1.0,
            taper: 0.5,
            sweep_deg: 30.0,
            dihedral_deg: 90.0,
            twist_deg: -2.0,
            panels: 4,
            spacing: Spacing::Uniform,
        });
        let b = BodyStrips::new(&s);
        assert_eq!(b.len(), 28);
        assert!((b.area - (7.5 + 2.0 * 0.375)).abs() < 1e-12);
        let tip = b.nodes.last().unwrap();
        assert!((tip[2] - 1.0).abs() < 1e-12 && (tip[1] - 5.0).abs() < 1e-12);
        assert!((tip[0] - 30f64.to_radians().tan()).abs() < 1e-12);
    }
}
