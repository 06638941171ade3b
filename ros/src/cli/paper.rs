//! `formation-drag paper [--out DIR]`: recomputes the paper's results into
//! `DIR/report.md`, beside the paper's numbers.

use std::fmt::Write as _;
use std::path::Path;

use super::CliError;
use super::prose::{extent, halves, pct, pct0, range, range_of};
use formation_drag::paper::wakes::{CoreRow, DescentRow, FLIGHT_TEST_BELOW, FLIGHT_TEST_OVERLAP, WakeOptimum};
use formation_drag::paper::{
    FIG11_ALPHA_DEG, FIG11_DX, FIG16_PAPER_OGE, FIG16_ZERO_LIFT_DEG, FreeOptimum, ModelVariant, TABLE1, Table1Row,
    fig7, fig11, fig16, fig16_oge, table1, three_wings,
};
use formation_drag::scene::Scene;
use formation_drag::solve::TrimRotation;
use formation_drag::sweep::{Axis, Param, Table, sweep};

/// Writes `name.svg` (and `name.csv`) of a sweep into `out`, linked from
/// the report, in root chords (`unit` `c`, the paper's cases) or metres;
/// returns the sweep's table.
fn figure(
    out: &Path,
    md: &mut String,
    name: &str,
    caption: &str,
    scene: &Scene,
    axes: &[Axis],
) -> Result<Table, CliError> {
    let unit = if name == "fig8" { "m" } else { "c" };
    figure_with(out, md, (name, caption, unit), scene, axes, Vec::new())
}

/// [`figure`] in `unit`, with `regions` outlined.
fn figure_with(
    out: &Path,
    md: &mut String,
    (name, caption, unit): (&str, &str, &str),
    scene: &Scene,
    axes: &[Axis],
    regions: Vec<crate::plot::Region>,
) -> Result<Table, CliError> {
    let t = sweep(scene, axes, &|| {}).map_err(|e| CliError::Sweep(e.to_string()))?;
    let figure = super::sweep::Figure {
        title: caption,
        unit,
        now: super::sweep::current(scene, axes),
        regions,
    };
    super::sweep::write_outputs(&t, axes.len(), &figure, out, name)?;
    let _ = writeln!(md, "![{caption}]({name}.svg)\n");
    Ok(t)
}

/// The paper's figures as sweeps of its own model (chord wake, singular).
fn figures(out: &Path, md: &mut String) -> Result<(), CliError> {
    let _ = writeln!(
        md,
        "\n## Figures (the paper's model: chord wake, singular vortex, uniform strips)\n"
    );
    for &(alpha, dx, _, _) in &TABLE1 {
        let wake = -(dx + 1.0) * alpha.to_radians().tan();
        let s = three_wings(ModelVariant::paper(120), alpha, dx, 5.0, 0.0, None);
        let caption = format!("Figs 3–4: vs Δz, Δy = 5, Δx = {dx}, α₁ = {alpha}°");
        figure(
            out,
            md,
            &format!("fig3_a{alpha}_dx{dx}"),
            &caption,
            &s,
            &[Axis::new(Param::Dz, wake - 1.5, wake + 1.5, 61, &[])],
        )?;
        let caption = format!("Fig. 2: vs Δy, Δz = 0, Δx = {dx}, α₁ = {alpha}°");
        figure(
            out,
            md,
            &format!("fig2_a{alpha}_dx{dx}"),
            &caption,
            &s,
            &[Axis::new(Param::Dy, 5.0, 12.0, 36, &[])],
        )?;
    }
    for (alpha, name) in [(1.0, "fig5"), (5.0, "fig6")] {
        let wake = -4.0 * f64::to_radians(alpha).tan();
        let s = three_wings(ModelVariant::paper(60), alpha, 3.0, 5.0, 0.0, None);
        let caption = format!("Figs 5–6: total over Δy, Δz, Δx = 3, α₁ = {alpha}°");
        let axes = [
            Axis::new(Param::Dy, 5.0, 12.0, 29, &[]),
            Axis::new(Param::Dz, wake - 1.5, wake + 1.5, 25, &[]),
        ];
        figure(out, md, name, &caption, &s, &axes)?;
    }
    let five = formation_drag::scene::Scene::from_yaml(FIVE).map_err(|source| CliError::Scene {
        path: "five-wing V".into(),
        source,
    })?;
    let axes = [
        Axis::new(Param::Dy, 5.0, 15.0, 21, &["left1", "right1"]),
        Axis::new(Param::Dy, 10.0, 25.0, 16, &["left2", "right2"]),
    ];
    figure(
        out,
        md,
        "fig9",
        "Figs 9–10: five-wing V, total over Δy₁ (x) and Δy₂ (y)",
        &five,
        &axes,
    )?;
    let fa18 = Scene::from_yaml(FA18).map_err(|source| CliError::Scene {
        path: "F/A-18 pair".into(),
        source,
    })?;
    let axes = [
        Axis::new(Param::Dy, 6.0, 14.0, 33, &[]),
        Axis::new(Param::Dz, -9.0, 1.0, 41, &[]),
    ];
    let caption = "Fig. 8: two F/A-18s, Δx = 3b, C_L = 0.58: total over y, z of the trailer (m)";
    let field = figure(out, md, "fig8", caption, &fa18, &axes)?;
    let fail = |source| CliError::Solve {
        path: "F/A-18 pair".into(),
        source,
    };
    let alpha = formation_drag::solve(&fa18).map_err(fail)?.surfaces[0].alpha_deg;
    let [lead, trailer] = [&fa18.surfaces[0], &fa18.surfaces[1]];
    let x = trailer.position[0] - lead.position[0];
    md.push_str(&fig8_prose(&field, alpha, [x, x + 0.75 * trailer.root_chord]));
    let s = three_wings(ModelVariant::paper(120), 5.0, 30.0, 5.0, 0.0, Some(1.0));
    figure(
        out,
        md,
        "fig11",
        "Fig. 11: vs h₁, Δx = 30, Δy = 5, Δz = 0, α₁ = 5°",
        &s,
        &[Axis::new(Param::H, 0.5, 20.0, 40, &[])],
    )?;
    let wake = -31.0 * 5f64.to_radians().tan();
    for (h, name) in [(Some(10.0), "fig12"), (None, "fig13")] {
        let s = three_wings(ModelVariant::paper(60), 5.0, 30.0, 5.0, 0.0, h);
        let at = h
            .map(|v| format!("h₁ = {v}"))
            .unwrap_or_else(|| "out of ground effect".into());
        let caption = format!("Figs 12–13: total over Δy, Δz, Δx = 30, α₁ = 5°, {at}");
        let axes = [
            Axis::new(Param::Dy, 5.0, 12.0, 29, &[]),
            Axis::new(Param::Dz, wake - 2.0, wake + 2.0, 25, &[]),
        ];
        figure(out, md, name, &caption, &s, &axes)?;
    }
    for (dx, name) in [(30.0, "fig14"), (3.0, "fig15")] {
        let wake = -(dx + 1.0) * 5f64.to_radians().tan();
        let caption = format!("Figs 14–15: vs Δz at h₁ = 5, Δx = {dx}, α₁ = 5°");
        let s = three_wings(ModelVariant::paper(120), 5.0, dx, 5.0, 0.0, Some(5.0));
        figure(
            out,
            md,
            name,
            &caption,
            &s,
            &[Axis::new(Param::Dz, wake - 1.5, (wake + 1.5).min(3.0), 41, &[])],
        )?;
    }
    Ok(())
}

