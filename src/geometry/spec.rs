//! The description of one lifting surface, as a user writes it in a scene.
//!
//! Body frame of a surface: origin at its root quarter-chord point, `x` aft
//! along the root chord, `y` to starboard, `z` up. Lengths in the scene's
//! unit, angles in degrees.

use serde::{Deserialize, Serialize};

use super::GeometryError;
use crate::InvalidValue;

/// How the spanwise nodes of a section are distributed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Spacing {
    /// Equal strip widths; the control point is at the middle of the strip.
    Uniform,
    /// On a surface: full-span Glauert spacing, nodes at
    /// `η = −cos(πk/N)`, dense at both tips (so each half is a sine
    /// distribution dense at its tip). On an outboard section: cosine across
    /// the section, dense at both of its ends. As in AVL, the control point
    /// of a strip is at the middle of the strip *in the angle* θ, not in `y`.
    #[default]
    Cosine,
    /// Cosine nodes as [`Spacing::Cosine`], with the control point at the
    /// middle of each strip in `y`, as most textbook lattice codes place it.
    /// It converges to the same limit, but only as `1/N`.
    CosineMidspan,
}

/// The chord distribution of a single-section surface.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Planform {
    /// Straight-tapered: the chord varies linearly from root to tip.
    #[default]
    Trapezoidal,
    /// Elliptic: `c(η) = c_r·√(1 − η²)` about a straight quarter-chord line.
    Elliptic,
}

/// The largest main-section dihedral of a symmetric surface, degrees: its
/// halves then meet at 10°.
pub const MAX_SYMMETRIC_DIHEDRAL_DEG: f64 = 85.0;

/// The lengths a surface may have (span, chords, section lengths,
/// reference span), in the scene's unit (metres for the node): from a
/// tenth of a millimetre to 100 km. Beyond, nothing flies, and 1e308 once
/// reached the solver, which said only "singular system".
pub const LENGTH_RANGE: [f64; 2] = [1e-4, 1e5];

/// The farthest a surface's root may lie from the origin, in the scene's
/// unit: a thousand of the longest spans allowed.
pub const MAX_POSITION: f64 = 1e8;

/// A straight-tapered panel outboard of the surface's main section (a kink,
/// a winglet), repeated on both sides of a symmetric surface.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionSpec {
    /// Length of the section's quarter-chord line projected on the `y–z`
    /// plane (for a winglet at 90° dihedral: its height).
    pub length: f64,
    /// Tip chord of this section over its root chord (the previous tip chord).
    #[serde(default = "one")]
    pub taper: f64,
    /// Quarter-chord sweep, positive aft.
    #[serde(default)]
    pub sweep_deg: f64,
    /// Dihedral, positive tip up.
    #[serde(default)]
    pub dihedral_deg: f64,
    /// Twist at this section's tip relative to the surface root, positive
    /// nose up (negative is wash-out); linear along the section.
    #[serde(default)]
    pub twist_deg: f64,
    /// Strips on one side of the surface.
    pub panels: usize,
    /// How this section's nodes are spaced across it (default: cosine,
    /// dense at both of its ends).
    #[serde(default)]
    pub spacing: Spacing,
}

