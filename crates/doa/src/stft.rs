//! The STFT every spectrogram feature starts from ([`Stft`], librosa's centred, zero-padded
//! transform) and its sizes.

use realfft::num_complex::Complex;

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
    outbuf: Vec<Complex<f32>>,
    scratch: Vec<Complex<f32>>,
}

impl Default for Stft {
    fn default() -> Self {
        Self::new()
    }
}

impl Stft {
    /// Plans the 512-point real FFT.
    pub fn new() -> Self {
        // Planned once per process (an STFT is made per clip set, room or thread).
        let (fft, _) = sneak_sim::render::real_fft_plans(N_FFT);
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
        for f in 0..t {
            self.transform_frame(x, f);
            for (b, c) in self.outbuf.iter().enumerate() {
                re[b * t + f] = c.re;
                im[b * t + f] = c.im;
            }
        }
        (re, im)
    }

    /// The same STFT laid out frame by frame: `[frame][bin]`, 257 complex bins per frame (the
    /// layout every cross-spectrum reads; no transposition on the way).
    pub fn process_frames(&mut self, x: &[f32]) -> Vec<Complex<f32>> {
        let t = n_frames(x.len());
        let mut out = Vec::with_capacity(N_BINS * t);
        for f in 0..t {
            self.transform_frame(x, f);
            out.extend_from_slice(&self.outbuf);
        }
        out
    }

    /// Frame `f` of `x` (centred at sample `f · HOP`, zeros beyond the ends), windowed and
    /// transformed into `self.outbuf`.
    fn transform_frame(&mut self, x: &[f32], f: usize) {
        let half = N_FFT / 2;
        let start = (f * HOP) as isize - half as isize;
        if start >= 0 && start as usize + N_FFT <= x.len() {
            let seg = &x[start as usize..start as usize + N_FFT];
            for ((o, v), w) in self.inbuf.iter_mut().zip(seg).zip(&self.window) {
                *o = v * w;
            }
        } else {
            for k in 0..N_FFT {
                let i = start + k as isize;
                let v = if i >= 0 && (i as usize) < x.len() {
                    x[i as usize]
                } else {
                    0.0
                };
                self.inbuf[k] = v * self.window[k];
            }
        }
        // Lengths are the planner's own, so this cannot fail.
        let _ = self
            .fft
            .process_with_scratch(&mut self.inbuf, &mut self.outbuf, &mut self.scratch);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both layouts hold the same numbers, edge frames (zero-padded) included.
    #[test]
    fn frame_major_and_bin_major_stfts_agree_bit_for_bit() {
        let x: Vec<f32> = (0..3000)
            .map(|i| ((i * 7919) % 613) as f32 / 613.0 - 0.5)
            .collect();
        let mut stft = Stft::new();
        let (re, im) = stft.process(&x);
        let frames = stft.process_frames(&x);
        let t = n_frames(x.len());
        assert_eq!(frames.len(), t * N_BINS);
        for f in 0..t {
            for k in 0..N_BINS {
                let c = frames[f * N_BINS + k];
                assert_eq!(
                    (c.re.to_bits(), c.im.to_bits()),
                    (re[k * t + f].to_bits(), im[k * t + f].to_bits())
                );
            }
        }
    }
}
