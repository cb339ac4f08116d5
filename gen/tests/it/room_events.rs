//! Room events (`noise.events`: doors, chairs, keyboards, knocks) are added where the metadata
//! says they are and nowhere else: with them on, a recording differs from the same recording
//! without them only from each listed event's onset to the end of its sound and RIR, and it
//! renders the same bytes twice; with them off (the default) nothing is listed.

use sneak_gen::noise::{EventKind, RoomEventsConfig};
use sneak_gen::plan::{RecordingKind, plan};
use sneak_gen::preset::Preset;
use sneak_gen::range::Span;
use sneak_gen::render::Renderer;

/// Longest event sound (a keyboard's 20 keys at 200 ms, s) plus the longest RIR (s).
const LONGEST_EVENT_S: f64 = 4.1 + 1.2;

fn onset_s(listed: &str) -> f64 {
    let at = listed.split('@').nth(1).expect("Kind@onset");
    at[..at.find('s').expect("onset in s")]
        .parse()
        .expect("a number")
}

#[test]
fn events_sound_where_the_metadata_lists_them_and_nowhere_else() {
    let off = Preset::Tiny.config();
    assert_eq!(
        off.noise.events,
        RoomEventsConfig::default(),
        "off by default"
    );
    let mut on = off.clone();
    on.noise.events = RoomEventsConfig {
        rate_per_min: Span::new(20.0, 20.0),
        level_db: Span::new(10.0, 10.0),
        kinds: EventKind::ALL.to_vec(),
    };
    let empty = plan(&off)
        .into_iter()
        .find(|r| matches!(r.kind, RecordingKind::Empty { .. }))
        .expect("the tiny preset plans an empty recording");
    let quiet = Renderer::new(&off).unwrap().render(&empty).unwrap();
    let busy = Renderer::new(&on).unwrap().render(&empty).unwrap();
    assert!(quiet.info.room_events.is_empty());
    assert!(
        !busy.info.room_events.is_empty(),
        "20 per minute over {} s",
        empty.length_s
    );
    let again = Renderer::new(&on).unwrap().render(&empty).unwrap();
    assert_eq!(busy.audio, again.audio, "same config, same bytes");

    let fs = 44_100.0;
    let spans: Vec<(usize, usize)> = busy
        .info
        .room_events
        .iter()
        .map(|e| {
            let t = onset_s(e);
            (
                (t * fs).floor() as usize,
                ((t + LONGEST_EVENT_S) * fs).ceil() as usize,
            )
        })
        .collect();
    let mut changed_inside = 0usize;
    for (a, b) in busy.audio.iter().zip(&quiet.audio) {
        for (i, (x, y)) in a.iter().zip(b).enumerate() {
            let inside = spans.iter().any(|&(lo, hi)| (lo..hi).contains(&i));
            if inside {
                changed_inside += usize::from(x != y);
            } else {
                assert_eq!(x, y, "sample {i} changed outside every listed event");
            }
        }
    }
    // A 10-dB event over the room noise changes nearly every sample it covers.
    assert!(
        changed_inside > busy.info.room_events.len() * 4_410,
        "{changed_inside}"
    );
}
