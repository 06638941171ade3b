//! The model against four formation flight tests: where it puts the
//! trailer, what it predicts the trailer saves in total drag (fuel flow),
//! and how precisely it must fly, beside what was measured.
//!
//! **What is modelled.** Each aircraft is its wing alone: a straight
//! tapered lifting line of the type's published span, area and sweep (40
//! cosine strips), trimmed in lift and roll (`trim: lift_and_roll`, the
//! outer 25 % of each semispan as aileron), at the test's lift coefficient
//! from an estimated weight, Mach number and altitude (ISA). The drag polar
//! is `C_D = C_D0 + C_Di`: an estimated parasite drag, no lift-dependent
//! viscous term (it cancels to first order: the lift is held). Total drag
//! stands for fuel flow: at one speed thrust balances drag, and the
//! thrust-specific fuel consumption is taken not to change in formation.
//! The trailer is flown where the advice puts it (its own drag, cores 5 %
//! of the span), in two wakes: the flat `freestream` sheet and the
//! `rollup` wake (two vortices, core 5 % of the span, no decay).
//!
//! **Where it differs, and why.** Fuel-flow figures are averages over
//! minutes of station keeping, not the drag at the optimum: the trailer
//! wanders about the recommendation. [`Prediction::scatter`] gives the
//! saving averaged over a Gaussian position error of σ (a 5 × 5
//! Gauss–Hermite product of trimmed solves, in Δy and Δz), and
//! [`FlightTest::sigma_to_band`] the σ that brings the prediction into the
//! measured band. Binetti et al. (JGCD 26(1), 2003) found a 10 %-of-span
//! error halves the benefit.
//!
//! Every figure of an aircraft or a test is a constant here with its
//! source; estimates say so.

use rayon::prelude::*;
use serde::Serialize;

use super::wakes::{flown, own_settings};
use crate::advice::settings::ValidSettings;
use crate::advice::sweet_spot::{Check, sweet_spots};
use crate::advice::{Advice, AdviceError, TrailerAdvice};
use crate::geometry::lattice::Wake;
use crate::geometry::spec::{Spacing, SurfaceSpec};
use crate::scene::{Scene, Trim};
use crate::solve::solve;

/// Standard gravity, m/s².
const G: f64 = 9.80665;
/// The shares of the saving whose sweet spots are given.
pub const KEEP: [f64; 2] = [0.9, 0.5];
/// The position errors the scatter is given for, spans.
pub const SIGMAS: [f64; 4] = [0.05, 0.1, 0.15, 0.2];
/// The rolled-up vortices' core, spans, unless said otherwise.
pub const CORE: f64 = 0.05;

/// A figure and where it comes from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Sourced {
    /// The figure, in the unit its field names.
    pub value: f64,
    /// The publication, or "estimate: …" with the reasoning.
    pub source: &'static str,
}

const fn pub_(value: f64, source: &'static str) -> Sourced {
    Sourced { value, source }
}

/// One flight-tested pair: the aircraft (both the same type), the test
/// condition and what was measured.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FlightTest {
    /// The pair and the programme.
    pub name: &'static str,
    /// Wing span, m.
    pub span: Sourced,
    /// Wing (reference) area, m².
    pub area: Sourced,
    /// Tip chord over root chord of the modelled trapezoid.
    pub taper: Sourced,
    /// Quarter-chord sweep, degrees.
    pub sweep_deg: Sourced,
    /// Mass at the test points, kg.
    pub mass: Sourced,
    /// Mach number.
    pub mach: Sourced,
    /// Pressure altitude, m (ISA).
    pub altitude: Sourced,
    /// Parasite drag coefficient on the wing's area.
    pub cd0: Sourced,
    /// Streamwise spacing, spans.
    pub dx: Sourced,
    /// The trailer's measured fuel-flow saving, `[low, high]` fractions.
    pub measured: [f64; 2],
    /// Where the measured figures come from, and what they are.
    pub measured_source: &'static str,
    /// A measured contour of the saving, where the source maps one: the
    /// saving (fraction) and its width across, `[low, high]` m.
    pub contour: Option<(f64, [f64; 2])>,
}

