//! Low-level kernels behind [`crate::compute_rir`], public for testing and reuse (like
//! parry's `query::details`): the fractional-delay table, image enumeration, the band
//! crossover, the Allen–Berkley high-pass, the diffuse-tail model and its noise banks.

pub mod cache;
pub mod crossover;
pub mod fdelay;
pub mod hpf;
pub mod image;
pub mod tail;
pub mod tail_noise;