/// One lifting surface: a wing, a tailplane, a fin.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSpec {
    /// Unique name, used in every output.
    pub id: String,
    /// The aircraft this surface belongs to (default: its own id). The
    /// surfaces of an aircraft are trimmed together and their forces summed.
    #[serde(default)]
    pub aircraft: Option<String>,
    /// Tip-to-tip span of the main section, measured along the surface
    /// (twice its quarter-chord line's projection on the `y–z` plane).
    pub span: f64,
    /// Root chord.
    pub root_chord: f64,
    /// Tip chord over root chord of the main section (trapezoidal only).
    #[serde(default = "one")]
    pub taper: f64,
    /// Quarter-chord sweep of the main section, positive aft.
    #[serde(default)]
    pub sweep_deg: f64,
    /// Dihedral of the main section, positive tip up.
    #[serde(default)]
    pub dihedral_deg: f64,
    /// Twist at the tip of the main section relative to the root, positive
    /// nose up (negative is wash-out); linear from root to tip.
    #[serde(default)]
    pub twist_deg: f64,
    /// Incidence of the root chord to the free stream, positive nose up. The
    /// surface is rotated by it about its root quarter-chord point.
    #[serde(default)]
    pub alpha_deg: f64,
    /// Zero-lift angle of the sections (camber): a cambered section at
    /// incidence α lifts like a flat plate at `α − zero_lift_alpha`.
    #[serde(default)]
    pub zero_lift_alpha_deg: f64,
    /// Strips across the main section, both sides together.
    pub panels: usize,
    /// How the main section's nodes are spaced along the span (default:
    /// cosine, dense at the tips).
    #[serde(default)]
    pub spacing: Spacing,
    /// The main section's chord distribution (default: trapezoidal).
    #[serde(default)]
    pub planform: Planform,
    /// Outboard sections, from the main section's tip outwards.
    #[serde(default)]
    pub sections: Vec<SectionSpec>,
    /// Mirror the surface about its root plane (false: a fin, or half a wing).
    #[serde(default = "yes")]
    pub symmetric: bool,
    /// Root quarter-chord point in the formation frame.
    #[serde(default)]
    pub position: [f64; 3],
    /// Reference area of the coefficients (default: the planform area).
    #[serde(default)]
    pub reference_area: Option<f64>,
    /// Reference span of the rolling moment (default: the `y` extent).
    #[serde(default)]
    pub reference_span: Option<f64>,
    /// Lift coefficient the constant-lift trim holds this aircraft at (on
    /// its first surface only; default: the leader's lift coefficient).
    #[serde(default)]
    pub cl_target: Option<f64>,
    /// Span of each aileron as a fraction of the semispan (`y`), from the
    /// tip inwards, on a symmetric surface: the strips whose stations lie
    /// there turn antisymmetrically to hold the wings level under
    /// `trim: lift_and_roll` (default 0.25).
    #[serde(default = "quarter")]
    pub aileron_span: f64,
    /// A fixed aileron deflection, degrees, positive starboard trailing edge
    /// down (starboard up, port down: a roll to port), turning the normals
    /// of the aileron strips only, as twist does.
    #[serde(default)]
    pub aileron_deg: f64,
    /// The aircraft's parasite drag coefficient `C_D0` (on the first
    /// surface of an aircraft only, on its reference area): with it, the
    /// solution gives the aircraft's total drag `C_D0 + k·C_L² + C_Di` and
    /// its ratio to flying alone, the fuel-flow ratio at constant speed.
    #[serde(default)]
    pub cd0: Option<f64>,
    /// The lift-dependent viscous drag factor `k` of the aircraft's drag
    /// polar (with `cd0`; default 0).
    #[serde(default)]
    pub k_viscous: f64,
}

fn one() -> f64 {
    1.0
}
fn quarter() -> f64 {
    0.25
}
fn yes() -> bool {
    true
}

impl SurfaceSpec {
    /// Strips of the surface's lattice: its panels and its sections', both
    /// sides of a symmetric surface (what sizes its linear systems).
    pub fn strips(&self) -> usize {
        let sides = if self.symmetric { 2 } else { 1 };
        self.panels + sides * self.sections.iter().map(|s| s.panels).sum::<usize>()
    }

    /// A flat, untwisted, symmetric rectangular wing of the given span and
    /// chord at zero incidence, its root quarter chord at the origin, with
    /// `panels` uniform strips (not the scene format's default cosine).
    pub fn rectangular(id: &str, span: f64, chord: f64, panels: usize) -> Self {
        SurfaceSpec {
            id: id.to_owned(),
            aircraft: None,
            span,
            root_chord: chord,
            taper: 1.0,
            sweep_deg: 0.0,
            dihedral_deg: 0.0,
            twist_deg: 0.0,
            alpha_deg: 0.0,
            zero_lift_alpha_deg: 0.0,
            panels,
            spacing: Spacing::Uniform,
            planform: Planform::Trapezoidal,
            sections: Vec::new(),
            symmetric: true,
            position: [0.0; 3],
            reference_area: None,
            reference_span: None,
            cl_target: None,
            aileron_span: 0.25,
            aileron_deg: 0.0,
            cd0: None,
            k_viscous: 0.0,
        }
    }

    /// The aircraft this surface belongs to.
    pub fn aircraft_id(&self) -> &str {
        self.aircraft.as_deref().unwrap_or(&self.id)
    }

    /// True when the two halves meet at an angle at the root (sweep or
    /// dihedral), so that a node must lie on the root.
    pub fn root_is_kink(&self) -> bool {
        self.sweep_deg != 0.0 || self.dihedral_deg != 0.0 || !self.sections.is_empty()
    }

