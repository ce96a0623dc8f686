//! One window's inference through the learned classifier (both heads), on
//! one core: the architecture of `configs/perception.toml` (what the mission
//! loads), T = 100 frames, all five modalities; and one training step at
//! batch 32.
//! Run: `cargo bench -p handsight-perception --bench inference -- --warm-up-time 1 --measurement-time 3`.

use criterion::{criterion_group, criterion_main, Criterion};
use handsight_perception::{
    train, AugmentationConfig, Availability, Example, FrameFeatures, Label, LearnedClassifier,
    LearnedConfig, NormalisationStats, ObjectClassifier, PerceptionConfig, TrainingConfig,
    WeightClass, Window, CELLS,
};

fn window(frames: usize) -> Window {
    let out: Vec<FrameFeatures> = (0..frames)
        .map(|t| {
            let mut f = FrameFeatures::default();
            for (c, p) in f.point_cloud.iter_mut().enumerate() {
                let x = 0.001 * (c + t) as f32;
                *p = [x, 0.5 * x, 0.2, 0.3, 0.4, 0.1];
            }
            f.raw_skin
                .iter_mut()
                .enumerate()
                .for_each(|(i, v)| *v = (i % 7) as f32 * 0.1);
            f.skin_wrenches[2] = 0.5 + 0.01 * t as f32;
            f.wrist_wrench[2] = -1.0;
            f.pose = [0.4, 0.1, 0.2 + 0.001 * t as f32, 0.0, 0.0, 0.0, 1.0];
            f
        })
        .collect();
    let mut mask = [false; CELLS];
    mask[..44].fill(true);
    Window::from_frames(&out, mask, Availability::all()).expect("valid window")
}

/// The `[learned]` architecture the mission and the committed model use.
fn committed_architecture() -> LearnedConfig {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../configs/perception.toml");
    PerceptionConfig::load(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .learned
}

fn inference(c: &mut Criterion) {
    let config = committed_architecture();
    let w = window(config.window_frames);
    let stats = NormalisationStats::fit([&w]).expect("stats");
    let mut model = LearnedClassifier::new(config, stats, 0).expect("model");
    c.bench_function(
        "learned classifier, one window (T=100, M12345), 1 thread",
        |b| b.iter(|| model.classify(std::hint::black_box(&w)).expect("classify")),
    );
}

/// One training epoch of one AdamW step on 32 windows (augmented), plus the
/// statistics fit and a one-window validation: the cost of a step at the
/// committed architecture, for planning training runs.
fn training_step(c: &mut Criterion) {
    let config = committed_architecture();
    let examples: Vec<Example> = (0..33)
        .map(|i| Example {
            window: window(config.window_frames),
            label: Label::new(i % 34, WeightClass::ALL[i % 4]).expect("label"),
        })
        .collect();
    let training = TrainingConfig {
        max_epochs: 1,
        batch_size: 32,
        ..TrainingConfig::default()
    };
    let mut group = c.benchmark_group("training");
    group.sample_size(10);
    group.bench_function("one AdamW step, batch 32 (T=100, M12345), 1 thread", |b| {
        b.iter(|| {
            train(
                &config,
                &AugmentationConfig::default(),
                &training,
                &examples[..32],
                &examples[32..],
                |_| {},
            )
            .expect("train")
        })
    });
    group.finish();
}

fn configured() -> Criterion {
    // candle's CPU kernels read RAYON_NUM_THREADS: one core, as the target says.
    if std::env::var_os("RAYON_NUM_THREADS").is_none() {
        std::env::set_var("RAYON_NUM_THREADS", "1");
    }
    Criterion::default()
}

criterion_group! {
    name = benches;
    config = configured();
    targets = inference, training_step
}
criterion_main!(benches);
