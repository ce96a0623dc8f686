//! Gap passes: low passes at sweep height over the reachable voxels that
//! the path so far leaves unknown (paper 003, III-B b: exploration goes on
//! "until all voxels are explored").
//!
//! Lifting over a collision region leaves unknown the voxels under the
//! raised hand beside the region and under its ramps. Those columns are
//! targets; each pass runs along x at one y, inside one stretch of that line
//! where the hand at sweep height is clear of every clearance zone, and
//! covers the targets its footprint holds. Lines are chosen greedily (most
//! targets first) among the lanes, the zones' edges (hand right beside an
//! obstacle) and the targets' own rows; passes are visited nearest first.

use nalgebra::Point2;

use crate::reachability::{Reach, COVER_TOLERANCE_M, ZONE_TOLERANCE_M};

/// One low pass, from `from` to `to` along x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pass {
    pub from: Point2<f64>,
    pub to: Point2<f64>,
    /// The free stretch of its line it lies in (x range).
    pub stretch: (f64, f64),
    /// For a probe: the lifted hand centre it visits from `from` (= `to`)
    /// and returns from, for voxels only a raised hand can hold.
    pub probe: Option<Point2<f64>>,
    /// For a probe entered by two axis moves: the corner between them.
    pub via: Option<Point2<f64>>,
}

impl Pass {
    /// The pass grown along its stretch to at least `min_len_m` (or the
    /// whole stretch), keeping its direction.
    pub fn extended(&self, min_len_m: f64) -> Pass {
        let len = (self.to.x - self.from.x).abs();
        if len >= min_len_m {
            return *self;
        }
        let (a, b) = self.stretch;
        let (lo, hi) = (self.from.x.min(self.to.x), self.from.x.max(self.to.x));
        let grow = (min_len_m - len) / 2.0;
        let mut lo2 = (lo - grow).max(a);
        let mut hi2 = (hi + grow).min(b);
        // Give what one side lacks to the other.
        lo2 = (lo2 - (hi + grow - hi2)).max(a);
        hi2 = (hi2 + (lo2 - (lo - grow)).max(0.0)).min(b);
        let y = self.from.y;
        let (from, to) = if self.from.x <= self.to.x {
            (lo2, hi2)
        } else {
            (hi2, lo2)
        };
        Pass {
            from: Point2::new(from, y),
            to: Point2::new(to, y),
            stretch: self.stretch,
            probe: self.probe,
            via: self.via,
        }
    }
}

/// Stretches of the line at `y` (hand-centre x intervals, closed) where the
/// hand at sweep height is clear of every zone.
fn free_intervals(reach: &Reach, y: f64) -> Vec<(f64, f64)> {
    let e = ZONE_TOLERANCE_M;
    let mut out = vec![(reach.bounds.lo.x, reach.bounds.hi.x)];
    for z in reach
        .zones
        .iter()
        .filter(|z| z.lo.y + e < y && y < z.hi.y - e)
    {
        let (zl, zh) = (z.lo.x + e, z.hi.x - e);
        let mut next = Vec::with_capacity(out.len() + 1);
        for &(a, b) in &out {
            if zh <= a || zl >= b {
                next.push((a, b));
                continue;
            }
            if a <= zl {
                next.push((a, zl));
            }
            if zh <= b {
                next.push((zh, b));
            }
        }
        out = next;
    }
    out
}

/// Where on the line's free stretches the hand can stand to hold column
/// `t`: `(stretch index, hand-centre x)`.
fn cover_from(
    reach: &Reach,
    stretches: &[(f64, f64)],
    y: f64,
    t: &Point2<f64>,
) -> Option<(usize, f64)> {
    let hx = reach.hand.half_x_m - COVER_TOLERANCE_M;
    let hy = reach.hand.half_y_m - COVER_TOLERANCE_M;
    if (t.y - y).abs() > hy {
        return None;
    }
    stretches.iter().enumerate().find_map(|(i, &(a, b))| {
        let x = t.x.clamp(a, b);
        ((x - t.x).abs() <= hx).then_some((i, x))
    })
}

/// Passes that cover as many of the `targets` (column centres) as the
/// hand can reach from sweep height, plus the `probes`, ordered nearest
/// first from `start`.
pub(crate) fn plan_passes(
    reach: &Reach,
    targets: &[Point2<f64>],
    probes: Vec<Pass>,
    lane_ys: &[f64],
    start: &Point2<f64>,
) -> Vec<Pass> {
    let (ylo, yhi) = (reach.bounds.lo.y, reach.bounds.hi.y);
    let mut ys: Vec<f64> = lane_ys
        .iter()
        .copied()
        .chain(reach.zones.iter().flat_map(|z| [z.lo.y, z.hi.y]))
        .chain([ylo, yhi])
        .chain(targets.iter().map(|t| t.y))
        .map(|y| y.clamp(ylo, yhi))
        .collect();
    ys.sort_by(f64::total_cmp);
    ys.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let lines: Vec<(f64, Vec<(f64, f64)>)> = ys
        .into_iter()
        .map(|y| (y, free_intervals(reach, y)))
        .collect();
    let mut left: Vec<Point2<f64>> = targets.to_vec();
    let mut passes = Vec::new();
    loop {
        let best = lines
            .iter()
            .enumerate()
            .map(|(i, (y, st))| {
                let n = left
                    .iter()
                    .filter(|t| cover_from(reach, st, *y, t).is_some())
                    .count();
                (n, i)
            })
            .max_by(|a, b| a.0.cmp(&b.0).then(b.1.cmp(&a.1)));
        let Some((n, i)) = best else { break };
        if n == 0 {
            break;
        }
        let (y, stretches) = &lines[i];
        let mut spans: Vec<Option<(f64, f64)>> = vec![None; stretches.len()];
        left.retain(|t| match cover_from(reach, stretches, *y, t) {
            Some((k, x)) => {
                let s = spans[k].get_or_insert((x, x));
                s.0 = s.0.min(x);
                s.1 = s.1.max(x);
                false
            }
            None => true,
        });
        passes.extend(
            spans
                .into_iter()
                .zip(stretches)
                .filter_map(|(span, st)| span.map(|sp| (sp, *st)))
                .map(|((a, b), stretch)| Pass {
                    from: Point2::new(a, *y),
                    to: Point2::new(b, *y),
                    stretch,
                    probe: None,
                    via: None,
                }),
        );
    }
    passes.extend(probes);
    order_nearest_first(passes, start)
}

/// Nearest-neighbour tour over the passes, each run from its nearer end.
fn order_nearest_first(mut passes: Vec<Pass>, start: &Point2<f64>) -> Vec<Pass> {
    let mut out = Vec::with_capacity(passes.len());
    let mut here = *start;
    while !passes.is_empty() {
        let (i, flip, _) = passes
            .iter()
            .enumerate()
            .flat_map(|(i, p)| {
                [
                    (i, false, (p.from - here).norm()),
                    (i, true, (p.to - here).norm()),
                ]
            })
            .min_by(|a, b| a.2.total_cmp(&b.2))
            .expect("passes is not empty");
        let p = passes.remove(i);
        let p = if flip {
            Pass {
                from: p.to,
                to: p.from,
                stretch: p.stretch,
                probe: p.probe,
                via: p.via,
            }
        } else {
            p
        };
        here = p.to;
        out.push(p);
    }
    out
}
