//! `formation-drag sweep SCENE.yaml --param P --from A --to B --steps N
//! [--aircraft ID]… [--param2 … --aircraft2 ID…] --out DIR`: CSV and an
//! SVG plot.

use std::path::Path;

use indicatif::{ProgressBar, ProgressStyle};

use super::{CliError, read_scene};
use crate::sweep::{Axis, plot, sweep};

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
    let io = |p: &Path, source| CliError::Read {
        path: p.display().to_string(),
        source,
    };
    std::fs::create_dir_all(out).map_err(|e| io(out, e))?;
    let csv = out.join("sweep.csv");
    std::fs::write(&csv, table.csv()).map_err(|e| io(&csv, e))?;
    let title = format!("{} — C_D/C_D,s", path.display());
    let svg = if axes.len() == 1 {
        plot::lines(&table, &title)
    } else {
        plot::contours(&table, table.columns.len() - 1, &title)
    }
    .map_err(CliError::Sweep)?;
    let svg_path = out.join("sweep.svg");
    std::fs::write(&svg_path, svg).map_err(|e| io(&svg_path, e))?;
    let mut report = format!("{points} points: wrote {} and {}\n", csv.display(), svg_path.display());
    if let Some(first) = table.failures.first() {
        report += &format!(
            "warning: {} points could not be solved (NaN in the CSV), first {first}\n",
            table.failures.len()
        );
    }
    Ok(report)
}
