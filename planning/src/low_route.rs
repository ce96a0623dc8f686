//! The shortest way between two hand centres at sweep height that keeps
//! the hand clear of every clearance zone and inside its bounds: a
//! visibility graph over the zones' corners (nudged outwards), searched with
//! Dijkstra. Used between gap passes so that the hand does not lift (and
//! leave more unknown) on its way from one pass to the next.

use nalgebra::Point2;

use crate::lift_profile::segment_in_rect;
use crate::reachability::{Reach, Zone};

const NUDGE_M: f64 = 1e-6;

/// Whether the segment `a -> b` passes through a zone's interior.
fn blocked(zones: &[Zone], a: &Point2<f64>, b: &Point2<f64>) -> bool {
    zones.iter().any(|z| {
        segment_in_rect(a, b, &z.lo, &z.hi).is_some_and(|(t0, t1)| {
            let m = a + (b - a) * ((t0 + t1) / 2.0);
            z.strictly_contains(&m)
        })
    })
}

/// The corners to pass between `a` and `b` (neither included); empty when
/// the straight move is clear, `None` when no low way exists (then the move
/// is left straight and the height profile lifts it).
pub(crate) fn low_route(
    reach: &Reach,
    a: &Point2<f64>,
    b: &Point2<f64>,
) -> Option<Vec<Point2<f64>>> {
    let zones = &reach.zones;
    if !blocked(zones, a, b) {
        return Some(Vec::new());
    }
    let mut nodes = vec![*a, *b];
    for z in zones {
        for (x, y) in [
            (z.lo.x - NUDGE_M, z.lo.y - NUDGE_M),
            (z.hi.x + NUDGE_M, z.lo.y - NUDGE_M),
            (z.hi.x + NUDGE_M, z.hi.y + NUDGE_M),
            (z.lo.x - NUDGE_M, z.hi.y + NUDGE_M),
        ] {
            let p = Point2::new(x, y);
            if reach.bounds.contains(&p) && zones.iter().all(|o| !o.strictly_contains(&p)) {
                nodes.push(p);
            }
        }
    }
    let n = nodes.len();
    let mut dist = vec![f64::INFINITY; n];
    let mut prev = vec![usize::MAX; n];
    let mut done = vec![false; n];
    dist[0] = 0.0;
    loop {
        let u = (0..n)
            .filter(|&i| !done[i] && dist[i].is_finite())
            .min_by(|&i, &j| dist[i].total_cmp(&dist[j]))?;
        if u == 1 {
            break;
        }
        done[u] = true;
        for v in 0..n {
            if done[v] || v == u {
                continue;
            }
            let d = dist[u] + (nodes[v] - nodes[u]).norm();
            if d < dist[v] && !blocked(zones, &nodes[u], &nodes[v]) {
                dist[v] = d;
                prev[v] = u;
            }
        }
    }
    let mut out = Vec::new();
    let mut v = prev[1];
    while v != 0 {
        out.push(nodes[v]);
        v = prev[v];
    }
    out.reverse();
    Some(out)
}
