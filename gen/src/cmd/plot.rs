//! `sneak-gen plot`: draws a sampled scene from above as a PNG.

use anyhow::Context;
use sneak_footsteps::{Style, WalkConfig, plan_walk_with};
use sneak_gen::placement::PlacementConfig;
use sneak_gen::plot::{PlotOptions, plot_scene};
use sneak_scenes::{MotionKind, Scene, SceneConfig};
use std::path::PathBuf;

/// Arguments of `sneak-gen plot`.
///
/// Samples a scene (room, materials, furniture, robot, mics) from the default scene config
/// (or `--scene-config`) with `--seed`, plans one person's walk in `--style` around the robot,
/// (with the generator's default `[placement]` waypoints: circling the robot), and draws both
/// from above: walls, furniture, the robot's path with heading arrows, the
/// mics and their look directions, the person's path and the left/right footsteps.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Master seed: the same seed draws the same scene and walk.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Walking style: still, sneaky, normal or loud.
    #[arg(long, default_value = "normal", value_parser = parse_style)]
    pub style: Style,
    /// How many seconds of robot motion and walking to draw.
    #[arg(long = "duration-s", default_value_t = 30.0)]
    pub duration_s: f64,
    /// Robot motion: static or dynamic (driven around the room at 0.25 m/s, 0.17 rad/s).
    #[arg(long, default_value = "dynamic", value_parser = parse_motion)]
    pub robot: MotionKind,
    /// Mic layout: a preset name (see `sneak-gen layouts`) or a layout TOML file.
    #[arg(long, default_value = "stretch4")]
    pub layout: String,
    /// Scene config TOML (domain-randomisation ranges); defaults built in.
    #[arg(long = "scene-config", value_name = "FILE")]
    pub scene_config: Option<PathBuf>,
    /// Image width in pixels.
    #[arg(long, default_value_t = 1000)]
    pub width: u32,
    /// Output PNG (written to a temporary file, then renamed).
    #[arg(long, default_value = "scene.png")]
    pub out: PathBuf,
}

fn parse_style(s: &str) -> Result<Style, String> {
    s.parse().map_err(|e| format!("{e}"))
}

fn parse_motion(s: &str) -> Result<MotionKind, String> {
    s.parse().map_err(|e| format!("{e}"))
}

/// Runs the subcommand.
pub fn run(args: Args) -> anyhow::Result<()> {
    anyhow::ensure!(
        args.duration_s.is_finite() && args.duration_s > 0.0 && args.duration_s <= 3600.0,
        "--duration-s {} must be in (0, 3600]",
        args.duration_s
    );
    let mut cfg = match &args.scene_config {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            SceneConfig::from_toml_str(&text, &path.display().to_string())?
        }
        None => SceneConfig::default(),
    };
    cfg.layout = args.layout.clone();
    cfg.motion.kind = args.robot;
    cfg.motion.duration_s = args.duration_s + 1.0;
    let scene = Scene::sample(&cfg, args.seed).context("sampling the scene")?;
    let walk = plan_walk_with(
        &scene,
        args.style,
        args.duration_s,
        &WalkConfig::default(),
        &PlacementConfig::default().waypoints(),
        args.seed,
        0,
    )
    .context("planning the walk")?;
    let opts = PlotOptions {
        width_px: args.width,
        duration_s: args.duration_s,
        arrow_every_s: 4.0,
        title: format!(
            "seed {} | {} person | robot {} | {:.0} s | {} steps",
            args.seed,
            args.style,
            args.robot.name(),
            args.duration_s,
            walk.footsteps_between(0.0, args.duration_s).len()
        ),
    };
    plot_scene(&args.out, &scene, Some(&walk), &opts)?;
    println!("wrote {}", args.out.display());
    Ok(())
}
