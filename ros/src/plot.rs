//! SVG plots of a sweep: lines for one axis, filled contours for two.

use plotters::prelude::*;

use formation_drag::sweep::Table;

/// Distinct colours for the lines.
const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(0, 0, 0),
];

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

/// Every ratio column against the axis in column 0.
pub fn lines(t: &Table, title: &str) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (x0, x1) = range(t.rows.iter().map(|r| r[0]));
        let (y0, y1) = range(t.rows.iter().flat_map(|r| r[1..].iter().copied()));
        let pad = 0.05 * (y1 - y0);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(t.columns[0].as_str())
            .y_desc("C_D/C_D,s")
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
                .label(name.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// Filled contours (ten bands) of column `value` over the two axes in
/// columns 0 and 1, with the levels in the legend.
pub fn contours(t: &Table, value: usize, title: &str) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (820, 620)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let xs: Vec<f64> = dedup(t.rows.iter().map(|r| r[0]));
        let ys: Vec<f64> = dedup(t.rows.iter().map(|r| r[1]));
        let (v0, v1) = range(t.rows.iter().map(|r| r[value]));
        let bands = 10;
        let band = |v: f64| (((v - v0) / (v1 - v0) * bands as f64).floor() as usize).min(bands - 1);
        let colour = |b: usize| {
            let s = b as f64 / (bands - 1) as f64;
            RGBColor(
                (40.0 + 215.0 * s) as u8,
                (80.0 + 120.0 * (1.0 - (2.0 * s - 1.0).abs())) as u8,
                (255.0 - 215.0 * s) as u8,
            )
        };
        let cell = |v: &[f64], i: usize| {
            let lo = if i > 0 {
                0.5 * (v[i - 1] + v[i])
            } else {
                v[0] - 0.5 * (v.get(1).copied().unwrap_or(v[0] + 1.0) - v[0])
            };
            let hi = if i + 1 < v.len() {
                0.5 * (v[i] + v[i + 1])
            } else {
                v[i] + 0.5 * (v[i] - v.get(i.wrapping_sub(1)).copied().unwrap_or(v[i] - 1.0))
            };
            (lo, hi)
        };
        let (x0, x1) = (cell(&xs, 0).0, cell(&xs, xs.len() - 1).1);
        let (y0, y1) = (cell(&ys, 0).0, cell(&ys, ys.len() - 1).1);
        let (area, legend) = root.split_horizontally(680);
        let mut chart = ChartBuilder::on(&area)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(t.columns[0].as_str())
            .y_desc(t.columns[1].as_str())
            .draw()
            .map_err(|e| e.to_string())?;
        chart
            .draw_series(t.rows.iter().filter(|r| r[value].is_finite()).map(|r| {
                let i = xs.iter().position(|x| *x == r[0]).unwrap_or(0);
                let j = ys.iter().position(|y| *y == r[1]).unwrap_or(0);
                let ((a, b), (c, d)) = (cell(&xs, i), cell(&ys, j));
                Rectangle::new([(a, c), (b, d)], colour(band(r[value])).filled())
            }))
            .map_err(|e| e.to_string())?;
        for b in 0..bands {
            let y = 60 + 45 * (bands - 1 - b) as i32;
            legend
                .draw(&Rectangle::new([(10, y), (40, y + 40)], colour(b).filled()))
                .map_err(|e| e.to_string())?;
            let label = format!(
                "{:.3}–{:.3}",
                v0 + (v1 - v0) * b as f64 / bands as f64,
                v0 + (v1 - v0) * (b + 1) as f64 / bands as f64
            );
            legend
                .draw(&Text::new(label, (46, y + 14), ("sans-serif", 12)))
                .map_err(|e| e.to_string())?;
        }
        legend
            .draw(&Text::new(t.columns[value].clone(), (10, 30), ("sans-serif", 14)))
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

fn dedup(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut out: Vec<f64> = v.collect();
    out.sort_by(f64::total_cmp);
    out.dedup();
    out
}
