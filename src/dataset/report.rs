//! The classifier's report on a split: object, weight and joint accuracy
//! per window and per segment (majority vote, as the mission decides), the
//! per-class weight precision of paper 003's Table II, confusion matrices
//! (JSON and SVG) and an ablation over modality subsets in the style of
//! Table I.
//!
//! The ablation evaluates the one trained model with the other modalities
//! masked out by the availability mask (the fusion transformer's mask),
//! not a model retrained per subset as in the paper.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use anyhow::Context;
use handsight_perception::{
    Availability, Example, LearnedClassifier, WeightClass, OBJECT_CLASSES, WEIGHT_CLASSES,
};
use serde::{Deserialize, Serialize};

use super::load::Origin;
use super::RecordingSource;

/// Windows classified per call (bounded memory).
const CHUNK: usize = 64;

/// Accuracies over a set.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Accuracies {
    /// Share with the object right.
    pub object: f64,
    /// Share with the weight class right.
    pub weight: f64,
    /// Share with both right.
    pub joint: f64,
    /// How many were scored.
    pub count: usize,
}

/// An (object, weight) class pair.
type Pair = (usize, usize);

/// Accuracies over one recording source's windows and segments.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SourceAccuracies {
    /// Per window.
    pub windows: Accuracies,
    /// Per segment, majority vote.
    pub segments: Accuracies,
}

/// The full report of a model on one split.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClassifierReport {
    /// Per window, all five modalities.
    pub windows: Accuracies,
    /// Per segment, majority vote of its windows' predictions.
    pub segments: Accuracies,
    /// Per segment kind (push, repush, squeeze, negative), per window.
    pub by_kind: BTreeMap<String, Accuracies>,
    /// Per recording source (`generated`, `mission`), per window and per
    /// segment (majority vote).
    #[serde(default)]
    pub by_source: BTreeMap<String, SourceAccuracies>,
    /// Precision of each weight class (none, light, medium, heavy) over
    /// windows: right predictions of the class / predictions of the class.
    pub weight_precision: BTreeMap<String, f64>,
    /// Object confusion, `[truth][prediction]` window counts.
    pub object_confusion: Vec<Vec<usize>>,
    /// Weight confusion, `[truth][prediction]`.
    pub weight_confusion: Vec<Vec<usize>>,
    /// Per modality subset (`M1` ... `M12345`), per window, in the
    /// order asked for.
    pub ablation: Vec<(String, Accuracies)>,
}

fn argmax(v: &[f32]) -> usize {
    let mut best = 0;
    for (i, x) in v.iter().enumerate() {
        if *x > v[best] {
            best = i;
        }
    }
    best
}

/// Argmax predictions `(object, weight)` of every example with `availability`.
fn predict(
    model: &LearnedClassifier,
    examples: &[Example],
    availability: Option<Availability>,
) -> anyhow::Result<Vec<(usize, usize)>> {
    let mut out = Vec::with_capacity(examples.len());
    for chunk in examples.chunks(CHUNK) {
        let masked: Vec<handsight_perception::Window> = chunk
            .iter()
            .map(|e| {
                let mut w = e.window.clone();
                if let Some(a) = availability {
                    w.availability = a;
                }
                w
            })
            .collect();
        let refs: Vec<&handsight_perception::Window> = masked.iter().collect();
        for (o, w) in model.logits(&refs)? {
            out.push((argmax(&o), argmax(&w)));
        }
    }
    Ok(out)
}

fn accuracies<'a>(pairs: impl Iterator<Item = (&'a (usize, usize), (usize, usize))>) -> Accuracies {
    let (mut n, mut o, mut w, mut j) = (0usize, 0usize, 0usize, 0usize);
    for (p, t) in pairs {
        n += 1;
        let ok_o = p.0 == t.0;
        let ok_w = p.1 == t.1;
        o += ok_o as usize;
        w += ok_w as usize;
        j += (ok_o && ok_w) as usize;
    }
    let d = n.max(1) as f64;
    Accuracies {
        object: o as f64 / d,
        weight: w as f64 / d,
        joint: j as f64 / d,
        count: n,
    }
}