/// Fig. 8's paragraph, from its sweep `t` (Δy, Δz, …, total): the
/// leader's incidence `alpha_deg` and its chord line's depth at
/// `reach` (m behind its quarter chord: the trailer's root quarter chord
/// and trailing edge); the field's lowest point, whose Δz row is the wake
/// plane's, and the least off that row.
fn fig8_prose(t: &Table, alpha_deg: f64, reach: [f64; 2]) -> String {
    let finite = || t.rows.iter().filter(|r| r[r.len() - 1].is_finite());
    let least = |rows: &mut dyn Iterator<Item = &Vec<f64>>| {
        rows.min_by(|a, b| a[a.len() - 1].total_cmp(&b[b.len() - 1]))
            .map_or([f64::NAN; 3], |r| [r[0], r[1], r[r.len() - 1]])
    };
    let [dy, plane, lowest] = least(&mut finite());
    let [off_dy, _, off] = least(&mut finite().filter(|r| r[1] != plane));
    let depth = reach.map(|x| x * alpha_deg.to_radians().tan());
    format!(
        "The leader flies at about {alpha_deg:.0}° for C_L = 0.58, so its chord wake is {} m below it at the \
         trailer. Along that row the singular model speckles: isolated points far below and above their \
         neighbours, and one singular system (a hole). That is the wake-plane artefact in the paper's own model. \
         The plot circles the isolated speckles and leaves them out of its minimum (the lowest, {lowest:.4} at \
         Δy = {dy} m, is one): the minimum marked, 0.577 near Δy ≈ 10.25 m, is on the wake-plane row itself, and \
         off that row the field's least is about {off:.2}, near Δy ≈ {}–{} m (a small tip overlap). The paper's \
         curve A, total 0.4, is from flight data.\n\n",
        range(halves(depth[0], f64::round), halves(depth[1], f64::round)),
        off_dy.floor(),
        off_dy.floor() + 1.0
    )
}

/// The F/A-18 pair of Fig. 8: trapezoidal wings (b = 11.34 m, c_r = 4.04 m,
/// c_t = 1.68 m, Λ_c/4 = 20°) on their own area (32.43 m²), C_L = 0.58,
/// quarter chords 3b apart, chord wake, 40 strips.
const FA18: &str = "wake: chord\nsurfaces:\n  - {id: lead, span: 11.34, root_chord: 4.04, taper: 0.415842, sweep_deg: 20, panels: 40, alpha_deg: 5, cl_target: 0.58}\n  - {id: wing, span: 11.34, root_chord: 4.04, taper: 0.415842, sweep_deg: 20, panels: 40, alpha_deg: 5, position: [34.02, 10, 0]}\n";

/// The five-wing V of Figs 9–10 (Δx₁ = Δx₂ = 10, Δz = 0, α₁ = 5°), 40 strips.
const FIVE: &str = "wake: chord\nsurfaces:\n  - {id: lead, span: 10, root_chord: 1, panels: 40, spacing: uniform, alpha_deg: 5}\n  - {id: left1, span: 10, root_chord: 1, panels: 40, spacing: uniform, alpha_deg: 5, position: [11, -5, 0]}\n  - {id: right1, span: 10, root_chord: 1, panels: 40, spacing: uniform, alpha_deg: 5, position: [11, 5, 0]}\n  - {id: left2, span: 10, root_chord: 1, panels: 40, spacing: uniform, alpha_deg: 5, position: [22, -10, 0]}\n  - {id: right2, span: 10, root_chord: 1, panels: 40, spacing: uniform, alpha_deg: 5, position: [22, 10, 0]}\n";

/// Spacings as prose: "2", "2 and 3", "2, 3 and 5".
fn and_list(values: &[f64]) -> String {
    let words: Vec<String> = values.iter().map(|v| v.to_string()).collect();
    match words.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => words.concat(),
    }
}

