//! `formation-drag sweep SCENE.yaml --param P --from A --to B --steps N
//! [--aircraft ID]… [--param2 … --aircraft2 ID…] --out DIR`: CSV and an
//! SVG plot.

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};

use super::{CliError, read_scene, write_file};
use crate::plot;
use formation_drag::scene::Scene;
use formation_drag::sweep::{Axis, Table, sweep};

/// How a sweep's plot is drawn: its title, the scene's length unit (`c`:
/// lengths over the leader's root chord), and the point it is at now.
pub struct Figure<'a> {
    /// The plot's title: the sweep's case, or a paper figure's caption.
    pub title: &'a str,
    /// The scene's length unit: `c` (lengths over the leader's root chord, the
    /// paper's cases) or `m`.
    pub unit: &'a str,
    /// The scene's own values of the axes ([`current`]).
    pub now: Option<Vec<f64>>,
    /// Rectangles to outline on a contour plot.
    pub regions: Vec<plot::Region>,
}

/// The scene's own value of each axis ([`Axis::current`]), `None` when one
/// has none.
pub fn current(scene: &Scene, axes: &[Axis]) -> Option<Vec<f64>> {
    axes.iter().map(|a| a.current(scene)).collect()
}

/// Writes `dir/name.csv`, `dir/name.svg` and `dir/name.png` (the same
/// figure): lines for one axis, filled contours of the formation total for
/// two, the current point marked.
pub fn write_outputs(
    table: &Table,
    axes: usize,
    figure: &Figure,
    dir: &Path,
    name: &str,
) -> Result<(PathBuf, PathBuf), CliError> {
    let marks: Vec<plot::Mark> = match &figure.now {
        Some(v) if axes == 2 => vec![plot::Mark {
            label: "now".into(),
            at: (v[0], v[1]),
        }],
        _ => Vec::new(),
    };
    let svg = if axes == 1 {
        plot::lines(table, figure.title, figure.unit, &marks)
    } else {
        plot::contours(
            table,
            table.columns.len() - 1,
            figure.title,
            figure.unit,
            &marks,
            &figure.regions,
        )
    }
    .map_err(CliError::Sweep)?;
    let png = plot::png(&svg, 1.5).map_err(CliError::Sweep)?;
    let csv = write_file(dir, &format!("{name}.csv"), table.csv())?;
    write_file(dir, &format!("{name}.png"), &png)?;
    let svg = write_file(dir, &format!("{name}.svg"), &svg)?;
    Ok((csv, svg))
}

/// Runs the sweep, writes `DIR/sweep.csv`, `DIR/sweep.svg` and `DIR/sweep.png`.
pub fn run(path: &Path, axes: &[Axis], unit: &str, out: &Path) -> Result<String, CliError> {
    let scene = read_scene(path)?;
    let points: usize = axes.iter().map(|a| a.steps.max(1)).product();
    let bar = ProgressBar::new(points as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} points, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let table = sweep(&scene, axes, &|| bar.inc(1)).map_err(|e| CliError::Sweep(e.to_string()))?;
    bar.finish_and_clear();
    // The case, not the path: the file's stem and what the scene flies.
    let stem = path.file_stem().map(|s| s.to_string_lossy()).unwrap_or_default();
    let title = plot::case_title(&stem, &scene, unit);
    let figure = Figure {
        title: &title,
        unit,
        now: current(&scene, axes),
        regions: Vec::new(),
    };
    let (csv, _) = write_outputs(&table, axes.len(), &figure, out, "sweep")?;
    // The directory in full: the default `out/sweep` is under wherever the
    // command ran.
    let dir = csv
        .parent()
        .map(|d| std::path::absolute(d).unwrap_or_else(|_| d.to_owned()));
    let mut report = format!(
        "{points} points: wrote sweep.csv, sweep.svg and sweep.png in {}\n",
        dir.unwrap_or_default().display()
    );
    if let Some(first) = table.failures.first() {
        report += &format!(
            "warning: {} points could not be solved (NaN in the CSV), first {first}\n",
            table.failures.len()
        );
    }
    Ok(report)
}
