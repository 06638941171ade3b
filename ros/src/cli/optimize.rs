//! `formation-drag optimize SCENE.yaml [--json] [--sweet-spot]`: the
//! recommended offsets, and how precisely each trailer must hold them.

use std::fmt::Write as _;
use std::path::Path;

use serde::Serialize;

use super::{CliError, read_scene_file, render};
use crate::names::setting_name as snake;
use crate::numbers::fixed;
use formation_drag::advice::{Advice, Check, SweetSpot, ValidSettings, advise, sweet_spots};
use formation_drag::geometry::Wake;
use formation_drag::scene::{Scene, Trim};
use formation_drag::solve::TrimRotation;
use formation_drag::vortex::CoreKind;

/// The shares of the saving whose regions `--sweet-spot` gives.
const KEEP: [f64; 2] = [0.9, 0.5];

/// The model the optimiser flies, which is not the scene's own: its core
/// and trim rotation come from the `advice` section, so its "now" ratios
/// differ from `solve`'s on the same scene.
#[derive(Serialize)]
struct Flown {
    wake: Wake,
    /// The core radius, leader chords (`advice.core_radius`).
    core_radius_chords: f64,
    core_model: CoreKind,
    trim: Trim,
    trim_rotation: TrimRotation,
    /// The scene's own core radius, as `solve` flies it, scene units.
    scene_core_radius: f64,
}

impl Flown {
    fn new(scene: &Scene, settings: &ValidSettings) -> Self {
        Flown {
            wake: scene.wake,
            core_radius_chords: settings.core_radius,
            core_model: scene.core_model,
            trim: scene.trim,
            trim_rotation: settings.trim_rotation,
            scene_core_radius: scene.core_radius,
        }
    }

    /// One line for the table.
    fn line(&self) -> String {
        format!(
            "model: {} wake, {} core of {} leader chords, trim {}, trim rotation {} (the scene's own core, as `solve` flies it: {}): the ratios below are this model's\n",
            snake(&self.wake),
            snake(&self.core_model),
            self.core_radius_chords,
            snake(&self.trim),
            snake(&self.trim_rotation),
            self.scene_core_radius
        )
    }
}

/// The advice and, when asked for, each trailer's sweet spot.
#[derive(Serialize)]
struct Optimized {
    /// What the optimiser flies.
    model: Flown,
    #[serde(flatten)]
    advice: Advice,
    #[serde(skip_serializing_if = "Option::is_none")]
    sweet_spots: Option<Vec<SweetSpot>>,
}

/// Optimises a scene file's trailers and renders the advice, with the
/// regions that keep 90 % and 50 % of each trailer's saving when
/// `sweet_spot`.
pub fn run(path: &Path, json: bool, sweet_spot: bool) -> Result<String, CliError> {
    let file = read_scene_file(path)?;
    let advice_error = |source| CliError::Advice {
        path: path.display().to_string(),
        source,
    };
    let advice = advise(&file.scene, &file.advice).map_err(advice_error)?;
    let sweet_spots = match sweet_spot {
        true => Some(sweet_spots(&file.scene, &file.advice, &advice, None, &KEEP, Check::Scan).map_err(advice_error)?),
        false => None,
    };
    let model = Flown::new(&file.scene, &file.advice);
    render(
        &Optimized {
            model,
            advice,
            sweet_spots,
        },
        json,
        |o| {
            let mut out = o.model.line() + &table(&o.advice);
            o.sweet_spots.iter().flatten().for_each(|s| out += &spot_lines(s));
            out
        },
    )
}

/// A trailer's sweet spot, one line per share of its saving.
fn spot_lines(s: &SweetSpot) -> String {
    let mut out = String::new();
    for l in &s.levels {
        let [a, b] = l.axes;
        let Some(scanned) = l.scanned else { continue };
        let angle = a[1].atan2(a[0]).to_degrees();
        let _ = writeln!(
            out,
            "sweet spot of `{}`, {:.0} % of its saving kept: {:.3} / {:.3} along ({:+.2}, {:+.2}) at {angle:+.0}° to y, {:.3} / {:.3} along ({:+.2}, {:+.2}) (quadratic model: ±{:.3}, ±{:.3})",
            s.id,
            100.0 * l.keep,
            scanned[0],
            scanned[1],
            a[0],
            a[1],
            scanned[2],
            scanned[3],
            b[0],
            b[1],
            l.ellipse[0],
            l.ellipse[1]
        );
    }
    out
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
            "{:<w$}  {:>8} {:>8} {:>8}  {:>7.4}  {:>8} {:>8}  {:>8} {:>8}  {:>7.4}  {:>9.2e}  {}",
            t.id,
            fixed(t.offset[0], 3, false),
            fixed(t.offset[1], 3, false),
            fixed(t.offset[2], 3, false),
            t.cd_ratio,
            fixed(t.recommended[0], 3, false),
            fixed(t.recommended[1], 3, false),
            fixed(t.correction[0], 3, true),
            fixed(t.correction[1], 3, true),
            t.cd_ratio_recommended,
            t.cl_roll_recommended,
            snake(&t.status)
        );
    }
    let _ = writeln!(
        out,
        "\nformation CD/CDs: {:.4} now, {:.4} at the recommendation ({} objective, leader `{}`, {} trimmed solves)",
        a.total_cd_ratio,
        a.total_cd_ratio_recommended,
        snake(&a.objective),
        a.leader,
        a.evaluations
    );
    out
}
