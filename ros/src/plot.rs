//! SVG plots of a sweep, for a report: lines for one axis, filled contours
//! with labelled iso-lines for two (marching squares by the `contour`
//! crate, the bands in viridis, perceptually uniform), axes in the
//! paper's notation with units (lengths over the leader's root chord `c`,
//! the scenes' unit), the grid's minimum and the formation's current
//! point marked.

use plotters::prelude::*;

use formation_drag::sweep::Table;

/// Distinct colours for the lines (Okabe–Ito, safe for colour-blind
/// readers).
const COLOURS: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(0, 0, 0),
];

/// A point to mark on a plot, in the axes' values, with its label.
#[derive(Clone, Debug, PartialEq)]
pub struct Mark {
    /// Its label, in the legend (lines) or beside its cross (contours), e.g.
    /// `now`.
    pub label: String,
    /// Where it is, `(x, y)` in the axes' values (for a line plot, y the
    /// ratio).
    pub at: (f64, f64),
}

/// A region to outline on a contour plot, in the axes' values, with its
/// label: a flight test's region of savings, a sweet spot.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// Its label, e.g. `90 %`, written at the outline's top left.
    pub label: String,
    /// Its outline.
    pub shape: Shape,
}

/// The outline of a [`Region`].
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A rectangle between two corners.
    Rectangle([(f64, f64); 2]),
    /// An ellipse: its centre, semi-axes and the first one's direction
    /// (a unit vector in the axes' values).
    Ellipse {
        /// The centre, `(x, y)` in the axes' values.
        centre: (f64, f64),
        /// The semi-axes, along `first` and across it, in the axes' units.
        semi: [f64; 2],
        /// The first semi-axis's direction, a unit vector.
        first: (f64, f64),
    },
}

impl Shape {
    /// The outline as a closed polyline (72 sides for an ellipse).
    fn outline(&self) -> Vec<(f64, f64)> {
        match *self {
            Shape::Rectangle([a, b]) => vec![a, (b.0, a.1), b, (a.0, b.1), a],
            Shape::Ellipse { centre, semi, first } => (0..=72)
                .map(|k| {
                    let (s, c) = (k as f64 * std::f64::consts::TAU / 72.0).sin_cos();
                    let (u, v) = (semi[0] * c, semi[1] * s);
                    (
                        centre.0 + u * first.0 - v * first.1,
                        centre.1 + u * first.1 + v * first.0,
                    )
                })
                .collect(),
        }
    }

    /// Where its label goes: the top left of its outline.
    fn label_at(&self) -> (f64, f64) {
        let o = self.outline();
        let left = o.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let top = o.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
        (left, top)
    }
}

/// The axis label of a sweep column, in the paper's notation, lengths
/// over `unit` when it is `c` (the leader's root chord, the paper's cases)
/// and in it otherwise (`m`): `dy` is `|Δy|/c`, `dy_left1+right1` is
/// `|Δy|/c of left1, right1` (each moved by the value, on its own side),
/// `h` is `h₁/c`, `alpha` is `α₁ (deg)`; a ratio column is the aircraft's
/// `C_D/C_D,s`.
pub fn axis_label(column: &str, unit: &str) -> String {
    let (param, movers) = column.split_once('_').unwrap_or((column, ""));
    let length = |symbol: &str| {
        if unit == "c" {
            format!("{symbol}/c")
        } else {
            format!("{symbol} ({unit})")
        }
    };
    let base = match param {
        "dx" => length("Δx"),
        "dy" => length("|Δy|"),
        "dz" => length("Δz"),
        "h" => length("h₁"),
        "alpha" => "α₁ (deg)".into(),
        _ => String::new(),
    };
    if base.is_empty() {
        return match column.strip_suffix("_cd_ratio") {
            Some("total") => "formation C_D/C_D,s".into(),
            Some(id) => format!("{id} C_D/C_D,s"),
            None => column.into(),
        };
    }
    if movers.is_empty() {
        base
    } else {
        format!("{base} of {}", movers.replace('+', ", "))
    }
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    if lo.is_finite() && hi > lo {
        (lo, hi)
    } else if lo.is_finite() {
        (lo - 0.5, lo + 0.5)
    } else {
        (0.0, 1.0)
    }
}

/// The number of decimals that writes every tick plotters puts on
/// `lo..hi` (about `n` of them) exactly: 0 for `0, 1, 2`, 1 for
/// `0.5, 1.0, 1.5`, so that one axis shows one format.
fn tick_decimals(lo: f64, hi: f64, n: usize) -> usize {
    use plotters::coord::ranged1d::Ranged;
    let ticks = plotters::coord::types::RangedCoordf64::from(lo..hi).key_points(n);
    decimals(&ticks, hi - lo)
}

/// The fewest decimals that write each of `values` to within a millionth
/// of `span` (round-off in a value is not a digit).
fn decimals(values: &[f64], span: f64) -> usize {
    let span = span.abs().max(f64::MIN_POSITIVE);
    values
        .iter()
        .map(|t| {
            (0..=12usize)
                .find(|d| {
                    let s = format!("{t:.d$}");
                    s.parse::<f64>().is_ok_and(|v| (v - t).abs() <= 1e-6 * span)
                })
                .unwrap_or(12)
        })
        .max()
        .unwrap_or(0)
}

