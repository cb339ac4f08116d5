//! The paper's metrics and tables (`train.py`, `run_dataloader`), as Markdown and JSON.
//!
//! Per bucket (`{sneaky,normal,loud,still}_{static,dynamic}`, `empty_{static,dynamic}`) and
//! overall: angular MAE in degrees (exact wrap-around, person clips only), the original's figure
//! (wrap-around pixel error of a 1440-px panorama truncated to an integer, then averaged; ÷4 for
//! degrees), near/far accuracy (clips with a valid depth), presence accuracy and F1 (logit > 0).
//! Unlike the original, the test tail is kept unless `drop_last` is asked for.

use crate::data::{Clip, ClipSet, Loader};
use crate::error::{Error, Result};
use crate::features::FeatureShape;
use crate::featurizer::Featurizer;
use crate::loss::{self, PX_PER_RAD};
use crate::model::Net;
use crate::symmetry::Symmetry;
use burn::module::Module;
use burn::tensor::{Device, Tensor, TensorData};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::Arc;

/// One clip's prediction. Baselines without a near/far or presence output leave them `None`.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct Prediction {
    /// Azimuth, radians in [0, 2π).
    pub theta: f64,
    /// Near/far logit (positive = far).
    pub far_logit: Option<f32>,
    /// Presence logit.
    pub presence_logit: Option<f32>,
}

/// Metrics of one bucket (or overall).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
pub struct BucketMetrics {
    /// Clips.
    pub n: usize,
    /// Person clips (angle metrics).
    pub n_person: usize,
    /// Exact wrap-around angular MAE, degrees.
    pub mae_deg: Option<f64>,
    /// The original's figure: mean of int-truncated wrap-around pixel errors (1440 px = 360°).
    pub mae_px_truncated: Option<f64>,
    /// `mae_px_truncated / 4`, degrees.
    pub mae_deg_truncated: Option<f64>,
    /// Clips with a valid depth.
    pub n_depth: usize,
    /// Near/far accuracy.
    pub near_far_acc: Option<f64>,
    /// Presence accuracy.
    pub presence_acc: Option<f64>,
    /// Presence F1 (None when it is 0/0, e.g. an empty bucket predicted empty).
    pub presence_f1: Option<f64>,
}

/// A report: per-bucket and overall metrics of one model (or baseline) on one split.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
pub struct EvalReport {
    /// Model or baseline name.
    pub name: String,
    /// Held-out rooms.
    pub test_rooms: Vec<String>,
    /// Per bucket.
    pub buckets: BTreeMap<String, BucketMetrics>,
    /// Over all clips.
    pub overall: BucketMetrics,
    /// Mean batch loss, when a network was evaluated.
    pub loss: Option<f64>,
}

fn metrics(items: &[(&Clip, &Prediction)]) -> BucketMetrics {
    let mut m = BucketMetrics {
        n: items.len(),
        ..Default::default()
    };
    let (mut sd, mut spx) = (0.0, 0.0);
    let (mut nd_ok, mut pres_ok, mut npres) = (0usize, 0usize, 0usize);
    let (mut tp, mut fp, mut fneg) = (0usize, 0usize, 0usize);
    for (c, p) in items {
        if c.person {
            m.n_person += 1;
            let d = loss::wrap_deg(p.theta, c.theta as f64);
            sd += d;
            spx += (d.to_radians() * PX_PER_RAD as f64).trunc();
        }
        if c.far >= 0.0
            && let Some(l) = p.far_logit
        {
            m.n_depth += 1;
            if (l > 0.0) == (c.far > 0.5) {
                nd_ok += 1;
            }
        }
        if let Some(l) = p.presence_logit {
            npres += 1;
            let pred = l > 0.0;
            if pred == c.person {
                pres_ok += 1;
            }
            match (pred, c.person) {
                (true, true) => tp += 1,
                (true, false) => fp += 1,
                (false, true) => fneg += 1,
                _ => {}
            }
        }
    }
    if m.n_person > 0 {
        m.mae_deg = Some(sd / m.n_person as f64);
        m.mae_px_truncated = Some(spx / m.n_person as f64);
        m.mae_deg_truncated = m
            .mae_px_truncated
            .map(|v| v / sneak_format::label::PX_PER_DEG);
    }
    if m.n_depth > 0 {
        m.near_far_acc = Some(nd_ok as f64 / m.n_depth as f64);
    }
    if npres > 0 {
        m.presence_acc = Some(pres_ok as f64 / npres as f64);
        let den = 2 * tp + fp + fneg;
        m.presence_f1 = (den > 0).then(|| 2.0 * tp as f64 / den as f64);
    }
    m
}