    /// Checks every value; the error names the key at fault.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let bad = |key: &str, why: &str| {
            Err(GeometryError::Invalid {
                surface: self.id.clone(),
                value: InvalidValue::new(key, why),
            })
        };
        if self.id.trim().is_empty() {
            return bad("id", "must not be empty");
        }
        let [lo, hi] = LENGTH_RANGE;
        let length = |v: f64| (lo..=hi).contains(&v);
        let out_of_range = |v: f64| format!("must be a length from {lo} to {hi}, got {v:?}");
        for (key, v) in [("span", self.span), ("root_chord", self.root_chord)] {
            if !length(v) {
                return bad(key, &out_of_range(v));
            }
        }
        if !(self.taper.is_finite() && self.taper >= 0.0) {
            return bad("taper", &format!("must be finite and ≥ 0, got {}", self.taper));
        }
        let angles = [
            ("sweep_deg", self.sweep_deg, 80.0),
            ("dihedral_deg", self.dihedral_deg, 90.0),
            ("twist_deg", self.twist_deg, 45.0),
            ("alpha_deg", self.alpha_deg, 45.0),
            ("zero_lift_alpha_deg", self.zero_lift_alpha_deg, 45.0),
            ("aileron_deg", self.aileron_deg, 30.0),
        ];
        for (key, v, limit) in angles {
            if !(v.is_finite() && v.abs() <= limit) {
                return bad(key, &format!("must be finite with |value| ≤ {limit}°, got {v}"));
            }
        }
        // The halves of a symmetric surface meet at 180° − 2Γ: near 90° they
        // fold onto each other, and the lattice's strips on the two sides,
        // closer than a chord, induce without bound (at 89.9° a flat AR 10
        // plate gave C_L = 2.4 and near-field C_Di 1600 times the Trefftz
        // plane's). A fin is a surface with `symmetric: false`.
        if self.symmetric && self.dihedral_deg.abs() > MAX_SYMMETRIC_DIHEDRAL_DEG {
            return bad(
                "dihedral_deg",
                &format!(
                    "{} folds the two halves of a symmetric surface to within {:.1}° of each other (at most {MAX_SYMMETRIC_DIHEDRAL_DEG}° allowed); model a fin with `symmetric: false`",
                    self.dihedral_deg,
                    180.0 - 2.0 * self.dihedral_deg.abs()
                ),
            );
        }
        if let Some(cd0) = self.cd0
            && !(cd0.is_finite() && (0.0..1.0).contains(&cd0))
        {
            return bad("cd0", &format!("must lie in 0–1, got {cd0}"));
        }
        if !(self.k_viscous.is_finite() && (0.0..1.0).contains(&self.k_viscous)) {
            return bad("k_viscous", &format!("must lie in 0–1, got {}", self.k_viscous));
        }
        if !(0.0..=1.0).contains(&self.aileron_span) {
            return bad(
                "aileron_span",
                &format!(
                    "must lie in 0–1 (a fraction of the semispan), got {}",
                    self.aileron_span
                ),
            );
        }
        if self.panels == 0 {
            return bad("panels", "must be at least 1");
        }
        if self.panels > 4000 {
            return bad("panels", &format!("{} is more than the 4000 allowed", self.panels));
        }
        if self.symmetric && self.root_is_kink() && self.panels % 2 == 1 {
            return bad(
                "panels",
                "must be even on a symmetric surface whose root is a kink (sweep, dihedral or sections): a node must lie on the root",
            );
        }
        if self.planform == Planform::Elliptic && (self.taper != 1.0 || !self.sections.is_empty()) {
            return bad("planform", "elliptic takes neither taper nor sections");
        }
        if self.planform == Planform::Trapezoidal && self.taper == 0.0 && !self.sections.is_empty() {
            return bad("taper", "0 leaves no chord for the outboard sections");
        }
        if self.position.iter().any(|v| !v.is_finite()) {
            return bad("position", "must be three finite numbers");
        }
        if let Some(v) = self.position.iter().find(|v| v.abs() > MAX_POSITION) {
            return bad(
                "position",
                &format!("must lie within {MAX_POSITION:e} of the origin, got {v:?}"),
            );
        }
        if let Some(v) = self.reference_span
            && !length(v)
        {
            return bad("reference_span", &out_of_range(v));
        }
        if let Some(v) = self.reference_area
            && !(lo * lo..=hi * hi).contains(&v)
        {
            return bad(
                "reference_area",
                &format!("must be an area from {} to {}, got {v:?}", lo * lo, hi * hi),
            );
        }
        if let Some(cl) = self.cl_target
            && !cl.is_finite()
        {
            return bad("cl_target", "must be finite");
        }
        for (i, s) in self.sections.iter().enumerate() {
            let key = |k: &str| format!("sections[{i}].{k}");
            if !length(s.length) {
                return bad(&key("length"), &out_of_range(s.length));
            }
            if !(s.taper.is_finite() && s.taper >= 0.0) {
                return bad(&key("taper"), &format!("must be finite and ≥ 0, got {}", s.taper));
            }
            if s.taper == 0.0 && i + 1 < self.sections.len() {
                return bad(&key("taper"), "0 leaves no chord for the next section");
            }
            for (k, v, limit) in [
                ("sweep_deg", s.sweep_deg, 80.0),
                ("dihedral_deg", s.dihedral_deg, 90.0),
                ("twist_deg", s.twist_deg, 45.0),
            ] {
                if !(v.is_finite() && v.abs() <= limit) {
                    return bad(&key(k), &format!("must be finite with |value| ≤ {limit}°, got {v}"));
                }
            }
            if s.panels == 0 || s.panels > 2000 {
                return bad(&key("panels"), &format!("must be from 1 to 2000, got {}", s.panels));
            }
        }
        Ok(())
    }
}
