//! `summary.svg`: one figure of a finished mission, seen from above with
//! forward (+x) up the page and left (+y) to the left, as the simulator's
//! and the planner's SVGs. The map's columns are shaded by their most
//! informative voxel (contact over free over unknown), collision regions
//! are hatched, labelled objects are boxed with their class and confidence
//! (the target green), the true objects (simulation) are dashed outlines,
//! each arm's path is a line in its colour and every push an arrow along
//! its normal, numbered per contact. A side panel gives the outcome and the
//! figures of the report.

use std::fmt::Write;

use handsight_behaviors::mission::{LabelConfidence, MissionOutcome, MissionReport};
use handsight_planning::{MapSnapshot, VoxelState};
use handsight_robot::Hand;

/// Pixels per metre.
const PX_PER_M: f64 = 1000.0;
/// Margin around the map, px.
const MARGIN_PX: f64 = 40.0;
/// Width of the text panel, px.
const PANEL_PX: f64 = 360.0;
/// How far beyond the map the page may reach to show paths and objects
/// that left it, m.
const PAGE_SLACK_M: f64 = 0.2;
/// Drawn length of a push arrow, m.
const PUSH_ARROW_M: f64 = 0.05;

/// An object as it really is, for the dashed outlines (simulation only).
#[derive(Clone, Debug, PartialEq)]
pub struct TrueObject {
    /// `weight name`, e.g. `light tomato_soup_can`.
    pub label: String,
    /// Footprint `[x_min, x_max, y_min, y_max]`, m.
    pub footprint_m: [f64; 4],
}

fn hand_colour(hand: Hand) -> &'static str {
    match hand {
        Hand::Left => "#1f6fd1",
        Hand::Right => "#b23ab0",
    }
}

