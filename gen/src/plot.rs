//! Top-down PNG drawings of a scene: walls, furniture, the robot's path with heading arrows,
//! the mics, the person's path and footsteps (left/right markers).
//!
//! The drawing is in room metres with equal x and y scales; text uses the embedded font
//! (`sneak_plot`) so the PNG looks the same everywhere.

use crate::error::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use sneak_footsteps::{Foot, Walk};
use sneak_scenes::{FurnitureKind, RobotPose, Scene};
use std::path::Path;

/// What to draw and how big.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotOptions {
    /// Width of the image, pixels (the height follows the room's aspect ratio).
    pub width_px: u32,
    /// Time span drawn for the robot and the person, seconds.
    pub duration_s: f64,
    /// Interval between the robot's heading arrows, seconds.
    pub arrow_every_s: f64,
    /// Title line (seed, style, …); the room size and materials are added below it.
    pub title: String,
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            width_px: 1000,
            duration_s: 30.0,
            arrow_every_s: 4.0,
            title: String::new(),
        }
    }
}

const WALL: RGBColor = RGBColor(40, 40, 40);
const ROBOT: RGBColor = RGBColor(30, 110, 200);
const PERSON: RGBColor = RGBColor(200, 60, 40);
const LEFT: RGBColor = RGBColor(0, 150, 80);
const RIGHT: RGBColor = RGBColor(160, 40, 170);
const MIC: RGBColor = RGBColor(240, 160, 0);

fn furniture_colour(kind: FurnitureKind) -> RGBColor {
    match kind {
        FurnitureKind::Table | FurnitureKind::Desk => RGBColor(205, 170, 120),
        FurnitureKind::Shelf => RGBColor(150, 110, 80),
        FurnitureKind::Sofa => RGBColor(150, 160, 190),
        FurnitureKind::Bed => RGBColor(190, 190, 160),
    }
}

/// Draws `scene` (and `walk`, if given) from above into a PNG at `out`, writing a temporary
/// file beside it first and renaming it, so `out` never holds half an image.
pub fn plot_scene(
    out: &Path,
    scene: &Scene,
    walk: Option<&Walk>,
    opts: &PlotOptions,
) -> Result<()> {
    let [lx, ly, lz] = scene.room.size_m;
    let header_px = 66u32;
    let legend_px = 36u32;
    let margin_px = 40u32;
    let width = opts.width_px.clamp(300, 4000);
    let plot_w = width - 2 * margin_px;
    let height =
        header_px + legend_px + 30 + ((plot_w.saturating_sub(40) as f64) * ly / lx).round() as u32;
    Ok(sneak_plot::write_png(out, (width, height), |root| {
        let frame = Frame {
            size_m: [lx, ly, lz],
            header_px,
            legend_px,
            margin_px,
        };
        draw(root, scene, walk, opts, &frame)
    })?)
}

use sneak_plot::DrawResult;

/// Where [`draw`] puts things: the room's size and the pixel bands around the chart.
struct Frame {
    /// Room size (x, y, z), metres.
    size_m: [f64; 3],
    /// Height of the title band, pixels.
    header_px: u32,
    /// Height of the legend band, pixels.
    legend_px: u32,
    /// Left and right margin, pixels.
    margin_px: u32,
}

/// The room-metre chart that every element below the header is drawn on.
type Chart<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The whole picture, in drawing order: header, chart mesh, room, robot, mics, person, legend.
fn draw(
    root: &DrawingArea<BitMapBackend<'_>, Shift>,
    scene: &Scene,
    walk: Option<&Walk>,
    opts: &PlotOptions,
    frame: &Frame,
) -> DrawResult<()> {
    root.fill(&WHITE)?;
    let (header, rest) = root.split_vertically(frame.header_px);
    let (plot_area, legend) = rest.split_vertically(rest.dim_in_pixel().1 - frame.legend_px);
    draw_header(&header, scene, opts, frame)?;

    let [lx, ly, _] = frame.size_m;
    let mut chart = ChartBuilder::on(&plot_area)
        .margin_left(frame.margin_px)
        .margin_right(frame.margin_px)
        .margin_bottom(4)
        .x_label_area_size(22)
        .y_label_area_size(40)
        .build_cartesian_2d(0.0..lx, 0.0..ly)?;
    chart
        .configure_mesh()
        .x_labels(((lx as usize) + 1).min(25))
        .y_labels(((ly as usize) + 1).min(25))
        .max_light_lines(0)
        .bold_line_style(RGBColor(228, 228, 228))
        .x_label_formatter(&|v| format!("{v:.0} m"))
        .y_label_formatter(&|v| format!("{v:.0} m"))
        .label_style(("sans-serif", 12))
        .draw()?;

    draw_room(&mut chart, scene, [lx, ly])?;
    draw_robot(&mut chart, scene, opts)?;
    draw_mics(&mut chart, scene)?;
    if let Some(walk) = walk {
        draw_person(&mut chart, walk, opts)?;
    }
    draw_legend(&legend, frame.margin_px)
}

