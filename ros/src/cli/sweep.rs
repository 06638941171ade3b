//! `formation-drag sweep SCENE.yaml --param P --from A --to B --steps N
//! [--aircraft ID]… [--param2 … --aircraft2 ID…] --out DIR`: CSV and an
//! SVG plot.

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};

use super::{CliError, read_scene, write_file};
use crate::plot;
use formation_drag::sweep::{Axis, Table, sweep};

/// Writes `dir/name.csv` and `dir/name.svg`: lines for one axis, filled
/// contours of the formation total for two.
pub fn write_outputs(
    table: &Table,
    axes: usize,
    title: &str,
    dir: &Path,
    name: &str,
) -> Result<(PathBuf, PathBuf), CliError> {
    let svg = if axes == 1 {
        plot::lines(table, title)
    } else {
        plot::contours(table, table.columns.len() - 1, title)
    }
    .map_err(CliError::Sweep)?;
    let csv = write_file(dir, &format!("{name}.csv"), &table.csv())?;
    let svg = write_file(dir, &format!("{name}.svg"), &svg)?;
    Ok((csv, svg))
}

/// Runs the sweep, writes `DIR/sweep.csv` and `DIR/sweep.svg`.
pub fn run(path: &Path, axes: &[Axis], out: &Path) -> Result<String, CliError> {
    let scene = read_scene(path)?;
    let points: usize = axes.iter().map(|a| a.steps.max(1)).product();
    let bar = ProgressBar::new(points as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} points, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let table = sweep(&scene, axes, &|| bar.inc(1)).map_err(|e| CliError::Sweep(e.to_string()))?;
    bar.finish_and_clear();
    let title = format!("{} — C_D/C_D,s", path.display());
    let (csv, svg_path) = write_outputs(&table, axes.len(), &title, out, "sweep")?;
    let mut report = format!("{points} points: wrote {} and {}\n", csv.display(), svg_path.display());
    if let Some(first) = table.failures.first() {
        report += &format!(
            "warning: {} points could not be solved (NaN in the CSV), first {first}\n",
            table.failures.len()
        );
    }
    Ok(report)
}