impl EvalReport {
    /// Builds the report from clips and their predictions (same order).
    pub fn from_predictions(
        name: &str,
        test_rooms: &[String],
        clips: &[Clip],
        preds: &[Prediction],
    ) -> EvalReport {
        let pairs: Vec<(&Clip, &Prediction)> = clips.iter().zip(preds).collect();
        let mut by: BTreeMap<String, Vec<(&Clip, &Prediction)>> = BTreeMap::new();
        for &(c, p) in &pairs {
            by.entry(c.meta.bucket()).or_default().push((c, p));
        }
        EvalReport {
            name: name.into(),
            test_rooms: test_rooms.to_vec(),
            buckets: by.iter().map(|(k, v)| (k.clone(), metrics(v))).collect(),
            overall: metrics(&pairs),
            loss: None,
        }
    }

    /// Per-bucket Markdown table of this report.
    pub fn to_markdown(&self) -> String {
        let f = |v: Option<f64>, pct: bool| match v {
            Some(x) if pct => format!("{:.1}", 100.0 * x),
            Some(x) => format!("{x:.1}"),
            None => "–".into(),
        };
        let mut s = format!(
            "### {} (test rooms: {})\n\n| bucket | n | MAE ° | MAE ° (orig. trunc. px ÷ 4) | near/far acc % | presence acc % | presence F1 % |\n|---|---|---|---|---|---|---|\n",
            self.name,
            self.test_rooms.join(", ")
        );
        let row = |k: &str, m: &BucketMetrics| {
            format!(
                "| {k} | {} | {} | {} | {} | {} | {} |\n",
                m.n,
                f(m.mae_deg, false),
                f(m.mae_deg_truncated, false),
                f(m.near_far_acc, true),
                f(m.presence_acc, true),
                f(m.presence_f1, true)
            )
        };
        for (k, m) in &self.buckets {
            s += &row(k, m);
        }
        s += &row("**overall**", &self.overall);
        if let Some(l) = self.loss {
            s += &format!("\nmean loss {l:.4}\n");
        }
        s
    }

    /// Averages reports (cross-validation folds), weighting each bucket by its clip counts.
    pub fn average(name: &str, reports: &[EvalReport]) -> EvalReport {
        fn avg(ms: &[&BucketMetrics]) -> BucketMetrics {
            let mut out = BucketMetrics::default();
            let w = |f: &dyn Fn(&BucketMetrics) -> (Option<f64>, usize)| {
                let (mut s, mut n) = (0.0, 0usize);
                for m in ms {
                    if let (Some(v), k) = f(m) {
                        s += v * k as f64;
                        n += k;
                    }
                }
                (n > 0).then(|| s / n as f64)
            };
            out.n = ms.iter().map(|m| m.n).sum();
            out.n_person = ms.iter().map(|m| m.n_person).sum();
            out.n_depth = ms.iter().map(|m| m.n_depth).sum();
            out.mae_deg = w(&|m| (m.mae_deg, m.n_person));
            out.mae_px_truncated = w(&|m| (m.mae_px_truncated, m.n_person));
            out.mae_deg_truncated = w(&|m| (m.mae_deg_truncated, m.n_person));
            out.near_far_acc = w(&|m| (m.near_far_acc, m.n_depth));
            out.presence_acc = w(&|m| (m.presence_acc, m.n));
            out.presence_f1 = w(&|m| (m.presence_f1, m.n));
            out
        }
        let mut keys: Vec<String> = reports
            .iter()
            .flat_map(|r| r.buckets.keys().cloned())
            .collect();
        keys.sort();
        keys.dedup();
        let buckets = keys
            .iter()
            .map(|k| {
                (
                    k.clone(),
                    avg(&reports
                        .iter()
                        .filter_map(|r| r.buckets.get(k))
                        .collect::<Vec<_>>()),
                )
            })
            .collect();
        EvalReport {
            name: name.into(),
            test_rooms: reports.iter().flat_map(|r| r.test_rooms.clone()).collect(),
            buckets,
            overall: avg(&reports.iter().map(|r| &r.overall).collect::<Vec<_>>()),
            loss: None,
        }
    }
}