/// How far `x` lies outside `[lo, hi]` (0 inside), signed: negative below.
fn outside(x: f64, [lo, hi]: [f64; 2]) -> f64 {
    if x < lo {
        x - lo
    } else if x > hi {
        x - hi
    } else {
        0.0
    }
}

/// The three wakes where the advice puts a trailer (`formation_drag::paper::wakes`).
fn wakes(out: &Path, md: &mut String) -> Result<(), CliError> {
    use formation_drag::geometry::Wake;
    use formation_drag::paper::wakes::*;
    let fail = |source| CliError::Advice {
        path: "paper (wakes)".into(),
        source,
    };
    let _ = writeln!(md, "\n## Three wakes where the advice puts a trailer\n");
    let _ = writeln!(
        md,
        "`chord`: the legs straight along each chord (the paper's, AVL's); `freestream`: along the chord to the \
         trailing edge, then along the free stream; `rollup`: from the trailing edge converging over Spreiter and \
         Sacks's roll-up distance 0.28 A/C_L spans onto two vortices at the centroids of the half sheets, which sink \
         at Γ₀/(2π b′) (and spread over a ground) under their own and their images' induction, core 5 % of the span \
         (docs/model.md, \"Wakes\"). Each trailer minimises its own drag over Δy and Δz (the advice, flown until it stands), \
         trimmed to the leader's C_L; the sheets' core is 5 % of the span in every wake.\n"
    );
    let _ = writeln!(md, "### A two-ship F-16-like pair\n");
    let _ = writeln!(
        md,
        "Wing alone: span {F16_SPAN} m, area {F16_AREA} m², taper {F16_TAPER}, leading-edge sweep {F16_LE_SWEEP_DEG}° \
         (the F-16's published wing data; A = {:.1}), 40 cosine strips, C_L = {F16_CL}. The flight test (AFIT, two \
         F-16s) found savings from {} to {} % span overlap and {} to {} % of the span below the leader; its \
         vortex-lattice study (HASC95, trimmed in roll and yaw) put the best point at {} % overlap.\n",
        F16_SPAN * F16_SPAN / F16_AREA,
        pct(FLIGHT_TEST_OVERLAP[0]),
        pct(FLIGHT_TEST_OVERLAP[1]),
        pct(FLIGHT_TEST_BELOW[0]),
        pct(FLIGHT_TEST_BELOW[1]),
        pct(HASC95_OVERLAP)
    );
    let _ = writeln!(
        md,
        "| Δx (spans) | wake | overlap (% span) | below the leader (% span) | outside the region: overlap, depth (% span) | trailer C_D/C_D,s | induced drag saved |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|");
    let rows = f16_optima().map_err(fail)?;
    for r in &rows {
        let (o, d) = (
            outside(r.overlap, FLIGHT_TEST_OVERLAP),
            outside(-r.dz, FLIGHT_TEST_BELOW),
        );
        let _ = writeln!(
            md,
            "| {} | {:?} | {} | {} | {}, {} | {:.4} | {} % |",
            r.dx,
            r.wake,
            pct(r.overlap),
            pct(-r.dz),
            pct(o),
            pct(d),
            r.ratio,
            pct(1.0 - r.ratio)
        );
    }
    let cores = core_sensitivity(&[0.025, 0.05, 0.0775, 0.1, 0.15]).map_err(fail)?;
    let descent = descent(&[1.0, 2.0, 3.0, 5.0, 10.0, 20.0, 40.0]).map_err(fail)?;
    let solve_fail = |source| CliError::Solve {
        path: "paper (wakes)".into(),
        source,
    };
    let rollup = rollup_spans(&f16_pair(Wake::Rollup, 2.0, 0.85, -0.05)).map_err(solve_fail)?;
    md.push_str(&differ_prose(&rows, &descent, &cores, rollup));
    let _ = writeln!(
        md,
        "The rolled-up optimum at 5 spans against the rolled-up pair's core radius:\n"
    );
    let _ = writeln!(
        md,
        "| core (% span) | overlap (% span) | below (% span) | trailer C_D/C_D,s | rolling moment C_l |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    for r in &cores {
        let o = &r.optimum;
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.4} | {:.4} |",
            pct(r.core),
            pct(o.overlap),
            pct(-o.dz),
            o.ratio,
            r.roll
        );
    }
    let _ = writeln!(
        md,
        "\nMeasured tip-vortex cores are a few per cent of the span; 7.75 % is Spreiter and Sacks's energy-equivalent \
         core for elliptic loading. A smaller core concentrates the upwash the trailer's tip sits in. The measured \
         savings are far smaller (NASA's AFF F/A-18 pair: 12 % of the trailer's fuel, all drag and trim counted).\n"
    );
    let b = F16_SPAN;
    let region = crate::plot::Region {
        label: "flight test".into(),
        shape: crate::plot::Shape::Rectangle([
            ((1.0 - FLIGHT_TEST_OVERLAP[1]) * b, -FLIGHT_TEST_BELOW[1] * b),
            ((1.0 - FLIGHT_TEST_OVERLAP[0]) * b, -FLIGHT_TEST_BELOW[0] * b),
        ]),
    };
    for (wake, name) in [
        (Wake::Rollup, "wakes_f16_rollup"),
        (Wake::Freestream, "wakes_f16_freestream"),
    ] {
        let mut s = f16_pair(wake, 3.0, 0.86, -0.05);
        s.core_radius = 0.05 * b;
        let axes = [
            Axis::new(Param::Dy, 6.5, 10.0, 36, &[]),
            Axis::new(Param::Dz, -1.5, 0.5, 26, &[]),
        ];
        let caption = format!("F-16 pair, Δx = 3 spans, {wake:?} wake: formation C_D/C_D,s; the trailer's sweet spot");
        let mut outlines = vec![region.clone()];
        outlines.extend(sweet_spot_outlines(wake).map_err(fail)?);
        figure_with(out, md, (name, &caption, "m"), &s, &axes, outlines)?;
    }
    let _ = writeln!(
        md,
        "The ellipses are the trailer's own sweet spot (the local quadratic model of its own C_D/C_D,s, keeping 90 % \
         and 50 % of its saving) around its own optimum; the map is the formation's total, whose minimum lies a \
         little apart. Untrimmed in roll, no drag polar: the flight-test section below trims and adds both.\n"
    );
    let _ = writeln!(md, "### The paper's five-wing V\n");
    let _ = writeln!(
        md,
        "AR 10 rectangular wings at α = 5°, 40 cosine strips, rows 1.1 spans apart (the paper's Fig. 9–10 V), each \
         trailer relative to the aircraft ahead of it nearest in span:\n"
    );
    let _ = writeln!(
        md,
        "| trailer | wake | overlap (% span) | below the one ahead (% span) | C_D/C_D,s |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    for r in five_wing_optima().map_err(fail)? {
        let _ = writeln!(
            md,
            "| {} | {:?} | {} | {} | {:.4} |",
            r.case,
            r.wake,
            pct(r.overlap),
            pct(-r.dz),
            r.ratio
        );
    }
    let v_rollup = rollup_spans(&five_wing_v()).map_err(solve_fail)?;
    let _ = writeln!(
        md,
        "\nAt 1.1 spans the sheet has hardly begun to roll up (the roll-up distance is about {v_rollup:.1} spans at \
         this C_L), so the three wakes agree within a few per cent; the rolled-up wake's legs, already converging, \
         give a little more.\n"
    );
    let _ = writeln!(md, "### The rolled-up optimum follows the descending vortex\n");
    let _ = writeln!(
        md,
        "The F-16-like pair with the rolled-up wake as the trailer drops back: the optimum's height, the leader's \
         vortex at the trailer, and elliptic lifting-line theory's (the trailing-edge centroid less Γ₀/(2π b′) times the \
         distance, Γ₀ = 2 C_L S/(π b), b′ = π b/4):\n"
    );
    let _ = writeln!(
        md,
        "| Δx (spans) | overlap (% span) | optimum Δz (% span) | vortex Δz | theory Δz | optimum − vortex | C_D/C_D,s |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|");
    for r in &descent {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {:.4} |",
            r.dx,
            pct(r.overlap),
            pct(r.dz),
            pct(r.vortex_dz),
            pct(r.theory_dz),
            pct(r.dz - r.vortex_dz),
            r.ratio
        );
    }
    md.push_str(&descent_prose(&rows, &descent, rollup));
    Ok(())
}