/// A tick label: `v` with `decimals` decimals, a round-off zero unsigned.
fn tick(v: f64, decimals: usize) -> String {
    crate::numbers::fixed(v, decimals, false)
}

/// The relative luminance (WCAG) of an sRGB colour.
fn luminance(c: RGBColor) -> f64 {
    let lin = |u: u8| {
        let u = u as f64 / 255.0;
        if u <= 0.04045 {
            u / 12.92
        } else {
            ((u + 0.055) / 1.055).powf(2.4)
        }
    };
    0.2126 * lin(c.0) + 0.7152 * lin(c.1) + 0.0722 * lin(c.2)
}

/// Black or white text, whichever contrasts more with `background`
/// (WCAG: black when the luminance is above 0.179, where the contrast
/// ratios with black and white are equal).
fn text_on(background: RGBColor) -> RGBColor {
    if luminance(background) > 0.179 { BLACK } else { WHITE }
}

/// The curves of a line plot: columns 1… whose values are all equal (to
/// 1e-12 relative, NaN where the other is NaN) are one curve, so that a
/// symmetric formation's left and right trailers are not one curve hiding
/// another under two legend entries. Each curve is its columns and its
/// label (`left1 = right1 C_D/C_D,s`).
fn curves(t: &Table, unit: &str) -> Vec<(Vec<usize>, String)> {
    let same = |a: usize, b: usize| {
        t.rows.iter().all(|r| {
            let (u, v) = (r[a], r[b]);
            (u.is_nan() && v.is_nan()) || (u - v).abs() <= 1e-12 * u.abs().max(v.abs()) || u == v
        })
    };
    let mut out: Vec<(Vec<usize>, String)> = Vec::new();
    for k in 1..t.columns.len() {
        match out.iter_mut().find(|(cols, _)| same(cols[0], k)) {
            Some((cols, _)) => cols.push(k),
            None => out.push((vec![k], String::new())),
        }
    }
    for (cols, label) in &mut out {
        let ids: Option<Vec<&str>> = cols.iter().map(|&k| t.columns[k].strip_suffix("_cd_ratio")).collect();
        *label = match ids {
            Some(ids) if ids.len() > 1 => {
                let names: Vec<String> = ids
                    .iter()
                    .map(|id| {
                        if *id == "total" {
                            "formation".to_string()
                        } else {
                            id.to_string()
                        }
                    })
                    .collect();
                format!("{} C_D/C_D,s", names.join(" = "))
            }
            _ => cols
                .iter()
                .map(|&k| axis_label(&t.columns[k], unit))
                .collect::<Vec<_>>()
                .join(" = "),
        };
    }
    out
}