/// The person buckets in the paper's Table I column order (action × robot state).
pub const TABLE_BUCKETS: [&str; 6] = [
    "sneaky_static",
    "sneaky_dynamic",
    "normal_static",
    "normal_dynamic",
    "loud_static",
    "loud_dynamic",
];

/// The paper's Table I layout, one row per report: MAE ° per action × robot state, plus overall
/// MAE, near/far accuracy and presence accuracy / F1.
pub fn table_markdown(reports: &[EvalReport]) -> String {
    let cols = TABLE_BUCKETS;
    let mut s = String::from(
        "| model | Quiet Sta. | Quiet Dyn. | Normal Sta. | Normal Dyn. | Loud Sta. | Loud Dyn. | overall MAE ° | near/far % | presence % | presence F1 % |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let f = |v: Option<f64>, k: f64| v.map_or("–".to_string(), |x| format!("{:.1}", x * k));
    for r in reports {
        s += &format!("| {} |", r.name);
        for c in cols {
            s += &format!(" {} |", f(r.buckets.get(c).and_then(|m| m.mae_deg), 1.0));
        }
        s += &format!(
            " {} | {} | {} | {} |\n",
            f(r.overall.mae_deg, 1.0),
            f(r.overall.near_far_acc, 100.0),
            f(r.overall.presence_acc, 100.0),
            f(r.overall.presence_f1, 100.0)
        );
    }
    s
}

/// Converts a host batch to tensors on `device`: (spec, profile) `[B, M, C, F, T]`.
/// The feature buffers are moved out of the batch (left empty), not copied.
pub fn batch_tensors(b: &mut crate::data::HostBatch, device: &Device) -> (Tensor<5>, Tensor<5>) {
    let s = b.shape;
    let dims = [b.b, s.mics, s.channels, s.bins, s.frames];
    (
        Tensor::from_data(TensorData::new(std::mem::take(&mut b.spec), dims), device),
        Tensor::from_data(
            TensorData::new(std::mem::take(&mut b.profile), dims),
            device,
        ),
    )
}

fn to_vec(t: Tensor<1>) -> Result<Vec<f32>> {
    t.into_data()
        .try_to_vec::<f32>()
        .map_err(|e| Error::TensorData(format!("{e:?}")))
}

/// Runs a (validation-mode) network over a set; returns predictions in set order and the mean
/// batch loss under `loss_cfg` / `pos_weight`.
pub fn predict_set(
    net: &Net,
    set: Arc<ClipSet>,
    o: &EvalOptions,
) -> Result<(Vec<Prediction>, f64)> {
    let (batch, drop_last, device) = (o.batch, o.drop_last, o.device);
    let (loss_cfg, pos_weight) = (o.loss, o.pos_weight);
    let order: Vec<usize> = (0..set.len()).collect();
    let mut preds = vec![None; set.len()];
    let (mut lsum, mut nb) = (0.0, 0usize);
    for hb in Loader::new(set.clone(), order, batch, drop_last, None, None) {
        let mut hb = hb?;
        let kept = (!set.tta.is_empty()).then(|| (hb.spec.clone(), hb.profile.clone()));
        let (x, e) = batch_tensors(&mut hb, device);
        let out = net.forward(x, e);
        let t = |v: &Vec<f32>| Tensor::<1>::from_floats(v.as_slice(), device);
        let l = loss::losses(
            &out,
            t(&hb.theta),
            t(&hb.person),
            t(&hb.far),
            loss_cfg,
            pos_weight,
        );
        lsum += l.total.into_scalar::<f32>() as f64;
        nb += 1;
        let (theta, far, pres) = match kept {
            Some((spec, profile)) => forward_symmetrized(
                net,
                &set.featurizer,
                &set.tta,
                spec,
                profile,
                hb.shape,
                device,
            )?,
            None => (
                to_vec(out.sin.atan2(out.cos))?,
                to_vec(out.far)?,
                to_vec(out.presence)?,
            ),
        };
        for (k, &i) in hb.index.iter().enumerate() {
            preds[i] = Some(Prediction {
                theta: (theta[k] as f64).rem_euclid(2.0 * std::f64::consts::PI),
                far_logit: Some(far[k]),
                presence_logit: Some(pres[k]),
            });
        }
    }
    let keep: Vec<Prediction> = preds.into_iter().flatten().collect();
    Ok((keep, if nb > 0 { lsum / nb as f64 } else { f64::NAN }))
}

/// Per-clip (θ in rad, near/far logit, presence logit) of a batch of feature maps and profiles
/// (`[B][M][C][F][T]` of `shape`), averaged over the symmetries `tta`: for each g the maps are
/// permuted by g ([`Featurizer::permute`]), the predicted angle is mapped back by g⁻¹, the
/// angles are averaged as unit vectors and the logits arithmetically. The result is exactly
/// equivariant: permuting a clip by a symmetry h turns its angle by h. Empty `tta`: one pass.
pub fn forward_symmetrized(
    net: &Net,
    feat: &Featurizer,
    tta: &[Symmetry],
    spec: Vec<f32>,
    profile: Vec<f32>,
    shape: FeatureShape,
    device: &Device,
) -> Result<(Vec<f32>, Vec<f32>, Vec<f32>)> {
    let n = shape.len();
    let b = spec.len() / n.max(1);
    let dims = [b, shape.mics, shape.channels, shape.bins, shape.frames];
    let identity = [Symmetry::identity(feat.mics())];
    let group: &[Symmetry] = if tta.is_empty() { &identity } else { tta };
    let (mut c, mut s) = (vec![0.0f64; b], vec![0.0f64; b]);
    let (mut far, mut pres) = (vec![0.0f32; b], vec![0.0f32; b]);
    for g in group {
        let (mut xs, mut es) = (spec.clone(), profile.clone());
        if !g.is_identity() {
            for k in 0..b {
                let r = k * n..(k + 1) * n;
                xs[r.clone()].copy_from_slice(&feat.permute(&spec[r.clone()], g));
                es[r.clone()].copy_from_slice(&feat.permute(&profile[r], g));
            }
        }
        let x = Tensor::from_data(TensorData::new(xs, dims), device);
        let e = Tensor::from_data(TensorData::new(es, dims), device);
        let o = net.forward(x, e);
        let th = to_vec(o.sin.atan2(o.cos))?;
        for (k, ((t, f), p)) in th
            .iter()
            .zip(to_vec(o.far)?)
            .zip(to_vec(o.presence)?)
            .enumerate()
        {
            let back = g.transform.inverse_azimuth(f64::from(*t));
            c[k] += back.cos();
            s[k] += back.sin();
            far[k] += f / group.len() as f32;
            pres[k] += p / group.len() as f32;
        }
    }
    let theta = s.iter().zip(&c).map(|(s, c)| s.atan2(*c) as f32).collect();
    Ok((theta, far, pres))
}

/// How a set is run through a network for evaluation.
#[derive(Clone, Copy)]
pub struct EvalOptions<'a> {
    /// Clips per batch.
    pub batch: usize,
    /// Drop a partial last batch (the original's `drop_last`).
    pub drop_last: bool,
    /// Where the network runs.
    pub device: &'a Device,
    /// The loss reported beside the metrics.
    pub loss: &'a crate::config::LossConfig,
    /// Presence pos_weight of that loss.
    pub pos_weight: f32,
}