/// The F-16 table's paragraph: where and why the wakes' optima differ,
/// from the table's `rows`, the rolled-up optimum's `descent`, the `cores`
/// table (its row of the default core) and the roll-up distance `rollup`
/// (spans).
fn differ_prose(rows: &[WakeOptimum], descent: &[DescentRow], cores: &[CoreRow], rollup: f64) -> String {
    use formation_drag::geometry::Wake;
    use formation_drag::paper::wakes::HASC95_OVERLAP;
    let of = |wake: Wake| rows.iter().filter(move |r| r.wake == wake);
    let rolled = of(Wake::Rollup).filter(|r| r.dx > rollup).map(|r| r.overlap);
    let chord: Vec<&WakeOptimum> = of(Wake::Chord).collect();
    let [first, last] = [chord[0], chord[chord.len() - 1]];
    let core = formation_drag::vortex::RollupSettings::default().core;
    let at = cores.iter().find(|r| r.core == core).map(|r| &r.optimum);
    let most = at.map_or_else(String::new, |o| {
        let saved = if o.ratio < 0.0 {
            "more than the whole induced drag".into()
        } else {
            format!("{} % of the induced drag", pct(1.0 - o.ratio))
        };
        format!("{saved} at {} spans with a {} % core", o.dx, pct0(core))
    });
    format!(
        "\n**Where and why they differ.** Every wake puts the trailer's wing tip a little inboard of the leader's: \
         the sheets at {} % overlap, inside the region's low end, where the leader's tip legs are; the rolled-up \
         wake at about {} %, on the vortex-lattice study's {} %, because its vortex sits at the half sheet's \
         centroid, inboard of the tip. In height they part. The freestream sheet never descends: its optimum stays \
         {} % of the span below the leader at every spacing, above the region. The chord sheet descends along the \
         leader's chord, too steeply: {} % at {} spans, {} % at {}. The rolled-up wake descends at Γ₀/(2π b′): \
         inside the measured {}–{} % from about {} to {} spans, deeper beyond (the depth column of the table: {}). \
         The flight test's spacing is not given with its figures here, so its depths cannot be put at one Δx; at \
         {} spans the rolled-up optimum is inside the region on both axes, and the maps below (Δx = 3 spans) draw \
         the region. The savings are the model's ideal, wing-alone, untrimmed in roll: the rolled-up wake's \
         concentrated vortex gives the most, and {most}. That saving is set by the core (next table), the position \
         is not.\n\n",
        sheets_overlap(rows),
        range_of(rolled, pct),
        pct(HASC95_OVERLAP),
        range_of(of(Wake::Freestream).map(|r| -r.dz), pct),
        pct0(-first.dz),
        first.dx,
        pct0(-last.dz),
        last.dx,
        pct(FLIGHT_TEST_BELOW[0]),
        pct(FLIGHT_TEST_BELOW[1]),
        halves(descends_to(descent, FLIGHT_TEST_BELOW[0]), f64::round),
        halves(descends_to(descent, FLIGHT_TEST_BELOW[1]), f64::round),
        too_deep(of(Wake::Rollup)),
        and_list(&inside_region(descent)),
    )
}

