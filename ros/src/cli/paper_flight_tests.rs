//! The flight-test section of `formation-drag paper`
//! ([`formation_drag::paper::flight_tests`]): the pairs' data with their
//! sources, the model's trimmed predictions beside the measured savings,
//! and what the difference takes.

use std::fmt::Write as _;

use super::CliError;
use super::prose::{extent, halves, pct, pct0, range, range_of};
use formation_drag::paper::flight_tests::{
    CORE, FLIGHT_TESTS, FlightTest, HASC95, Prediction, SIGMAS, hasc95_comparison, predictions,
};
use formation_drag::paper::wakes::{FLIGHT_TEST_BELOW, FLIGHT_TEST_OVERLAP};

/// Binetti et al.'s position error (spans) that halves the benefit.
const BINETTI_ERROR: f64 = 0.1;

/// Writes the section into `md`.
pub fn section(md: &mut String) -> Result<(), CliError> {
    let fail = |source| CliError::Advice {
        path: "paper (flight tests)".into(),
        source,
    };
    let rows = predictions().map_err(fail)?;
    let _ = writeln!(md, "\n## Against formation flight tests\n");
    let _ = writeln!(
        md,
        "Each aircraft is its wing alone (40 cosine strips), both trimmed in lift and roll (`trim: lift_and_roll`, \
         the outer 25 % of each semispan as aileron) to the test's C_L, with a drag polar C_D = C_D0 + C_Di. Total \
         drag stands for fuel flow: at one speed thrust balances drag, and the thrust-specific fuel consumption is \
         taken not to change in formation. The trailer flies where the advice puts it (its own drag; sheets' core 5 % \
         of the span), in the flat `freestream` sheet and in the `rollup` wake (core {} % of the span, no decay).\n",
        pct(CORE)
    );
    let _ = writeln!(md, "### The pairs\n");
    let _ = writeln!(md, "| pair | figure | value | source |");
    let _ = writeln!(md, "|---|---|---|---|");
    for t in &FLIGHT_TESTS {
        for (what, s) in [
            ("span (m)", t.span),
            ("area (m²)", t.area),
            ("taper", t.taper),
            ("quarter-chord sweep (°)", t.sweep_deg),
            ("mass (kg)", t.mass),
            ("Mach", t.mach),
            ("altitude (m)", t.altitude),
            ("C_D0", t.cd0),
            ("spacing (spans)", t.dx),
        ] {
            let _ = writeln!(md, "| {} | {what} | {} | {} |", t.name, s.value, s.source);
        }
        let _ = writeln!(md, "| {} | C_L (ISA) | {:.3} | W/(½ γ p M² S) |", t.name, t.cl());
        let _ = writeln!(
            md,
            "| {} | measured fuel saving | {}–{} % | {} |",
            t.name,
            pct(t.measured[0]),
            pct(t.measured[1]),
            t.measured_source
        );
    }
    predictions_table(md, &rows);
    effects(md, &rows).map_err(fail)?;
    Ok(())
}

/// The predictions beside the measured bands.
fn predictions_table(md: &mut String, rows: &[Prediction]) {
    let _ = writeln!(md, "\n### Predicted and measured\n");
    let _ = writeln!(
        md,
        "| pair | wake | overlap (% span) | below (% span) | aileron (°) | C_Di/C_Di,s | fuel saved, trimmed | untrimmed in roll | 90 % spot, long × short (± % span) | 50 % spot | measured |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|");
    for (r, t) in rows.iter().zip(FLIGHT_TESTS.iter().flat_map(|t| [t, t])) {
        let _ = writeln!(
            md,
            "| {} | {:?} | {} | {} | {:.2} | {:.3} | {} % | {} % | {} × {} | {} × {} | {}–{} % |",
            r.test,
            r.wake,
            pct(r.overlap),
            pct(-r.dz),
            r.aileron_deg,
            r.induced_ratio,
            pct(r.saving),
            pct(r.saving_untrimmed),
            pct(r.spot[0][0]),
            pct(r.spot[0][1]),
            pct(r.spot[1][0]),
            pct(r.spot[1][1]),
            pct(t.measured[0]),
            pct(t.measured[1])
        );
    }
}