/// A sweep's title: the scene's file stem and its case, as the paper
/// states one: the leader's α₁, each trailer's Δx (from the leader's
/// trailing edge to its leading edge, the paper's Δx), the wake, the
/// strips per wing N, and the vortex core (its radius in the scene's
/// unit, or singular).
pub fn case_title(stem: &str, scene: &formation_drag::scene::Scene, unit: &str) -> String {
    fn name<T: serde::Serialize>(v: &T) -> String {
        crate::names::setting_name(v).replace('_', "-")
    }
    let num = |v: f64| {
        let s = format!("{v:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        if s == "-0" { "0".to_string() } else { s.to_string() }
    };
    let length = |v: f64| {
        if unit == "c" {
            num(v)
        } else {
            format!("{} {unit}", num(v))
        }
    };
    let lead = scene.main_surface(scene.leader_id());
    let mut parts = Vec::new();
    if let Some(l) = lead {
        parts.push(format!("α₁ = {}°", num(l.alpha_deg)));
    }
    // Each value once, in the order met.
    fn distinct<T: PartialEq>(values: impl Iterator<Item = T>) -> Vec<T> {
        values.fold(Vec::new(), |mut out, v| {
            if !out.contains(&v) {
                out.push(v);
            }
            out
        })
    }
    let ids = distinct(scene.surfaces.iter().map(|s| s.aircraft_id()));
    let dxs = distinct(ids.iter().filter(|id| **id != scene.leader_id()).filter_map(|id| {
        let (l, t) = (lead?, scene.main_surface(id)?);
        Some(length(
            t.position[0] - l.position[0] - 0.75 * l.root_chord - 0.25 * t.root_chord,
        ))
    }));
    if !dxs.is_empty() {
        parts.push(format!("Δx = {}", dxs.join(", ")));
    }
    parts.push(format!("{} wake", name(&scene.wake)));
    let ns = distinct(
        ids.iter()
            .filter_map(|id| Some(scene.main_surface(id)?.panels.to_string())),
    );
    parts.push(format!("N = {}", ns.join(", ")));
    if let Some(h) = scene.ground_height {
        parts.push(format!("h₁ = {}", length(h)));
    }
    parts.push(if scene.core_radius > 0.0 {
        format!("{} core {}", name(&scene.core_model), length(scene.core_radius))
    } else {
        "singular vortex".into()
    });
    format!("{stem}: {}", parts.join(", "))
}

/// Every ratio column against the axis in column 0, `marks` drawn as
/// points (a paper's value, say). Equal columns are one curve
/// (`curves`); the legend is beside the plot, where it hides no curve;
/// a sweep of one point is drawn as dots (a line of one point is no
/// line).
pub fn lines(t: &Table, title: &str, unit: &str, marks: &[Mark]) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1060, 540)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (area, side) = root.split_horizontally(830);
        let (x0, x1) = range(t.rows.iter().map(|r| r[0]));
        let (y0, y1) = range(
            t.rows
                .iter()
                .flat_map(|r| r[1..].iter().copied())
                .chain(marks.iter().map(|m| m.at.1)),
        );
        let pad = 0.05 * (y1 - y0);
        let (y0, y1) = (y0 - pad, y1 + pad);
        let (dx, dy) = (tick_decimals(x0, x1, 10), tick_decimals(y0, y1, 10));
        let mut chart = ChartBuilder::on(&area)
            .caption(title, ("sans-serif", 18))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(235, 235, 235))
            .x_labels(10)
            .y_labels(10)
            .x_label_formatter(&|v| tick(*v, dx))
            .y_label_formatter(&|v| tick(*v, dy))
            .x_desc(axis_label(&t.columns[0], unit))
            .y_desc("C_D/C_D,s (induced drag over the same aircraft's alone)")
            .draw()
            .map_err(|e| e.to_string())?;
        let curves = curves(t, unit);
        let mut legend: Vec<(RGBColor, String, bool)> = Vec::new();
        for (n, (cols, label)) in curves.iter().enumerate() {
            let colour = COLOURS[n % COLOURS.len()];
            let points: Vec<(f64, f64)> = t
                .rows
                .iter()
                .map(|r| (r[0], r[cols[0]]))
                .filter(|p| p.1.is_finite())
                .collect();
            if points.len() > 1 {
                chart
                    .draw_series(LineSeries::new(points, colour.stroke_width(2)))
                    .map_err(|e| e.to_string())?;
            } else {
                chart
                    .draw_series(points.into_iter().map(|p| Circle::new(p, 4, colour.filled())))
                    .map_err(|e| e.to_string())?;
            }
            legend.push((colour, label.clone(), false));
        }
        for m in marks {
            chart
                .draw_series(std::iter::once(Cross::new(m.at, 6, BLACK.stroke_width(2))))
                .map_err(|e| e.to_string())?;
            legend.push((BLACK, m.label.clone(), true));
        }
        // The legend, beside the plot: a sample of each curve or mark and
        // its label.
        for (k, (colour, label, cross)) in legend.iter().enumerate() {
            let y = 60 + 22 * k as i32;
            if *cross {
                side.draw(&Cross::new((12, y), 5, BLACK.stroke_width(2)))
            } else {
                side.draw(&PathElement::new(vec![(2, y), (22, y)], colour.stroke_width(2)))
            }
            .map_err(|e| e.to_string())?;
            side.draw(&Text::new(
                label.clone(),
                (28, y - 7),
                ("sans-serif", 13).into_font().color(&BLACK),
            ))
            .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// A "nice" step (1, 2, 2.5 or 5 × 10ᵏ) that cuts `span` into about `n`.
fn nice_step(span: f64, n: f64) -> f64 {
    let raw = span / n;
    let k = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * k)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * k)
}

/// The iso-levels of values in `[v0, v1]`: about a dozen, at nice values.
fn levels(v0: f64, v1: f64) -> Vec<f64> {
    let step = nice_step(v1 - v0, 12.0);
    let first = (v0 / step).ceil() * step;
    (0..).map(|k| first + k as f64 * step).take_while(|l| *l < v1).collect()
}

