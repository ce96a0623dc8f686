//! The campaign's SVG figures, drawn directly as grouped bar charts (the
//! figures are counts and shares; a bar with its value printed on it reads
//! faster than a styled axis).

use std::fmt::Write;
use std::path::Path;

use anyhow::Context;

use super::CampaignSummary;
use crate::summary_svg::wrap;

const WIDTH: f64 = 640.0;
const HEIGHT: f64 = 400.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 60.0;
const BOTTOM: f64 = 90.0;
const PALETTE: [&str; 4] = ["#1f6fd1", "#2e9d3a", "#e07b00", "#b23ab0"];

/// One group of bars (one category), a value per series.
pub struct Group {
    /// The category's name under the bars.
    pub label: String,
    /// One value per series; `None` draws no bar (no data).
    pub values: Vec<Option<f64>>,
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A grouped bar chart; `percent` prints values as percentages of 1.
pub fn bar_chart(
    title: &str,
    y_label: &str,
    series: &[&str],
    groups: &[Group],
    percent: bool,
) -> String {
    let y_max = if percent {
        1.0
    } else {
        let m = groups
            .iter()
            .flat_map(|g| g.values.iter().flatten())
            .fold(0.0f64, |a, b| a.max(*b));
        if m <= 0.0 {
            1.0
        } else {
            nice_ceiling(m)
        }
    };
    let plot_w = WIDTH - LEFT - RIGHT;
    let plot_h = HEIGHT - TOP - BOTTOM;
    let y_of = |v: f64| TOP + plot_h * (1.0 - (v / y_max).clamp(0.0, 1.0));
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="24" font-size="16" font-weight="bold" text-anchor="middle">{}</text>"#,
        WIDTH / 2.0,
        escape(title)
    );
    for k in 0..=4 {
        let v = y_max * k as f64 / 4.0;
        let y = y_of(v);
        let tick = if percent {
            format!("{:.0} %", v * 100.0)
        } else {
            format_value(v)
        };
        let _ = writeln!(
            svg,
            r##"<line x1="{LEFT}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{tick}</text>"##,
            WIDTH - RIGHT,
            LEFT - 6.0,
            y + 4.0
        );
    }
    let _ = writeln!(
        svg,
        r#"<text transform="translate(16 {:.1}) rotate(-90)" text-anchor="middle">{}</text>"#,
        TOP + plot_h / 2.0,
        escape(y_label)
    );
    let n_groups = groups.len().max(1) as f64;
    let group_w = plot_w / n_groups;
    let bar_w = (group_w * 0.8) / series.len().max(1) as f64;
    for (gi, g) in groups.iter().enumerate() {
        let gx = LEFT + gi as f64 * group_w + group_w * 0.1;
        for (si, v) in g.values.iter().enumerate() {
            let x = gx + si as f64 * bar_w;
            match v {
                Some(v) => {
                    let y = y_of(*v);
                    let text = if percent {
                        format!("{:.1} %", v * 100.0)
                    } else {
                        format_value(*v)
                    };
                    let _ = writeln!(
                        svg,
                        r#"<rect x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="{}"/><text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="11">{text}</text>"#,
                        bar_w * 0.92,
                        TOP + plot_h - y,
                        PALETTE[si % PALETTE.len()],
                        x + bar_w * 0.46,
                        y - 4.0
                    );
                }
                None => {
                    let _ = writeln!(
                        svg,
                        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="11" fill="#888">n/a</text>"##,
                        x + bar_w * 0.46,
                        TOP + plot_h - 4.0
                    );
                }
            }
        }
        // Long category names wrap under their bars (about 6.5 px a glyph).
        let chars = ((group_w * 0.95) / 6.5).max(6.0) as usize;
        let cx = gx + group_w * 0.4;
        let _ = write!(svg, r#"<text text-anchor="middle" font-size="11">"#);
        for (k, line) in wrap(&g.label, chars).iter().enumerate() {
            let _ = write!(
                svg,
                r#"<tspan x="{cx:.1}" y="{:.1}">{}</tspan>"#,
                TOP + plot_h + 16.0 + 13.0 * k as f64,
                escape(line)
            );
        }
        let _ = writeln!(svg, "</text>");
    }
    let _ = writeln!(
        svg,
        r#"<line x1="{LEFT}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="black"/>"#,
        TOP + plot_h,
        WIDTH - RIGHT,
        TOP + plot_h
    );
    if series.len() > 1 {
        let mut x = LEFT;
        for (si, name) in series.iter().enumerate() {
            let y = HEIGHT - 24.0;
            let _ = writeln!(
                svg,
                r#"<rect x="{x:.1}" y="{:.1}" width="12" height="12" fill="{}"/><text x="{:.1}" y="{y:.1}">{}</text>"#,
                y - 10.0,
                PALETTE[si % PALETTE.len()],
                x + 16.0,
                escape(name)
            );
            x += 30.0 + 7.0 * name.len() as f64;
        }
    }
    let _ = writeln!(svg, "</svg>");
    svg
}

fn format_value(v: f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

/// The smallest of 1, 2, 2.5, 5 times a power of ten at or above `v`.
fn nice_ceiling(v: f64) -> f64 {
    let p = 10f64.powf(v.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|c| *c >= v)
        .unwrap_or(10.0 * p)
}

fn share(a: usize, b: usize) -> Option<f64> {
    (b > 0).then(|| a as f64 / b as f64)
}

/// Every figure of the summary: file name and SVG text.
pub fn figures(s: &CampaignSummary) -> Vec<(&'static str, String)> {
    let mut out = Vec::new();
    out.push((
        "success_rate.svg",
        bar_chart(
            "Success rate",
            "share of missions",
            &["success"],
            &[
                Group {
                    label: format!("target present (n={})", s.target_present),
                    values: vec![s.success_rate_present],
                },
                Group {
                    label: format!("target absent (n={})", s.target_absent),
                    values: vec![s.success_rate_absent],
                },
                Group {
                    label: format!("all (n={})", s.runs + s.errors),
                    values: vec![s.success_rate],
                },
            ],
            true,
        ),
    ));
    let sh = s.single_hand.rates();
    let ve = s.verification.rates();
    out.push((
        "accuracy.svg",
        bar_chart(
            "Classification accuracy per contact",
            "share right",
            &[
                &format!("single hand (n={})", s.single_hand.n),
                &format!("after verification (n={})", s.verification.n),
            ],
            &["object", "weight", "joint"]
                .iter()
                .enumerate()
                .map(|(k, name)| Group {
                    label: name.to_string(),
                    values: vec![sh.map(|r| r[k]), ve.map(|r| r[k])],
                })
                .collect::<Vec<_>>(),
            true,
        ),
    ));
    let c = &s.corrections;
    out.push((
        "verification_corrections.svg",
        bar_chart(
            &format!(
                "Single-hand errors corrected by verification ({} verified)",
                c.verified
            ),
            "share of single-hand errors",
            &["corrected"],
            &["object", "weight", "joint"]
                .iter()
                .enumerate()
                .map(|(k, name)| Group {
                    label: format!("{name} ({}/{})", c.corrected[k], c.errors[k]),
                    values: vec![share(c.corrected[k], c.errors[k])],
                })
                .collect::<Vec<_>>(),
            true,
        ),
    ));
    out.push((
        "pushes_per_contact.svg",
        bar_chart(
            &format!(
                "Pushes per contact (mean {})",
                s.mean_pushes_per_contact
                    .map_or("n/a".to_string(), |m| format!("{m:.2}"))
            ),
            "contacts",
            &["contacts"],
            &s.pushes_per_contact
                .iter()
                .enumerate()
                .map(|(n, count)| Group {
                    label: format!("{n}"),
                    values: vec![Some(*count as f64)],
                })
                .collect::<Vec<_>>(),
            false,
        ),
    ));
    let t = &s.time_to_retrieve_s;
    out.push((
        "time_to_retrieve.svg",
        bar_chart(
            &format!("Simulated time to retrieve (n={})", t.n),
            "s",
            &["time"],
            &[
                Group {
                    label: "median".into(),
                    values: vec![t.median],
                },
                Group {
                    label: "p90".into(),
                    values: vec![t.p90],
                },
                Group {
                    label: "mean".into(),
                    values: vec![t.mean],
                },
            ],
            false,
        ),
    ));
    let cv = &s.coverage_absent;
    out.push((
        "coverage_absent.svg",
        bar_chart(
            &format!(
                "Coverage with the target absent (n={}, {} at >= 99 %)",
                cv.n, s.coverage_absent_full
            ),
            "share of the reachable workspace",
            &["coverage"],
            &[
                Group {
                    label: "min".into(),
                    values: vec![cv.min],
                },
                Group {
                    label: "median".into(),
                    values: vec![cv.median],
                },
                Group {
                    label: "mean".into(),
                    values: vec![cv.mean],
                },
            ],
            true,
        ),
    ));
    out.push((
        "failures.svg",
        bar_chart(
            "Failures by cause",
            "missions",
            &["missions"],
            &s.failures
                .iter()
                .map(|(cause, n)| Group {
                    label: cause.clone(),
                    values: vec![Some(*n as f64)],
                })
                .collect::<Vec<_>>(),
            false,
        ),
    ));
    out
}

/// Writes every figure into `dir`.
pub fn write_figures(s: &CampaignSummary, dir: &Path) -> anyhow::Result<Vec<String>> {
    let mut names = Vec::new();
    for (name, svg) in figures(s) {
        let path = dir.join(name);
        std::fs::write(&path, svg).with_context(|| format!("writing {}", path.display()))?;
        names.push(name.to_string());
    }
    Ok(names)
}
