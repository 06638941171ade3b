//! The floor of `panels` ([`MIN_FORMATION_PANELS`]: the node's
//! `model.panels`, and every main wing of a formation scene): the fewest
//! spanwise strips at which a trailer at 20 % tip overlap (the node's wing,
//! AR 10 at 5°, trimmed to the leader's lift, 2 spans behind) keeps the
//! sign of its 40-strip drag ratio at every height of the scan, and is
//! within [`TOLERANCE`] of it from 0.2 chords above on.
//!
//! The study, trailer ratio against 40 strips (cosine spacing, freestream
//! wake, singular vortices as the node's present model):
//!
//! ```text
//! dz/c   N=8     10     11     12     14     16     20     24     30    40
//! 0     -200%   +33%   -81%   -12%   +25%   +84%   +13%   -14%   +11%  0.504
//! 0.1   -138%   +37%   -55%   -23%    -3%   +29%   +13%    -2%    +4%  0.470
//! 0.2    -80%   +23%   -33%    -6%    -4%   +12%    +5%    -1%    +1%  0.500
//! 0.3    -47%   +13%   -19%    -1%    -3%    +5%    +2%     0%     0%  0.532
//! 0.5    -17%    +4%    -6%     0%    -1%    +1%     0%     0%     0%  0.589
//! ```
//!
//! Below 12 the ratio changes sign (8: −0.50 against 0.50) or is 13–80 %
//! off at every height. Above it the coplanar case (dz = 0: the leader's
//! singular trailing legs in the trailer's plane) never converges: 15 and
//! 18 strips flip its sign, and 38 strips are still 36 % off 40; that is
//! the singular model's, not the floor's, and why the tolerance is stated
//! from 0.2 chords on.

use crate::common::*;
use formation_drag::geometry::{Spacing, Wake};
use formation_drag::scene::{MIN_FORMATION_PANELS, Scene, Trim};
use formation_drag::solve::solve;

/// How far from 40 strips' a ratio may be at the floor, at 0.2 chords
/// above the leader's plane and higher.
const TOLERANCE: f64 = 0.07;

/// The heights of the scan, chords (= m: the chord is 1 m).
const HEIGHTS: [f64; 7] = [-0.3, 0.0, 0.05, 0.1, 0.2, 0.3, 0.5];

fn pair(n: usize, dz: f64) -> Scene {
    let lead = wing("lead", 10.0, 1.0, n, Spacing::Cosine, 5.0);
    let mut t = wing("trail", 10.0, 1.0, n, Spacing::Cosine, 5.0);
    // 2 spans behind, 8 m out: the tips overlap by 2 m, 20 % of the span.
    t.position = [20.0, 8.0, dz];
    scene(vec![lead, t], Wake::Freestream, Trim::ConstantLift, None)
}

fn trailer_ratio(n: usize, dz: f64) -> f64 {
    solve(&pair(n, dz)).unwrap().aircraft[1].cd_ratio.unwrap()
}

/// Whether `n` strips keep every height's sign, and the tolerance from
/// 0.2 chords up; with the worst relative error there.
fn meets(n: usize, reference: &[f64]) -> (bool, f64) {
    let mut worst: f64 = 0.0;
    let mut ok = true;
    for (dz, r40) in HEIGHTS.iter().zip(reference) {
        let r = trailer_ratio(n, *dz);
        ok &= r.signum() == r40.signum();
        if *dz >= 0.2 {
            worst = worst.max(((r - r40) / r40).abs());
        }
    }
    (ok && worst <= TOLERANCE, worst)
}

#[test]
fn the_floor_is_the_fewest_strips_that_keep_sign_and_tolerance_at_tip_overlap() {
    let reference: Vec<f64> = HEIGHTS.iter().map(|&dz| trailer_ratio(40, dz)).collect();
    // The issue's case: coplanar, 8 strips say -0.50 where 40 say 0.50.
    assert!((reference[1] - 0.5042).abs() < 1e-3, "{}", reference[1]);
    assert!(trailer_ratio(8, 0.0) < -0.4);
    let floor = MIN_FORMATION_PANELS;
    let (ok, worst) = meets(floor, &reference);
    assert!(
        ok,
        "{floor} strips: worst {worst:.3} from 0.2 chords up, or a sign lost"
    );
    for n in 2..floor {
        let (ok, worst) = meets(n, &reference);
        assert!(
            !ok,
            "{n} strips already meet it (worst {worst:.3}): the floor can come down"
        );
    }
}

/// The floor is enforced: a formation scene's main wing with fewer strips
/// is refused naming its key; a lone wing may have fewer.
#[test]
fn scenes_below_the_floor_are_refused_by_key() {
    let two = "surfaces:\n  - {id: a, span: 10, root_chord: 1, panels: 12}\n  - {id: b, span: 10, root_chord: 1, panels: 8, position: [20, 8, 0]}\n";
    let e = Scene::from_yaml(two).unwrap_err().to_string();
    assert!(
        e.contains("surfaces[1].panels") && e.contains("fewer than the 12"),
        "{e}"
    );
    assert_eq!(
        pair(8, 0.3).check_panel_floor(),
        Err(Scene::from_yaml(&two.replace("12}", "8}")).unwrap_err())
    );
    assert!(Scene::from_yaml("surfaces:\n  - {id: w, span: 10, root_chord: 1, panels: 4}\n").is_ok());
}
