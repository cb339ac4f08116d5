//! Compute backends: which burn device trains, evaluates and predicts.
//!
//! One code path serves every backend: burn 0.22's [`Device`] dispatches at run time, so the
//! model, the losses and the loops never name a backend. What differs is only which device is
//! opened:
//!
//! | [`Backend`] | burn backend | crate feature | notes |
//! |---|---|---|---|
//! | `cpu` | `flex` (im2col + gemm, rayon) | always | the default; bit-reproducible |
//! | `wgpu` | CubeCL on wgpu (Vulkan, Metal, DX12) | `wgpu` | any GPU with a Vulkan driver; Mesa's lavapipe runs it on a CPU |
//! | `cuda` | CubeCL on CUDA | `cuda` | not built on the project's machines: its build script downloads LLVM |
//!
//! The binary opens one with [`select`] (from `--device` or `SNEAK_TRAIN_DEVICE`); the library
//! functions then take [`device`] / [`train_device`]. Without a selection they are `flex`, so the
//! library stays deterministic and needs nothing at run time. Asking for a backend that was not
//! compiled in, or one whose device cannot be opened, is a [`BackendError`] — never a panic and
//! never a silent fall back to the CPU.
//!
//! ndarray is deliberately not offered: it is deprecated in burn 0.22 and its strided-conv
//! backward is ≈ 40× slower than flex (`reference/rust-stack.md` §4).

use burn::tensor::Device;
use std::fmt;
use std::str::FromStr;
use std::sync::{Mutex, OnceLock};

/// A compute backend the trainer can run on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Backend {
    /// burn's `flex` CPU backend.
    Cpu,
    /// burn's wgpu backend (CubeCL kernels through wgpu), default adapter.
    Wgpu,
    /// burn's CUDA backend (CubeCL), GPU 0.
    Cuda,
}

impl Backend {
    /// Every backend sneak knows, compiled in or not.
    pub const ALL: [Backend; 3] = [Backend::Cpu, Backend::Wgpu, Backend::Cuda];

    /// The name `--device` takes.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Cpu => "cpu",
            Backend::Wgpu => "wgpu",
            Backend::Cuda => "cuda",
        }
    }

    /// The crate feature that compiles it in (`None`: always there).
    pub fn feature(self) -> Option<&'static str> {
        match self {
            Backend::Cpu => None,
            Backend::Wgpu => Some("wgpu"),
            Backend::Cuda => Some("cuda"),
        }
    }

    /// Whether this build has it.
    pub fn compiled(self) -> bool {
        match self {
            Backend::Cpu => true,
            Backend::Wgpu => cfg!(feature = "wgpu"),
            Backend::Cuda => cfg!(feature = "cuda"),
        }
    }

    /// Opens its device (no autodiff) and says what it found. A GPU runtime can be opened once
    /// per process: use the module's [`open`] or [`select`], which keep it.
    fn open(self) -> Result<Opened, BackendError> {
        match self {
            Backend::Cpu => Ok(Opened {
                device: Device::flex(),
                description: format!("flex on the CPU, {} threads", rayon::current_num_threads()),
            }),
            Backend::Wgpu => open_wgpu(),
            Backend::Cuda => open_cuda(),
        }
    }
}

impl fmt::Display for Backend {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Backend {
    type Err = BackendError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Backend::ALL
            .into_iter()
            .find(|b| b.name() == s.trim().to_ascii_lowercase())
            .ok_or_else(|| BackendError::Unknown {
                value: s.to_string(),
            })
    }
}

/// An opened device and a line saying what it is (adapter name, driver).
#[derive(Clone, Debug)]
pub struct Opened {
    /// The device, without autodiff.
    pub device: Device,
    /// What was found, for `sneak-train info` and run logs.
    pub description: String,
}

/// Why a backend could not be used.
#[derive(Debug, thiserror::Error)]
pub enum BackendError {
    /// `--device` named no backend sneak knows.
    #[error("unknown device {value:?}: expected one of cpu, wgpu, cuda")]
    Unknown {
        /// What was given.
        value: String,
    },
    /// The backend exists but this binary was built without it.
    #[error(
        "device {backend} is not compiled into this sneak-train: rebuild with `--features {feature}` \
         (compiled in: {})",
        compiled_names()
    )]
    NotCompiled {
        /// The backend asked for.
        backend: Backend,
        /// The feature that compiles it in.
        feature: &'static str,
    },
    /// It is compiled in, but no device could be opened (no driver, no adapter).
    #[error("device {backend} could not be opened: {reason}")]
    Unavailable {
        /// The backend asked for.
        backend: Backend,
        /// What the runtime said.
        reason: String,
    },
    /// The device failed while running (a lost GPU, a failed kernel).
    #[error("device {backend} failed: {reason}")]
    Failed {
        /// The backend in use.
        backend: Backend,
        /// What the runtime said.
        reason: String,
    },
    /// A second, different selection in one process.
    #[error("device {wanted} asked for after {chosen} was already selected in this process")]
    AlreadySelected {
        /// The first selection.
        chosen: Backend,
        /// The later one.
        wanted: Backend,
    },
}

