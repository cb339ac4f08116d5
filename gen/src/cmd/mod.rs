//! One module per subcommand: clap `Args` plus `run`.

pub mod footsteps;
pub mod layouts;
pub mod plot;
pub mod rir;