/// What it would take to meet each band: the position scatter, the
/// far-wake core; and the measured contour's width.
fn effects(md: &mut String, rows: &[Prediction]) -> Result<(), formation_drag::advice::AdviceError> {
    let _ = writeln!(md, "\n### Where the model and the flights part, and by how much\n");
    let sig: Vec<String> = SIGMAS.iter().map(|s| format!("σ = {} % span", pct(*s))).collect();
    let _ = writeln!(
        md,
        "The rolled-up saving averaged over a Gaussian position error of the trailer (Δy and Δz, a 5 × 5 \
         Gauss–Hermite product of trimmed solves), the error σ that brings it to the measured band's top, and the \
         rolled-up vortices' core that does the same on its own:\n"
    );
    let _ = writeln!(
        md,
        "| pair | saving at the optimum | {} | σ to the band (% span) | core to the band (% span) |",
        sig.join(" | ")
    );
    let _ = writeln!(md, "|---|---|{}---|---|", "---|".repeat(SIGMAS.len()));
    let rolled = rows.iter().skip(1).step_by(2);
    let mut contour = String::new();
    for (t, r) in FLIGHT_TESTS.iter().zip(rolled) {
        let scatter: Vec<String> = r.scatter.iter().map(|s| format!("{} %", pct(*s))).collect();
        let _ = writeln!(
            md,
            "| {} | {} % | {} | {} | {} |",
            t.name,
            pct(r.saving),
            scatter.join(" | "),
            opt(t.sigma_to_band(r)),
            opt(t.effective_core()?)
        );
        contour += &contour_line(t, r);
    }
    md.push_str(&missed_prose(rows));
    let _ = write!(md, "{contour}");
    let _ = writeln!(
        md,
        "\nThe F-16 pair against AFIT's HASC95 study (the whole aircraft, an inviscid lattice trimmed in roll and \
         yaw; Morgan, AFIT/GAE/ENY/05-M13, 2005), at its three airspeeds (C_L from the estimated mass):\n"
    );
    let _ = writeln!(
        md,
        "| equivalent airspeed (kt) | C_L | this model, rolled-up, trimmed in roll | HASC95 | ratio |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|");
    for ((kt, cl, ours), (_, theirs)) in hasc95_comparison()?.iter().zip(HASC95) {
        let _ = writeln!(
            md,
            "| {kt} | {cl:.3} | {} % | {} % | {:.2} |",
            pct(*ours),
            pct(theirs),
            ours / theirs
        );
    }
    md.push_str(&hasc95_prose(&hasc95_comparison()?));
    Ok(())
}

/// The pairs flown at fingertip spacing (a few spans), not in trail.
fn fingertip(t: &FlightTest) -> bool {
    t.dx.value < 10.0
}

