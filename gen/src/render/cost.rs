//! Where a render's time goes, per realism factor: [`Renderer::render_costed`] fills a
//! [`CostSheet`], `sneak-gen bench` prints it (BENCHMARKS.md).
//!
//! Every render keeps one (a handful of `Instant::now` calls per recording, ~20 ns each),
//! so the figures come from the code path `generate` runs, not from a copy of it.
//!
//! [`Renderer::render_costed`]: super::Renderer::render_costed

use std::time::{Duration, Instant};

/// One realism factor of a recording's render.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Factor {
    /// Sampling a room's scene, noise character and participants (once per room).
    Room,
    /// Drawing the robot's pose and motion and planning the collision-checked walk.
    Placement,
    /// The dry footstep sounds (synthesiser or recorded bank).
    StepSound,
    /// The footsteps' RIR sets without their tails: image sources, crossover, high-pass.
    StepImages,
    /// The hybrid diffuse tails: the footsteps' drawn tails, the noise sources' late fields.
    Tail,
    /// Convolving each footstep with its RIR set and summing (overlap-add).
    StepConvolution,
    /// The room's diffuse noise field (or a recorded noise segment).
    DiffuseNoise,
    /// The room's directional noise sources: signals, RIR sets without tails, convolution.
    RoomSources,
    /// The switched-on robot's fans and electronics, radiated from the body.
    Fans,
    /// Transient room events (doors, chairs, keyboards, knocks): sounds, RIRs, convolution.
    RoomEvents,
    /// The driving noise while the robot drives (or a recorded self-noise segment).
    Driving,
    /// Summing, mic self-noise, gains and rounding to the recorder's resolution.
    Mixing,
    /// Clip labels and the geometry track.
    Labels,
    /// Interleaving, encoding, hashing and writing the files (timed by the caller).
    Writing,
}

impl Factor {
    /// Every factor, in the order of a recording's render.
    pub const ALL: [Factor; 14] = [
        Factor::Room,
        Factor::Placement,
        Factor::StepSound,
        Factor::StepImages,
        Factor::Tail,
        Factor::StepConvolution,
        Factor::DiffuseNoise,
        Factor::RoomSources,
        Factor::Fans,
        Factor::RoomEvents,
        Factor::Driving,
        Factor::Mixing,
        Factor::Labels,
        Factor::Writing,
    ];

    /// The factor's name in tables.
    pub fn name(self) -> &'static str {
        match self {
            Factor::Room => "room (scene, noise draw)",
            Factor::Placement => "robot pose, walk plan",
            Factor::StepSound => "footstep sounds",
            Factor::StepImages => "footstep RIRs (images)",
            Factor::Tail => "diffuse RIR tails (all)",
            Factor::StepConvolution => "footstep convolution",
            Factor::DiffuseNoise => "diffuse room noise",
            Factor::RoomSources => "directional room sources",
            Factor::Fans => "robot fans, electronics",
            Factor::RoomEvents => "room events (doors, chairs, keys, knocks)",
            Factor::Driving => "driving noise",
            Factor::Mixing => "mixing, self-noise, rounding",
            Factor::Labels => "labels, track",
            Factor::Writing => "writing (encode, hash, files)",
        }
    }
}

/// Time per [`Factor`], summed over the recordings it was kept for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CostSheet {
    spent: [Duration; Factor::ALL.len()],
}

impl CostSheet {
    /// An empty sheet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Runs `op`, charging its time to `factor`.
    pub fn time<T>(&mut self, factor: Factor, op: impl FnOnce(&mut Self) -> T) -> T {
        let start = Instant::now();
        let before = self.total();
        let out = op(self);
        // Time `op` charged to other factors itself is not charged twice.
        let nested = self.total() - before;
        self.charge(factor, start.elapsed().saturating_sub(nested));
        out
    }

    /// Adds `d` to `factor`. Inside [`CostSheet::time`] this moves `d` out of the outer
    /// factor (e.g. an RIR's tail out of the source that needed it).
    pub fn charge(&mut self, factor: Factor, d: Duration) {
        self.spent[factor as usize] += d;
    }

    /// Time charged to `factor`.
    pub fn get(&self, factor: Factor) -> Duration {
        self.spent[factor as usize]
    }

    /// Time charged to all factors.
    pub fn total(&self) -> Duration {
        self.spent.iter().sum()
    }

    /// Adds another sheet's times to this one.
    pub fn add(&mut self, other: &CostSheet) {
        for (a, b) in self.spent.iter_mut().zip(&other.spent) {
            *a += *b;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nested_time_is_charged_once() {
        let mut c = CostSheet::new();
        c.time(Factor::Fans, |c| {
            c.charge(Factor::Tail, Duration::from_millis(5));
            std::thread::sleep(Duration::from_millis(10));
        });
        assert_eq!(c.get(Factor::Tail), Duration::from_millis(5));
        // The sleep ran inside the outer op: ≥ 10 ms in total, the 5 ms not twice.
        assert!(c.total() >= Duration::from_millis(10));
        assert!(c.get(Factor::Fans) >= Duration::from_millis(5));
    }
}