fn vote(preds: &[(usize, usize)]) -> (usize, usize) {
    let mut objects = BTreeMap::new();
    let mut weights = BTreeMap::new();
    for (o, w) in preds {
        *objects.entry(*o).or_insert(0usize) += 1;
        *weights.entry(*w).or_insert(0usize) += 1;
    }
    // Most votes; ties to the lower class index (BTreeMap order).
    let pick = |m: &BTreeMap<usize, usize>| {
        m.iter()
            .fold(
                (0usize, 0usize),
                |best, (k, v)| if *v > best.1 { (*k, *v) } else { best },
            )
            .0
    };
    (pick(&objects), pick(&weights))
}

/// The report of `model` on `examples`, whose origins (source, recording
/// seed, segment index, kind) are in `origins`; `subsets` are the
/// ablation's.
pub fn report(
    model: &LearnedClassifier,
    examples: &[Example],
    origins: &[Origin],
    subsets: &[String],
) -> anyhow::Result<ClassifierReport> {
    let truth: Vec<(usize, usize)> = examples
        .iter()
        .map(|e| (e.label.object, e.label.weight.index()))
        .collect();
    let preds = predict(model, examples, None)?;
    let mut r = ClassifierReport {
        windows: accuracies(preds.iter().zip(truth.iter().copied())),
        object_confusion: vec![vec![0; OBJECT_CLASSES]; OBJECT_CLASSES],
        weight_confusion: vec![vec![0; WEIGHT_CLASSES]; WEIGHT_CLASSES],
        ..Default::default()
    };
    for (p, t) in preds.iter().zip(&truth) {
        r.object_confusion[t.0][p.0] += 1;
        r.weight_confusion[t.1][p.1] += 1;
    }
    for (k, class) in WeightClass::ALL.iter().enumerate() {
        let predicted: usize = (0..WEIGHT_CLASSES).map(|t| r.weight_confusion[t][k]).sum();
        let right = r.weight_confusion[k][k];
        let precision = if predicted == 0 {
            0.0
        } else {
            right as f64 / predicted as f64
        };
        r.weight_precision
            .insert(class.name().to_string(), precision);
    }
    let mut kinds: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    let mut segments: BTreeMap<(RecordingSource, u64, usize), Vec<usize>> = BTreeMap::new();
    for (i, o) in origins.iter().enumerate() {
        let name = serde_json::to_value(o.kind)?
            .as_str()
            .unwrap_or("unknown")
            .to_string();
        kinds.entry(name).or_default().push(i);
        segments
            .entry((o.source, o.seed, o.segment))
            .or_default()
            .push(i);
    }
    for (name, idx) in kinds {
        let acc = accuracies(idx.iter().map(|&i| (&preds[i], truth[i])));
        r.by_kind.insert(name, acc);
    }
    let voted: Vec<(RecordingSource, Pair, Pair)> = segments
        .iter()
        .map(|((source, _, _), idx)| {
            let p: Vec<(usize, usize)> = idx.iter().map(|&i| preds[i]).collect();
            (*source, vote(&p), truth[idx[0]])
        })
        .collect();
    r.segments = accuracies(voted.iter().map(|(_, p, t)| (p, *t)));
    let sources: std::collections::BTreeSet<RecordingSource> =
        origins.iter().map(|o| o.source).collect();
    for source in sources {
        let windows = accuracies(
            origins
                .iter()
                .enumerate()
                .filter(|(_, o)| o.source == source)
                .map(|(i, _)| (&preds[i], truth[i])),
        );
        let segments = accuracies(
            voted
                .iter()
                .filter(|(s, _, _)| *s == source)
                .map(|(_, p, t)| (p, *t)),
        );
        r.by_source.insert(
            source.name().to_string(),
            SourceAccuracies { windows, segments },
        );
    }
    for name in subsets {
        let a =
            Availability::from_subset(name).with_context(|| format!("ablation subset `{name}`"))?;
        let p = predict(model, examples, Some(a))?;
        let acc = accuracies(p.iter().zip(truth.iter().copied()));
        r.ablation.push((name.clone(), acc));
    }
    Ok(r)
}