/// Evaluates a network on a set: the report of [`EvalReport::from_predictions`] plus the loss.
pub fn evaluate_net(
    name: &str,
    net: &Net,
    set: Arc<ClipSet>,
    test_rooms: &[String],
    o: &EvalOptions,
) -> Result<EvalReport> {
    Ok(report_and_predictions(name, net, &set, test_rooms, o)?.0)
}

/// [`evaluate_net`]'s report and the predictions it is made of (in set order).
fn report_and_predictions(
    name: &str,
    net: &Net,
    set: &Arc<ClipSet>,
    test_rooms: &[String],
    o: &EvalOptions,
) -> Result<(EvalReport, Vec<Prediction>)> {
    let (preds, l) = predict_set(net, set.clone(), o)?;
    let clips = &set.clips[..preds.len()];
    let mut r = EvalReport::from_predictions(name, test_rooms, clips, &preds);
    r.loss = Some(l);
    Ok((r, preds))
}

/// Evaluates a saved run on `data` (its `data_dir` and `test_rooms`): rebuilds the network from
/// the run's `net.json`, loads `model.bpk` (or the last checkpoint) and reports on the test split.
pub fn evaluate(
    run: &std::path::Path,
    data: &crate::config::DataConfig,
    batch: usize,
    drop_last: bool,
) -> Result<EvalReport> {
    Ok(evaluate_clips(run, data, batch, drop_last)?.0)
}