/// The spacing (spans) at which the rolled-up optimum of `descent` reaches
/// `depth` (spans below the leader), linear between the rows; NaN if it
/// never does.
fn descends_to(descent: &[DescentRow], depth: f64) -> f64 {
    (descent.windows(2))
        .find(|w| -w[0].dz <= depth && depth <= -w[1].dz)
        .map_or(f64::NAN, |w| {
            w[0].dx + (depth + w[0].dz) * (w[1].dx - w[0].dx) / (w[0].dz - w[1].dz)
        })
}

/// How far below the flight test's region each of `rolled` (the rolled-up
/// optima) lies, where it does: "1.4 % of the span too deep at 5 spans,
/// 9.4 % at 10".
fn too_deep<'a>(rolled: impl Iterator<Item = &'a WakeOptimum>) -> String {
    let deep = rolled.filter_map(|r| {
        let d = outside(-r.dz, FLIGHT_TEST_BELOW);
        (d > 0.0).then_some((pct(d), r.dx))
    });
    let items: Vec<String> = (deep.enumerate())
        .map(|(k, (d, dx))| match k {
            0 => format!("{d} % of the span too deep at {dx} spans"),
            _ => format!("{d} % at {dx}"),
        })
        .collect();
    items.join(", ")
}

/// The sheets' (`chord`, `freestream`) optimum overlap over the F-16
/// table's `rows`, whole per cent.
fn sheets_overlap(rows: &[WakeOptimum]) -> String {
    use formation_drag::geometry::Wake;
    range_of(rows.iter().filter(|r| r.wake != Wake::Rollup).map(|r| r.overlap), pct0)
}

/// The spacings of `descent` whose rolled-up optimum is inside the flight
/// test's region on both axes.
fn inside_region(descent: &[DescentRow]) -> Vec<f64> {
    (descent.iter())
        .filter(|r| outside(r.overlap, FLIGHT_TEST_OVERLAP) == 0.0 && outside(-r.dz, FLIGHT_TEST_BELOW) == 0.0)
        .map(|r| r.dx)
        .collect()
}

/// The descent table's paragraph, from the F-16 table's `rows`, the
/// `descent` rows and the roll-up distance `rollup` (spans): the optimum's
/// height above the vortex beyond the roll-up distance, the vortex against
/// the theory's line.
fn descent_prose(rows: &[WakeOptimum], descent: &[DescentRow], rollup: f64) -> String {
    let beyond: Vec<&DescentRow> = descent.iter().filter(|r| r.dx > rollup).collect();
    let above = range_of(beyond.iter().map(|r| r.dz - r.vortex_dz), pct);
    let above = if above.contains('–') {
        above
    } else {
        format!("a constant {above}")
    };
    let off = descent
        .iter()
        .map(|r| (r.vortex_dz - r.theory_dz).abs())
        .fold(0.0, f64::max);
    format!(
        "\nThe optimum rides {above} % of the span above the vortex from {} spans on; the vortex is within {:.1} % of \
         the span of the theory's line out to {} spans (the model's Γ₀ and b′ are the lattice's, not the elliptic \
         ideal's). Inside the roll-up distance ({rollup:.1} spans here) the optimum moves out from the sheet's {} % \
         overlap to the rolled-up {} %, continuously.\n\n",
        beyond.first().map_or(f64::NAN, |r| r.dx),
        (1000.0 * off).ceil() / 10.0,
        descent.last().map_or(f64::NAN, |r| r.dx),
        sheets_overlap(rows),
        range_of(beyond.iter().map(|r| r.overlap), pct),
    )
}

/// The F-16-like trailer's sweet-spot ellipses at its optimum 3 spans
/// behind, in `wake` (`paper::wakes::f16_sweet_spot`), in metres.
fn sweet_spot_outlines(
    wake: formation_drag::geometry::Wake,
) -> Result<Vec<crate::plot::Region>, formation_drag::advice::AdviceError> {
    let (at, spot) = formation_drag::paper::wakes::f16_sweet_spot(wake, 3.0)?;
    Ok(spot
        .levels
        .iter()
        .map(|l| crate::plot::Region {
            label: format!("{:.0} %", 100.0 * l.keep),
            shape: crate::plot::Shape::Ellipse {
                centre: (at[0], at[1]),
                semi: l.ellipse,
                first: (l.axes[0][0], l.axes[0][1]),
            },
        })
        .collect())
}

/// Writes the report and returns a one-line summary.
pub fn run(out: &Path, step: f64) -> Result<String, CliError> {
    if !(1e-3..=0.5).contains(&step) {
        return Err(CliError::Usage(format!(
            "--step must be from 0.001 to 0.5 chord, got {step}"
        )));
    }
    let mut md = String::new();
    let _ = writeln!(md, "# The paper's results, recomputed\n");
    let _ = writeln!(
        md,
        "Generated by `formation-drag paper` (Δz scan step {step} chord, refined by a parabola).\n"
    );
    table1_section(&mut md, step)?;
    free_section(&mut md)?;
    ground_sections(&mut md)?;
    let _ = writeln!(md, "\n## Fig. 7: AR 2 delta wing\n");
    let _ = writeln!(md, "| α (°) | C_L, this lattice | Polhamus potential term |");
    let _ = writeln!(md, "|---|---|---|");
    for (a, cl, p) in fig7(&[2.0, 5.0, 10.0, 15.0, 20.0]).map_err(solve_fail)? {
        let _ = writeln!(md, "| {a} | {cl:.4} | {p:.4} |");
    }
    figures(out, &mut md)?;
    wakes(out, &mut md)?;
    super::paper_flight_tests::section(&mut md)?;
    let path = super::write_file(out, "report.md", &md)?;
    // In full: the default `out/paper` is under wherever the command ran.
    let path = std::path::absolute(&path).unwrap_or(path);
    Ok(format!("wrote {} and the figures beside it\n", path.display()))
}