/// "The target is missed", from the predictions `rows` (each pair's
/// freestream row, then its rolled-up row): by how much, what the roll
/// trim costs, the sweet spots and the scatter that closes the gap at
/// fingertip spacing, and where the optimum is.
fn missed_prose(rows: &[Prediction]) -> String {
    let rolled: Vec<(&FlightTest, &Prediction)> = FLIGHT_TESTS.iter().zip(rows.iter().skip(1).step_by(2)).collect();
    let near = || rolled.iter().filter(|(t, _)| fingertip(t));
    let far = || rolled.iter().filter(|(t, _)| !fingertip(t));
    let times = |p: &[&(&FlightTest, &Prediction)]| {
        range_of(p.iter().map(|(t, r)| r.saving / t.measured[1]), |x| format!("{x:.0}"))
    };
    let trim = extent_points(rows.iter().map(|r| r.saving_untrimmed - r.saving));
    let spot = |k: usize, axis: usize| range_of(near().map(|(_, r)| r.spot[k][axis]), pct0);
    let [deep, wide] = [
        extent(near().map(|(_, r)| r.spot[1][1])),
        extent(near().map(|(_, r)| r.spot[1][0])),
    ];
    format!(
        "\n**The target is missed.** The trimmed, rolled-up saving lies above every measured band: by about {}× at \
         fingertip spacing (F-16, F/A-18) and {}× in trail (C-17 at 24 spans, C-20A at 51). Holding the wings level \
         costs {trim} points of it (the untrimmed column); it does not close the gap. What closes it:\n\n\
         - **Station keeping, at fingertip spacing.** The 90 % region is about ±{} % of the span deep and ±{} % wide: \
         a trailer that wanders by σ = {} % of the span about its best point keeps what the fighter tests \
         measured. Binetti et al. found that a {} %-of-span error halves the benefit; the model keeps more than half \
         at {} % in every direction (its 50 % region is ±{} % deep, ±{} % wide), so it is {}× as tolerant. \
         Pilots flew the fighter test points by hand; a position scatter of that size is the first cause.\n\
         - **The far wake, in trail.** At 24–51 spans the model's vortex is the rolled-up pair, frozen: no decay, no \
         meander, a 5 % core. The measured savings ask for a core of about a third of the span, or a scatter of a \
         quarter span, and the C-20A's measured contour is wider than the model's (below): the wake the trailer met \
         was more diffuse than a frozen pair. Vortex meander in turbulence, core growth and the leader's fuselage \
         and tail vortices are outside this model.\n\
         - **Not modelled, each a few points:** the trailer's yaw trim (rudder and sideslip in the vortex's \
         sidewash), its tails and fuselage in the vortex, the lift-dependent viscous drag (0 here: it dilutes the \
         saving), and a thrust-specific fuel consumption that rises as the engines throttle back (NASA's AFF \
         measured up to 20 % less drag for 18 % less fuel).\n\n\
         The position of the optimum agrees: {} % tip overlap and {} % of the span below the leader at fingertip \
         spacing, inside the F-16 test's region ({}–{} % overlap, {}–{} % below), and the HASC95 study trimmed \
         in roll and yaw found the F-16 pair's saving 16 / 21 / 34 % at 300 / 271 / 211 kt: an inviscid model of the \
         same kind, also above the measured 12–13 %.\n\n",
        times(&near().collect::<Vec<_>>()),
        times(&far().collect::<Vec<_>>()),
        spot(0, 1),
        spot(0, 0),
        range_of(near().filter_map(|(t, r)| t.sigma_to_band(r)), pct0),
        pct0(BINETTI_ERROR),
        pct0(BINETTI_ERROR),
        spot(1, 1),
        spot(1, 0),
        range(
            halves(deep[0] / BINETTI_ERROR, f64::round),
            halves(wide[1] / BINETTI_ERROR, f64::round)
        ),
        range_of(rolled.iter().map(|(_, r)| r.overlap), pct0),
        range_of(near().map(|(_, r)| -r.dz), pct0),
        pct(FLIGHT_TEST_OVERLAP[0]),
        pct(FLIGHT_TEST_OVERLAP[1]),
        pct(FLIGHT_TEST_BELOW[0]),
        pct(FLIGHT_TEST_BELOW[1]),
    )
}

/// `[lo, hi]` of fractions `values` as points (per cent), widened to whole
/// halves: "0.5–3" for 0.6 to 2.8.
fn extent_points(values: impl IntoIterator<Item = f64>) -> String {
    let [lo, hi] = extent(values.into_iter().map(|v| 100.0 * v));
    range(halves(lo, f64::floor), halves(hi, f64::ceil))
}

/// The HASC95 table's paragraph, from its rows `(knots, C_L, ours)` beside
/// [`HASC95`]: how much more the wing alone saves, in ratio and in points.
fn hasc95_prose(ours: &[(f64, f64, f64)]) -> String {
    let pairs = || ours.iter().zip(HASC95).map(|((_, _, o), (_, h))| (*o, h));
    format!(
        "\nThe wing alone saves {}× what the whole aircraft does, more as C_L grows: the tails and fuselage in \
         the vortex and the yaw trim, which HASC95 has and this model has not, take {} points. Both inviscid models \
         are above the flight test.\n\n",
        range_of(pairs().map(|(o, h)| o / h), |x| format!("{x:.1}")),
        range_of(pairs().map(|(o, h)| o - h), pct0)
    )
}

