//! `formation-drag solve SCENE.yaml [--json]`.

use std::fmt::Write as _;
use std::path::Path;

use super::{CliError, read_scene, render};
use formation_drag::solve::{Solution, solve};

/// Solves a scene file and renders the report.
pub fn run(path: &Path, json: bool) -> Result<String, CliError> {
    let scene = read_scene(path)?;
    let solution = solve(&scene).map_err(|source| CliError::Solve {
        path: path.display().to_string(),
        source,
    })?;
    render(&solution, json, table)
}

fn opt(v: Option<f64>, width: usize, digits: usize) -> String {
    match v {
        Some(v) => format!("{v:>width$.digits$}"),
        None => format!("{:>width$}", "-"),
    }
}

/// The human-readable report: one row per surface, then the totals.
pub fn table(s: &Solution) -> String {
    let mut out = String::new();
    let id_w = s.surfaces.iter().map(|x| x.id.len()).max().unwrap_or(2).max(7);
    let _ = writeln!(
        out,
        "{:<id_w$}  {:>9}  {:>9}  {:>11}  {:>9}  {:>10}",
        "surface", "alpha_deg", "CL", "CDi", "CD/CDs", "Cl_roll"
    );
    for x in &s.surfaces {
        let _ = writeln!(
            out,
            "{:<id_w$}  {:>9.4}  {:>9.5}  {:>11.4e}  {}  {:>10.3e}",
            x.id,
            x.alpha_deg,
            x.cl,
            x.cdi,
            opt(x.cd_ratio, 9, 4),
            x.cl_roll
        );
    }
    if s.aircraft.len() != s.surfaces.len() {
        let _ = writeln!(out, "\naircraft");
        for a in &s.aircraft {
            let _ = writeln!(
                out,
                "{:<id_w$}  {:>9}  {:>9.5}  {:>11.4e}  {}  {:>10.3e}",
                a.id,
                "",
                a.cl,
                a.cdi,
                opt(a.cd_ratio, 9, 4),
                a.cl_roll
            );
        }
    }
    let _ = writeln!(out, "\nformation CD/CDs: {}", opt(s.total_cd_ratio, 0, 4));
    let _ = writeln!(
        out,
        "formation CDi on the leader's area: near field {:.5e}, Trefftz plane {:.5e}",
        s.total_cdi, s.total_cdi_trefftz
    );
    let _ = writeln!(
        out,
        "trim: {} evaluations; linear system: {}",
        s.trim_iterations, s.solver
    );
    for a in s.aircraft.iter().filter(|a| a.cd_total.is_some()) {
        let _ = writeln!(
            out,
            "total drag of `{}` (its polar): C_D {:.5} against {} alone, ratio {}",
            a.id,
            a.cd_total.unwrap_or(f64::NAN),
            opt(a.cd_total_solo, 0, 5),
            opt(a.total_drag_ratio, 0, 4)
        );
    }
    if let Some(r) = s.total_drag_ratio {
        let _ = writeln!(
            out,
            "formation total drag / solo: {r:.4} (fuel flow {:+.1} % at one speed)",
            100.0 * (r - 1.0)
        );
    }
    let ailerons: Vec<String> = (s.aircraft.iter())
        .filter(|a| a.aileron_deg != 0.0)
        .map(|a| format!("{} {:+.3}°", a.id, a.aileron_deg))
        .collect();
    if !ailerons.is_empty() {
        let _ = writeln!(
            out,
            "ailerons holding the wings level (starboard trailing edge down): {}",
            ailerons.join(", ")
        );
    }
    for w in &s.warnings {
        let _ = writeln!(out, "warning: {w}");
    }
    out
}