/// The title line and, below it, the room's size, materials and mic layout.
fn draw_header(
    header: &DrawingArea<BitMapBackend<'_>, Shift>,
    scene: &Scene,
    opts: &PlotOptions,
    frame: &Frame,
) -> DrawResult<()> {
    let [lx, ly, lz] = frame.size_m;
    let margin_px = frame.margin_px;
    let room = &scene.room;
    header.draw(&Text::new(
        opts.title.clone(),
        (margin_px as i32, 8),
        ("sans-serif", 22).into_font(),
    ))?;
    let w = room.walls;
    let sub = format!(
        "room {lx:.2} x {ly:.2} x {lz:.2} m | floor {} | ceiling {} | walls x0 {}, x1 {}, y0 {}, y1 {} | mics {}",
        room.floor, room.ceiling, w[0], w[1], w[2], w[3], scene.layout.name
    );
    header.draw(&Text::new(
        sub,
        (margin_px as i32, 40),
        ("sans-serif", 14).into_font(),
    ))?;
    Ok(())
}

/// The walls, then each piece of furniture: its footprint, outline and kind.
fn draw_room(chart: &mut Chart<'_, '_>, scene: &Scene, [lx, ly]: [f64; 2]) -> DrawResult<()> {
    let room = &scene.room;
    // Walls.
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(0.0, 0.0), (lx, 0.0), (lx, ly), (0.0, ly), (0.0, 0.0)],
        WALL.stroke_width(4),
    )))?;
    // Furniture footprints with their kind.
    for f in &room.furniture {
        let pts: Vec<(f64, f64)> = f
            .footprint()
            .corners()
            .iter()
            .map(|c| (c[0], c[1]))
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(
            pts.clone(),
            furniture_colour(f.kind).filled(),
        )))?;
        let mut outline = pts.clone();
        outline.push(pts[0]);
        chart.draw_series(std::iter::once(PathElement::new(
            outline,
            BLACK.stroke_width(1),
        )))?;
        chart.draw_series(std::iter::once(Text::new(
            f.kind.name().to_string(),
            (f.center_m[0], f.center_m[1]),
            ("sans-serif", 12)
                .into_font()
                .color(&BLACK)
                .pos(text_centre()),
        )))?;
    }
    Ok(())
}

/// The robot: its path, its footprint at the end and at the start, and heading arrows.
fn draw_robot(chart: &mut Chart<'_, '_>, scene: &Scene, opts: &PlotOptions) -> DrawResult<()> {
    let n = ((opts.duration_s / 0.1).ceil() as usize).max(1);
    let robot_path: Vec<(f64, f64)> = (0..=n)
        .map(|k| scene.robot_pose_at(opts.duration_s * k as f64 / n as f64))
        .map(|p| (p.x_m, p.y_m))
        .collect();
    chart.draw_series(std::iter::once(PathElement::new(
        robot_path,
        ROBOT.stroke_width(2),
    )))?;
    let end_pose = scene.robot_pose_at(opts.duration_s);
    for (pose, alpha) in [(end_pose, 0.25), (scene.robot_pose_at(0.0), 0.6)] {
        let pts: Vec<(f64, f64)> = scene
            .robot
            .footprint(pose)
            .corners()
            .iter()
            .map(|c| (c[0], c[1]))
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(
            pts,
            ROBOT.mix(alpha).filled(),
        )))?;
    }
    let mut t = 0.0;
    while t <= opts.duration_s + 1e-9 {
        arrow(chart, scene.robot_pose_at(t), 0.35, ROBOT)?;
        t += opts.arrow_every_s.max(0.1);
    }
    Ok(())
}

/// The mics at the start pose, with their look directions.
fn draw_mics(chart: &mut Chart<'_, '_>, scene: &Scene) -> DrawResult<()> {
    for m in scene.world_mics_at(0.0) {
        let (x, y) = (m.position_m[0], m.position_m[1]);
        let tip = (
            x + 0.12 * m.azimuth_rad.cos(),
            y + 0.12 * m.azimuth_rad.sin(),
        );
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(x, y), tip],
            MIC.stroke_width(2),
        )))?;
        chart.draw_series(std::iter::once(Circle::new((x, y), 4, MIC.filled())))?;
    }
    Ok(())
}

