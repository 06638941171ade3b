//! `formation-drag paper [--out DIR]`: recomputes the paper's results into
//! `DIR/report.md`, beside the paper's numbers.

use std::fmt::Write as _;
use std::path::Path;

use super::CliError;
use formation_drag::paper::{FIG16_ZERO_LIFT_DEG, ModelVariant, TABLE1, fig7, fig11, fig16, table1, three_wings};
use formation_drag::scene::Scene;
use formation_drag::sweep::{Axis, Param, sweep};

/// Writes `name.svg` (and `name.csv`) of a sweep into `out`, linked from
/// the report, in root chords (`unit` `c`, the paper's cases) or metres.
fn figure(
    out: &Path,
    md: &mut String,
    name: &str,
    caption: &str,
    scene: &Scene,
    axes: &[Axis],
) -> Result<(), CliError> {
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
) -> Result<(), CliError> {
    let t = sweep(scene, axes, &|| {}).map_err(|e| CliError::Sweep(e.to_string()))?;
    let figure = super::sweep::Figure {
        title: caption,
        unit,
        now: super::sweep::current(scene, axes),
        regions,
    };
    super::sweep::write_outputs(&t, axes.len(), &figure, out, name)?;
    let _ = writeln!(md, "![{caption}]({name}.svg)\n");
    Ok(())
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
    figure(out, md, "fig8", caption, &fa18, &axes)?;
    let _ = writeln!(
        md,
        "The leader flies at about 10° for C_L = 0.58, so its chord wake is 5.5–6 m below it at the trailer. Along that \
         row the singular model speckles: isolated points far below and above their neighbours, and one singular \
         system (a hole). That is the wake-plane artefact in the paper's own model. The plot circles the isolated speckles and leaves \
         them out of its minimum (the lowest, 0.4757 at Δy = 7.25 m, is one): the minimum marked, 0.577 near \
         Δy ≈ 10.25 m, is on the wake-plane row itself, and off that row the field's least is about 0.61, near \
         Δy ≈ 10–11 m (a small tip overlap). The paper's curve A, total 0.4, is from flight data.\n"
    );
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

/// The F/A-18 pair of Fig. 8: trapezoidal wings (b = 11.34 m, c_r = 4.04 m,
/// c_t = 1.68 m, Λ_c/4 = 20°) on their own area (32.43 m²), C_L = 0.58,
/// quarter chords 3b apart, chord wake, 40 strips.
const FA18: &str = "wake: chord\nsurfaces:\n  - {id: lead, span: 11.34, root_chord: 4.04, taper: 0.415842, sweep_deg: 20, panels: 40, alpha_deg: 5, cl_target: 0.58}\n  - {id: wing, span: 11.34, root_chord: 4.04, taper: 0.415842, sweep_deg: 20, panels: 40, alpha_deg: 5, position: [34.02, 10, 0]}\n";

/// The five-wing V of Figs 9–10 (Δx₁ = Δx₂ = 10, Δz = 0, α₁ = 5°), 40 strips.
const FIVE: &str = "wake: chord\nsurfaces:\n  - {id: lead, span: 10, root_chord: 1, panels: 40, spacing: uniform, alpha_deg: 5}\n  - {id: left1, span: 10, root_chord: 1, panels: 40, spacing: uniform, alpha_deg: 5, position: [11, -5, 0]}\n  - {id: right1, span: 10, root_chord: 1, panels: 40, spacing: uniform, alpha_deg: 5, position: [11, 5, 0]}\n  - {id: left2, span: 10, root_chord: 1, panels: 40, spacing: uniform, alpha_deg: 5, position: [22, -10, 0]}\n  - {id: right2, span: 10, root_chord: 1, panels: 40, spacing: uniform, alpha_deg: 5, position: [22, 10, 0]}\n";

/// A percentage of the span.
fn pct(x: f64) -> String {
    format!("{:.1}", 100.0 * x)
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
         (the F-16's published wing data; A = 3.2), 40 cosine strips, C_L = {F16_CL}. The flight test (AFIT, two \
         F-16s) found savings from {} to {} % span overlap and {} to {} % of the span below the leader; its \
         vortex-lattice study (HASC95, trimmed in roll and yaw) put the best point at {} % overlap.\n",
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
    let _ = writeln!(
        md,
        "\n**Where and why they differ.** Every wake puts the trailer's wing tip a little inboard of the leader's: the \
         sheets at 9 % overlap, inside the region's low end, where the leader's tip legs are; the rolled-up wake at \
         about 13.6 %, on the vortex-lattice study's 13.5 %, because its vortex sits at the half sheet's centroid, \
         inboard of the tip. In height they part. The freestream sheet never descends: its optimum stays 1.1 % of the \
         span below the leader at every spacing, above the region. The chord sheet descends along the leader's chord, \
         too steeply: 14 % at 2 spans, 70 % at 10. The rolled-up wake descends at Γ₀/(2π b′): inside the measured \
         3.2–7.3 % from about 1.5 to 4 spans, deeper beyond (the depth column of the table: 1.4 % of the span too \
         deep at 5 spans, 9.4 % at 10). The flight test's spacing is not given with its figures here, so its depths \
         cannot be put at one Δx; at 2 and 3 spans the rolled-up optimum is inside the region on both axes, and the \
         maps below (Δx = 3 spans) draw the region. The savings are the model's \
         ideal, wing-alone, untrimmed in roll: the rolled-up wake's concentrated vortex gives the most, and more than \
         the whole induced drag at 5 spans with a 5 % core. That saving is set by the core (next table), the position \
         is not.\n"
    );
    let _ = writeln!(
        md,
        "The rolled-up optimum at 5 spans against the rolled-up pair's core radius:\n"
    );
    let _ = writeln!(
        md,
        "| core (% span) | overlap (% span) | below (% span) | trailer C_D/C_D,s | rolling moment C_l |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    for r in core_sensitivity(&[0.025, 0.05, 0.0775, 0.1, 0.15]).map_err(fail)? {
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
    let _ = writeln!(
        md,
        "\nAt 1.1 spans the sheet has hardly begun to roll up (the roll-up distance is about 6.7 spans at this C_L), so \
         the three wakes agree within a few per cent; the rolled-up wake's legs, already converging, give a little \
         more.\n"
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
    for r in descent(&[1.0, 2.0, 3.0, 5.0, 10.0, 20.0, 40.0]).map_err(fail)? {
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
    let _ = writeln!(
        md,
        "\nThe optimum rides a constant 1.5 % of the span above the vortex from 3 spans on; the vortex is within 0.3 % of \
         the span of the theory's line out to 40 spans (the model's Γ₀ and b′ are the lattice's, not the elliptic \
         ideal's). Inside the roll-up distance (2.2 spans here) the optimum moves out from the sheet's 9 % overlap to \
         the rolled-up 13.6 %, continuously.\n"
    );
    Ok(())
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
    let fail = |source| CliError::Solve {
        path: "paper".into(),
        source,
    };
    let models = [
        ModelVariant::paper(60),
        ModelVariant::paper(120),
        ModelVariant::paper(240),
        ModelVariant::cored(),
    ];
    let rows = table1(&models, step).map_err(fail)?;
    let mut md = String::new();
    let _ = writeln!(md, "# The paper's results, recomputed\n");
    let _ = writeln!(
        md,
        "Generated by `formation-drag paper` (Δz scan step {step} chord, refined by a parabola).\n"
    );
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
    let singular: Vec<_> = rows.iter().filter(|r| !r.model.contains("core")).collect();
    let spread = singular
        .chunks(3)
        .map(|c| {
            c.iter().map(|r| r.trailer_ratio).fold(f64::MIN, f64::max)
                - c.iter().map(|r| r.trailer_ratio).fold(f64::MAX, f64::min)
        })
        .fold(0.0, f64::max);
    let worst_dz = rows.iter().map(|r| (r.dz_opt - r.wake_dz).abs()).fold(0.0, f64::max);
    let (lo, hi) = singular
        .iter()
        .map(|r| r.trailer_ratio)
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    let _ = writeln!(
        md,
        "\n**What this shows.** Every optimum lies within {worst_dz:.3} chord of −(Δx+1) tan α₁, where the leader's \
         chord-wake legs cross the trailers' quarter-chord line; the paper's Δz_opt are 9–11 % smaller in magnitude. \
         The minimum ratios of the paper's own model (singular, uniform, N = 60 to 240) are {lo:.2}–{hi:.2}, and move \
         by at most {spread:.4} between N = 60 and 240 at these Δy = 5 positions; the cored model gives higher \
         minima still. None comes near the paper's 0.27–0.45, while AVL on the same lattice gives about 0.6 to 0.85. \
         The singular artefact is real but local: a trailer whose control or force points fall a fraction of a strip \
         from the leader's legs gets a drag set by that fraction (`tests/model/wake_plane_trap.rs`: Δy = 7.85 gives 0.58, \
         0.76 and 1.37 at N = 60, 120 and 240, as AVL does with one component, and negative values with cosine \
         spacing). At the Table 1 positions the trailers' nodes, not their control points, lie on the legs, and the \
         artefact is small. So the mesh artefact makes numbers like the paper's only at special positions, and the \
         paper's Table 1 is not reproduced at Δy = 5 by its own model on this lattice. What does reproduce its \
         minima is the optimum over Δy as well (next table).\n"
    );
    let _ = writeln!(md, "### Table 1 with Δy free\n");
    let _ = writeln!(
        md,
        "Each trailer optimises its own drag over Δy and Δz (advice SQP, core 0.25 c, N = 60 cosine, the trim turning \
         the normals: its ratios differ from the geometric trim's by at most 6e-4, below the mesh error), from Δy = 5 in \
         the wake plane:\n"
    );
    let _ = writeln!(
        md,
        "| α₁ | Δx | Δy_opt | Δz_opt | trailer min | paper min (at Δy = 5) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    let free =
        formation_drag::paper::table1_free(60, formation_drag::solve::TrimRotation::Normals).map_err(|source| {
            CliError::Advice {
                path: "paper".into(),
                source,
            }
        })?;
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
    let heights = [Some(0.5), Some(1.0), Some(2.0), Some(5.0), Some(10.0), Some(20.0), None];
    let _ = writeln!(
        md,
        "## Fig. 11: formation total against h₁ (Δx = 30, Δy = 5, Δz = 0, α₁ = 5°)\n"
    );
    let _ = writeln!(md, "| h₁ | paper's model (N = 120) | freestream wake, core 0.1 c |");
    let _ = writeln!(md, "|---|---|---|");
    let paper_model = fig11(ModelVariant::paper(120), &heights).map_err(fail)?;
    let physical = fig11(
        ModelVariant {
            wake: formation_drag::geometry::Wake::Freestream,
            ..ModelVariant::cored()
        },
        &heights,
    )
    .map_err(fail)?;
    for ((h, a), (_, b)) in paper_model.iter().zip(&physical) {
        let h = h.map(|v| v.to_string()).unwrap_or_else(|| "∞".into());
        let _ = writeln!(md, "| {h} | {a:.4} | {b:.4} |");
    }
    let _ = writeln!(
        md,
        "\nThe paper gives 0.87 at h₁ → ∞. With the chord wake the leader's legs reach the ground 11.4 h₁ downstream: for \
         h₁ < 2.7 they pass under the ground before the trailers, which the solver reports as a warning.\n"
    );
    let _ = writeln!(md, "## Fig. 16: C_L(h)/C_L(OGE) of the cambered wing\n");
    let _ = writeln!(
        md,
        "AR 10 rectangular, zero-lift angle {FIG16_ZERO_LIFT_DEG}°, which gives this lattice the paper's C_L(OGE) of −0.578 \
         at α = −1° and −0.914 at −5°.\n"
    );
    let _ = writeln!(md, "| h/c | α = −1° | α = −5° |");
    let _ = writeln!(md, "|---|---|---|");
    for (h, a, b) in fig16(&[0.1, 0.2, 0.3, 0.5, 1.0, 2.0, 5.0]).map_err(fail)? {
        let _ = writeln!(md, "| {h} | {a:.4} | {b:.4} |");
    }
    let _ = writeln!(
        md,
        "\nDownforce grows towards the ground, as in the paper. Our copy of the paper is text only, so its curves are \
         not digitised here. Below h/c ≈ 0.3 a single chordwise panel, whose image vortex is then closer than a \
         chord, cannot represent the channel flow under the wing and the ratio grows without bound; the paper \
         itself attributes its differences from experiment there to viscosity and free-stream turbulence.\n"
    );
    let _ = writeln!(md, "\n## Fig. 7: AR 2 delta wing\n");
    let _ = writeln!(md, "| α (°) | C_L, this lattice | Polhamus potential term |");
    let _ = writeln!(md, "|---|---|---|");
    for (a, cl, p) in fig7(&[2.0, 5.0, 10.0, 15.0, 20.0]).map_err(fail)? {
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