/// A percentage of the span, or a dash.
fn opt(x: Option<f64>) -> String {
    x.map_or_else(|| "–".into(), pct)
}

/// The model's width of a measured contour, where the test maps one.
fn contour_line(t: &FlightTest, r: &Prediction) -> String {
    let (Some((level, [lo, hi])), Some(w)) = (t.contour, r.contour_width) else {
        return String::new();
    };
    format!(
        "\n{}: the model's contour of {} % fuel saved is {:.1} m ({:.2} spans) across; Hanson et al. measured \
         {lo:.1}–{hi:.1} m ({:.2}–{:.2} spans): {:.1}–{:.1}× the model's.\n",
        t.name,
        pct(level),
        w,
        w / t.span.value,
        lo / t.span.value,
        hi / t.span.value,
        lo / w,
        hi / w
    )
}

#[cfg(test)]
mod tests {
    //! The section's prose figures are the predictions': given values
    //! unlike today's report, its paragraphs write those.

    use super::*;
    use crate::cli::prose::writes;
    use formation_drag::geometry::Wake;

    /// A prediction at `(overlap, depth)` saving `saving` (`trim` more
    /// untrimmed), its 90 % and 50 % spots `[long, short]`.
    fn prediction(wake: Wake, [overlap, depth]: [f64; 2], saving: f64, trim: f64, spot: [[f64; 2]; 2]) -> Prediction {
        Prediction {
            test: "pair",
            wake,
            cl: 0.4,
            overlap,
            dz: -depth,
            aileron_deg: 3.0,
            induced_ratio: 0.1,
            saving,
            spot,
            spot_angle_deg: 0.0,
            contour_width: None,
            saving_untrimmed: saving + trim,
            scatter: [0.5, 0.3, 0.15, 0.1],
        }
    }

    #[test]
    fn the_missed_target_paragraph_writes_the_predictions() {
        let sheet = prediction(Wake::Freestream, [0.12, 0.01], 0.3, 0.012, [[0.1, 0.05]; 2]);
        let rolled = [
            ([0.18, 0.07], 0.6, [[0.11, 0.05], [0.3, 0.16]]),
            ([0.19, 0.08], 0.72, [[0.12, 0.05], [0.3, 0.17]]),
            ([0.15, 0.2], 0.5, [[0.1, 0.05], [0.3, 0.2]]),
            ([0.15, 0.4], 0.4, [[0.1, 0.05], [0.3, 0.2]]),
        ];
        let rows: Vec<Prediction> = (rolled.iter())
            .flat_map(|&(at, saving, spot)| [sheet.clone(), prediction(Wake::Rollup, at, saving, 0.038, spot)])
            .collect();
        writes(
            &missed_prose(&rows),
            &[
                "by about 3–4× at fingertip spacing",
                "and 5× in trail",
                "costs 1–4 points of it",
                "about ±5 % of the span deep and ±11–12 % wide",
                "wanders by σ = 13–14 % of the span",
                "its 50 % region is ±16–17 % deep, ±30 % wide), so it is 1.5–3× as tolerant",
                "agrees: 15–19 % tip overlap and 7–8 % of the span below",
                "(7.9–19.9 % overlap, 3.2–7.3 % below)",
            ],
        );
    }

    #[test]
    fn the_hasc95_paragraph_writes_the_comparison() {
        let ours = [(300.0, 0.3, 0.24), (271.0, 0.3, 0.42), (211.0, 0.5, 0.68)];
        writes(
            &hasc95_prose(&ours),
            &["saves 1.5–2.0× what the whole aircraft does", "take 8–34 points"],
        );
    }
}
