//! One module per subcommand: clap `Args` plus `run`.

pub mod bench;
pub mod footsteps;
pub mod generate;
pub mod init;
pub mod inspect;
pub mod layouts;
pub mod merge;
pub mod plot;
pub mod rir;
