//! Routing a sweep polyline around a keep-out rectangle that the hand can
//! neither enter nor pass over (the stopped arm's hand and the arm above
//! it). Each stretch inside is replaced by the shorter way round the
//! rectangle's boundary that stays inside the hand-centre bounds (the arm's
//! region and the map), else the longer one; when neither fits, the
//! polyline ends where it meets the rectangle (what lies beyond cannot be
//! reached without entering the keep-out or leaving the map).

use nalgebra::Point2;

use crate::connector::CentreBounds;
use crate::lift_profile::segment_in_rect;

fn strictly_inside(p: &Point2<f64>, lo: &Point2<f64>, hi: &Point2<f64>) -> bool {
    p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y
}

/// Position along the rectangle's boundary, counter-clockwise from `lo`.
fn perimeter_u(p: &Point2<f64>, lo: &Point2<f64>, hi: &Point2<f64>) -> f64 {
    let (w, h) = (hi.x - lo.x, hi.y - lo.y);
    let d = [
        (p.y - lo.y).abs(),
        (p.x - hi.x).abs(),
        (p.y - hi.y).abs(),
        (p.x - lo.x).abs(),
    ];
    let edge = (0..4).min_by(|&a, &b| d[a].total_cmp(&d[b])).unwrap_or(0);
    match edge {
        0 => (p.x - lo.x).clamp(0.0, w),
        1 => w + (p.y - lo.y).clamp(0.0, h),
        2 => w + h + (hi.x - p.x).clamp(0.0, w),
        _ => 2.0 * w + h + (hi.y - p.y).clamp(0.0, h),
    }
}

/// Corners passed going the shorter way round from `a` to `b` if they are
/// all inside `bounds`, else the longer way's if they are, else `None`.
fn detour(
    a: &Point2<f64>,
    b: &Point2<f64>,
    lo: &Point2<f64>,
    hi: &Point2<f64>,
    bounds: &CentreBounds,
) -> Option<Vec<Point2<f64>>> {
    let (w, h) = (hi.x - lo.x, hi.y - lo.y);
    let perimeter = 2.0 * (w + h);
    let corners = [
        (0.0, Point2::new(lo.x, lo.y)),
        (w, Point2::new(hi.x, lo.y)),
        (w + h, Point2::new(hi.x, hi.y)),
        (2.0 * w + h, Point2::new(lo.x, hi.y)),
    ];
    let ua = perimeter_u(a, lo, hi);
    let ub = perimeter_u(b, lo, hi);
    let ccw = (ub - ua).rem_euclid(perimeter);
    let way = |counter_clockwise: bool| {
        let mut out = Vec::new();
        for (u, c) in corners {
            let (du, len) = if counter_clockwise {
                ((u - ua).rem_euclid(perimeter), ccw)
            } else {
                ((ua - u).rem_euclid(perimeter), perimeter - ccw)
            };
            if du > 1e-12 && du < len - 1e-12 {
                out.push((du, c));
            }
        }
        out.sort_by(|x, y| x.0.total_cmp(&y.0));
        let out: Vec<Point2<f64>> = out.into_iter().map(|(_, c)| c).collect();
        out.iter().all(|c| bounds.contains(c)).then_some(out)
    };
    let shorter_ccw = ccw <= perimeter - ccw;
    way(shorter_ccw).or_else(|| way(!shorter_ccw))
}

/// `poly` with every stretch strictly inside `[lo, hi]` replaced by the
/// shorter way round the boundary. A polyline that starts inside begins
/// where it leaves; one that ends inside ends where it enters.
pub(crate) fn route_around(
    poly: &[Point2<f64>],
    lo: &Point2<f64>,
    hi: &Point2<f64>,
    bounds: &CentreBounds,
) -> Vec<Point2<f64>> {
    let mut out: Vec<Point2<f64>> = Vec::with_capacity(poly.len());
    let Some(first) = poly.first() else {
        return out;
    };
    let mut entry: Option<Point2<f64>> = None;
    let mut inside = strictly_inside(first, lo, hi);
    if !inside {
        out.push(*first);
    }
    for w in poly.windows(2) {
        let (a, b) = (w[0], w[1]);
        let crossing = segment_in_rect(&a, &b, lo, hi).filter(|&(t0, t1)| {
            t1 - t0 > 1e-12 && strictly_inside(&(a + (b - a) * ((t0 + t1) / 2.0)), lo, hi)
        });
        match crossing {
            None => {
                if !inside {
                    out.push(b);
                }
            }
            Some((t0, t1)) => {
                if !inside {
                    let e = a + (b - a) * t0;
                    out.push(e);
                    entry = Some(e);
                    inside = true;
                }
                if t1 < 1.0 - 1e-12 {
                    let x = a + (b - a) * t1;
                    if let Some(e) = entry.take() {
                        match detour(&e, &x, lo, hi, bounds) {
                            Some(corners) => out.extend(corners),
                            None => break,
                        }
                    }
                    out.push(x);
                    out.push(b);
                    inside = false;
                }
            }
        }
    }
    out.dedup_by(|p, q| (*p - *q).norm() < 1e-12);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lane_through_the_rectangle_goes_round_it() {
        let lo = Point2::new(0.4, -0.1);
        let hi = Point2::new(0.5, 0.05);
        let poly = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.0)];
        let got = route_around(&poly, &lo, &hi, &wide());
        // Shorter way: round the top edge (y = 0.05), 0.05 away versus 0.1.
        assert_eq!(
            got,
            vec![
                Point2::new(0.0, 0.0),
                Point2::new(0.4, 0.0),
                Point2::new(0.4, 0.05),
                Point2::new(0.5, 0.05),
                Point2::new(0.5, 0.0),
                Point2::new(1.0, 0.0),
            ]
        );
        for w in got.windows(2) {
            let mid = w[0] + (w[1] - w[0]) / 2.0;
            assert!(!strictly_inside(&mid, &lo, &hi));
        }
    }

    #[test]
    fn a_polyline_clear_of_the_rectangle_is_unchanged() {
        let lo = Point2::new(0.4, 0.1);
        let hi = Point2::new(0.5, 0.2);
        let poly = vec![
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(1.0, 0.3),
        ];
        assert_eq!(route_around(&poly, &lo, &hi, &wide()), poly);
    }

    fn wide() -> CentreBounds {
        CentreBounds {
            lo: Point2::new(-10.0, -10.0),
            hi: Point2::new(10.0, 10.0),
        }
    }

    #[test]
    fn the_detour_stays_inside_the_bounds() {
        let lo = Point2::new(0.4, -0.1);
        let hi = Point2::new(0.5, 0.05);
        let poly = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.0)];
        // The shorter way (y = 0.05) is outside: it goes the longer way.
        let bounds = CentreBounds {
            lo: Point2::new(0.0, -0.2),
            hi: Point2::new(1.0, 0.02),
        };
        let got = route_around(&poly, &lo, &hi, &bounds);
        assert!(got.iter().all(|p| bounds.contains(p)), "{got:?}");
        assert!(got.contains(&Point2::new(0.4, -0.1)));
        assert_eq!(got.last(), Some(&Point2::new(1.0, 0.0)));
        // Neither way fits: the polyline ends where it meets the rectangle.
        let tight = CentreBounds {
            lo: Point2::new(0.0, -0.05),
            hi: Point2::new(1.0, 0.02),
        };
        let got = route_around(&poly, &lo, &hi, &tight);
        assert_eq!(got, vec![Point2::new(0.0, 0.0), Point2::new(0.4, 0.0)]);
    }
}
