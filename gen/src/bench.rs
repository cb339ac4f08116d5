//! `sneak-gen bench`: where a generation's time goes, per realism factor, for a standing and
//! a driving robot.
//!
//! The plan's recordings (or an evenly spaced subset) are rendered and written one after the
//! other on one thread, through the same [`Renderer`] and writer `generate` uses, into a
//! scratch folder; [`CostSheet`]s gather the time per [`Factor`]. One thread, so each figure
//! is CPU time rather than a share of a parallel wall clock.

use crate::config::{FS_HZ, GenConfig};
use crate::dataset::RobotState;
use crate::dataset::writer::write_recording;
use crate::error::{GenError, Result};
use crate::plan::{Recording, plan};
use crate::render::Renderer;
use crate::render::cost::{CostSheet, Factor};
use std::path::PathBuf;
use std::time::Instant;

/// What to measure.
#[derive(Clone, Debug)]
pub struct BenchOptions {
    /// Render at most this many recordings, evenly spaced over the plan (None: all of them).
    pub recordings: Option<usize>,
    /// Scratch folder the recordings are written into (created, then removed).
    pub scratch: PathBuf,
}

/// The costs of one robot state's recordings.
#[derive(Clone, Debug, Default)]
pub struct StateCosts {
    /// Recordings rendered.
    pub recordings: usize,
    /// Seconds of multichannel audio they hold.
    pub audio_s: f64,
    /// Time per factor, summed over them.
    pub costs: CostSheet,
}

impl StateCosts {
    /// Milliseconds of `factor` per second of audio.
    pub fn ms_per_audio_s(&self, factor: Factor) -> f64 {
        1e3 * self.costs.get(factor).as_secs_f64() / self.audio_s.max(1e-9)
    }

    /// Audio seconds rendered and written per second of CPU (one thread).
    pub fn realtime_factor(&self) -> f64 {
        self.audio_s / self.costs.total().as_secs_f64().max(1e-9)
    }
}

/// A bench run's result: the standing robot's recordings, the driving robot's, and both.
#[derive(Clone, Debug, Default)]
pub struct BenchReport {
    /// Recordings with the robot standing.
    pub standing: StateCosts,
    /// Recordings with the robot driving.
    pub driving: StateCosts,
}

impl BenchReport {
    /// Both states together.
    pub fn all(&self) -> StateCosts {
        let mut costs = self.standing.costs.clone();
        costs.add(&self.driving.costs);
        StateCosts {
            recordings: self.standing.recordings + self.driving.recordings,
            audio_s: self.standing.audio_s + self.driving.audio_s,
            costs,
        }
    }
}

/// The recordings a bench renders: all, or `n` evenly spaced over the plan (rooms, styles,
/// robot states and the background recordings all take their share).
fn subset(all: Vec<Recording>, n: Option<usize>) -> Vec<Recording> {
    match n {
        Some(n) if n < all.len() => (0..n).map(|i| all[i * all.len() / n].clone()).collect(),
        _ => all,
    }
}

/// Renders and writes the chosen recordings of `cfg` on one thread (see the module doc).
pub fn bench(cfg: &GenConfig, opts: &BenchOptions) -> Result<BenchReport> {
    let renderer = Renderer::new(cfg)?;
    let recordings = subset(plan(cfg), opts.recordings);
    let scratch = &opts.scratch;
    std::fs::create_dir_all(scratch.join("meta").join("recordings"))
        .map_err(|e| GenError::io(scratch, e))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| GenError::Invalid(format!("cannot start the bench thread: {e}")))?;
    let result = pool.install(|| -> Result<BenchReport> {
        let mut report = BenchReport::default();
        for rec in &recordings {
            let state = match rec.kind.robot() {
                RobotState::Static => &mut report.standing,
                RobotState::Dynamic => &mut report.driving,
            };
            let rendered = renderer.render_costed(rec, &mut state.costs)?;
            let writing = Instant::now();
            write_recording(scratch, FS_HZ, cfg.storage, cfg.sample_format, &rendered)?;
            state.costs.charge(Factor::Writing, writing.elapsed());
            state.recordings += 1;
            state.audio_s += rec.length_s;
        }
        Ok(report)
    });
    let removed = std::fs::remove_dir_all(scratch).map_err(|e| GenError::io(scratch, e));
    let report = result?;
    removed?;
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_subset_spreads_over_the_plan_and_bench_charges_every_rendered_factor() {
        let cfg = GenConfig {
            rooms: 1,
            minutes: 0.1,
            ..GenConfig::default()
        };
        let all = plan(&cfg);
        let some = subset(all.clone(), Some(4));
        assert_eq!(some.len(), 4);
        assert_eq!(some[0].index, all[0].index);
        assert!(
            some[3].index >= all.len() / 2,
            "the subset reaches the plan's end"
        );
        let scratch = std::env::temp_dir().join(format!("sneak-bench-test-{}", std::process::id()));
        let report = bench(
            &cfg,
            &BenchOptions {
                recordings: Some(5),
                scratch: scratch.clone(),
            },
        )
        .unwrap();
        assert!(!scratch.exists(), "the scratch folder is removed");
        let all = report.all();
        assert_eq!(all.recordings, 5);
        for f in [
            Factor::Room,
            Factor::DiffuseNoise,
            Factor::Fans,
            Factor::Mixing,
            Factor::Writing,
        ] {
            assert!(
                all.costs.get(f) > std::time::Duration::ZERO,
                "{f:?} charged"
            );
        }
        assert!(report.driving.recordings > 0 && report.standing.recordings > 0);
        assert!(report.driving.costs.get(Factor::Driving) > std::time::Duration::ZERO);
        assert_eq!(
            report.standing.costs.get(Factor::Driving),
            std::time::Duration::ZERO
        );
    }
}
