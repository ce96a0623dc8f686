//! Coverage over seeded random scenes: 2 to 6 non-target boxes (4-10 cm
//! wide, 4-14 cm tall, at least 4 cm apart) in the left arm's region, one
//! full search each, only hand sweeps integrated. A measurement, not a
//! gate: it prints the distribution and asserts only that every search
//! plans and ends with a verdict. Run with
//! `cargo test -p handsight-planning --test coverage_scenes -- --ignored --nocapture`.

mod common;

use common::{cfg, label_box, map, run};
use handsight_planning::{Arm, ArmSearch, SearchStatus};

/// A small seeded generator (64-bit LCG, top 53 bits), so the scenes are
/// the same on every machine.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
#[ignore = "a measurement (about 2 s): run with --ignored --nocapture"]
fn coverage_over_100_random_scenes() {
    let c = cfg();
    let mut rng = Lcg(12345);
    let mut fractions = Vec::new();
    for scene in 0..100 {
        let mut m = map();
        let n = 2 + (rng.next() * 5.0) as usize;
        let mut boxes: Vec<([f64; 2], [f64; 2], f64)> = Vec::new();
        for _ in 0..200 {
            if boxes.len() == n {
                break;
            }
            let half = [0.02 + rng.next() * 0.03, 0.02 + rng.next() * 0.03];
            let centre = [0.36 + rng.next() * 0.48, 0.05 + rng.next() * 0.30];
            let height = 0.04 + rng.next() * 0.10;
            let apart = boxes.iter().all(|(c2, h2, _)| {
                (c2[0] - centre[0]).abs() >= h2[0] + half[0] + 0.04
                    || (c2[1] - centre[1]).abs() >= h2[1] + half[1] + 0.04
            });
            if apart {
                boxes.push((centre, half, height));
            }
        }
        for (centre, half, height) in &boxes {
            label_box(&mut m, *centre, *half, *height, false);
        }
        let mut s = ArmSearch::new(&m, Arm::Left, &c).unwrap();
        run(&mut s, &mut m, None);
        let coverage = m.search_coverage(Arm::Left, &c);
        assert!(matches!(
            s.status(&m),
            SearchStatus::Done { .. } | SearchStatus::Exhausted { .. }
        ));
        if coverage.fraction() < 0.99 {
            eprintln!(
                "scene {scene}: {} boxes, {:.4} of the reachable ({coverage:?})",
                boxes.len(),
                coverage.fraction()
            );
        }
        fractions.push((boxes.len(), coverage.fraction()));
    }
    let mut all: Vec<f64> = fractions.iter().map(|f| f.1).collect();
    all.sort_by(f64::total_cmp);
    for n in 2..=6 {
        let of_n: Vec<f64> = fractions.iter().filter(|f| f.0 == n).map(|f| f.1).collect();
        eprintln!(
            "{n} boxes: {} scenes, {} below 99 %, worst {:.4}",
            of_n.len(),
            of_n.iter().filter(|&&f| f < 0.99).count(),
            of_n.iter().cloned().fold(1.0, f64::min)
        );
    }
    eprintln!(
        "all: median {:.4}, worst {:.4}, {} of {} below 99 %",
        all[all.len() / 2],
        all[0],
        all.iter().filter(|&&f| f < 0.99).count(),
        all.len()
    );
}