/// The value at `(x, y)` of the grid `z` (row-major, `xs` fastest) by
/// bilinear interpolation.
fn bilinear(xs: &[f64], ys: &[f64], z: &[f64], x: f64, y: f64) -> f64 {
    let cell = |v: &[f64], t: f64| {
        let i = v.partition_point(|a| *a <= t).clamp(1, v.len().max(2) - 1) - 1;
        let w = if v.len() > 1 {
            ((t - v[i]) / (v[i + 1] - v[i])).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (i, w)
    };
    let (i, u) = cell(xs, x);
    let (j, w) = cell(ys, y);
    let n = xs.len();
    let at = |a: usize, b: usize| z[b.min(ys.len() - 1) * n + a.min(n - 1)];
    let bottom = at(i, j) * (1.0 - u) + at(i + 1, j) * u;
    let top = at(i, j + 1) * (1.0 - u) + at(i + 1, j + 1) * u;
    bottom * (1.0 - w) + top * w
}

/// The grid points (indices into `z`, row-major with `nx` per row) that
/// are singular: isolated points far below their neighbours, as the
/// singular vortex's wake plane speckles (fig8's 0.4757 among values
/// about 0.58–0.7), left out of the minimum. `floor` is the least depth
/// that counts (round-off is no speckle).
///
/// The rule: with the point's finite neighbours (of 8) sorted, its gap is
/// how far it lies below the second lowest (the lowest at an edge), and
/// the spread is from that one to the third highest (the highest at an
/// edge): one low and two high neighbours may be speckles themselves (a
/// wake plane's row speckles at neighbouring points). A point is
/// singular when its gap exceeds 3 spreads. At a smooth minimum the gap
/// is at most one spread: a bowl `a x² + b y²` (b ≥ a) on the grid has gap
/// a h² and spread b h², whatever its aspect, a narrow valley's too; a
/// point on a slope has no gap.
///
/// A valley one grid step wide is not isolated and stays: Table 1's
/// minimum on the leader's wake plane (0.436 at α₁ = 1°, Δx = 3, the
/// paper's Δz_opt row) is a cusp of the singular model along the whole
/// row, its own result rather than a speckle. A rule on second
/// differences along each row and column would take that row out too.
fn singular_points(nx: usize, ny: usize, z: &[f64], floor: f64) -> Vec<usize> {
    let get = |u: i64, v: i64| {
        ((0..nx as i64).contains(&u) && (0..ny as i64).contains(&v))
            .then(|| z[v as usize * nx + u as usize])
            .filter(|x| x.is_finite())
    };
    let mut out = Vec::new();
    for j in 0..ny as i64 {
        for i in 0..nx as i64 {
            let Some(z0) = get(i, j) else { continue };
            let mut n: Vec<f64> = (-1..=1)
                .flat_map(|b| (-1..=1).map(move |a| (a, b)))
                .filter(|&(a, b)| (a, b) != (0, 0))
                .filter_map(|(a, b)| get(i + a, j + b))
                .collect();
            if n.len() < 3 {
                continue;
            }
            n.sort_by(f64::total_cmp);
            let (lo, hi) = if n.len() == 8 {
                (n[1], n[5])
            } else {
                (n[0], n[n.len() - 1])
            };
            let gap = lo - z0;
            if gap > floor && gap > 3.0 * (hi - lo) {
                out.push(j as usize * nx + i as usize);
            }
        }
    }
    out
}

/// A closed polyline, in the axes' values.
type Ring = Vec<(f64, f64)>;

/// The bands' outlines: every ring of the region above each level (the
/// `contour` crate's polygons, smoothed by linear interpolation like the
/// iso-lines), with the band inside it (an outer ring: the band above the
/// level; a hole: the band below), largest first. Rings of different
/// levels never cross, so drawn in that order over the lowest band each
/// point takes the colour of the innermost ring around it: its band.
fn band_rings(builder: &contour::ContourBuilder, z: &[f64], levels: &[f64]) -> Result<Vec<(Ring, usize)>, String> {
    let area = |r: &[(f64, f64)]| {
        0.5 * r
            .windows(2)
            .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
            .sum::<f64>()
            .abs()
    };
    let mut rings: Vec<(f64, Ring, usize)> = Vec::new();
    let regions = builder.contours(z, levels).map_err(|e| format!("bands: {e}"))?;
    for (k, region) in regions.iter().enumerate() {
        for polygon in region.geometry() {
            let ring = |l: &geo_types::LineString<f64>| l.0.iter().map(|c| (c.x, c.y)).collect::<Vec<_>>();
            let outer = ring(polygon.exterior());
            rings.push((area(&outer), outer, k + 1));
            for hole in polygon.interiors() {
                let hole = ring(hole);
                rings.push((area(&hole), hole, k));
            }
        }
    }
    rings.sort_by(|a, b| b.0.total_cmp(&a.0));
    Ok(rings.into_iter().map(|(_, r, b)| (r, b)).collect())
}

/// Where each of `outside` (marks off the grid) is, one note each.
fn outside_notes(outside: &[&Mark]) -> Vec<String> {
    outside
        .iter()
        .map(|m| format!("{} outside the grid, at {:.3}, {:.3}", m.label, m.at.0, m.at.1))
        .collect()
}

/// Filled contours of column `value` over the two axes in columns 0 and
/// 1: bands between iso-levels in viridis (smooth polygons,
/// `band_rings`), each iso-line drawn and labelled in black or white by
/// the bands' luminance, the minimum of the smooth field (singular points,
/// `singular_points`, left out of it and circled) and `marks` (the
/// current point) marked, a colour bar with the levels.
pub fn contours(
    t: &Table,
    value: usize,
    title: &str,
    unit: &str,
    marks: &[Mark],
    regions: &[Region],
) -> Result<String, String> {
    let xs = dedup(t.rows.iter().map(|r| r[0]));
    let ys = dedup(t.rows.iter().map(|r| r[1]));
    if xs.len() < 2 || ys.len() < 2 {
        return Err("a contour plot needs at least two values on each axis".into());
    }
    let (v0, v1) = range(t.rows.iter().map(|r| r[value]));
    // The grid, row-major with x fastest, NaN where a point could not be
    // solved; `z` draws such a point as above every level (the top band).
    let mut raw = vec![f64::NAN; xs.len() * ys.len()];
    for r in &t.rows {
        let i = xs.partition_point(|x| *x < r[0]);
        let j = ys.partition_point(|y| *y < r[1]);
        raw[j * xs.len() + i] = r[value];
    }
    let z: Vec<f64> = raw.iter().map(|v| if v.is_finite() { *v } else { v1 }).collect();
    let levels = levels(v0, v1);
    let level_decimals = decimals(&levels, v1 - v0);
    let edges: Vec<f64> = std::iter::once(v0).chain(levels.iter().copied()).chain([v1]).collect();
    let bands = edges.len() - 1;
    let colour = |b: usize| ViridisRGB.get_color_normalized(b as f64, 0.0, (bands - 1).max(1) as f64);
    let band = |v: f64| edges[1..].iter().position(|e| v < *e).unwrap_or(bands - 1);
    // The crate puts sample `i` at the centre of cell `i`, half a step in.
    let (sx, sy) = (
        (xs[xs.len() - 1] - xs[0]) / (xs.len() - 1) as f64,
        (ys[ys.len() - 1] - ys[0]) / (ys.len() - 1) as f64,
    );
    let builder = contour::ContourBuilder::new(xs.len(), ys.len(), true)
        .x_origin(xs[0] - 0.5 * sx)
        .y_origin(ys[0] - 0.5 * sy)
        .x_step(sx)
        .y_step(sy);
    let lines = builder.lines(&z, &levels).map_err(|e| format!("iso-lines: {e}"))?;
    let rings = band_rings(&builder, &z, &levels)?;
    let (x0, x1, y0, y1) = (xs[0], xs[xs.len() - 1], ys[0], ys[ys.len() - 1]);
    let at = |k: usize| (xs[k % xs.len()], ys[k / xs.len()]);
    let singular = singular_points(xs.len(), ys.len(), &raw, 1e-3 * (v1 - v0));
    let lowest = (0..raw.len())
        .filter(|k| raw[*k].is_finite() && !singular.contains(k))
        .min_by(|a, b| raw[*a].total_cmp(&raw[*b]));
    // Black or white, by the colour of the field at a point.
    let ink = |p: (f64, f64)| text_on(colour(band(bilinear(&xs, &ys, &z, p.0, p.1))));

    // A mark off the grid is not drawn (the chart would pin it to an
    // edge, where it reads as a point of the grid): a note under the
    // title says where it is.
    let inside = |m: &&Mark| (x0..=x1).contains(&m.at.0) && (y0..=y1).contains(&m.at.1);
    let (marks, outside): (Vec<&Mark>, Vec<&Mark>) = marks.iter().partition(inside);
    let mut notes = outside_notes(&outside);
    match singular.len() {
        0 => {}
        1 => notes.push("1 singular point, circled, left out of the minimum".into()),
        n => notes.push(format!("{n} singular points, circled, left out of the minimum")),
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 640)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (area, bar) = root.split_horizontally(760);
        // The title, and under it what the plot does not show.
        let mut area = area.titled(title, ("sans-serif", 18)).map_err(|e| e.to_string())?;
        if !notes.is_empty() {
            area = area
                .titled(&notes.join("; "), ("sans-serif", 13))
                .map_err(|e| e.to_string())?;
        }
        let mut chart = ChartBuilder::on(&area)
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        let (dx, dy) = (tick_decimals(x0, x1, 10), tick_decimals(y0, y1, 10));
        chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(10)
            .y_labels(10)
            .x_label_formatter(&|v| tick(*v, dx))
            .y_label_formatter(&|v| tick(*v, dy))
            .x_desc(axis_label(&t.columns[0], unit))
            .y_desc(axis_label(&t.columns[1], unit))
            .draw()
            .map_err(|e| e.to_string())?;
        // The bands: the lowest over the whole plot, then each ring of the
        // regions above the levels, largest first, clipped to the grid
        // (the crate closes rings half a step outside it).
        chart
            .draw_series([Rectangle::new([(x0, y0), (x1, y1)], colour(0).filled())])
            .map_err(|e| e.to_string())?;
        let clip = |p: &(f64, f64)| (p.0.clamp(x0, x1), p.1.clamp(y0, y1));
        chart
            .draw_series(
                rings
                    .iter()
                    .map(|(ring, b)| Polygon::new(ring.iter().map(clip).collect::<Vec<_>>(), colour(*b).filled())),
            )
            .map_err(|e| e.to_string())?;
        // The iso-lines, each labelled once, at its point farthest from the
        // frame (inside the plot, clear of the axes), in black or white
        // by the luminance of the two bands it parts.
        let inside = |c: &geo_types::Coord<f64>| {
            ((c.x - x0) / (x1 - x0))
                .min((x1 - c.x) / (x1 - x0))
                .min((c.y - y0) / (y1 - y0))
                .min((y1 - c.y) / (y1 - y0))
        };
        for (k, line) in lines.iter().enumerate() {
            let mut label: Option<geo_types::Coord<f64>> = None;
            for piece in line.geometry() {
                let points: Vec<(f64, f64)> = piece.0.iter().map(|c| (c.x, c.y)).collect();
                chart
                    .draw_series(LineSeries::new(points, BLACK.mix(0.7).stroke_width(1)))
                    .map_err(|e| e.to_string())?;
                for c in &piece.0 {
                    if label.is_none_or(|l| inside(c) > inside(&l)) {
                        label = Some(*c);
                    }
                }
            }
            if let Some(c) = label.filter(|c| inside(c) > 0.03) {
                chart
                    .draw_series(std::iter::once(Text::new(
                        tick(line.threshold(), level_decimals),
                        (c.x, c.y),
                        ("sans-serif", 12)
                            .into_font()
                            .color(&label_ink(colour(k), colour(k + 1))),
                    )))
                    .map_err(|e| e.to_string())?;
            }
        }
        for r in regions {
            chart
                .draw_series(LineSeries::new(r.shape.outline(), WHITE.stroke_width(2)))
                .map_err(|e| e.to_string())?;
            chart
                .draw_series([Text::new(
                    r.label.clone(),
                    r.shape.label_at(),
                    ("sans-serif", 13).into_font().color(&WHITE),
                )])
                .map_err(|e| e.to_string())?;
        }
        chart
            .draw_series(
                singular
                    .iter()
                    .map(|k| Circle::new(at(*k), 4, ink(at(*k)).stroke_width(1))),
            )
            .map_err(|e| e.to_string())?;
        let mut points: Vec<Mark> = lowest
            .map(|k| Mark {
                label: format!("minimum {:.4}", raw[k]),
                at: at(k),
            })
            .into_iter()
            .collect();
        points.extend(marks.iter().map(|m| (*m).clone()));
        for (k, m) in points.iter().enumerate() {
            let text = ink(m.at);
            let style = if k == 0 && lowest.is_some() {
                RED.stroke_width(2)
            } else {
                text.stroke_width(2)
            };
            chart
                .draw_series([EmptyElement::at(m.at)
                    + Cross::new((0, 0), 7, style)
                    + Text::new(m.label.clone(), (9, -16), ("sans-serif", 13).into_font().color(&text))])
                .map_err(|e| e.to_string())?;
        }
        // The colour bar: one box per band, the levels between them.
        let (top, h) = (60, 500 / bands as i32);
        for b in 0..bands {
            let y = top + h * (bands - 1 - b) as i32;
            bar.draw(&Rectangle::new([(12, y), (40, y + h)], colour(b).filled()))
                .map_err(|e| e.to_string())?;
            let edge = if b + 1 < bands {
                tick(edges[b + 1], level_decimals)
            } else {
                format!("{:.4}", edges[b + 1])
            };
            bar.draw(&Text::new(edge, (46, y - 6), ("sans-serif", 12)))
                .map_err(|e| e.to_string())?;
        }
        bar.draw(&Text::new(
            format!("{:.4}", edges[0]),
            (46, top + h * bands as i32 - 6),
            ("sans-serif", 12),
        ))
        .map_err(|e| e.to_string())?;
        bar.draw(&Text::new(
            axis_label(&t.columns[value], unit),
            (4, 30),
            ("sans-serif", 13),
        ))
        .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// The ink of an iso-line's label, which sits across the line, half on
/// each of the bands `below` and `above` it: black or white by their mean
/// luminance ([`text_on`]).
fn label_ink(below: RGBColor, above: RGBColor) -> RGBColor {
    let mean = 0.5 * (luminance(below) + luminance(above));
    if mean > 0.179 { BLACK } else { WHITE }
}

/// A PNG of `svg` at `scale` times its size, its text in the system's
/// fonts (sans-serif: DejaVu Sans or Liberation Sans on Debian, package
/// `fonts-dejavu-core`); without any, the text is left out and the figure
/// drawn still.
pub fn png(svg: &str, scale: f32) -> Result<Vec<u8>, String> {
    use resvg::{tiny_skia, usvg};
    let fonts = usvg::FontdbResolver::new(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_system_fonts();
        // `sans-serif` is Arial to fontdb: take the first of Debian's.
        let family = ["DejaVu Sans", "Liberation Sans", "Noto Sans", "Arial"]
            .into_iter()
            .find(|f| db.faces().any(|face| face.families.iter().any(|(name, _)| name == f)));
        if let Some(f) = family {
            db.set_sans_serif_family(f);
        }
        db
    });
    let resolvers = usvg::Resolvers {
        font: &fonts,
        ..usvg::Resolvers::default()
    };
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default(), &resolvers).map_err(|e| e.to_string())?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or("the figure has no size")?;
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).ok_or("the figure has no size")?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| e.to_string())
}