/// The four pairs. Spans, areas and sweeps are the types' published data
/// (manufacturers' and USAF fact sheets); weights, conditions of the
/// fighter tests and parasite drags are estimates, said so.
pub const FLIGHT_TESTS: [FlightTest; 4] = [
    FlightTest {
        name: "F-16 pair (AFIT)",
        span: pub_(9.45, "USAF fact sheet (without tip launchers)"),
        area: pub_(27.87, "USAF fact sheet (300 ft²)"),
        taper: pub_(0.2275, "Nguyen et al., NASA TP-1538 (1979)"),
        sweep_deg: pub_(32.73, "from the 40° leading-edge sweep, NASA TP-1538"),
        mass: pub_(11_000.0, "estimate: mid-mission weight of a two-tank F-16"),
        mach: pub_(0.6, "estimate: cruise, 243 kt EAS (the HASC95 study: 211-300 kt)"),
        altitude: pub_(7_600.0, "estimate"),
        cd0: pub_(0.021, "estimate: clean F-16 about 0.018, pylons and tanks added"),
        dx: pub_(3.0, "estimate: fingertip spacing; not given with the figures"),
        measured: [0.05, 0.20],
        measured_source: "Wagner, Jacques, Blake and Pachter, AIAA 2002-4490: 12-13 % ± 7 % fuel",
        contour: None,
    },
    FlightTest {
        name: "F/A-18 pair (NASA AFF)",
        span: pub_(11.43, "NASA Dryden fact sheet (37.5 ft, without tip missiles)"),
        area: pub_(37.16, "NASA Dryden fact sheet (400 ft²)"),
        taper: pub_(0.35, "estimate: published planforms, about 0.35"),
        sweep_deg: pub_(20.0, "the paper's Fig. 8 wing (quarter-chord)"),
        mass: pub_(14_500.0, "estimate: mid-flight weight of the test aircraft"),
        mach: pub_(0.56, "Vachon, Ray, Walsh and Ennix, AIAA 2002-4491"),
        altitude: pub_(7_620.0, "Vachon et al., AIAA 2002-4491 (25,000 ft)"),
        cd0: pub_(0.022, "estimate: clean F/A-18 at M 0.56, about 0.02"),
        dx: pub_(
            2.96,
            "55 ft nose to tail (Vachon et al.) plus the 56 ft length, over the span",
        ),
        measured: [0.12, 0.18],
        measured_source: "Vachon et al., AIAA 2002-4491: 14-18 % fuel at the test points; 12 % over a 96-min flight",
        contour: None,
    },
    FlightTest {
        name: "C-17 pair (DARPA FFAB / AFRL SAVE)",
        span: pub_(51.75, "USAF fact sheet (169 ft 10 in)"),
        area: pub_(353.0, "Boeing data (3,800 ft²)"),
        taper: pub_(0.3, "estimate: published planforms"),
        sweep_deg: pub_(25.0, "Boeing data (quarter-chord)"),
        mass: pub_(200_000.0, "estimate: mid-cruise weight"),
        mach: pub_(0.74, "estimate: long-range cruise"),
        altitude: pub_(9_450.0, "estimate: 31,000 ft"),
        cd0: pub_(0.02, "estimate: transport cruise, about 0.02"),
        dx: pub_(23.6, "4,000 ft in trail (Bieniawski et al., AIAA 2014-1457)"),
        measured: [0.068, 0.10],
        measured_source: "Bieniawski et al., AIAA 2014-1457, and AFRL's SAVE flights: 6.8-10 % fuel at 1,000-4,000 ft",
        contour: None,
    },
    FlightTest {
        name: "C-20A behind a G-III (NASA)",
        span: pub_(23.72, "Gulfstream data (77 ft 10 in)"),
        area: pub_(86.83, "Gulfstream data (934.6 ft²)"),
        taper: pub_(0.3, "estimate: published planforms"),
        sweep_deg: pub_(25.0, "estimate: from the 27.7° leading-edge sweep"),
        mass: pub_(25_000.0, "estimate: mid-flight weight"),
        mach: pub_(0.7, "estimate"),
        altitude: pub_(12_190.0, "estimate: 40,000 ft"),
        cd0: pub_(0.02, "estimate: business jet cruise, about 0.02"),
        dx: pub_(51.4, "4,000 ft in trail (Hanson et al., AIAA 2018-3560)"),
        measured: [0.035, 0.08],
        measured_source: "Hanson et al., AIAA 2018-3560: 3.5-8 % fuel sustained; an 8 % contour 80-90 ft across",
        contour: Some((0.08, [80.0 * 0.3048, 90.0 * 0.3048])),
    },
];

