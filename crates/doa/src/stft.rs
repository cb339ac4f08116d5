//! The STFT every spectrogram feature starts from ([`Stft`], librosa's centred, zero-padded
//! transform) and its sizes.

use realfft::RealFftPlanner;

/// FFT size (512).
pub const N_FFT: usize = 512;
/// Hop length (128).
pub const HOP: usize = 128;
/// Frequency bins, n_fft/2 + 1 (257).
pub const N_BINS: usize = N_FFT / 2 + 1;
/// dB floor below the maximum (librosa `top_db` = 80).
pub const TOP_DB: f32 = 80.0;
/// librosa `amin` for amplitudes (1e-5).
pub const AMIN: f32 = 1e-5;

/// Frames of a centred STFT of `n` samples: 1 + n / hop (345 for 44 100).
pub fn n_frames(n: usize) -> usize {
    1 + n / HOP
}
/// A centred, zero-padded STFT (periodic Hann window of n_fft). Reusable across calls.
pub struct Stft {
    fft: std::sync::Arc<dyn realfft::RealToComplex<f32>>,
    window: Vec<f32>,
    inbuf: Vec<f32>,
    outbuf: Vec<realfft::num_complex::Complex<f32>>,
    scratch: Vec<realfft::num_complex::Complex<f32>>,
}

impl Default for Stft {
    fn default() -> Self {
        Self::new()
    }
}

impl Stft {
    /// Plans the 512-point real FFT.
    pub fn new() -> Self {
        let fft = RealFftPlanner::<f32>::new().plan_fft_forward(N_FFT);
        // scipy.signal.get_window("hann", 512, fftbins=True): periodic.
        let window = (0..N_FFT)
            .map(|n| {
                (0.5 - 0.5 * (2.0 * std::f64::consts::PI * n as f64 / N_FFT as f64).cos()) as f32
            })
            .collect();
        let inbuf = fft.make_input_vec();
        let outbuf = fft.make_output_vec();
        let scratch = fft.make_scratch_vec();
        Stft {
            fft,
            window,
            inbuf,
            outbuf,
            scratch,
        }
    }

    /// STFT of `x`: (re, im), each `[bin][frame]` row-major, 257 × (1 + len/128).
    pub fn process(&mut self, x: &[f32]) -> (Vec<f32>, Vec<f32>) {
        let t = n_frames(x.len());
        let mut re = vec![0.0; N_BINS * t];
        let mut im = vec![0.0; N_BINS * t];
        let half = (N_FFT / 2) as isize;
        for f in 0..t {
            let start = (f * HOP) as isize - half;
            for k in 0..N_FFT {
                let i = start + k as isize;
                let v = if i >= 0 && (i as usize) < x.len() {
                    x[i as usize]
                } else {
                    0.0
                };
                self.inbuf[k] = v * self.window[k];
            }
            // Lengths are the planner's own, so this cannot fail.
            let _ =
                self.fft
                    .process_with_scratch(&mut self.inbuf, &mut self.outbuf, &mut self.scratch);
            for (b, c) in self.outbuf.iter().enumerate() {
                re[b * t + f] = c.re;
                im[b * t + f] = c.im;
            }
        }
        (re, im)
    }
}