fn dedup(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut out: Vec<f64> = v.collect();
    out.sort_by(f64::total_cmp);
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_labels_are_the_papers() {
        assert_eq!(axis_label("dy", "c"), "|Δy|/c");
        assert_eq!(axis_label("dy", "m"), "|Δy| (m)");
        assert_eq!(axis_label("dz_left1+right1", "c"), "Δz/c of left1, right1");
        assert_eq!(axis_label("total_cd_ratio", "c"), "formation C_D/C_D,s");
        assert_eq!(axis_label("left1_cd_ratio", "c"), "left1 C_D/C_D,s");
    }

    /// Levels at nice values inside the range; the field between grid
    /// points is the bilinear one (exact for a plane).
    #[test]
    fn levels_are_nice_and_the_field_is_interpolated() {
        let l = levels(0.61, 0.98);
        assert_eq!(l.len(), 7);
        assert!(
            l.iter()
                .zip([0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95])
                .all(|(a, b)| (a - b).abs() < 1e-12)
        );
        let (xs, ys) = (vec![0.0, 1.0, 2.0], vec![0.0, 2.0]);
        let z: Vec<f64> = ys.iter().flat_map(|y| xs.iter().map(move |x| 3.0 * x - y)).collect();
        assert!((bilinear(&xs, &ys, &z, 1.5, 0.5) - 4.0).abs() < 1e-12);
        assert!((bilinear(&xs, &ys, &z, 2.0, 2.0) - 4.0).abs() < 1e-12);
    }

    /// A bowl `(x − 1)² + (y − 2)²` sampled on a grid: its minimum is
    /// marked where it is, with its value; every level inside the range is
    /// an iso-line; the PNG is one.
    #[test]
    fn a_bowl_is_drawn_with_its_minimum_and_levels() {
        let mut rows = Vec::new();
        for i in 0..21 {
            for j in 0..21 {
                let (x, y) = (i as f64 * 0.1, 1.0 + j as f64 * 0.1);
                rows.push(vec![x, y, (x - 1.0).powi(2) + (y - 2.0).powi(2)]);
            }
        }
        let t = Table {
            columns: vec!["dy".into(), "dz".into(), "total_cd_ratio".into()],
            rows,
            failures: Vec::new(),
        };
        let svg = contours(&t, 2, "bowl", "c", &[], &[]).unwrap();
        assert!(svg.contains("minimum 0.0000"), "the minimum's label");
        for level in ["0.2", "0.4", "1.6", "1.8"] {
            assert!(svg.contains(&format!(">\n{level}\n</text>")), "iso-line {level}");
        }
        assert!(png(&svg, 1.0).unwrap().starts_with(b"\x89PNG"));
        // A mark inside is drawn with its label; one outside the grid is
        // not drawn (it once sat at the corner), the caption says where.
        let mark = |x, y| Mark {
            label: "now".into(),
            at: (x, y),
        };
        let svg = contours(&t, 2, "bowl", "c", &[mark(1.5, 2.5)], &[]).unwrap();
        assert!(svg.contains(">\nnow\n</text>") && !svg.contains("outside the grid"));
        let svg = contours(&t, 2, "bowl", "c", &[mark(5.0, 0.0)], &[]).unwrap();
        assert!(!svg.contains(">\nnow\n</text>"), "a mark off the grid is not drawn");
        assert!(svg.contains(">\nnow outside the grid, at 5.000, 0.000\n</text>"));
    }

    /// The bowl `(x − 1)² + (y − 2)²` on a 21 × 21 grid, with `spike`
    /// (grid indices and value) put in.
    fn bowl(spike: Option<(usize, usize, f64)>) -> Table {
        let mut rows = Vec::new();
        for i in 0..21 {
            for j in 0..21 {
                let (x, y) = (i as f64 * 0.1, 1.0 + j as f64 * 0.1);
                let v = match spike {
                    Some((a, b, v)) if (a, b) == (i, j) => v,
                    _ => (x - 1.0).powi(2) + (y - 2.0).powi(2),
                };
                rows.push(vec![x, y, v]);
            }
        }
        Table {
            columns: vec!["dy".into(), "dz".into(), "total_cd_ratio".into()],
            rows,
            failures: Vec::new(),
        }
    }

    /// A spike far below a smooth bowl (fig8's speckle) is left out of the
    /// minimum, which stays the bowl's, and is circled and counted; a
    /// smooth bowl and a narrow valley have no singular point.
    #[test]
    fn the_minimum_is_the_smooth_fields_and_a_spike_is_left_out() {
        let t = bowl(Some((5, 15, -0.5)));
        let svg = contours(&t, 2, "bowl", "c", &[], &[]).unwrap();
        assert!(svg.contains("minimum 0.0000"), "the smooth minimum");
        assert!(!svg.contains("minimum -0.5000"), "not the spike");
        assert!(svg.contains(">\n1 singular point, circled, left out of the minimum\n</text>"));
        assert!(svg.contains("<circle"), "the spike circled");
        let z: Vec<f64> = (0..21)
            .flat_map(|j| (0..21).map(move |i| (i, j)))
            .map(|(i, j)| {
                if (i, j) == (5, 15) {
                    -0.5
                } else {
                    (i as f64 * 0.1 - 1.0).powi(2) + (j as f64 * 0.1 - 1.0).powi(2)
                }
            })
            .collect();
        assert_eq!(singular_points(21, 21, &z, 1e-6), vec![15 * 21 + 5]);
        // The same spike at a corner is found too.
        let mut corner = z.clone();
        corner[0] = -0.5;
        assert!(singular_points(21, 21, &corner, 1e-6).contains(&0));
        let smooth = bowl(None);
        let svg = contours(&smooth, 2, "bowl", "c", &[], &[]).unwrap();
        assert!(!svg.contains("singular"));
        // A valley 100 times steeper across than along, minimum on the grid.
        let valley: Vec<f64> = (0..21)
            .flat_map(|j| (0..21).map(move |i| (i, j)))
            .map(|(i, j)| (i as f64 - 10.0).powi(2) + 100.0 * (j as f64 - 7.0).powi(2))
            .collect();
        assert!(singular_points(21, 21, &valley, 1e-6).is_empty());
    }

    /// Equal columns (a symmetric formation's left and right trailers) are
    /// one curve, labelled with both, so no legend entry names a hidden
    /// curve.
    #[test]
    fn equal_columns_are_one_curve_naming_both() {
        let rows: Vec<Vec<f64>> = (0..5)
            .map(|k| {
                let x = k as f64;
                let side = 0.8 - 0.01 * x;
                vec![x, 0.99, side, side * (1.0 + 1e-14), 0.9 - 0.005 * x]
            })
            .collect();
        let t = Table {
            columns: [
                "dz",
                "lead_cd_ratio",
                "left1_cd_ratio",
                "right1_cd_ratio",
                "total_cd_ratio",
            ]
            .map(String::from)
            .to_vec(),
            rows,
            failures: Vec::new(),
        };
        let c = curves(&t, "c");
        assert_eq!(c.len(), 3);
        assert_eq!(c[1], (vec![2, 3], "left1 = right1 C_D/C_D,s".to_string()));
        let svg = lines(&t, "V", "c", &[]).unwrap();
        assert_eq!(svg.matches("left1 = right1 C_D/C_D,s").count(), 1);
        assert!(!svg.contains(">\nleft1 C_D/C_D,s\n<") && !svg.contains(">\nright1 C_D/C_D,s\n<"));
        // Three curves take the first three colours; a fourth would take
        // Okabe–Ito's reddish purple.
        assert!(svg.contains("#009E73") && !svg.contains("#CC79A7"), "three curves");
    }

    /// Ticks: 1 reads "1" (or "1.0" on an axis of tenths), a round-off
    /// zero reads "0"; iso-line labels are black on the light (yellow)
    /// bands and white on the dark ones.
    #[test]
    fn ticks_read_plainly_and_labels_contrast_with_their_bands() {
        assert_eq!(tick(1.0, 0), "1");
        assert_eq!(tick(1.0, 1), "1.0");
        assert_eq!(tick(-0.0, 0), "0");
        assert_eq!(tick(-1e-17, 1), "0.0");
        assert_eq!(tick(-0.5, 1), "-0.5");
        assert_eq!(tick_decimals(5.0, 12.0, 10), 0);
        assert_eq!(tick_decimals(-1.7, 1.3, 10), 1);
        assert_eq!(tick_decimals(0.0, 2.0, 10), 1);
        assert_eq!(decimals(&[0.65, 0.7, 0.75], 0.4), 2);
        let svg = contours(&bowl(None), 2, "bowl", "c", &[], &[]).unwrap();
        assert!(!svg.contains(">\n1.\n</text>") && !svg.contains(">\n-0.0\n</text>"));
        assert!(svg.contains(">\n1.0\n</text>"), "the ticks of 0..2 in tenths");
        let top = ViridisRGB.get_color_normalized(1.0, 0.0, 1.0);
        let bottom = ViridisRGB.get_color_normalized(0.0, 0.0, 1.0);
        assert_eq!(text_on(top), BLACK);
        assert_eq!(text_on(bottom), WHITE);
        let nearly_top = ViridisRGB.get_color_normalized(0.9, 0.0, 1.0);
        assert_eq!(label_ink(nearly_top, top), BLACK);
        assert_eq!(label_ink(bottom, ViridisRGB.get_color_normalized(0.1, 0.0, 1.0)), WHITE);
    }

    /// The bands are filled polygons from the iso-lines' rings, largest
    /// first, not cells or raster runs: a bowl's levels are nested smooth
    /// rings, the band inside each the one above its level, none below
    /// the lowest.
    #[test]
    fn bands_are_smooth_polygons() {
        let t = bowl(None);
        let z: Vec<f64> = (0..21)
            .flat_map(|j| (0..21).map(move |i| (i, j)))
            .map(|(i, j)| (i as f64 * 0.1 - 1.0).powi(2) + (j as f64 * 0.1 - 1.0).powi(2))
            .collect();
        let levels = [0.2, 0.4, 0.6];
        let builder = contour::ContourBuilder::new(21, 21, true)
            .x_origin(-0.05)
            .y_origin(-0.05)
            .x_step(0.1)
            .y_step(0.1);
        let rings = band_rings(&builder, &z, &levels).unwrap();
        // Each level: the region above it is the square with a hole.
        let holes: Vec<&(Vec<(f64, f64)>, usize)> = rings
            .iter()
            .filter(|r| r.0.len() > 20 && r.0.iter().all(|p| p.0 > 0.05 && p.0 < 1.95))
            .collect();
        assert_eq!(holes.len(), 3, "one round hole per level");
        assert_eq!(
            holes.iter().map(|r| r.1).collect::<Vec<_>>(),
            vec![2, 1, 0],
            "largest first, the band below each level"
        );
        for (ring, band) in &holes {
            let r = levels[*band].sqrt();
            assert!(
                ring.iter().all(|p| ((p.0 - 1.0).hypot(p.1 - 1.0) - r).abs() < 0.02),
                "a circle of radius {r}"
            );
        }
        let svg = contours(&t, 2, "bowl", "c", &[], &[]).unwrap();
        assert!(svg.matches("<polygon").count() >= levels.len());
    }

    /// A sweep's title is its case, read from the scene, and the file's
    /// stem.
    #[test]
    fn the_title_is_the_case() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../config/scenes/fig11_three_wings.yaml");
        let scene = formation_drag::SceneFile::from_yaml(&std::fs::read_to_string(path).unwrap())
            .unwrap()
            .scene;
        assert_eq!(
            case_title("fig11_three_wings", &scene, "c"),
            "fig11_three_wings: α₁ = 5°, Δx = 30, chord wake, N = 120, singular vortex"
        );
        let mut cored = scene.clone();
        cored.core_radius = 0.1;
        cored.ground_height = Some(2.0);
        assert!(case_title("x", &cored, "m").ends_with("h₁ = 2 m, vatistas core 0.1 m"));
    }
}
