//! How compressible the influence matrix is between wings: the numerical
//! rank of every block between two aircraft's surfaces of a 20-aircraft V
//! (AR 10 wings of 40 cosine strips, the node's 20 × 40 case), with and
//! without the ground's images, against the distance between the two wings.
//!
//! A block of `m × n` kernel values of rank `r` at a tolerance costs an
//! adaptive cross approximation about `(m + n)·r` of them instead of
//! `m·n`: the lines after each table give that share of the whole
//! matrix's kernel values, self blocks counted whole. The tolerance is
//! relative to the whole matrix's largest singular value (what the solve's
//! accuracy sees), and, in the last column, to each block's own.
//!
//! ```sh
//! cargo run --release --example block_ranks
//! ```

use formation_drag::Scene;
use formation_drag::internals::influence_at_rest;
use formation_drag::solve::Formation;
use nalgebra::DMatrix;

/// Tolerances of the ranks, relative.
const TOLERANCES: [f64; 2] = [1e-8, 1e-6];

/// The V: the leader, then ranks of two, 11 chords apart streamwise, 9
/// chords apart laterally (1 chord of tip overlap), one more at the end.
fn v_of_20(ground: Option<f64>) -> Scene {
    let mut yaml = String::from("wake: freestream\n");
    if let Some(h) = ground {
        yaml += &format!("ground_height: {h}\n");
    }
    yaml += "surfaces:\n";
    for k in 0..20 {
        let rank = (k + 1) / 2;
        let side = if k % 2 == 1 { -1.0 } else { 1.0 };
        let (x, y) = (11.0 * rank as f64, side * 9.0 * rank as f64);
        yaml +=
            &format!("  - {{id: w{k}, span: 10, root_chord: 1, panels: 40, alpha_deg: 5, position: [{x}, {y}, 0]}}\n");
    }
    Scene::from_yaml(&yaml).expect("the V is a valid scene")
}

/// One block between two aircraft's surfaces.
struct Block {
    /// The distance between the two wings' scene positions, spans.
    distance: f64,
    /// Its rank at each of [`TOLERANCES`] times the whole matrix's largest
    /// singular value.
    global: [usize; 2],
    /// Its rank at the first of [`TOLERANCES`] times its own largest
    /// singular value.
    own: usize,
    /// Its size (rows = columns: every wing has the same strips).
    size: usize,
}

/// The median and the largest of `key` over `blocks`.
fn median_max(blocks: &[&Block], key: impl Fn(&Block) -> usize) -> (usize, usize) {
    let mut v: Vec<usize> = blocks.iter().map(|b| key(b)).collect();
    v.sort_unstable();
    (v[v.len() / 2], v[v.len() - 1])
}

/// Singular values of `a`, largest first.
fn singular_values(a: DMatrix<f64>) -> Vec<f64> {
    let mut s: Vec<f64> = a.singular_values().iter().copied().collect();
    s.sort_by(|x, y| y.total_cmp(x));
    s
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for ground in [None, Some(2.0)] {
        let scene = v_of_20(ground);
        let f = Formation::new(&scene.clone().validated()?);
        let (a, starts) = influence_at_rest(&f)?;
        let n = *starts.last().unwrap_or(&0);
        let whole = DMatrix::from_row_slice(n, n, &a);
        let top = singular_values(whole.clone())[0];
        let centres: Vec<[f64; 2]> = scene.surfaces.iter().map(|s| [s.position[0], s.position[1]]).collect();
        let span = scene.surfaces[0].span;
        let mut rows: Vec<Block> = Vec::new();
        let surfaces = starts.len() - 1;
        for i in 0..surfaces {
            for j in (0..surfaces).filter(|&j| j != i) {
                let (r0, r1, c0, c1) = (starts[i], starts[i + 1], starts[j], starts[j + 1]);
                let block = whole.view((r0, c0), (r1 - r0, c1 - c0)).into_owned();
                let s = singular_values(block);
                let rank = |tol: f64, scale: f64| s.iter().filter(|v| **v > tol * scale).count();
                let d = (centres[i][0] - centres[j][0]).hypot(centres[i][1] - centres[j][1]) / span;
                rows.push(Block {
                    distance: d,
                    global: TOLERANCES.map(|t| rank(t, top)),
                    own: rank(TOLERANCES[0], s[0]),
                    size: r1 - r0,
                });
            }
        }
        println!(
            "\n{} aircraft, {} unknowns, {}: largest singular value {top:.3e}",
            surfaces,
            n,
            ground.map_or("no ground".to_string(), |h| format!("the ground {h} chords below"))
        );
        println!(
            "| distance, spans | blocks | rank 1e-8 (median, max) | rank 1e-6 (median, max) | rank 1e-8 of the block's own |"
        );
        println!("|---|---|---|---|---|");
        let bins = [0.0, 1.5, 3.0, 6.0, 12.0, f64::INFINITY];
        for w in bins.windows(2) {
            let inside: Vec<&Block> = rows.iter().filter(|r| (w[0]..w[1]).contains(&r.distance)).collect();
            if inside.is_empty() {
                continue;
            }
            let g8 = median_max(&inside, |b| b.global[0]);
            let g6 = median_max(&inside, |b| b.global[1]);
            let o8 = median_max(&inside, |b| b.own);
            println!(
                "| {}–{} | {} | {}, {} | {}, {} | {}, {} |",
                w[0],
                w[1],
                inside.len(),
                g8.0,
                g8.1,
                g6.0,
                g6.1,
                o8.0,
                o8.1
            );
        }
        for (t, tol) in TOLERANCES.iter().enumerate() {
            let kept: usize = rows
                .iter()
                .map(|b| (2 * b.size * b.global[t]).min(b.size * b.size))
                .sum();
            let own: usize = (0..surfaces).map(|i| (starts[i + 1] - starts[i]).pow(2)).sum();
            println!(
                "kernel values with ACA at {tol:e}: {:.1} % of the whole matrix's",
                100.0 * (kept + own) as f64 / (n * n) as f64
            );
        }
    }
    Ok(())
}
