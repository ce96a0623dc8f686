//! A top-down SVG of the simulated scene, as seen from behind the robot:
//! forward (+x) is up the page and left (+y) to the left, as planning's map
//! SVG. The workspace is a grey rectangle, objects their footprints (boxes
//! as rotated rectangles, round shapes as circles) with their names, each
//! hand the outline of its box with its skin cells as dots (palm green,
//! back grey, edges orange), and optional hand trails as polylines.

use std::fmt::Write;

use handsight_robot::{Hand, PerHand, Robot, SkinRegion};
use nalgebra::{Point3, Vector3};

use crate::{ObjectShape, SimRobot};

/// Pixels per metre.
const PX_PER_M: f64 = 1000.0;
/// Margin around the workspace, m.
const MARGIN_M: f64 = 0.12;

/// Renders `robot`'s current state, with `trails` (world `[x, y]` per frame,
/// per hand) drawn as lines.
pub fn top_view_svg(robot: &SimRobot, trails: &PerHand<Vec<[f64; 2]>>) -> String {
    let [x0, x1, y0, y1] = robot.config().world.workspace_bounds_m();
    let (w, h) = (
        (y1 - y0 + 2.0 * MARGIN_M) * PX_PER_M,
        (x1 - x0 + 2.0 * MARGIN_M) * PX_PER_M,
    );
    let page = |x: f64, y: f64| {
        (
            (y1 + MARGIN_M - y) * PX_PER_M,
            (x1 + MARGIN_M - x) * PX_PER_M,
        )
    };
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}">"#
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let (l, t) = page(x1, y1);
    let _ = writeln!(
        svg,
        r#"<rect x="{l:.1}" y="{t:.1}" width="{:.1}" height="{:.1}" fill="rgb(235,235,235)" stroke="black"/>"#,
        (y1 - y0) * PX_PER_M,
        (x1 - x0) * PX_PER_M
    );
    let truth = robot.ground_truth();
    for (placement, object) in robot.placements().zip(&truth.objects) {
        let c = object.pose.translation.vector;
        let (cx, cy) = page(c.x, c.y);
        match &placement.shape {
            ObjectShape::Box { size_m } => {
                let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
                let mut points = String::new();
                for (sx, sy) in corners {
                    let p =
                        object.pose * Point3::new(sx * size_m[0] / 2.0, sy * size_m[1] / 2.0, 0.0);
                    let (u, v) = page(p.x, p.y);
                    let _ = write!(points, "{u:.1},{v:.1} ");
                }
                let _ = writeln!(
                    svg,
                    r#"<polygon points="{points}" fill="rgb(120,150,210)" stroke="rgb(40,60,120)"/>"#
                );
            }
            ObjectShape::Cylinder { radius_m, .. } | ObjectShape::Sphere { radius_m } => {
                let _ = writeln!(
                    svg,
                    r#"<circle cx="{cx:.1}" cy="{cy:.1}" r="{:.1}" fill="rgb(120,150,210)" stroke="rgb(40,60,120)"/>"#,
                    radius_m * PX_PER_M
                );
            }
            ObjectShape::Frustum {
                bottom_radius_m,
                top_radius_m,
                ..
            } => {
                let r = bottom_radius_m.max(*top_radius_m);
                let _ = writeln!(
                    svg,
                    r#"<circle cx="{cx:.1}" cy="{cy:.1}" r="{:.1}" fill="rgb(120,150,210)" stroke="rgb(40,60,120)"/>"#,
                    r * PX_PER_M
                );
            }
        }
        let _ = writeln!(
            svg,
            r#"<text x="{cx:.1}" y="{cy:.1}" font-size="11" text-anchor="middle" font-family="sans-serif">{} ({})</text>"#,
            placement.name,
            placement.weight.name()
        );
    }
    for hand in Hand::BOTH {
        let trail = &trails[hand];
        if trail.len() > 1 {
            let mut points = String::new();
            for [x, y] in trail {
                let (u, v) = page(*x, *y);
                let _ = write!(points, "{u:.1},{v:.1} ");
            }
            let _ = writeln!(
                svg,
                r#"<polyline points="{points}" fill="none" stroke="rgb(200,60,60)" stroke-width="2"/>"#
            );
        }
        let pose = robot.hand_pose(hand);
        let layout = robot.skin_layout(hand);
        let e = layout.hand_half_extents_m;
        // The box's outline from above: the hull of its corners' projections.
        let mut corners: Vec<(f64, f64)> = Vec::with_capacity(8);
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                for sz in [-1.0, 1.0] {
                    let p = pose * Point3::from(Vector3::new(sx * e.x, sy * e.y, sz * e.z));
                    corners.push(page(p.x, p.y));
                }
            }
        }
        let mut points = String::new();
        for (u, v) in convex_hull(corners) {
            let _ = write!(points, "{u:.1},{v:.1} ");
        }
        let _ = writeln!(
            svg,
            r#"<polygon points="{points}" fill="rgb(250,230,200)" stroke="black"/>"#
        );
        for cell in &layout.cells {
            let p = pose * cell.position_in_hand_m();
            let (u, v) = page(p.x, p.y);
            let fill = match cell.region {
                SkinRegion::Palm => "rgb(40,160,60)",
                SkinRegion::Back => "rgb(130,130,130)",
                SkinRegion::TipEdge | SkinRegion::SideEdge => "rgb(230,140,30)",
            };
            let _ = writeln!(
                svg,
                r#"<circle cx="{u:.1}" cy="{v:.1}" r="3" fill="{fill}"/>"#
            );
        }
        let (u, v) = page(pose.translation.x, pose.translation.y);
        let _ = writeln!(
            svg,
            r#"<text x="{u:.1}" y="{:.1}" font-size="12" text-anchor="middle" font-family="sans-serif">{}</text>"#,
            v - 50.0,
            hand.name()
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// Andrew's monotone chain, counter-clockwise, no repeated first point.
fn convex_hull(mut p: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::convex_hull;

    #[test]
    fn hull_of_a_square_with_an_inner_point() {
        let h = convex_hull(vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (0.5, 0.5),
            (1.0, 1.0),
            (0.0, 1.0),
            (1.0, 1.0),
        ]);
        assert_eq!(h.len(), 4);
        assert!(!h.contains(&(0.5, 0.5)));
    }
}