/// The ISA atmosphere's pressure (Pa) at `altitude` (m, up to 20 km).
fn isa_pressure(altitude: f64) -> f64 {
    if altitude <= 11_000.0 {
        101_325.0 * (1.0 - 0.0065 * altitude / 288.15).powf(5.255_88)
    } else {
        22_632.1 * (-(altitude - 11_000.0) / 6_341.62).exp()
    }
}

impl FlightTest {
    /// The lift coefficient at the test condition, `W/(½ γ p M² S)`.
    pub fn cl(&self) -> f64 {
        let q = 0.5 * 1.4 * isa_pressure(self.altitude.value) * self.mach.value.powi(2);
        self.mass.value * G / (q * self.area.value)
    }

    /// The modelled trapezoid's root chord, m.
    fn root_chord(&self) -> f64 {
        2.0 * self.area.value / (self.span.value * (1.0 + self.taper.value))
    }

    /// The aircraft's wing, its root quarter chord at `position` (m).
    fn wing(&self, id: &str, position: [f64; 3]) -> SurfaceSpec {
        let mut w = SurfaceSpec::rectangular(id, self.span.value, self.root_chord(), 40);
        w.taper = self.taper.value;
        w.sweep_deg = self.sweep_deg.value;
        w.spacing = Spacing::Cosine;
        w.alpha_deg = 4.0;
        w.position = position;
        w.cd0 = Some(self.cd0.value);
        w
    }

    /// The pair with `wake`, trimmed in lift and roll, the trailer at
    /// (Δy, Δz) spans.
    pub fn scene(&self, wake: Wake, dy: f64, dz: f64) -> Scene {
        let b = self.span.value;
        let mut lead = self.wing("lead", [0.0; 3]);
        lead.cl_target = Some(self.cl());
        Scene {
            wake,
            trim: Trim::LiftAndRoll,
            ..Scene::from_surfaces(vec![lead, self.wing("wing", [self.dx.value * b, dy * b, dz * b])])
        }
    }

