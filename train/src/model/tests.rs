//! Parameter counts, size bounds and output shapes of the networks.

use super::*;
use crate::features::FeatureKind;
use burn::module::Module;
use burn::tensor::{Device, Tensor};

fn spec(kind: ModelKind, mics: usize) -> NetSpec {
    NetSpec::stft(
        ModelConfig {
            kind,
            ..Default::default()
        },
        mics,
        FeatureKind::Paper.channels(),
    )
}

#[test]
fn paper_parameter_count_is_the_originals() {
    let net = spec(ModelKind::Paper, 4).init(&Device::flex());
    assert_eq!(trainable_params(&net), 8_374_472);
    let parts: usize = net.parts().iter().map(|p| p.1).sum();
    assert_eq!(parts, 8_374_472);
    let mut no_bs = spec(ModelKind::Paper, 4);
    no_bs.model.background_sub = false;
    assert_eq!(trainable_params(&no_bs.init(&Device::flex())), 8_366_404);
}

#[test]
fn the_size_estimate_is_close_and_corrupt_specs_are_refused_before_allocating() {
    for (kind, m) in [
        (ModelKind::Paper, 4),
        (ModelKind::Small, 4),
        (ModelKind::Small, 1),
    ] {
        let s = spec(kind, m);
        s.validate().unwrap();
        let n = trainable_params(&s.init(&Device::flex())) as f64;
        let e = s.estimated_params();
        assert!(
            (e / n - 1.0).abs() < 0.05,
            "{kind:?} {m} mics: estimate {e}, actual {n}"
        );
    }
    // Found by sneak-fuzz (checkpoint target): a net.json with a huge width made
    // load_run allocate 38 GB and abort.
    let mut s = spec(ModelKind::Small, 4);
    s.model.small_widths = vec![32, 100_000, 64];
    let e = s.validate().unwrap_err().to_string();
    assert!(e.contains("small_widths[1]") && e.contains("100000"), "{e}");
    s.model.small_widths = vec![4096; 16];
    let e = s.validate().unwrap_err().to_string();
    assert!(
        e.contains("estimated parameters") && e.contains("MAX_PARAMS"),
        "{e}"
    );
    let mut s = spec(ModelKind::Paper, 64);
    s.model.spec_feat_nc = 4096;
    assert!(s.validate().unwrap_err().to_string().contains("MAX_PARAMS"));
    for bad in [0, 65, usize::MAX] {
        let s = spec(ModelKind::Small, bad);
        assert!(s.validate().unwrap_err().to_string().contains("mics"));
    }
    let mut s = spec(ModelKind::Paper, 4);
    s.model.dilations = vec![2, 0];
    assert!(
        s.validate()
            .unwrap_err()
            .to_string()
            .contains("dilations[1]")
    );
}

#[test]
fn small_is_well_under_a_million() {
    for m in [1, 2, 4, 8] {
        let n = trainable_params(&spec(ModelKind::Small, m).init(&Device::flex()));
        assert!(n < 1_000_000 && n > 10_000, "{m} mics: {n}");
    }
}

#[test]
fn output_shapes() {
    let d = Device::flex();
    for (kind, m, b) in [(ModelKind::Small, 3, 2), (ModelKind::Paper, 2, 1)] {
        let net = spec(kind, m).init(&d).valid();
        let x = Tensor::<5>::random(
            [b, m, 2, 257, 345],
            burn::tensor::Distribution::Normal(0.0, 1.0),
            &d,
        );
        let o = net.forward(x.clone(), x);
        assert_eq!(o.sin.dims(), [b]);
        assert_eq!(o.presence.dims(), [b]);
        let s: Vec<f32> = o.sin.into_data().try_to_vec::<f32>().unwrap();
        assert!(s.iter().all(|v| v.abs() <= 1.0 && v.is_finite()));
    }
}

fn max_abs_diff(a: Tensor<4>, b: Tensor<4>) -> (f32, f32) {
    let a: Vec<f32> = a.into_data().try_to_vec::<f32>().unwrap();
    let b: Vec<f32> = b.into_data().try_to_vec::<f32>().unwrap();
    assert_eq!(a.len(), b.len());
    let scale = a.iter().fold(0f32, |m, v| m.max(v.abs()));
    let diff = a
        .iter()
        .zip(&b)
        .fold(0f32, |m, (x, y)| m.max((x - y).abs()));
    (diff, scale)
}

#[test]
fn paper_final_conv_with_the_resize_inside_equals_resize_then_conv() {
    let d = Device::flex();
    d.seed(3);
    let net = super::PaperNet::new(&ModelConfig::default(), 2, 2, &d);
    let y = Tensor::<4>::random(
        [2, 256, 6, 12],
        burn::tensor::Distribution::Normal(0.0, 1.0),
        &d,
    );
    let (diff, scale) = max_abs_diff(
        net.direct_final_conv(y.clone(), 24, 48),
        net.final_conv_for_test(y, 24, 48),
    );
    assert!(scale > 0.1, "{scale}");
    assert!(
        diff <= 1e-5 * scale,
        "max |direct − resized| = {diff} at scale {scale}"
    );
}

