//! Computed impulse responses.

/// One room impulse response (one source, one mic).
#[derive(Debug, Clone, PartialEq)]
pub struct Rir {
    /// Sample rate (Hz).
    pub fs_hz: f64,
    /// Samples (pressure per unit source strength, in the chosen [`crate::Convention`]).
    pub samples: Vec<f32>,
    /// Arrival time of the direct path (samples, fractional), including the convention's
    /// global delay. Present even if the direct path is occluded.
    pub direct_delay_samples: f64,
}

impl Rir {
    /// Energy Σ h² of the samples.
    pub fn energy(&self) -> f64 {
        self.samples.iter().map(|&v| (v as f64) * (v as f64)).sum()
    }

    /// Length in seconds.
    pub fn duration_s(&self) -> f64 {
        self.samples.len() as f64 / self.fs_hz
    }
}

/// The RIRs from one source to every mic, in the order of the mics.
#[derive(Debug, Clone, PartialEq)]
pub struct RirSet {
    /// Sample rate (Hz).
    pub fs_hz: f64,
    /// One [`Rir`] per mic, all of the same length.
    pub rirs: Vec<Rir>,
}

impl RirSet {
    /// Number of channels (mics).
    pub fn n_channels(&self) -> usize {
        self.rirs.len()
    }

    /// Length (samples) of the RIRs (0 if none).
    pub fn len(&self) -> usize {
        self.rirs.first().map_or(0, |r| r.samples.len())
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
