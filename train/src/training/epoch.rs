//! One training epoch: the batches of the epoch's order through the network and Adam, with
//! a progress bar, summed into an [`EpochRow`] (test columns left NaN for the caller).

use super::State;
use crate::config::ExperimentConfig;
use crate::data::{self, ClipSet, Loader};
use crate::error::{Error, Result};
use crate::eval;
use crate::loss;
use crate::model::Net;
use crate::plot::EpochRow;
use burn::optim::{GradientsParams, ModuleOptimizer};
use burn::tensor::{Device, Tensor};
use std::sync::Arc;
use std::time::Instant;

/// What stays the same from epoch to epoch.
pub(super) struct Epochs<'a> {
    /// The run's config (`optim` schedule, `loss` weights).
    pub cfg: &'a ExperimentConfig,
    /// The training device (autodiff).
    pub device: &'a Device,
    /// Presence pos_weight.
    pub pos_weight: f32,
    /// Draw a progress bar (stderr is a terminal and progress is wanted).
    pub tty: bool,
    /// Fine-tuning's rehearsal: pretraining clips and the share of batches drawn from them.
    pub rehearsal: Option<(Arc<ClipSet>, f64)>,
}

/// Rehearsal batches to interleave with `n_target` target batches so that they make up the
/// share `r` of all batches.
fn rehearsal_batches(n_target: usize, r: f64) -> usize {
    if r <= 0.0 {
        0
    } else {
        (n_target as f64 * r / (1.0 - r)).round() as usize
    }
}

/// Whether step `s` of `total` is a rehearsal one: `n_extra` of them spread evenly.
fn is_rehearsal_step(s: usize, total: usize, n_extra: usize) -> bool {
    (s + 1) * n_extra / total > s * n_extra / total
}

impl Epochs<'_> {
    /// Trains epoch `epoch` (0-based) on `train_set`; counts the steps in `state.steps`.
    pub(super) fn run(
        &self,
        train_set: &Arc<ClipSet>,
        epoch: usize,
        mut net: Net,
        optim: &mut ModuleOptimizer,
        state: &mut State,
    ) -> Result<(Net, EpochRow)> {
        let (cfg, device, pos_weight) = (self.cfg, self.device, self.pos_weight);
        let o = &cfg.optim;
        let loader = self.target_loader(train_set, epoch)?;
        let n_target = loader.n_batches;
        let mut rehearsal = self.rehearsal_loader(n_target, epoch);
        let n_extra = rehearsal.as_ref().map_or(0, |l| l.n_batches);
        let n_batches = n_target + n_extra;
        let mut loader = loader;
        // The loss of rehearsal batches: the direction alone unless configured otherwise.
        let rehearsal_loss = crate::config::LossConfig {
            depth_w: 0.0,
            cls_w: 0.0,
            ..cfg.loss.clone()
        };
        let rehearsal_loss = if cfg.finetune.rehearsal_angle_only {
            &rehearsal_loss
        } else {
            &cfg.loss
        };
        let bar = crate::progress::bar(
            n_batches,
            self.tty,
            "epoch {prefix} [{bar:30}] {pos}/{len} {msg} ETA {eta}",
        );
        bar.set_prefix(format!("{}/{}", epoch + 1, o.epochs));
        let t0 = Instant::now();
        let mut sums = Sums::default();
        let mut wait = 0.0f64;
        let mut tw = Instant::now();
        for b in 0..n_batches {
            let from_rehearsal = is_rehearsal_step(b, n_batches, n_extra);
            let next = match (&mut rehearsal, from_rehearsal) {
                (Some(r), true) => r.next(),
                _ => loader.next(),
            };
            let mut hb = next.ok_or_else(|| {
                Error::Empty(format!("the batch loader ended early at step {}", b + 1))
            })??;
            wait += tw.elapsed().as_secs_f64();
            let (x, e) = eval::batch_tensors(&mut hb, device);
            let t = |v: &Vec<f32>| Tensor::<1>::from_floats(v.as_slice(), device);
            let out_t = net.forward(x, e);
            let l = loss::losses(
                &out_t,
                t(&hb.theta),
                t(&hb.person),
                t(&hb.far),
                if from_rehearsal {
                    rehearsal_loss
                } else {
                    &cfg.loss
                },
                pos_weight,
            );
            let total: f32 = l.total.clone().into_scalar();
            if !total.is_finite() {
                return Err(Error::NonFiniteLoss {
                    value: total,
                    epoch: epoch + 1,
                    step: state.steps + 1,
                });
            }
            // The epoch's row reports the target's batches; rehearsal ones only train.
            if !from_rehearsal {
                sums.add(total, &l);
            }
            let grads = GradientsParams::from_grads(l.total.backward(), &net);
            let progress = (epoch as f64 + b as f64 / n_batches as f64) / o.epochs.max(1) as f64;
            net = optim.step(o.lr_schedule.rate(o.lr, progress), net, grads);
            state.steps += 1;
            bar.set_message(format!(
                "loss {:.4} (angle {:.0} px)",
                sums.tot / sums.n.max(1) as f64,
                sums.ang / sums.n.max(1) as f64
            ));
            bar.inc(1);
            tw = Instant::now();
        }
        bar.finish_and_clear();
        let secs = t0.elapsed().as_secs_f64();
        let row = sums.row(epoch, state.steps, secs, wait, n_batches * o.batch_size);
        Ok((net, row))
    }

    /// The epoch's loader of target batches (its own order, augmented where the set has
    /// augmentation or symmetries), or an error when the set gives no full batch.
    fn target_loader(&self, train_set: &Arc<ClipSet>, epoch: usize) -> Result<Loader> {
        let o = &self.cfg.optim;
        let order = data::epoch_order(train_set.len(), o.seed, epoch, true);
        let augment = (train_set.aug.is_some() || !train_set.symmetries.is_empty())
            .then_some((o.seed, epoch));
        let loader = Loader::new(
            train_set.clone(),
            order,
            o.batch_size,
            true,
            augment,
            o.max_steps_per_epoch,
        );
        if loader.n_batches == 0 {
            return Err(Error::Empty(format!(
                "{} training clips give no full batch of {} (drop_last); lower optim.batch_size",
                train_set.len(),
                o.batch_size
            )));
        }
        Ok(loader)
    }

    /// Fine-tuning's loader of rehearsal batches: their share beside `n_target` target
    /// batches (at most what the pretraining clips hold), in an order seeded on their own.
    fn rehearsal_loader(&self, n_target: usize, epoch: usize) -> Option<Loader> {
        let o = &self.cfg.optim;
        self.rehearsal.as_ref().map(|(set, r)| {
            let n = rehearsal_batches(n_target, *r).min(set.len() / o.batch_size.max(1));
            let seed = sneak_seed::derive(o.seed, crate::seeds::REHEARSAL, &[]);
            let order = data::epoch_order(set.len(), seed, epoch, true);
            Loader::new(
                set.clone(),
                order,
                o.batch_size,
                true,
                Some((seed, epoch)),
                Some(n),
            )
        })
    }
}

