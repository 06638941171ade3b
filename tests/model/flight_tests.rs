//! The flight-test comparison of `formation-drag paper`
//! (`formation_drag::paper::flight_tests`): its figures are the sources'
//! own, and the model's trimmed, rolled-up saving either falls in each
//! test's measured band or is brought into it by a station-keeping error
//! no larger than the one Binetti et al. found to halve the benefit.

use formation_drag::geometry::Wake;
use formation_drag::paper::flight_tests::{FLIGHT_TESTS, HASC95, hasc95_comparison, predictions};

const FT: f64 = 0.3048;

/// The published figures, from the units the sources give them in.
#[test]
fn the_figures_are_the_sources() {
    let [f16, fa18, c17, g3] = FLIGHT_TESTS;
    // Each figure, what the source gives (in its units), the tolerance.
    let figures = [
        (f16.area.value, 300.0 * FT * FT, 0.01, "F-16 area, 300 ft²"),
        (fa18.area.value, 400.0 * FT * FT, 0.01, "F/A-18 area, 400 ft²"),
        (fa18.span.value, 37.5 * FT, 0.01, "F/A-18 span, 37.5 ft"),
        (c17.area.value, 3800.0 * FT * FT, 0.1, "C-17 area, 3,800 ft²"),
        (
            c17.span.value,
            (169.0 + 10.0 / 12.0) * FT,
            0.02,
            "C-17 span, 169 ft 10 in",
        ),
        (g3.area.value, 934.6 * FT * FT, 0.01, "G-III area, 934.6 ft²"),
        (
            g3.span.value,
            (77.0 + 10.0 / 12.0) * FT,
            0.01,
            "G-III span, 77 ft 10 in",
        ),
        // NASA AFF: M 0.56 at 25,000 ft, 55 ft nose to tail (a 56 ft
        // aircraft).
        (fa18.mach.value, 0.56, 0.0, "AFF Mach"),
        (fa18.altitude.value, 25_000.0 * FT, 1.0, "AFF altitude"),
        (fa18.dx.value, (55.0 + 56.0) * FT / fa18.span.value, 0.01, "AFF spacing"),
        // 4,000 ft in trail.
        (c17.dx.value, 4000.0 * FT / c17.span.value, 0.05, "C-17 spacing"),
        (g3.dx.value, 4000.0 * FT / g3.span.value, 0.05, "C-20A spacing"),
        // The F-16's lift at 11 t, Mach 0.6 and 7.6 km: the 0.40 of the
        // wakes comparison (`paper::wakes`).
        (f16.cl(), 0.40, 0.01, "F-16 C_L"),
    ];
    for (got, want, tol, what) in figures {
        assert!((got - want).abs() <= tol, "{what}: {got} against {want}");
    }
    // The measured bands as the sources state them.
    // 12-13 % ± 7 %.
    let f16_band = [0.12 - 0.07, 0.13 + 0.07];
    assert!(
        (0..2).all(|i| (f16.measured[i] - f16_band[i]).abs() < 1e-12),
        "{:?}",
        f16.measured
    );
    assert_eq!(fa18.measured, [0.12, 0.18]);
    assert_eq!(c17.measured, [0.068, 0.10]);
    assert_eq!(g3.measured, [0.035, 0.08]);
}

/// What the report says of the comparison, checked: the trimmed, rolled-up
/// saving misses every band, from above; the roll trim costs a little of
/// it; a station-keeping scatter of 0.14-0.25 span or a far-wake core of
/// 19-36 % of the span would bring it into the band; and the model's
/// contour of the C-20A's measured 8 % is narrower than Hanson et al.'s.
#[test]
fn the_rolled_up_saving_is_above_every_band_by_what_the_report_says() {
    let rows = predictions().unwrap();
    for (test, pair) in FLIGHT_TESTS.iter().zip(rows.chunks(2)) {
        let [sheet, rolled] = pair else { unreachable!() };
        assert_eq!((sheet.wake, rolled.wake), (Wake::Freestream, Wake::Rollup));
        println!("{}: {sheet:?}\n{rolled:?}", test.name);
        for r in pair {
            // Holding the wings level costs 0.5-3 points of the saving.
            let cost = r.saving_untrimmed - r.saving;
            assert!((0.005..0.03).contains(&cost), "{}: roll trim costs {cost}", test.name);
            assert!(
                r.aileron_deg > 1.0 && r.aileron_deg < 6.0,
                "{}: {}°",
                test.name,
                r.aileron_deg
            );
            // A scatter costs more as it grows.
            assert!(
                r.scatter.windows(2).all(|w| w[1] < w[0]) && r.scatter[0] < r.saving,
                "{r:?}"
            );
            // The 90 % spot inside the 50 % one; the stiff axis is Δz.
            assert!(r.spot[0][0] < r.spot[1][0] && r.spot[0][1] < r.spot[1][1], "{r:?}");
            assert!(r.spot_angle_deg.abs() < 10.0, "{r:?}");
        }
        // The rolled-up optimum at a tip overlap of 16-17 %, 5-6 % of the
        // span below the leader at fingertip spacing (the F-16 test's
        // region: 7.9-19.9 % overlap, 3.2-7.3 % below).
        assert!(
            (0.15..0.18).contains(&rolled.overlap),
            "{}: {}",
            test.name,
            rolled.overlap
        );
        // The report's sweet spot: 90 % of the saving within ±7-9 % of
        // the span in Δy and ±3.5-4.5 % in Δz, 50 % within ±20-22 % and
        // ±14-16 %.
        let [[l90, s90], [l50, s50]] = rolled.spot;
        assert!(
            (0.07..0.09).contains(&l90) && (0.035..0.045).contains(&s90),
            "{rolled:?}"
        );
        assert!((0.2..0.22).contains(&l50) && (0.14..0.16).contains(&s50), "{rolled:?}");
        let [lo, hi] = test.measured;
        assert!(
            rolled.saving > hi && sheet.saving > hi,
            "{}: {} in {lo}-{hi}",
            test.name,
            rolled.saving
        );
        let sigma = test.sigma_to_band(rolled).unwrap();
        assert!((0.13..0.26).contains(&sigma), "{}: σ {sigma}", test.name);
        let core = test.effective_core().unwrap().unwrap();
        assert!((0.18..0.37).contains(&core), "{}: core {core}", test.name);
        if let Some((_, [w_lo, _])) = test.contour {
            let w = rolled.contour_width.unwrap();
            assert!(w > 0.5 * w_lo && w < 0.7 * w_lo, "{}: contour {w} m", test.name);
        }
    }
}

/// Against AFIT's HASC95 study of the same pair (an inviscid lattice of the
/// whole aircraft, trimmed in roll and yaw): the model's wing-alone saving
/// is above it at every airspeed, by a factor that grows with C_L, from
/// 1.2 to 1.5.
#[test]
fn the_f16_saving_is_above_the_whole_aircraft_lattice_by_its_tails_and_yaw_trim() {
    let rows = hasc95_comparison().unwrap();
    for ((kt, cl, ours), (_, theirs)) in rows.iter().zip(HASC95) {
        let r = ours / theirs;
        println!("{kt} kt: C_L {cl:.3}, ours {ours:.3}, HASC95 {theirs}: {r:.2}×");
        assert!((1.1..1.5).contains(&r), "{kt} kt: {ours} against {theirs}");
    }
    assert!(rows.windows(2).all(|w| w[1].2 > w[0].2 && w[1].1 > w[0].1));
}
