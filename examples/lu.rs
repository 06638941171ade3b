use faer::Mat;
use std::time::Instant;
fn main() {
    for par in [false, true] {
        if !par {
            faer::set_global_parallelism(faer::Par::Seq);
        } else {
            faer::set_global_parallelism(faer::Par::rayon(0));
        }
        for n in [120, 240, 600] {
            let m = Mat::<f64>::from_fn(n, n, |i, j| {
                if i == j {
                    4.0
                } else {
                    1.0 / (1.0 + (i as f64 - j as f64).abs())
                }
            });
            let t = Instant::now();
            let k = 50;
            for _ in 0..k {
                std::hint::black_box(m.partial_piv_lu());
            }
            println!("par={par} n={n}: {:.3} ms", t.elapsed().as_secs_f64() * 1e3 / k as f64);
        }
    }
}
