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
    pub label: String,
    pub at: (f64, f64),
}

/// A region to outline on a contour plot, in the axes' values, with its
/// label: a flight test's region of savings, a sweet spot.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    pub label: String,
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
        centre: (f64, f64),
        semi: [f64; 2],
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

/// Every ratio column against the axis in column 0, `marks` drawn as
/// points (a paper's value, say).
pub fn lines(t: &Table, title: &str, unit: &str, marks: &[Mark]) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (860, 540)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (x0, x1) = range(t.rows.iter().map(|r| r[0]));
        let (y0, y1) = range(
            t.rows
                .iter()
                .flat_map(|r| r[1..].iter().copied())
                .chain(marks.iter().map(|m| m.at.1)),
        );
        let pad = 0.05 * (y1 - y0);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(235, 235, 235))
            .x_desc(axis_label(&t.columns[0], unit))
            .y_desc("C_D/C_D,s (induced drag over the same aircraft's alone)")
            .draw()
            .map_err(|e| e.to_string())?;
        for (k, name) in t.columns.iter().enumerate().skip(1) {
            let colour = COLOURS[(k - 1) % COLOURS.len()];
            let points: Vec<(f64, f64)> = t
                .rows
                .iter()
                .map(|r| (r[0], r[k]))
                .filter(|p| p.1.is_finite())
                .collect();
            chart
                .draw_series(LineSeries::new(points, colour.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(axis_label(name, unit))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
        }
        for m in marks {
            chart
                .draw_series(std::iter::once(Cross::new(m.at, 6, BLACK.stroke_width(2))))
                .map_err(|e| e.to_string())?
                .label(m.label.as_str())
                .legend(|(x, y)| Cross::new((x + 9, y), 5, BLACK.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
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

/// `title`, and where each of `outside` (marks off the grid) is.
fn outside_caption(title: &str, outside: &[&Mark]) -> String {
    outside.iter().fold(title.to_owned(), |c, m| {
        format!("{c} ({} outside the grid, at {:.3}, {:.3})", m.label, m.at.0, m.at.1)
    })
}

/// Filled contours of column `value` over the two axes in columns 0 and
/// 1: bands between iso-levels in viridis, each iso-line drawn and
/// labelled, the grid's minimum and `marks` (the current point) marked,
/// a colour bar with the levels.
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
    // The grid, row-major with x fastest; a point that could not be solved
    // reads as above every level (drawn in the top band).
    let mut z = vec![v1; xs.len() * ys.len()];
    for r in &t.rows {
        let i = xs.partition_point(|x| *x < r[0]);
        let j = ys.partition_point(|y| *y < r[1]);
        if r[value].is_finite() {
            z[j * xs.len() + i] = r[value];
        }
    }
    let levels = levels(v0, v1);
    let edges: Vec<f64> = std::iter::once(v0).chain(levels.iter().copied()).chain([v1]).collect();
    let bands = edges.len() - 1;
    let colour = |b: usize| ViridisRGB.get_color_normalized(b as f64, 0.0, (bands - 1).max(1) as f64);
    let band = |v: f64| edges[1..].iter().position(|e| v < *e).unwrap_or(bands - 1);
    // The crate puts sample `i` at the centre of cell `i`, half a step in.
    let (sx, sy) = (
        (xs[xs.len() - 1] - xs[0]) / (xs.len() - 1) as f64,
        (ys[ys.len() - 1] - ys[0]) / (ys.len() - 1) as f64,
    );
    let lines = contour::ContourBuilder::new(xs.len(), ys.len(), true)
        .x_origin(xs[0] - 0.5 * sx)
        .y_origin(ys[0] - 0.5 * sy)
        .x_step(sx)
        .y_step(sy)
        .lines(&z, &levels)
        .map_err(|e| format!("iso-lines: {e}"))?;
    let (x0, x1, y0, y1) = (xs[0], xs[xs.len() - 1], ys[0], ys[ys.len() - 1]);
    let lowest = t
        .rows
        .iter()
        .filter(|r| r[value].is_finite())
        .min_by(|a, b| a[value].total_cmp(&b[value]));

    // A mark off the grid is not drawn (the chart would pin it to an
    // edge, where it reads as a point of the grid): the caption says where
    // it is.
    let inside = |m: &&Mark| (x0..=x1).contains(&m.at.0) && (y0..=y1).contains(&m.at.1);
    let (marks, outside): (Vec<&Mark>, Vec<&Mark>) = marks.iter().partition(inside);
    let caption = outside_caption(title, &outside);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 640)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (area, bar) = root.split_horizontally(760);
        let mut chart = ChartBuilder::on(&area)
            .caption(&caption, ("sans-serif", 18))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(axis_label(&t.columns[0], unit))
            .y_desc(axis_label(&t.columns[1], unit))
            .draw()
            .map_err(|e| e.to_string())?;
        // The bands: the field interpolated on a fine raster, each row's
        // runs of one band drawn as one rectangle.
        let (nx, ny) = (240usize, 180usize);
        let (dx, dy) = ((x1 - x0) / nx as f64, (y1 - y0) / ny as f64);
        let mut cells = Vec::new();
        for j in 0..ny {
            let y = y0 + (j as f64 + 0.5) * dy;
            let mut start = 0;
            let mut run = band(bilinear(&xs, &ys, &z, x0 + 0.5 * dx, y));
            for i in 1..=nx {
                let b = (i < nx).then(|| band(bilinear(&xs, &ys, &z, x0 + (i as f64 + 0.5) * dx, y)));
                if b != Some(run) {
                    let (a, c) = (x0 + start as f64 * dx, x0 + i as f64 * dx);
                    // Up into the next row, which is drawn over it: no
                    // seams between rows once rounded to pixels.
                    cells.push(Rectangle::new(
                        [(a, y - 0.5 * dy), (c, (y + 1.5 * dy).min(y1))],
                        colour(run).filled(),
                    ));
                    start = i;
                    run = b.unwrap_or(run);
                }
            }
        }
        chart.draw_series(cells).map_err(|e| e.to_string())?;
        // The iso-lines, each labelled once, at its point farthest from the
        // frame (inside the plot, clear of the axes).
        let inside = |c: &geo_types::Coord<f64>| {
            ((c.x - x0) / (x1 - x0))
                .min((x1 - c.x) / (x1 - x0))
                .min((c.y - y0) / (y1 - y0))
                .min((y1 - c.y) / (y1 - y0))
        };
        for line in &lines {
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
                let text = format!("{:.4}", line.threshold());
                chart
                    .draw_series(std::iter::once(Text::new(
                        text.trim_end_matches('0').to_string(),
                        (c.x, c.y),
                        ("sans-serif", 12).into_font().color(&WHITE),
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
        let mut points: Vec<Mark> = lowest
            .map(|r| Mark {
                label: format!("minimum {:.4}", r[value]),
                at: (r[0], r[1]),
            })
            .into_iter()
            .collect();
        points.extend(marks.iter().map(|m| (*m).clone()));
        for (k, m) in points.iter().enumerate() {
            let style = if k == 0 {
                RED.stroke_width(2)
            } else {
                WHITE.stroke_width(2)
            };
            let text = if k == 0 { WHITE } else { BLACK };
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
            bar.draw(&Text::new(
                format!("{:.4}", edges[b + 1]),
                (46, y - 6),
                ("sans-serif", 12),
            ))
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
        assert!(svg.contains("bowl (now outside the grid, at 5.000, 0.000)"));
    }
}
