//! Mesh convergence against the paper's claim of errors ≤ 1e-4 in C_L and
//! C_D at N = 120 (AR 10 rectangular plate, α = 5°, chord wake).
//!
//! Cosine spacing (AVL's control points) meets the claim with a wide margin:
//! C_L is converged to 1e-9 and C_Di to 1e-5 already at N = 120. Uniform
//! spacing does not: it converges as 1/N, and C_L still moves by 2.5e-3
//! between N = 120 and 240, so the paper's claim holds only for a
//! tip-clustered distribution.

use crate::common::*;
use formation_drag::geometry::{Spacing, Wake};
use formation_drag::scene::Trim;
use formation_drag::solve::solve;

fn coefficients(n: usize, spacing: Spacing) -> (f64, f64) {
    let w = wing("w", 10.0, 1.0, n, spacing, 5.0);
    let r = solve(&scene(vec![w], Wake::Chord, Trim::None, None)).unwrap();
    (r.surfaces[0].cl, r.surfaces[0].cdi)
}

#[test]
fn cosine_spacing_meets_the_papers_claim_at_120() {
    let (cl120, cd120) = coefficients(120, Spacing::Cosine);
    let (cl480, cd480) = coefficients(480, Spacing::Cosine);
    assert!(rel(cl120, cl480) < 1e-6, "CL {cl120} vs {cl480}");
    assert!(rel(cd120, cd480) < 1e-4, "CDi {cd120} vs {cd480}");
}

#[test]
fn uniform_spacing_converges_only_as_one_over_n() {
    let c: Vec<(f64, f64)> = [60, 120, 240, 480]
        .iter()
        .map(|&n| coefficients(n, Spacing::Uniform))
        .collect();
    let d: Vec<f64> = c.windows(2).map(|p| p[0].0 - p[1].0).collect();
    // Successive differences halve: first order in 1/N.
    for p in d.windows(2) {
        assert!((p[0] / p[1] - 2.0).abs() < 0.1, "ratio of differences {}", p[0] / p[1]);
    }
    assert!(rel(c[1].0, c[2].0) > 1e-3, "CL(120) = {}, CL(240) = {}", c[1].0, c[2].0);
    // Richardson extrapolation lands on the cosine answer.
    let limit = 2.0 * c[3].0 - c[2].0;
    let (cosine, _) = coefficients(120, Spacing::Cosine);
    assert!(rel(limit, cosine) < 2e-4, "uniform limit {limit} vs cosine {cosine}");
}
