//! Backend selection. The default is burn's `flex` CPU backend. With the crate feature `wgpu`
//! (`cargo build --release -p sneak-train --features wgpu`, never needed by CI) the environment
//! variable `SNEAK_TRAIN_DEVICE=wgpu` selects the default wgpu adapter instead.
//!
//! ndarray is deliberately not offered: it is deprecated in burn 0.22 and its strided-conv
//! backward is ≈ 40× slower than flex (22–25 s against ≈ 0.55 s per forward+backward step of a
//! 4-layer strided encoder on this 2-core machine, `reference/rust-stack.md` §4).

use burn::tensor::Device;

/// The inference device (no autodiff).
pub fn device() -> Device {
    #[cfg(feature = "wgpu")]
    if std::env::var("SNEAK_TRAIN_DEVICE").is_ok_and(|v| v == "wgpu") {
        return Device::wgpu(burn::tensor::DeviceKind::DefaultDevice);
    }
    Device::flex()
}

/// The training device: [`device`] with autodiff.
pub fn train_device() -> Device {
    device().autodiff()
}