/// A failed solve of the report's own cases.
fn solve_fail(source: formation_drag::SolveError) -> CliError {
    CliError::Solve {
        path: "paper".into(),
        source,
    }
}

/// Table 1 at Δy = 5 with each model, `step` the Δz scan's, and what it
/// shows.
fn table1_section(md: &mut String, step: f64) -> Result<(), CliError> {
    let models = [
        ModelVariant::paper(60),
        ModelVariant::paper(120),
        ModelVariant::paper(240),
        ModelVariant::cored(),
    ];
    let rows = table1(&models, step).map_err(solve_fail)?;
    let _ = writeln!(
        md,
        "## Table 1: Δy = 5, each trailer's optimum Δz and minimum C_D/C_D,s\n"
    );
    let _ = writeln!(
        md,
        "| α₁ | Δx | model | Δz_opt | trailer min | formation total there | paper Δz_opt | paper min | −(Δx+1) tan α₁ |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
    for r in &rows {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.3} | {:.4} | {:.4} | {:.2} | {:.2} | {:.3} |",
            r.alpha_deg,
            r.dx,
            r.model,
            r.dz_opt,
            r.trailer_ratio,
            r.total_ratio,
            r.paper_dz_opt,
            r.paper_ratio,
            r.wake_dz
        );
    }
    md.push_str(&table1_prose(&rows));
    Ok(())
}

/// What Table 1's `rows` show: the optima against the wake's height and
/// the paper's, the singular models' minima and their spread over N.
fn table1_prose(rows: &[Table1Row]) -> String {
    let singular: Vec<_> = rows.iter().filter(|r| !r.model.contains("core")).collect();
    let spread = singular
        .chunks(3)
        .map(|c| {
            c.iter().map(|r| r.trailer_ratio).fold(f64::MIN, f64::max)
                - c.iter().map(|r| r.trailer_ratio).fold(f64::MAX, f64::min)
        })
        .fold(0.0, f64::max);
    let worst_dz = rows.iter().map(|r| (r.dz_opt - r.wake_dz).abs()).fold(0.0, f64::max);
    let [lo, hi] = extent(singular.iter().map(|r| r.trailer_ratio));
    // How much smaller the paper's nonzero Δz_opt are than ours, per cent.
    let smaller = (rows.iter().filter(|r| r.paper_dz_opt != 0.0)).map(|r| 1.0 - r.paper_dz_opt / r.dz_opt);
    format!(
        "\n**What this shows.** Every optimum lies within {worst_dz:.3} chord of −(Δx+1) tan α₁, where the leader's \
         chord-wake legs cross the trailers' quarter-chord line; the paper's Δz_opt are {} % smaller in magnitude. \
         The minimum ratios of the paper's own model (singular, uniform, N = 60 to 240) are {lo:.2}–{hi:.2}, and move \
         by at most {spread:.4} between N = 60 and 240 at these Δy = 5 positions; the cored model gives higher \
         minima still. None comes near the paper's 0.27–0.45, while AVL on the same lattice gives about 0.6 to 0.85. \
         The singular artefact is real but local: a trailer whose control or force points fall a fraction of a strip \
         from the leader's legs gets a drag set by that fraction (`tests/model/wake_plane_trap.rs`: Δy = 7.85 gives 0.58, \
         0.76 and 1.37 at N = 60, 120 and 240, as AVL does with one component, and negative values with cosine \
         spacing). At the Table 1 positions the trailers' nodes, not their control points, lie on the legs, and the \
         artefact is small. So the mesh artefact makes numbers like the paper's only at special positions, and the \
         paper's Table 1 is not reproduced at Δy = 5 by its own model on this lattice. What does reproduce its \
         minima is the optimum over Δy as well (next table).\n\n",
        range_of(smaller, pct0)
    )
}

/// Table 1 with Δy free (the advice's trim turning the normals), and how
/// far the geometric trim's ratios are from it.
fn free_section(md: &mut String) -> Result<(), CliError> {
    let _ = writeln!(md, "### Table 1 with Δy free\n");
    let free_at = |rotation| {
        formation_drag::paper::table1_free(60, rotation).map_err(|source| CliError::Advice {
            path: "paper".into(),
            source,
        })
    };
    let free = free_at(TrimRotation::Normals)?;
    md.push_str(&free_intro(&free, &free_at(TrimRotation::Geometry)?));
    let _ = writeln!(
        md,
        "| α₁ | Δx | Δy_opt | Δz_opt | trailer min | paper min (at Δy = 5) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for r in &free {
        let _ = writeln!(
            md,
            "| {} | {} | {:.3} | {:.3} | {:.4} | {:.2} |",
            r.alpha_deg, r.dx, r.dy, r.dz, r.ratio, r.paper_ratio
        );
    }
    let _ = writeln!(
        md,
        "\nWith Δy free the trailers move out to a small tip overlap, and there the model's minima come close to the \
         paper's Table 1 values. Whether the paper's Δy is measured otherwise than between the planes of symmetry (its \
         text says it is), or its optimiser moved Δy too, cannot be told from the text.\n"
    );
    Ok(())
}