/// The compiled-in backends, comma-separated.
pub fn compiled_names() -> String {
    Backend::ALL
        .into_iter()
        .filter(|b| b.compiled())
        .map(Backend::name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// Devices opened in this process, one per backend (a GPU runtime is initialised once).
static OPENED: Mutex<Vec<(Backend, Opened)>> = Mutex::new(Vec::new());
/// The process's device for [`device`] and [`train_device`], set by [`select`].
static SELECTED: OnceLock<(Backend, Opened)> = OnceLock::new();

/// Opens `backend` once per process and returns its device (later calls return the same one).
///
/// Unlike [`select`] this does not change [`device`]: tests and benchmarks use it to hold a GPU
/// device beside the CPU one.
pub fn open(backend: Backend) -> Result<Opened, BackendError> {
    let mut opened = OPENED.lock().unwrap_or_else(|p| p.into_inner());
    if let Some((_, o)) = opened.iter().find(|(b, _)| *b == backend) {
        return Ok(o.clone());
    }
    let o = backend.open()?;
    opened.push((backend, o.clone()));
    Ok(o)
}

/// Opens `backend` and makes it this process's device for [`device`] and [`train_device`].
///
/// Selecting the same backend again returns the same device; another one is an error (one
/// process trains on one device).
pub fn select(backend: Backend) -> Result<Opened, BackendError> {
    let o = open(backend)?;
    let (chosen, o) = SELECTED.get_or_init(|| (backend, o));
    if *chosen != backend {
        return Err(BackendError::AlreadySelected {
            chosen: *chosen,
            wanted: backend,
        });
    }
    Ok(o.clone())
}

/// The selected backend ([`Backend::Cpu`] when none was selected).
pub fn selected() -> Backend {
    SELECTED.get().map_or(Backend::Cpu, |(b, _)| *b)
}

/// The inference device: the selected one, else flex.
pub fn device() -> Device {
    SELECTED
        .get()
        .map_or_else(Device::flex, |(_, o)| o.device.clone())
}

/// The training device: [`device`] with autodiff.
pub fn train_device() -> Device {
    device().autodiff()
}

/// Waits for `device`'s queued work (a no-op on the CPU); a failure is [`BackendError::Failed`].
pub fn sync(device: &Device) -> Result<(), BackendError> {
    device.sync().map_err(|e| BackendError::Failed {
        backend: selected(),
        reason: format!("{e:?}"),
    })
}

#[cfg(feature = "wgpu")]
fn open_wgpu() -> Result<Opened, BackendError> {
    let (device, setup) =
        Device::wgpu_options()
            .init_with_setup()
            .map_err(|e| BackendError::Unavailable {
                backend: Backend::Wgpu,
                reason: e.to_string(),
            })?;
    let info = setup.adapter.get_info();
    Ok(Opened {
        device,
        description: format!(
            "wgpu on {} ({:?}, {:?}; driver {} {})",
            info.name, info.device_type, info.backend, info.driver, info.driver_info
        ),
    })
}

#[cfg(not(feature = "wgpu"))]
fn open_wgpu() -> Result<Opened, BackendError> {
    Err(BackendError::NotCompiled {
        backend: Backend::Wgpu,
        feature: "wgpu",
    })
}

#[cfg(feature = "cuda")]
fn open_cuda() -> Result<Opened, BackendError> {
    // burn's CUDA device opens lazily and panics without a driver: probe it with one small
    // operation and turn a panic into an error.
    let device = Device::cuda(0);
    let probe = device.clone();
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let ok = std::panic::catch_unwind(move || {
        let t = burn::tensor::Tensor::<1>::ones([1], &probe);
        t.into_data().try_to_vec::<f32>().is_ok()
    });
    std::panic::set_hook(hook);
    match ok {
        Ok(true) => Ok(Opened {
            device,
            description: "CUDA GPU 0".into(),
        }),
        _ => Err(BackendError::Unavailable {
            backend: Backend::Cuda,
            reason: "no CUDA driver or GPU 0 (libcuda and NVRTC are needed at run time)".into(),
        }),
    }
}

#[cfg(not(feature = "cuda"))]
fn open_cuda() -> Result<Opened, BackendError> {
    Err(BackendError::NotCompiled {
        backend: Backend::Cuda,
        feature: "cuda",
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_is_an_error() {
        for b in Backend::ALL {
            assert_eq!(b.name().parse::<Backend>().unwrap(), b);
        }
        assert_eq!(" WGPU ".parse::<Backend>().unwrap(), Backend::Wgpu);
        let e = "tpu".parse::<Backend>().unwrap_err().to_string();
        assert!(
            e.contains("\"tpu\"") && e.contains("cpu, wgpu, cuda"),
            "{e}"
        );
    }

    #[test]
    fn a_backend_not_compiled_in_is_an_error_naming_its_feature() {
        for b in Backend::ALL.into_iter().filter(|b| !b.compiled()) {
            let e = b.open().unwrap_err();
            assert!(matches!(e, BackendError::NotCompiled { .. }), "{e}");
            let msg = e.to_string();
            assert!(msg.contains(&format!("--features {}", b.name())), "{msg}");
        }
        assert!(Backend::Cpu.open().is_ok());
        assert!(compiled_names().starts_with("cpu"));
    }
}