#[test]
fn a_bias_free_1x1_conv_commutes_with_the_bilinear_resize() {
    let d = Device::flex();
    d.seed(4);
    let proj = burn::nn::conv::Conv2dConfig::new([32, 8], [1, 1])
        .with_bias(false)
        .init(&d);
    let x = Tensor::<4>::random(
        [3, 32, 16, 21],
        burn::tensor::Distribution::Normal(0.0, 1.0),
        &d,
    );
    let (diff, scale) = max_abs_diff(
        proj.forward(super::layers::resize(x.clone(), 60, 120)),
        super::layers::resize(proj.forward(x), 60, 120),
    );
    assert!(scale > 0.1, "{scale}");
    assert!(diff <= 1e-5 * scale, "max diff {diff} at scale {scale}");
}

#[test]
fn resize_as_two_matrix_products_equals_burns_bilinear_interpolate() {
    let d = Device::flex();
    d.seed(5);
    // The network's resizes: up (16×21 → 60×120, 60×120 → 240×480), down (64×86 → 60×80),
    // and the ASPP's broadcast of a pooled 1×1 map.
    for ([h0, w0], [h, w]) in [
        ([16, 21], [60, 120]),
        ([60, 120], [240, 480]),
        ([64, 86], [60, 80]),
        ([1, 1], [60, 120]),
    ] {
        let x = Tensor::<4>::random(
            [2, 3, h0, w0],
            burn::tensor::Distribution::Normal(0.0, 1.0),
            &d,
        );
        let (diff, scale) = max_abs_diff(
            super::layers::resize_reference(x.clone(), h, w),
            super::layers::resize(x, h, w),
        );
        assert!(scale > 0.1, "{scale}");
        assert!(
            diff <= 1e-5 * scale,
            "{h0}×{w0} → {h}×{w}: max diff {diff} at scale {scale}"
        );
    }
}

/// `compact` with a distance row: the size estimate is exact, the row is not read by the
/// trunk (sin, cos and presence ignore it; presence reads it with
/// `model.compact_distance_presence`) and the near/far logit depends on it; a spec whose
/// distance rows leave no trunk row is refused by name.
#[test]
fn compacts_distance_rows_reach_the_near_far_head_alone() {
    for presence in [false, true] {
        distance_rows_reach(presence);
    }
}

fn distance_rows_reach(presence_reads_them: bool) {
    let d = Device::flex();
    let (rows, lags, segments) = (7, 93, 8);
    let s = NetSpec {
        model: ModelConfig {
            kind: ModelKind::Compact,
            compact_width: 64,
            compact_distance_presence: presence_reads_them,
            ..Default::default()
        },
        mics: rows,
        in_channels: 1,
        bins: lags,
        frames: segments,
        distance_rows: 1,
    };
    s.validate().unwrap();
    let net = s.init(&d);
    assert_eq!(trainable_params(&net) as f64, s.estimated_params());
    let net = net.valid();
    let x = Tensor::<5>::random(
        [2, rows, 1, lags, segments],
        burn::tensor::Distribution::Normal(0.0, 1.0),
        &d,
    );
    let other = Tensor::<5>::random(
        [2, 1, 1, lags, segments],
        burn::tensor::Distribution::Normal(0.0, 1.0),
        &d,
    );
    let y = Tensor::cat(vec![x.clone().narrow(1, 0, rows - 1), other], 1);
    let (a, b) = (net.forward(x.clone(), x), net.forward(y.clone(), y));
    let v = |t: Tensor<1>| t.into_data().try_to_vec::<f32>().unwrap();
    let moved = |p: &[f32], q: &[f32]| p.iter().zip(q).any(|(p, q)| (p - q).abs() > 1e-4);
    assert_eq!(v(a.sin), v(b.sin));
    assert_eq!(v(a.cos), v(b.cos));
    let (pa, pb) = (v(a.presence), v(b.presence));
    if presence_reads_them {
        assert!(moved(&pa, &pb), "{pa:?} {pb:?}");
    } else {
        assert_eq!(pa, pb);
    }
    let (fa, fb) = (v(a.far), v(b.far));
    assert!(moved(&fa, &fb), "{fa:?} {fb:?}");
    let bad = NetSpec {
        distance_rows: rows,
        ..s
    };
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("distance_rows"), "{e}");
}

/// Calibration's shift lowers the near/far logit by exactly its amount and leaves every other
/// output alone, with and without a distance head.
#[test]
fn shifting_the_far_logit_moves_it_alone() {
    let d = Device::flex();
    for distance_rows in [0, 1] {
        let s = NetSpec {
            model: ModelConfig {
                kind: ModelKind::Compact,
                compact_width: 32,
                ..Default::default()
            },
            mics: 7,
            in_channels: 1,
            bins: 33,
            frames: 8,
            distance_rows,
        };
        let net = s.init(&d);
        let x = Tensor::<5>::random([3, 7, 1, 33, 8], burn::tensor::Distribution::Default, &d);
        let v = |t: Tensor<1>| t.into_data().try_to_vec::<f32>().unwrap();
        let a = net.valid().forward(x.clone(), x.clone());
        let b = net.shift_far_logit(1.5).valid().forward(x.clone(), x);
        assert_eq!(v(a.sin), v(b.sin));
        assert_eq!(v(a.presence), v(b.presence));
        for (p, q) in v(a.far).iter().zip(v(b.far)) {
            assert!(
                (p - 1.5 - q).abs() < 1e-5,
                "rows {distance_rows}: {p} -> {q}"
            );
        }
    }
}