/// The Δy-free table's introduction: how far the `free` ratios (the trim
/// turning the normals) are from the `geometric` trim's.
fn free_intro(free: &[FreeOptimum], geometric: &[FreeOptimum]) -> String {
    let gap = (free.iter().zip(geometric)).fold(0.0, |m: f64, (a, b)| m.max((a.ratio - b.ratio).abs()));
    format!(
        "Each trailer optimises its own drag over Δy and Δz (advice SQP, core 0.25 c, N = 60 cosine, the trim turning \
         the normals: its ratios differ from the geometric trim's by at most {gap:.0e}, below the mesh error), from Δy = 5 in \
         the wake plane:\n\n"
    )
}

/// Figs 11 and 16, in ground effect.
fn ground_sections(md: &mut String) -> Result<(), CliError> {
    let heights = [Some(0.5), Some(1.0), Some(2.0), Some(5.0), Some(10.0), Some(20.0), None];
    let _ = writeln!(
        md,
        "## Fig. 11: formation total against h₁ (Δx = 30, Δy = 5, Δz = 0, α₁ = 5°)\n"
    );
    let _ = writeln!(md, "| h₁ | paper's model (N = 120) | freestream wake, core 0.1 c |");
    let _ = writeln!(md, "|---|---|---|");
    let paper_model = fig11(ModelVariant::paper(120), &heights).map_err(solve_fail)?;
    let physical = fig11(
        ModelVariant {
            wake: formation_drag::geometry::Wake::Freestream,
            ..ModelVariant::cored()
        },
        &heights,
    )
    .map_err(solve_fail)?;
    for ((h, a), (_, b)) in paper_model.iter().zip(&physical) {
        let h = h.map(|v| v.to_string()).unwrap_or_else(|| "∞".into());
        let _ = writeln!(md, "| {h} | {a:.4} | {b:.4} |");
    }
    md.push_str(&fig11_prose(FIG11_ALPHA_DEG, FIG11_DX));
    let _ = writeln!(md, "## Fig. 16: C_L(h)/C_L(OGE) of the cambered wing\n");
    md.push_str(&fig16_intro(fig16_oge().map_err(solve_fail)?));
    let _ = writeln!(md, "| h/c | α = −1° | α = −5° |");
    let _ = writeln!(md, "|---|---|---|");
    for (h, a, b) in fig16(&[0.1, 0.2, 0.3, 0.5, 1.0, 2.0, 5.0]).map_err(solve_fail)? {
        let _ = writeln!(md, "| {h} | {a:.4} | {b:.4} |");
    }
    let _ = writeln!(
        md,
        "\nDownforce grows towards the ground, as in the paper. Our copy of the paper is text only, so its curves are \
         not digitised here. Below h/c ≈ 0.3 a single chordwise panel, whose image vortex is then closer than a \
         chord, cannot represent the channel flow under the wing and the ratio grows without bound; the paper \
         itself attributes its differences from experiment there to viscosity and free-stream turbulence.\n"
    );
    Ok(())
}

/// Fig. 11's paragraph for the leader at `alpha_deg` and trailers `dx`
/// chords behind its trailing edge: where its chord-wake legs reach the
/// ground, and the height below which they do so before the trailers.
fn fig11_prose(alpha_deg: f64, dx: f64) -> String {
    let slope = alpha_deg.to_radians().tan();
    format!(
        "\nThe paper gives 0.87 at h₁ → ∞. With the chord wake the leader's legs reach the ground {:.1} h₁ downstream: for \
         h₁ < {:.1} they pass under the ground before the trailers, which the solver reports as a warning.\n\n",
        1.0 / slope,
        (dx + 1.0) * slope
    )
}

/// Fig. 16's introduction: the zero-lift angle and the out-of-ground C_L
/// it gives this lattice (`oge`, at [`FIG16_PAPER_OGE`]'s incidences),
/// said to be the paper's when they read the same.
fn fig16_intro(oge: [f64; 2]) -> String {
    let minus = |x: String| x.replace('-', "−");
    let cl = |x: f64| minus(format!("{x:.3}"));
    let [(a1, p1), (a5, p5)] = FIG16_PAPER_OGE.map(|(a, p)| (minus(a.to_string()), cl(p)));
    let [o1, o5] = oge.map(cl);
    let gives = if [&o1, &o5] == [&p1, &p5] {
        format!("the paper's C_L(OGE) of {o1} at α = {a1}° and {o5} at {a5}°")
    } else {
        format!("C_L(OGE) = {o1} at α = {a1}° and {o5} at {a5}° (the paper's: {p1} and {p5})")
    };
    format!("AR 10 rectangular, zero-lift angle {FIG16_ZERO_LIFT_DEG}°, which gives this lattice {gives}.\n\n")
}

#[cfg(test)]
mod tests {
    //! The prose's figures are the computed values: each paragraph, given
    //! values unlike today's report, writes those.

    use super::*;
    use crate::cli::prose::writes;
    use formation_drag::geometry::Wake;

    fn optimum(wake: Wake, dx: f64, overlap: f64, dz: f64, ratio: f64) -> WakeOptimum {
        WakeOptimum {
            case: "pair, wing".into(),
            wake,
            dx,
            overlap,
            dz,
            ratio,
        }
    }

    fn descent_row(dx: f64, overlap: f64, dz: f64, gap: f64, ratio: f64) -> DescentRow {
        DescentRow {
            dx,
            overlap,
            dz,
            vortex_dz: dz - 0.02,
            theory_dz: dz - 0.02 - gap,
            ratio,
        }
    }

