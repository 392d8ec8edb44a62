//! What the car decomposition examples (`car_decompose`,
//! `car_bank_decompose`) share: the tune draws of a family, a two-thread
//! map over them, and the median / p95 summary of a sweep.

use leanest_sim::population::{CarDraw, CarFamily, Split};

/// The median (NaN for none).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The first `n` draws of `fam` on the `tune` split.
pub fn tune_draws(fam: &CarFamily, n: usize) -> Vec<CarDraw> {
    Split::Tune.seeds(n).iter().map(|&s| fam.draw(s)).collect()
}

/// `f` over `draws` on two threads (the machine has two cores), in order.
pub fn par_map<R: Send>(draws: &[CarDraw], f: impl Fn(&CarDraw) -> R + Sync) -> Vec<R> {
    let f = &f;
    std::thread::scope(|sc| {
        let half = draws.len().div_ceil(2).max(1);
        let hs: Vec<_> = draws
            .chunks(half)
            .map(|c| sc.spawn(move || c.iter().map(f).collect::<Vec<_>>()))
            .collect();
        hs.into_iter()
            .flat_map(|h| h.join().expect("thread"))
            .collect()
    })
}

/// One sweep line: the family's name, then for each column `i` of `res`
/// (one row per draw) `label(i): median / p95`.
pub fn sweep_line(name: &str, res: &[Vec<f64>], label: impl Fn(usize) -> String) -> String {
    let mut line = format!("{name:<11}");
    for i in 0..res.first().map_or(0, Vec::len) {
        let mut v: Vec<f64> = res.iter().map(|r| r[i]).collect();
        v.sort_by(|a, b| a.total_cmp(b));
        let p95 = v[(0.95 * v.len() as f64).ceil() as usize - 1];
        line += &format!(" {}: {:.3} / {:.3} |", label(i), median(v), p95);
    }
    line
}
