//! The flight-test section of `formation-drag paper`
//! ([`formation_drag::paper::flight_tests`]): the pairs' data with their
//! sources, the model's trimmed predictions beside the measured savings,
//! and what the difference takes.

use std::fmt::Write as _;

use super::CliError;
use formation_drag::paper::flight_tests::{
    CORE, FLIGHT_TESTS, FlightTest, HASC95, Prediction, SIGMAS, hasc95_comparison, predictions,
};

/// A fraction as a percentage, one decimal.
fn pct(x: f64) -> String {
    format!("{:.1}", 100.0 * x)
}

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
    let _ = writeln!(
        md,
        "\n**The target is missed.** The trimmed, rolled-up saving lies above every measured band: by about 2× at \
         fingertip spacing (F-16, F/A-18) and 3× in trail (C-17 at 24 spans, C-20A at 51). Holding the wings level \
         costs 0.5–3 points of it (the untrimmed column); it does not close the gap. What closes it:\n\n\
         - **Station keeping, at fingertip spacing.** The 90 % region is about ±4 % of the span deep and ±8 % wide: \
         a trailer that wanders by σ = 14–17 % of the span about its best point keeps what the fighter tests \
         measured. Binetti et al. found that a 10 %-of-span error halves the benefit; the model keeps more than half \
         at 10 % in every direction (its 50 % region is ±14–15 % deep, ±21 % wide), so it is 1.5–2× as tolerant. \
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
         The position of the optimum agrees: 16–17 % tip overlap and 5–6 % of the span below the leader at fingertip \
         spacing, inside the F-16 test's region (7.9–19.9 % overlap, 3.2–7.3 % below), and the HASC95 study trimmed \
         in roll and yaw found the F-16 pair's saving 16 / 21 / 34 % at 300 / 271 / 211 kt: an inviscid model of the \
         same kind, also above the measured 12–13 %.\n"
    );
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
    let _ = writeln!(
        md,
        "\nThe wing alone saves 1.2–1.4× what the whole aircraft does, more as C_L grows: the tails and fuselage in \
         the vortex and the yaw trim, which HASC95 has and this model has not, take 3–14 points. Both inviscid models \
         are above the flight test.\n"
    );
    Ok(())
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
