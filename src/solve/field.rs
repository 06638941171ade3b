//! The flow field around a solved formation: velocity and pressure
//! coefficient at any point (the paper maps them to explain the drag
//! reductions).

use serde::Serialize;

use super::model::Evaluation;
use crate::vortex::sheet::Points;

/// The flow at one point, formation frame, free-stream speed 1.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FlowSample {
    /// Where the flow is sampled, formation frame.
    pub point: [f64; 3],
    /// Total velocity `V∞ x̂ + v_induced` (u downstream, v starboard, w up).
    pub velocity: [f64; 3],
    /// Incompressible pressure coefficient `1 − |V|²/V∞²`.
    pub cp: f64,
}

/// The flow at `points` for an evaluated formation (ground images included;
/// a point on a singular vortex line gets that line's principal value).
pub fn flow(e: &Evaluation, points: &[[f64; 3]]) -> Vec<FlowSample> {
    let mut soa = Points::with_capacity(points.len());
    points.iter().for_each(|p| soa.push(*p));
    e.system
        .velocities(&soa, &e.gamma)
        .into_iter()
        .zip(points)
        .map(|(v, p)| {
            let velocity = [1.0 + v[0], v[1], v[2]];
            let cp = 1.0 - velocity.iter().map(|c| c * c).sum::<f64>();
            FlowSample {
                point: *p,
                velocity,
                cp,
            }
        })
        .collect()
}