/// [`evaluate`], with the test clips and their predictions (same order): the rows of
/// `crate::clip_predictions`.
pub fn evaluate_clips(
    run: &std::path::Path,
    data: &crate::config::DataConfig,
    batch: usize,
    drop_last: bool,
) -> Result<(EvalReport, Vec<Clip>, Vec<Prediction>)> {
    let device = crate::backend::device();
    let loaded = crate::run::load_run(run, &device)?;
    let mut dcfg = loaded.config.data.clone();
    dcfg.data_dir = data.data_dir.clone();
    dcfg.empty_dir = data.empty_dir.clone();
    dcfg.test_rooms = data.test_rooms.clone();
    // The run's calibration rooms set its threshold in training; here every room may be scored.
    dcfg.calibration_rooms = Vec::new();
    if dcfg.test_rooms.is_empty() {
        return Err(Error::invalid(
            "test_room",
            "",
            "give at least one room to evaluate on",
        ));
    }
    let rows = crate::data::read_csv(&dcfg.data_dir, dcfg.depth_threshold)?;
    let (_, test) = crate::data::split(rows, &dcfg)?;
    if test.clips.is_empty() {
        return Err(Error::Empty("the test split is empty".into()));
    }
    let feat = loaded.featurizer()?;
    let tta = crate::featurizer::tta(&loaded.config.model, &feat, loaded.layout.as_ref());
    let set = Arc::new(ClipSet::new(&dcfg, test.clips, &feat, Vec::new(), false)?.with_tta(tta));
    let name = run
        .file_name()
        .map_or("run".into(), |s| s.to_string_lossy().to_string());
    let (r, preds) = report_and_predictions(
        &name,
        &loaded.net.valid(),
        &set,
        &dcfg.test_rooms,
        &EvalOptions {
            batch,
            drop_last,
            device: &device,
            loss: &loaded.config.loss,
            pos_weight: loaded.pos_weight,
        },
    )?;
    let clips = set.clips[..preds.len()].to_vec();
    Ok((r, clips, preds))
}
