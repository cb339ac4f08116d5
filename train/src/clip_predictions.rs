//! Per-clip predictions beside their labels (`sneak-train eval --predictions FILE`): what a
//! per-bucket table averages away — which clips a head gets wrong, the presence scores of the
//! empty clips against the person ones (a threshold's trade-off), errors against distance.

use crate::data::Clip;
use crate::error::{Error, Result};
use crate::eval::Prediction;
use crate::predict::sigmoid;
use serde::Serialize;
use std::path::Path;

/// One clip's labels and the model's outputs, one CSV row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ClipPrediction {
    /// The clip folder (`data.csv`'s `path`).
    pub path: String,
    /// The paper's bucket (`empty_static`, `sneaky_dynamic`, …).
    pub bucket: String,
    /// Person present (label).
    pub person: bool,
    /// True azimuth, degrees in [0, 360), counter-clockwise from robot forward (empties: 0).
    pub azimuth_deg: f64,
    /// True horizontal distance, metres (−1: unknown).
    pub depth_m: f32,
    /// Predicted azimuth, degrees in [0, 360).
    pub predicted_azimuth_deg: f64,
    /// P(far) (sigmoid of the near/far logit); empty for a model without that head.
    pub far_prob: Option<f64>,
    /// P(person present) (sigmoid of the presence logit); empty without that head.
    pub presence_prob: Option<f64>,
}

/// The rows of `clips` and their `preds` (same order and length).
pub fn rows(clips: &[Clip], preds: &[Prediction]) -> Vec<ClipPrediction> {
    clips
        .iter()
        .zip(preds)
        .map(|(c, p)| ClipPrediction {
            path: c.path.clone(),
            bucket: c.meta.bucket(),
            person: c.person,
            azimuth_deg: (c.theta as f64).to_degrees(),
            depth_m: c.depth,
            predicted_azimuth_deg: p.theta.to_degrees(),
            far_prob: p.far_logit.map(sigmoid),
            presence_prob: p.presence_logit.map(sigmoid),
        })
        .collect()
}

/// Writes `rows` as CSV to `path` (a temporary name, then renamed: never half a file).
pub fn write_csv(path: &Path, rows: &[ClipPrediction]) -> Result<()> {
    let err = |e: csv::Error| Error::Io {
        path: path.to_path_buf(),
        source: std::io::Error::other(e),
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(err)?;
    }
    let bytes = w.into_inner().map_err(|e| err(e.into_error().into()))?;
    Ok(sneak_format::write_atomic(path, &bytes)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sneak_format::ClipName;

    #[test]
    fn rows_carry_labels_and_probabilities() {
        let name = "20240101_synth-00_p0000_sneaky_static_0_0003";
        let clip = Clip {
            path: name.into(),
            meta: name.parse::<ClipName>().unwrap(),
            person: true,
            theta: std::f32::consts::FRAC_PI_2,
            centerpoint_x: 360.0,
            depth: 2.5,
            far: 1.0,
            emptycond: "20240101_synth-00_static_emptycond".into(),
            class: 2.0,
        };
        let pred = Prediction {
            theta: std::f64::consts::PI,
            far_logit: Some(0.0),
            presence_logit: None,
        };
        let r = rows(&[clip], &[pred]);
        assert_eq!(r[0].bucket, "sneaky_static");
        assert!((r[0].azimuth_deg - 90.0).abs() < 1e-4);
        assert!((r[0].predicted_azimuth_deg - 180.0).abs() < 1e-9);
        assert_eq!((r[0].far_prob, r[0].presence_prob), (Some(0.5), None));
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("p.csv");
        write_csv(&p, &r).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(
            text.starts_with("path,bucket,person,azimuth_deg,depth_m,"),
            "{text}"
        );
        assert!(text.contains(",sneaky_static,true,"), "{text}");
        assert!(text.trim_end().ends_with(",0.5,"), "{text}");
    }
}