    /// The rolled-up vortices' core (spans) at which the model's saving at
    /// its optimum falls to the measured band's top: how diffuse the wake
    /// the trailer met must have been, if nothing else accounts for the
    /// difference. [`CORE`] when already inside; bisected to 1e-3 span
    /// within 0.45 span (`None` beyond).
    pub fn effective_core(&self) -> Result<Option<f64>, AdviceError> {
        let top = self.measured[1];
        let saving = |core: f64| -> Result<f64, AdviceError> { Ok(optimum(self, Wake::Rollup, core)?.1) };
        if saving(CORE)? <= top {
            return Ok(Some(CORE));
        }
        let (mut lo, mut hi) = (CORE, 0.45);
        if saving(hi)? > top {
            return Ok(None);
        }
        while hi - lo > 1e-3 {
            let mid = 0.5 * (lo + hi);
            if saving(mid)? > top {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(Some(0.5 * (lo + hi)))
    }

    /// The position error σ (spans) at which `p`'s scattered saving meets
    /// the measured band's top, from its figures at [`SIGMAS`] (linear
    /// between them, or beyond the last); `None` when already inside or
    /// below.
    pub fn sigma_to_band(&self, p: &Prediction) -> Option<f64> {
        let top = self.measured[1];
        if p.saving <= top {
            return None;
        }
        let pts: Vec<(f64, f64)> = std::iter::once((0.0, p.saving))
            .chain(SIGMAS.iter().copied().zip(p.scatter.iter().copied()))
            .collect();
        let k = pts.windows(2).position(|w| w[1].1 <= top).unwrap_or(pts.len() - 2);
        let ((s0, f0), (s1, f1)) = (pts[k], pts[k + 1]);
        (f1 < f0).then(|| s0 + (top - f0) * (s1 - s0) / (f1 - f0))
    }
}

/// What the model predicts for one pair in one wake.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Prediction {
    /// The pair ([`FlightTest::name`]).
    pub test: &'static str,
    /// The wake modelled.
    pub wake: Wake,
    /// The lift coefficient both aircraft are trimmed to.
    pub cl: f64,
    /// The optimum's tip overlap, fraction of the span.
    pub overlap: f64,
    /// The optimum's height above the leader, spans.
    pub dz: f64,
    /// The roll-trim aileron there, degrees.
    pub aileron_deg: f64,
    /// The trailer's induced-drag ratio `C_Di/C_Di,s` there.
    pub induced_ratio: f64,
    /// Its total-drag (fuel-flow) saving there, `1 − C_D/C_D,s`.
    pub saving: f64,
    /// The sweet spot: semi-axes (long, short, spans) of the regions
    /// keeping [`KEEP`] of the saving, as scanned by trimmed solves along
    /// the Hessian's axes (the mean of each axis's two ways).
    pub spot: [[f64; 2]; 2],
    /// The sweet spot's long axis from +y towards +z, degrees.
    pub spot_angle_deg: f64,
    /// The width across (m, along the long axis, both ways) of the
    /// contour of the test's measured saving ([`FlightTest::contour`]),
    /// where it has one and the model's saving exceeds it.
    pub contour_width: Option<f64>,
    /// The same optimum's saving trimmed in lift only (wings not held
    /// level): what the roll trim costs.
    pub saving_untrimmed: f64,
    /// The saving averaged over Gaussian position errors of each σ in
    /// [`SIGMAS`].
    pub scatter: [f64; 4],
}

/// Five-point Gauss–Hermite nodes and weights for a standard normal.
const HERMITE: [(f64, f64); 5] = [
    (-2.856_970_013_872_806, 0.011_257_411_327_720_69),
    (-1.355_626_179_974_266, 0.222_075_922_005_612_6),
    (0.0, 0.533_333_333_333_333_3),
    (1.355_626_179_974_266, 0.222_075_922_005_612_6),
    (2.856_970_013_872_806, 0.011_257_411_327_720_69),
];

/// The trailer's total-drag saving of `scene` (the pair) moved by `(dy,
/// dz)` m from its place there.
fn saving_at(scene: &Scene, d: [f64; 2]) -> Result<f64, AdviceError> {
    let mut s = scene.clone();
    s.surfaces[1].position[1] += d[0];
    s.surfaces[1].position[2] += d[1];
    let a = &solve(&s)?.aircraft[1];
    Ok(1.0 - a.total_drag_ratio.unwrap_or(f64::NAN))
}

/// The advice's settings for `test`: each trailer its own drag, the
/// sheets' core 5 % of the span.
fn test_settings(test: &FlightTest) -> Result<ValidSettings, AdviceError> {
    Ok(own_settings(0.05 * test.span.value / test.root_chord()).validated()?)
}

/// The pair in `wake` (rolled-up core `core`, spans) with the trailer
/// flown to the advice's optimum, the advice there and the trailer's
/// total-drag saving.
fn optimum(test: &FlightTest, wake: Wake, core: f64) -> Result<(Scene, f64, Advice), AdviceError> {
    optimum_trimmed(test, wake, core, Trim::LiftAndRoll)
}

/// [`optimum`] with the trim `trim`.
fn optimum_trimmed(test: &FlightTest, wake: Wake, core: f64, trim: Trim) -> Result<(Scene, f64, Advice), AdviceError> {
    let mut start = test.scene(wake, 0.87, -0.05);
    start.rollup.core = core;
    start.trim = trim;
    let advice = flown(&start, &test_settings(test)?)?;
    let saving = 1.0 - advice.trailers[0].total_drag_ratio_recommended.unwrap_or(f64::NAN);
    Ok((start, saving, advice))
}

/// The model's prediction for `test` in `wake`.
pub fn predict(test: &FlightTest, wake: Wake) -> Result<Prediction, AdviceError> {
    let b = test.span.value;
    let settings = test_settings(test)?;
    let (start, saving, advice) = optimum(test, wake, CORE)?;
    let t: &TrailerAdvice = &advice.trailers[0];
    // The advice's model, the trailer at its recommendation.
    let mut at = Scene {
        core_radius: settings.core_radius,
        trim_rotation: settings.trim_rotation,
        ..start.clone()
    };
    at.surfaces[1].position[1] = t.recommended[0];
    at.surfaces[1].position[2] = t.recommended[1];
    // The shares of KEEP, then the measured contour's where it has one
    // below the model's saving: one Hessian for all.
    let contour = test.contour.filter(|(level, _)| *level < saving);
    let keep: Vec<f64> = KEEP
        .iter()
        .copied()
        .chain(contour.map(|(level, _)| level / saving))
        .collect();
    let spots = sweet_spots(&start, &settings, &advice, None, &keep, Check::Scan)?;
    let (levels, contour_level) = spots[0].levels.split_at(KEEP.len());
    let contour_width = contour_level.first().and_then(|l| l.scanned).map(|d| d[2] + d[3]);
    let (_, saving_untrimmed, _) = optimum_trimmed(test, wake, CORE, Trim::ConstantLift)?;
    let mean = |s: &[f64; 4], j: usize| 0.5 * (s[2 * j] + s[2 * j + 1]) / b;
    let spot = levels
        .iter()
        .map(|l| {
            let s = l.scanned.unwrap_or([f64::NAN; 4]);
            [mean(&s, 1), mean(&s, 0)]
        })
        .collect::<Vec<_>>();
    let long = levels[0].axes[1];
    let mut scatter = [0.0; SIGMAS.len()];
    for (out, sigma) in scatter.iter_mut().zip(SIGMAS) {
        for (y, wy) in HERMITE {
            for (z, wz) in HERMITE {
                *out += wy * wz * saving_at(&at, [y * sigma * b, z * sigma * b])?;
            }
        }
    }
    Ok(Prediction {
        test: test.name,
        wake,
        cl: test.cl(),
        overlap: 1.0 - t.recommended[0] / b,
        dz: t.recommended[1] / b,
        aileron_deg: t.aileron_deg_recommended,
        induced_ratio: t.cd_ratio_recommended,
        saving,
        spot: [spot[0], spot[1]],
        spot_angle_deg: long[1].atan2(long[0]).to_degrees(),
        contour_width,
        saving_untrimmed,
        scatter,
    })
}

/// AFIT's vortex-lattice study of the F-16 pair (HASC95, the whole
/// aircraft trimmed in roll and yaw; Morgan, AFIT/GAE/ENY/05-M13, 2005):
/// its total-drag saving at the best point at each airspeed, (knots
/// equivalent, fraction).
pub const HASC95: [(f64, f64); 3] = [(300.0, 0.16), (271.0, 0.21), (211.0, 0.34)];

/// The model's rolled-up, roll-trimmed saving for the F-16 pair at each
/// of [`HASC95`]'s airspeeds (C_L from the F-16 test's mass at that
/// equivalent airspeed): `(knots, C_L, saving)`.
pub fn hasc95_comparison() -> Result<Vec<(f64, f64, f64)>, AdviceError> {
    let f16 = &FLIGHT_TESTS[0];
    HASC95
        .par_iter()
        .map(|&(kt, _)| {
            // The same pair at sea level at that speed: the lift is all the
            // model sees of the condition.
            let at = FlightTest {
                altitude: pub_(0.0, "equivalent airspeed"),
                mach: pub_(kt * 1852.0 / 3600.0 / 340.294, "equivalent airspeed"),
                ..*f16
            };
            Ok((kt, at.cl(), optimum(&at, Wake::Rollup, CORE)?.1))
        })
        .collect()
}

/// Every pair in both wakes, the freestream sheet's row first.
pub fn predictions() -> Result<Vec<Prediction>, AdviceError> {
    let jobs: Vec<(&FlightTest, Wake)> = (FLIGHT_TESTS.iter())
        .flat_map(|t| [Wake::Freestream, Wake::Rollup].map(|w| (t, w)))
        .collect();
    jobs.par_iter().map(|(t, w)| predict(t, *w)).collect()
}
