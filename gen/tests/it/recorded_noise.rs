//! Recorded empty-room noise (`sources.noise_dir`) stands in for every noise the robot hears
//! while standing: the room's sources and the robot's own fans (a recording made on the robot
//! carries them), so the synthesised fans are not added on top.

use sneak_format::{RobotState, wav::wav_bytes_f32, write_atomic};
use sneak_gen::plan::{RecordingKind, plan};
use sneak_gen::preset::Preset;
use sneak_gen::render::Renderer;

#[test]
fn recorded_noise_replaces_the_synthesised_fans_of_a_standing_robot() {
    let dir = tempfile::tempdir().unwrap();
    // 4 channels of 3 s of a low-level pseudo-random signal (the stretch4 layout has 4 mics).
    let chans: Vec<Vec<f32>> = (0..4u32)
        .map(|c| {
            (0..3 * 44_100u32)
                .map(|i| ((i.wrapping_mul(2_654_435_761) ^ c) % 2001) as f32 / 1e5 - 0.01)
                .collect()
        })
        .collect();
    write_atomic(
        &dir.path().join("hall.wav"),
        &wav_bytes_f32(&chans, 44_100).unwrap(),
    )
    .unwrap();

    let synth = Preset::Tiny.config();
    let mut recorded = synth.clone();
    recorded.sources.noise_dir = Some(dir.path().to_path_buf());
    assert!(
        synth.noise.powered.enabled,
        "the tiny preset's robot is switched on"
    );

    let standing = plan(&synth)
        .into_iter()
        .find(|r| {
            matches!(r.kind, RecordingKind::Person { .. }) && r.kind.robot() == RobotState::Static
        })
        .expect("the tiny preset plans a standing person recording");
    let with_synth = Renderer::new(&synth).unwrap().render(&standing).unwrap();
    let with_recorded = Renderer::new(&recorded).unwrap().render(&standing).unwrap();

    assert!(
        with_synth.info.powered_db.is_some(),
        "{:?}",
        with_synth.info
    );
    assert_eq!(with_synth.info.noise_source, "synth");
    assert_eq!(
        with_recorded.info.powered_db, None,
        "{:?}",
        with_recorded.info
    );
    assert!(
        with_recorded.info.noise_source.contains("hall"),
        "{}",
        with_recorded.info.noise_source
    );
    assert!(with_recorded.info.room_sources.is_empty());
}