    /// The F-16 table's rows at 2 and 10 spans, and a descent whose rows
    /// beyond a roll-up distance of 2.5 spans ride 2.0 % above the vortex.
    fn wakes_case() -> (Vec<WakeOptimum>, Vec<DescentRow>) {
        let rows = vec![
            optimum(Wake::Chord, 2.0, 0.11, -0.21, 0.3),
            optimum(Wake::Freestream, 2.0, 0.12, -0.023, 0.3),
            optimum(Wake::Rollup, 2.0, 0.14, -0.05, 0.1),
            optimum(Wake::Chord, 10.0, 0.11, -0.81, 0.3),
            optimum(Wake::Freestream, 10.0, 0.12, -0.023, 0.3),
            optimum(Wake::Rollup, 10.0, 0.147, -0.15, 0.05),
        ];
        let descent = vec![
            descent_row(1.0, 0.12, -0.022, 0.0, 0.2),
            descent_row(2.0, 0.14, -0.042, 0.001, 0.1),
            descent_row(4.0, 0.147, -0.062, 0.0036, 0.05),
            descent_row(8.0, 0.147, -0.102, 0.002, 0.05),
        ];
        (rows, descent)
    }

    #[test]
    fn the_wakes_paragraphs_write_their_rows() {
        let (rows, descent) = wakes_case();
        let core = |ratio| CoreRow {
            core: 0.05,
            optimum: optimum(Wake::Rollup, 6.0, 0.147, -0.1, ratio),
            roll: 0.0,
        };
        let differ = differ_prose(&rows, &descent, &[core(0.25)], 2.5);
        writes(
            &differ,
            &[
                "the sheets at 11–12 % overlap",
                "wake at about 14.7 %",
                "stays 2.3 % of the span below",
                "21 % at 2 spans, 81 % at 10.",
                "from about 1.5 to 5 spans",
                "7.7 % of the span too deep at 10 spans)",
                "at 2 and 4 spans the rolled-up optimum",
                "gives the most, and 75.0 % of the induced drag at 6 spans with a 5 % core.",
            ],
        );
        let differ = differ_prose(&rows, &descent, &[core(-0.1)], 2.5);
        writes(&differ, &["and more than the whole induced drag at 6 spans"]);
        writes(
            &descent_prose(&rows, &descent, 2.5),
            &[
                "rides a constant 2.0 % of the span above the vortex from 4 spans on",
                "within 0.4 % of the span of the theory's line out to 8 spans",
                "roll-up distance (2.5 spans here)",
                "from the sheet's 11–12 % overlap to the rolled-up 14.7 %",
            ],
        );
        let mut varying = descent.clone();
        varying[3].dz += 0.003;
        writes(
            &descent_prose(&rows, &varying, 2.5),
            &["rides 2.0–2.3 % of the span above"],
        );
    }

    #[test]
    fn the_fig8_paragraph_writes_the_fields_least() {
        // A 3 × 3 field: the wake-plane row (Δz = −6) holds the lowest.
        let mut t = Table {
            columns: ["dy", "dz", "total_cd_ratio"].map(String::from).to_vec(),
            rows: Vec::new(),
            failures: Vec::new(),
        };
        for (dy, dz, v) in [
            (8.0, -6.5, 0.71),
            (8.0, -6.0, 0.3),
            (8.0, -5.5, 0.8),
            (9.0, -6.5, 0.66),
            (9.0, -6.0, f64::NAN),
            (9.0, -5.5, 0.9),
        ] {
            t.rows.push(vec![dy, dz, v]);
        }
        writes(
            &fig8_prose(&t, 8.2, [30.0, 33.0]),
            &[
                "at about 8° for",
                "is 4.5–5 m below it",
                "the lowest, 0.3000 at Δy = 8 m, is one",
                "least is about 0.66, near Δy ≈ 9–10 m",
            ],
        );
    }

    #[test]
    fn the_table1_paragraphs_write_their_rows() {
        let row = |model: &str, dz_opt: f64, paper_dz_opt: f64, trailer_ratio: f64| Table1Row {
            alpha_deg: 5.0,
            dx: 30.0,
            model: model.into(),
            dz_opt,
            trailer_ratio,
            total_ratio: 0.7,
            paper_dz_opt,
            paper_ratio: 0.27,
            wake_dz: -2.0,
        };
        let rows = [
            row("singular", -2.002, -1.6, 0.51),
            row("singular", -2.0, -1.6, 0.52),
            row("singular", -2.0, 0.0, 0.5312),
            row("core 0.1 c", -2.0, -1.5, 0.9),
        ];
        writes(
            &table1_prose(&rows),
            &[
                "within 0.002 chord",
                "are 20–25 % smaller",
                "are 0.51–0.53, and move by at most 0.0212 between",
            ],
        );
        let free = |ratio| FreeOptimum {
            alpha_deg: 5.0,
            dx: 30.0,
            dy: 9.0,
            dz: -2.0,
            ratio,
            paper_ratio: 0.27,
        };
        writes(
            &free_intro(&[free(0.3), free(0.4)], &[free(0.3002), free(0.4)]),
            &["by at most 2e-4, below"],
        );
    }

    #[test]
    fn the_ground_paragraphs_write_their_figures() {
        writes(
            &fig11_prose(10.0, 20.0),
            &["reach the ground 5.7 h₁ downstream: for h₁ < 3.7 they"],
        );
        writes(
            &fig16_intro([-0.5784, -0.9136]),
            &["gives this lattice the paper's C_L(OGE) of −0.578 at α = −1° and −0.914 at −5°."],
        );
        writes(
            &fig16_intro([-0.59, -0.9136]),
            &["gives this lattice C_L(OGE) = −0.590 at α = −1° and −0.914 at −5° (the paper's: −0.578 and −0.914)."],
        );
    }
}