/// A row-normalised confusion matrix as an SVG heat map.
pub fn confusion_svg(title: &str, labels: &[String], counts: &[Vec<usize>]) -> String {
    let n = labels.len();
    let cell = if n > 10 { 14.0 } else { 48.0 };
    let left = 130.0;
    let top = 40.0;
    let size = cell * n as f64;
    let width = left + size + 20.0;
    let height = top + size + 130.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif">"#
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="20" font-size="14" text-anchor="middle">{title} (rows: truth, columns: prediction, row-normalised)</text>"#,
        left + size / 2.0
    );
    for (t, row) in counts.iter().enumerate() {
        let total: usize = row.iter().sum();
        for (p, &c) in row.iter().enumerate() {
            let v = if total == 0 {
                0.0
            } else {
                c as f64 / total as f64
            };
            let shade = (255.0 * (1.0 - v)).round() as u8;
            let _ = writeln!(
                s,
                r#"<rect x="{:.1}" y="{:.1}" width="{cell}" height="{cell}" fill="rgb({shade},{shade},255)" stroke="\#ddd" stroke-width="0.5"><title>{} -> {}: {c} of {total}</title></rect>"#,
                left + p as f64 * cell,
                top + t as f64 * cell,
                labels[t],
                labels[p]
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="{}" text-anchor="end">{}</text>"#,
            left - 4.0,
            top + (t as f64 + 0.75) * cell,
            (cell * 0.7).min(12.0),
            labels[t]
        );
    }
    for (p, label) in labels.iter().enumerate() {
        let x = left + (p as f64 + 0.75) * cell;
        let y = top + size + 4.0;
        let _ = writeln!(
            s,
            r#"<text x="{x:.1}" y="{y:.1}" font-size="{}" text-anchor="end" transform="rotate(-60 {x:.1} {y:.1})">{label}</text>"#,
            (cell * 0.7).min(12.0)
        );
    }
    s.push_str("</svg>\n");
    s
}

/// Writes `report.json` and the two confusion SVGs into `dir`.
pub fn write_report(
    dir: &Path,
    report: &ClassifierReport,
    object_names: &[String],
) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let json = dir.join("report.json");
    std::fs::write(&json, serde_json::to_string_pretty(report)?)
        .with_context(|| format!("writing {}", json.display()))?;
    let weights: Vec<String> = WeightClass::ALL
        .iter()
        .map(|w| w.name().to_string())
        .collect();
    for (file, title, labels, counts) in [
        (
            "confusion_object.svg",
            "Object confusion",
            object_names,
            &report.object_confusion,
        ),
        (
            "confusion_weight.svg",
            "Weight confusion",
            &weights[..],
            &report.weight_confusion,
        ),
    ] {
        let path = dir.join(file);
        std::fs::write(&path, confusion_svg(title, labels, counts))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

/// The report as Markdown tables.
pub fn markdown(report: &ClassifierReport) -> String {
    let pct = |v: f64| format!("{:.1} %", 100.0 * v);
    let mut s = String::new();
    let row = |s: &mut String, name: &str, a: &Accuracies| {
        let _ = writeln!(
            s,
            "| {name} | {} | {} | {} | {} |",
            pct(a.object),
            pct(a.weight),
            pct(a.joint),
            a.count
        );
    };
    s.push_str("| set | object | weight | joint | n |\n| --- | --- | --- | --- | --- |\n");
    row(&mut s, "windows (M12345)", &report.windows);
    row(&mut s, "segments (majority vote)", &report.segments);
    for (k, a) in &report.by_kind {
        row(&mut s, &format!("windows of {k}"), a);
    }
    for (k, a) in &report.by_source {
        row(&mut s, &format!("windows from {k} recordings"), &a.windows);
        row(
            &mut s,
            &format!("segments from {k} recordings"),
            &a.segments,
        );
    }
    s.push_str(
        "\nWeight precision per class (Table II style):\n\n| class | precision |\n| --- | --- |\n",
    );
    for class in WeightClass::ALL {
        let _ = writeln!(
            s,
            "| {} | {} |",
            class.name(),
            pct(report
                .weight_precision
                .get(class.name())
                .copied()
                .unwrap_or(0.0))
        );
    }
    s.push_str("\nModality ablation (Table I style; one model, other modalities masked):\n\n| subset | object | weight | joint | n |\n| --- | --- | --- | --- | --- |\n");
    for (k, a) in &report.ablation {
        row(&mut s, k, a);
    }
    s
}