/// Running sums of the target batches' losses over an epoch (rehearsal batches only train).
#[derive(Default)]
struct Sums {
    tot: f64,
    ang: f64,
    far: f64,
    pres: f64,
    /// Batches summed.
    n: usize,
}

impl Sums {
    /// Adds one target batch: its total loss (already read back) and its terms.
    fn add(&mut self, total: f32, l: &loss::Losses) {
        self.tot += total as f64;
        self.ang += l.angle_px.clone().into_scalar::<f32>() as f64;
        self.far += l.far.clone().into_scalar::<f32>() as f64;
        self.pres += l.presence.clone().into_scalar::<f32>() as f64;
        self.n += 1;
    }

    /// The epoch's row: mean training losses, timings, throughput (`samples` clips in
    /// `secs`); test columns NaN for the caller to fill.
    fn row(&self, epoch: usize, steps: usize, secs: f64, wait: f64, samples: usize) -> EpochRow {
        let n = self.n;
        EpochRow {
            epoch: epoch + 1,
            step: steps,
            train_loss: self.tot / n as f64,
            train_angle_px: self.ang / n as f64,
            train_far: self.far / n as f64,
            train_presence: self.pres / n as f64,
            test_loss: f64::NAN,
            test_mae_deg: f64::NAN,
            test_presence_acc: f64::NAN,
            seconds: secs,
            data_wait_s: wait,
            samples_per_s: samples as f64 / secs,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rehearsal_batches_are_their_share_and_spread_evenly() {
        assert_eq!(rehearsal_batches(10, 0.0), 0);
        assert_eq!(rehearsal_batches(10, 0.5), 10);
        assert_eq!(rehearsal_batches(9, 0.25), 3);
        let (n_t, n_x) = (7, 7);
        let steps: Vec<bool> = (0..n_t + n_x)
            .map(|s| is_rehearsal_step(s, n_t + n_x, n_x))
            .collect();
        assert_eq!(steps.iter().filter(|&&x| x).count(), n_x);
        // Alternating at one half: never two rehearsal batches in a row.
        assert!(steps.windows(2).all(|w| !(w[0] && w[1])), "{steps:?}");
        assert!((0..5).all(|s| !is_rehearsal_step(s, 5, 0)));
    }
}
