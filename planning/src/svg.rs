//! A top-down SVG of the map, as seen from behind the robot: forward (+x)
//! is up the page and left (+y) is to the left. Each column is drawn grey
//! while unknown, paler as more of it is known, white-green when all of it
//! is free, and red when it holds contact (darker = higher). Collision
//! regions are dashed blue boxes, the target a green box, and the line
//! between the arm regions is black.

use std::fmt::Write;

use crate::{VoxelMap, VoxelState};

impl VoxelMap {
    /// The map as an SVG document, `pixels_per_voxel` pixels per voxel edge
    /// (at least 1).
    pub fn to_svg(&self, pixels_per_voxel: u32) -> String {
        let px = f64::from(pixels_per_voxel.max(1));
        let [nx, ny, nz] = self.grid.dims();
        let s = self.grid.voxel_size_m();
        let o = self.grid.origin_m();
        let top = nz as f64 * s;
        let (w, h) = (ny as f64 * px, nx as f64 * px);
        // World (x, y) to page (left, top).
        let page = |x: f64, y: f64| {
            let col = (o.y + ny as f64 * s - y) / s;
            let row = (o.x + nx as f64 * s - x) / s;
            (col * px, row * px)
        };
        let mut svg = String::new();
        let _ = writeln!(
            svg,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
        );
        for ix in 0..nx {
            for iy in 0..ny {
                let start = self.grid.column_start(ix, iy);
                let col = &self.states[start..start + nz];
                let known = col.iter().filter(|s| **s != VoxelState::Unknown).count();
                let fill = match self.column_max_contact_z_m(ix, iy) {
                    Some(z) => {
                        let t = ((z - o.z) / top).clamp(0.0, 1.0);
                        let g = (200.0 * (1.0 - t)) as u8;
                        format!("rgb(220,{g},{g})")
                    }
                    None if known == nz => "rgb(232,246,232)".to_string(),
                    None => {
                        let v = 150 + (80 * known / nz) as u8;
                        format!("rgb({v},{v},{v})")
                    }
                };
                let (left, top_px) = page(o.x + (ix + 1) as f64 * s, o.y + (iy + 1) as f64 * s);
                let _ = writeln!(
                    svg,
                    r#"<rect x="{left}" y="{top_px}" width="{px}" height="{px}" fill="{fill}"/>"#
                );
            }
        }
        let region = |svg: &mut String, lo: (f64, f64), hi: (f64, f64), style: &str| {
            let (l, t) = page(hi.0, hi.1);
            let (r, b) = page(lo.0, lo.1);
            let _ = writeln!(
                svg,
                r#"<rect x="{l}" y="{t}" width="{}" height="{}" fill="none" {style}/>"#,
                r - l,
                b - t
            );
        };
        for c in self.collision_regions() {
            region(
                &mut svg,
                (c.min_m.x, c.min_m.y),
                (c.max_m.x, c.max_m.y),
                r#"stroke="blue" stroke-width="2" stroke-dasharray="4 3""#,
            );
        }
        for ob in self.objects.iter().filter(|ob| ob.label.is_target) {
            let b = self.bounds_of(ob);
            region(
                &mut svg,
                (b.min_m.x, b.min_m.y),
                (b.max_m.x, b.max_m.y),
                r#"stroke="green" stroke-width="2""#,
            );
        }
        let split_y = o.y + self.split_iy as f64 * s;
        let (sx, _) = page(o.x, split_y);
        let _ = writeln!(
            svg,
            r#"<line x1="{sx}" y1="0" x2="{sx}" y2="{h}" stroke="black" stroke-width="1"/>"#
        );
        svg.push_str("</svg>\n");
        svg
    }
}