fn outcome_colour(outcome: MissionOutcome) -> &'static str {
    match outcome {
        MissionOutcome::Retrieved => "#2e9d3a",
        MissionOutcome::NotFound => "#d98b00",
        MissionOutcome::WrongObject | MissionOutcome::Aborted => "#c62828",
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn label_text(l: &LabelConfidence) -> String {
    format!(
        "{} {} ({:.2} / {:.2})",
        l.label.weight, l.label.object, l.object_confidence, l.weight_confidence
    )
}

/// Renders the figure.
pub fn summary_svg(report: &MissionReport, map: &MapSnapshot, truth: &[TrueObject]) -> String {
    let s = map.voxel_size_m;
    let [mx0, my0, _] = map.origin_m;
    let (mx1, my1) = (mx0 + map.dims[0] as f64 * s, my0 + map.dims[1] as f64 * s);
    // The page shows the map and whatever left it (paths, pushed objects),
    // up to PAGE_SLACK_M beyond it.
    let (mut x0, mut x1, mut y0, mut y1) = (mx0, mx1, my0, my1);
    let mut include = |x: f64, y: f64| {
        if x.is_finite() && y.is_finite() {
            x0 = x0.min(x.max(mx0 - PAGE_SLACK_M));
            x1 = x1.max(x.min(mx1 + PAGE_SLACK_M));
            y0 = y0.min(y.max(my0 - PAGE_SLACK_M));
            y1 = y1.max(y.min(my1 + PAGE_SLACK_M));
        }
    };
    for o in truth {
        let [a, b, c, d] = o.footprint_m;
        include(a, c);
        include(b, d);
    }
    for (_, path) in &report.paths_m {
        for p in path {
            include(p[0], p[1]);
        }
    }
    let map_w = (y1 - y0) * PX_PER_M;
    let map_h = (x1 - x0) * PX_PER_M;
    let width = map_w + 2.0 * MARGIN_PX + PANEL_PX;
    let height = (map_h + 2.0 * MARGIN_PX + 40.0).max(620.0);
    let page = |x: f64, y: f64| {
        (
            MARGIN_PX + (y1 - y) * PX_PER_M,
            MARGIN_PX + 40.0 + (x1 - x) * PX_PER_M,
        )
    };
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(
        svg,
        r##"<defs><pattern id="hatch" width="8" height="8" patternUnits="userSpaceOnUse" patternTransform="rotate(45)"><line x1="0" y1="0" x2="0" y2="8" stroke="#e07b00" stroke-width="2"/></pattern><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="6" markerHeight="6" orient="auto-start-reverse"><path d="M 0 0 L 10 5 L 0 10 z" fill="context-stroke"/></marker></defs>"##
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        svg,
        r#"<text x="{MARGIN_PX}" y="26" font-size="18" font-weight="bold">{} · seed {}</text>"#,
        escape(&report.mission),
        report.seed
    );

    // Workspace and voxel columns.
    let (l, t) = page(mx1, my1);
    let _ = writeln!(
        svg,
        r##"<rect x="{l:.1}" y="{t:.1}" width="{:.1}" height="{:.1}" fill="#d9d9d9" stroke="black"/>"##,
        (my1 - my0) * PX_PER_M,
        (mx1 - mx0) * PX_PER_M
    );
    let mut columns = vec![VoxelState::Unknown; map.dims[0] * map.dims[1]];
    for v in &map.voxels {
        let [ix, iy, _] = v.index;
        if ix < map.dims[0] && iy < map.dims[1] {
            let c = &mut columns[ix * map.dims[1] + iy];
            if (v.state as u8) > (*c as u8) {
                *c = v.state;
            }
        }
    }
    let cell = s * PX_PER_M;
    for ix in 0..map.dims[0] {
        for iy in 0..map.dims[1] {
            let fill = match columns[ix * map.dims[1] + iy] {
                VoxelState::Unknown => continue,
                VoxelState::Free => "#eef4fb",
                VoxelState::Contact => "#5a5a5a",
            };
            let (u, v) = page(mx0 + (ix + 1) as f64 * s, my0 + (iy + 1) as f64 * s);
            let _ = writeln!(
                svg,
                r#"<rect x="{u:.1}" y="{v:.1}" width="{cell:.1}" height="{cell:.1}" fill="{fill}"/>"#
            );
        }
    }
    for r in &map.collision_regions {
        let (u, v) = page(r.max_m[0], r.max_m[1]);
        let _ = writeln!(
            svg,
            r##"<rect x="{u:.1}" y="{v:.1}" width="{:.1}" height="{:.1}" fill="url(#hatch)" fill-opacity="0.6" stroke="#e07b00"/>"##,
            (r.max_m[1] - r.min_m[1]) * PX_PER_M,
            (r.max_m[0] - r.min_m[0]) * PX_PER_M
        );
    }
    for o in truth {
        let [a, b, c, d] = o.footprint_m;
        let (u, v) = page(b, d);
        let _ = writeln!(
            svg,
            r##"<rect x="{u:.1}" y="{v:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#333" stroke-dasharray="5 4"/><text x="{u:.1}" y="{:.1}" font-size="11" fill="#333">{}</text>"##,
            (d - c) * PX_PER_M,
            (b - a) * PX_PER_M,
            v + (b - a) * PX_PER_M + 12.0,
            escape(&o.label)
        );
    }
    for o in &map.objects {
        let (u, v) = page(o.max_m[0], o.max_m[1]);
        let colour = if o.is_target { "#2e9d3a" } else { "#e07b00" };
        let _ = writeln!(
            svg,
            r#"<rect x="{u:.1}" y="{v:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="{colour}" stroke-width="3"/><text x="{u:.1}" y="{:.1}" fill="{colour}" font-weight="bold">{} {:.2}</text>"#,
            (o.max_m[1] - o.min_m[1]) * PX_PER_M,
            (o.max_m[0] - o.min_m[0]) * PX_PER_M,
            v - 5.0,
            escape(&o.class),
            o.confidence
        );
    }

    // Paths and pushes.
    for (hand, path) in &report.paths_m {
        if path.len() < 2 {
            continue;
        }
        let mut points = String::new();
        for p in path {
            let (u, v) = page(p[0], p[1]);
            let _ = write!(points, "{u:.1},{v:.1} ");
        }
        let _ = writeln!(
            svg,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="1.5" stroke-opacity="0.75"/>"#,
            points.trim_end(),
            hand_colour(*hand)
        );
    }
    for c in &report.contacts {
        for (k, push) in c.pushes.iter().enumerate() {
            let (u0, v0) = page(push.start_m[0], push.start_m[1]);
            let (u1, v1) = page(
                push.start_m[0] + push.normal[0] * PUSH_ARROW_M,
                push.start_m[1] + push.normal[1] * PUSH_ARROW_M,
            );
            let colour = hand_colour(push.hand);
            let _ = writeln!(
                svg,
                r#"<line x1="{u0:.1}" y1="{v0:.1}" x2="{u1:.1}" y2="{v1:.1}" stroke="{colour}" stroke-width="2.5" marker-end="url(#arrow)"/><circle cx="{u0:.1}" cy="{v0:.1}" r="7" fill="white" stroke="{colour}"/><text x="{u0:.1}" y="{:.1}" font-size="10" text-anchor="middle" fill="{colour}">{}</text>"#,
                v0 + 3.5,
                k + 1
            );
        }
    }

    // Side panel.
    let px = MARGIN_PX * 2.0 + map_w;
    let mut y = MARGIN_PX + 40.0;
    let colour = outcome_colour(report.outcome);
    let _ = writeln!(
        svg,
        r#"<rect x="{px:.1}" y="{:.1}" width="{:.1}" height="34" rx="6" fill="{colour}"/><text x="{:.1}" y="{:.1}" font-size="20" font-weight="bold" fill="white">{}</text>"#,
        y - 24.0,
        PANEL_PX - 20.0,
        px + 10.0,
        y,
        report.outcome.name().to_uppercase()
    );
    y += 30.0;
    let mut lines: Vec<(String, &str)> = Vec::new();
    for chunk in wrap(&report.reason, 48) {
        lines.push((chunk, "#333"));
    }
    lines.push((String::new(), "#000"));
    lines.push((
        format!("target: {} {}", report.target.weight, report.target.object),
        "#000",
    ));
    lines.push((format!("classifier: {}", report.classifier), "#000"));
    lines.push((format!("evidence: {}", report.evidence_policy), "#000"));
    if let Some(id) = &report.identified {
        lines.push((format!("identified contact #{}", id.contact_id), "#000"));
        lines.push((
            format!("  single hand: {}", label_text(&id.single_hand)),
            "#000",
        ));
        if let Some(v) = &id.verification {
            lines.push((format!("  verified: {}", label_text(v)), "#000"));
        }
    }
    let pushes: usize = report.contacts.iter().map(|c| c.pushes.len()).sum();
    lines.push((String::new(), "#000"));
    lines.push((
        format!("contacts {} · pushes {pushes}", report.contacts.len()),
        "#000",
    ));
    lines.push((
        format!(
            "coverage left {:.1} % · right {:.1} % · all {:.1} %",
            report.coverage.left * 100.0,
            report.coverage.right * 100.0,
            report.coverage_total * 100.0
        ),
        "#000",
    ));
    lines.push((
        format!(
            "sim time {:.1} s · wall {:.1} s",
            report.sim_time_s, report.wall_time_s
        ),
        "#000",
    ));
    lines.push((
        format!(
            "path left {:.2} m · right {:.2} m",
            report.path_length_m.left, report.path_length_m.right
        ),
        "#000",
    ));
    lines.push((
        format!(
            "peak skin cell {:.2} N · wrist {:.1} N",
            report.peak_skin_cell_force_n, report.peak_wrist_force_n
        ),
        "#000",
    ));
    lines.push((
        format!(
            "grip {:.2} / {:.2} N · lift {:.3} m held {:.1} s{}",
            report.grip_force_n.left,
            report.grip_force_n.right,
            report.lift_height_m,
            report.hold_time_s,
            report
                .carried_load_n
                .map_or_else(String::new, |l| format!(" carrying {l:.2} N"))
        ),
        "#000",
    ));
    if let Some(gt) = &report.ground_truth {
        lines.push((String::new(), "#000"));
        lines.push((
            format!(
                "ground truth: target {}",
                if gt.target_present {
                    "present"
                } else {
                    "absent"
                }
            ),
            "#000",
        ));
        if let Some(l) = &gt.lifted {
            lines.push((format!("  lifted: {} {}", l.weight, l.object), "#000"));
        }
        for (id, class) in &gt.contacts {
            lines.push((
                format!("  contact #{id}: {} {}", class.weight, class.object),
                "#555",
            ));
        }
    }
    for (text, fill) in lines {
        let _ = writeln!(
            svg,
            r#"<text x="{px:.1}" y="{y:.1}" fill="{fill}">{}</text>"#,
            escape(&text)
        );
        y += 18.0;
    }
    // Legend.
    y += 12.0;
    for (name, swatch) in [
        ("free", "#eef4fb"),
        ("contact", "#5a5a5a"),
        ("unknown", "#d9d9d9"),
    ] {
        let _ = writeln!(
            svg,
            r#"<rect x="{px:.1}" y="{:.1}" width="14" height="14" fill="{swatch}" stroke="black"/><text x="{:.1}" y="{y:.1}">{name}</text>"#,
            y - 11.0,
            px + 20.0
        );
        y += 18.0;
    }
    for hand in Hand::BOTH {
        let _ = writeln!(
            svg,
            r#"<line x1="{px:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{c}" stroke-width="2.5" marker-end="url(#arrow)"/><text x="{:.1}" y="{y:.1}">{} arm path, pushes</text>"#,
            y - 5.0,
            px + 14.0,
            y - 5.0,
            px + 20.0,
            hand.name(),
            c = hand_colour(hand)
        );
        y += 18.0;
    }
    let _ = writeln!(svg, "</svg>");
    svg
}

/// Splits `text` into lines of at most about `width` characters at spaces
/// (also the campaign plots' labels).
pub(crate) fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split_whitespace() {
        let last = lines.last_mut().expect("never empty");
        if !last.is_empty() && last.len() + 1 + word.len() > width {
            lines.push(word.to_string());
        } else {
            if !last.is_empty() {
                last.push(' ');
            }
            last.push_str(word);
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::fixtures::{contact, decision, name, report};
    use handsight_planning::{Coverage, ObjectRecord, RegionRecord, VoxelRecord};

    #[test]
    fn summary_of_a_hand_made_mission() {
        let r = report(
            MissionOutcome::Retrieved,
            true,
            vec![
                contact(0, 2, decision("bowl", "medium", 0.95), None),
                contact(
                    1,
                    1,
                    decision("mug", "light", 0.93),
                    Some(decision("mug", "light", 0.98)),
                ),
            ],
            vec![(0, name("bowl", "medium")), (1, name("mug", "light"))],
            120.0,
            0.7,
        );
        let coverage = Coverage {
            explored: 10,
            unreachable: 0,
            total: 20,
        };
        let map = MapSnapshot {
            voxel_size_m: 0.02,
            origin_m: [0.0, -0.4, 0.0],
            dims: [30, 40, 8],
            voxels: vec![
                VoxelRecord {
                    index: [5, 5, 0],
                    centre_m: [0.11, -0.29, 0.01],
                    state: VoxelState::Free,
                },
                VoxelRecord {
                    index: [5, 5, 1],
                    centre_m: [0.11, -0.29, 0.03],
                    state: VoxelState::Contact,
                },
                VoxelRecord {
                    index: [6, 5, 0],
                    centre_m: [0.13, -0.29, 0.01],
                    state: VoxelState::Free,
                },
            ],
            objects: vec![
                ObjectRecord {
                    id: 0,
                    class: "bowl".into(),
                    confidence: 0.95,
                    is_target: false,
                    min_m: [0.2, 0.05, 0.0],
                    max_m: [0.3, 0.15, 0.06],
                    voxel_count: 12,
                },
                ObjectRecord {
                    id: 1,
                    class: "mug".into(),
                    confidence: 0.98,
                    is_target: true,
                    min_m: [0.4, -0.2, 0.0],
                    max_m: [0.48, -0.12, 0.1],
                    voxel_count: 9,
                },
            ],
            collision_regions: vec![RegionRecord {
                min_m: [0.18, 0.03, 0.0],
                max_m: [0.32, 0.17, 0.08],
            }],
            coverage_left: coverage,
            coverage_right: coverage,
        };
        let truth = vec![TrueObject {
            label: "light mug".into(),
            footprint_m: [0.41, 0.47, -0.19, -0.13],
        }];
        let svg = summary_svg(&r, &map, &truth);
        let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
        let count = |tag: &str| {
            doc.descendants()
                .filter(|n| n.tag_name().name() == tag)
                .count()
        };
        // Two arm paths; three push arrows plus the two legend arrows.
        assert_eq!(count("polyline"), 2);
        let arrows = doc
            .descendants()
            .filter(|n| n.attribute("marker-end").is_some())
            .count();
        assert_eq!(arrows, 3 + 2);
        // One rect per observed column (the contact one over the free one).
        let columns = doc
            .descendants()
            .filter(|n| {
                n.tag_name().name() == "rect"
                    && matches!(n.attribute("fill"), Some("#eef4fb") | Some("#5a5a5a"))
                    && n.attribute("width") == Some("20.0")
            })
            .count();
        assert_eq!(columns, 2);
        assert!(svg.contains("RETRIEVED"));
        assert!(svg.contains("mug 0.98") && svg.contains("bowl 0.95"));
        assert!(svg.contains("verified: light mug (0.98 / 0.98)"));
        assert!(svg.contains("url(#hatch)"));
        assert!(svg.contains("light mug</text>"));
    }
}