/// The person: path, footsteps (left and right markers) and the start position.
fn draw_person(chart: &mut Chart<'_, '_>, walk: &Walk, opts: &PlotOptions) -> DrawResult<()> {
    let end = opts.duration_s.min(walk.trajectory.end_s());
    let pts: Vec<(f64, f64)> = walk
        .trajectory
        .samples
        .iter()
        .filter(|s| s.t_s <= end)
        .map(|s| (s.position_m[0], s.position_m[1]))
        .collect();
    chart.draw_series(std::iter::once(PathElement::new(
        pts,
        PERSON.stroke_width(2),
    )))?;
    for f in walk.footsteps_between(0.0, end) {
        let c = (f.position_m[0], f.position_m[1]);
        match f.foot {
            Foot::Left => {
                chart.draw_series(std::iter::once(TriangleMarker::new(c, 5, LEFT.filled())))?
            }
            Foot::Right => {
                chart.draw_series(std::iter::once(Cross::new(c, 4, RIGHT.stroke_width(2))))?
            }
        };
    }
    let p0 = walk.position_at(0.0);
    chart.draw_series(std::iter::once(Circle::new(
        (p0[0], p0[1]),
        6,
        PERSON.filled(),
    )))?;
    Ok(())
}

/// The legend band, in pixel coordinates.
fn draw_legend(legend: &DrawingArea<BitMapBackend<'_>, Shift>, margin_px: u32) -> DrawResult<()> {
    let y = 12;
    let font = ("sans-serif", 14).into_font();
    let mut x = margin_px as i32;
    let mut item = |legend: &DrawingArea<BitMapBackend<'_>, Shift>,
                    label: &str,
                    colour: RGBColor,
                    kind: u8|
     -> DrawResult<()> {
        match kind {
            0 => legend.draw(&PathElement::new(
                vec![(x, y + 6), (x + 24, y + 6)],
                colour.stroke_width(3),
            ))?,
            1 => legend.draw(&TriangleMarker::new((x + 10, y + 6), 5, colour.filled()))?,
            2 => legend.draw(&Cross::new((x + 10, y + 6), 4, colour.stroke_width(2)))?,
            _ => legend.draw(&Circle::new((x + 10, y + 6), 4, colour.filled()))?,
        }
        legend.draw(&Text::new(label.to_string(), (x + 30, y - 2), font.clone()))?;
        x += 40 + 8 * label.len() as i32;
        Ok(())
    };
    item(legend, "robot path (arrows: heading)", ROBOT, 0)?;
    item(legend, "mic (line: look)", MIC, 3)?;
    item(legend, "person path (dot: start)", PERSON, 0)?;
    item(legend, "left foot", LEFT, 1)?;
    item(legend, "right foot", RIGHT, 2)?;
    Ok(())
}

fn text_centre() -> plotters::style::text_anchor::Pos {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    Pos::new(HPos::Center, VPos::Center)
}

/// A heading arrow of `len_m` metres from the robot's position.
fn arrow<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    pose: RobotPose,
    len_m: f64,
    colour: RGBColor,
) -> DrawResult<()>
where
    DB::ErrorType: 'static,
{
    let (x, y, h) = (pose.x_m, pose.y_m, pose.yaw_rad);
    let tip = (x + len_m * h.cos(), y + len_m * h.sin());
    let wing = |a: f64| (tip.0 - 0.12 * (h + a).cos(), tip.1 - 0.12 * (h + a).sin());
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(x, y), tip],
        colour.stroke_width(2),
    )))?;
    chart.draw_series(std::iter::once(PathElement::new(
        vec![wing(0.5), tip, wing(-0.5)],
        colour.stroke_width(2),
    )))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use sneak_footsteps::{Style, WalkConfig, plan_walk};
    use sneak_scenes::{MotionKind, SceneConfig};

    #[test]
    fn writes_a_png_atomically_and_identically_for_the_same_seed() {
        let dir = std::env::temp_dir().join(format!("sneak-plot-test-{}", std::process::id()));
        let mut cfg = SceneConfig::default();
        cfg.motion.kind = MotionKind::Dynamic;
        let scene = Scene::sample(&cfg, 2).unwrap();
        let walk = plan_walk(&scene, Style::Loud, 10.0, &WalkConfig::default(), 2, 0).unwrap();
        let opts = PlotOptions {
            width_px: 400,
            duration_s: 10.0,
            ..PlotOptions::default()
        };
        let (a, b) = (dir.join("a.png"), dir.join("b.png"));
        plot_scene(&a, &scene, Some(&walk), &opts).unwrap();
        plot_scene(&b, &scene, Some(&walk), &opts).unwrap();
        let bytes = std::fs::read(&a).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        assert_eq!(bytes, std::fs::read(&b).unwrap());
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().contains("partial"))
            .collect();
        assert!(leftovers.is_empty());
        std::fs::remove_dir_all(&dir).ok();
    }
}
