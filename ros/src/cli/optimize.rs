//! `formation-drag optimize SCENE.yaml [--json]`: the recommended offsets.

use std::fmt::Write as _;
use std::path::Path;

use super::{CliError, read_scene_file, render};
use formation_drag::advice::{Advice, advise};

/// Optimises a scene file's trailers and renders the advice.
pub fn run(path: &Path, json: bool) -> Result<String, CliError> {
    let file = read_scene_file(path)?;
    let advice = advise(&file.scene, &file.advice).map_err(|source| CliError::Advice {
        path: path.display().to_string(),
        source,
    })?;
    render(&advice, json, table)
}

/// One row per trailer: where it is, where to go, and what it gains.
pub fn table(a: &Advice) -> String {
    let mut out = String::new();
    let w = a.trailers.iter().map(|t| t.id.len()).max().unwrap_or(7).max(7);
    let _ = writeln!(
        out,
        "{:<w$}  {:>8} {:>8} {:>8}  {:>7}  {:>8} {:>8}  {:>8} {:>8}  {:>7}  {:>9}  status",
        "trailer", "dx", "dy", "dz", "CD/CDs", "dy_rec", "dz_rec", "fly_dy", "fly_dz", "CD/CDs", "Cl_roll"
    );
    for t in &a.trailers {
        let _ = writeln!(
            out,
            "{:<w$}  {:>8.3} {:>8.3} {:>8.3}  {:>7.4}  {:>8.3} {:>8.3}  {:>+8.3} {:>+8.3}  {:>7.4}  {:>9.2e}  {:?}",
            t.id,
            t.offset[0],
            t.offset[1],
            t.offset[2],
            t.cd_ratio,
            t.recommended[0],
            t.recommended[1],
            t.correction[0],
            t.correction[1],
            t.cd_ratio_recommended,
            t.cl_roll_recommended,
            t.status
        );
    }
    let _ = writeln!(
        out,
        "\nformation CD/CDs: {:.4} now, {:.4} at the recommendation ({:?} objective, leader `{}`, {} trimmed solves)",
        a.total_cd_ratio, a.total_cd_ratio_recommended, a.objective, a.leader, a.evaluations
    );
    out
}
