//! Rooms rendered on a background thread into feature maps ([`Producer`]), and the training
//! sides built from them ([`side_of_rooms`]).

use super::render::{Generator, RoomAudio};
use crate::config::DataConfig;
use crate::data::{CLIP_SAMPLES, Clip, ClipSet, prepare_side, profile_of_recording_serial};
use crate::error::{Error, Result};
use crate::features::Stft;
use crate::featurizer::Featurizer;
use crate::symmetry::Symmetry;
use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel, sync_channel};

/// A rendered room reduced to what training keeps: clips, their features, background profiles.
pub struct RoomFeatures {
    /// Room index in the generator config.
    pub room: usize,
    /// Clips in `data.csv` order.
    pub clips: Vec<Clip>,
    /// `features[i]` belongs to `clips[i]`.
    pub features: Vec<Arc<Vec<f32>>>,
    /// `emptycond` key → background profile (as [`ClipSet::new`] computes it from the file).
    pub profiles: Vec<(String, Arc<Vec<f32>>)>,
}

/// Computes a rendered room's features and background profiles.
pub fn featurize(room: RoomAudio, featurizer: &Featurizer) -> Result<RoomFeatures> {
    let mics = featurizer.mics();
    let bad = |what: String| Error::WavShape {
        path: format!("<streamed room {}>", room.room).into(),
        what,
    };
    if let Some((c, a)) = room.clips.iter().find(|(_, a)| a.len() != mics) {
        return Err(bad(format!(
            "clip {} has {} channels, the features are for {mics}",
            c.path,
            a.len()
        )));
    }
    // On the calling thread, as the room was rendered ([`Producer`] runs rooms side by side).
    let mut stft = Stft::new();
    let features = room
        .clips
        .iter()
        .map(|(_, a)| Arc::new(featurizer.compute(a, &mut stft)))
        .collect();
    let mut profiles = Vec::new();
    for (key, a) in &room.emptycond {
        let n = a.len() / CLIP_SAMPLES;
        if n == 0 || a.n_channels() != mics {
            return Err(bad(format!(
                "background {key}: {} channels × {} frames",
                a.n_channels(),
                a.len()
            )));
        }
        profiles.push((
            key.clone(),
            Arc::new(profile_of_recording_serial(a, n, featurizer, &mut stft)),
        ));
    }
    Ok(RoomFeatures {
        room: room.room,
        clips: room.clips.into_iter().map(|(c, _)| c).collect(),
        features,
        profiles,
    })
}

/// Lowers the calling thread's scheduling priority to niceness `nice`: rendering then yields
/// to the trainer's threads while an epoch trains, and runs at full speed while the trainer
/// waits for it. Only the timing changes; what is rendered is a function of the seed alone.
fn lower_priority(nice: i32) {
    #[cfg(target_os = "linux")]
    // SAFETY: setpriority only reads its arguments; on Linux `who = 0` with PRIO_PROCESS is
    // the calling thread. A failure (not permitted) leaves the priority as it was.
    unsafe {
        libc::setpriority(libc::PRIO_PROCESS, 0, nice);
    }
    #[cfg(not(target_os = "linux"))]
    let _ = nice;
}

/// What a [`Producer`] renders rooms with: the [`Generator`], or a stand-in in tests.
pub trait RoomSource: Send + Sync + 'static {
    /// Renders room `k` (labels with near/far at `depth_threshold`, m).
    fn render_room(&self, k: usize, depth_threshold: f32) -> Result<RoomAudio>;
    /// Room `k`'s name, for errors.
    fn room_name(&self, k: usize) -> String;
}

impl RoomSource for Generator {
    fn render_room(&self, k: usize, depth_threshold: f32) -> Result<RoomAudio> {
        Generator::render_room(self, k, depth_threshold)
    }
    fn room_name(&self, k: usize) -> String {
        Generator::room_name(self, k)
    }
}

/// Rooms rendered at once beyond one per worker: each room renders and featurises on one
/// worker from start to end, so a worker is never left waiting inside a room's parallel loop
/// for a long recording the other worker took from it (0.1–0.25-s stalls about once a second
/// when rooms ran their recordings in parallel, measured with `perf sched`); the spare room
/// is the next one ready to start.
const SPARE_ROOMS: usize = 1;

/// Renders rooms `rooms` of `generator` on a background thread and hands them out in that
/// order, at most `ahead` finished rooms waiting for the trainer (and at most as many more that
/// finished before an earlier one): memory stays bounded whatever the trainer's pace. A room
/// per worker renders at once, plus a spare (`SPARE_ROOMS`); each room is a function of the
/// seed alone, so the order they finish in changes nothing. A room that fails (an error or a
/// panic in the renderer) is the last one sent, as an error naming it
/// ([`Error::StreamedRoom`]): the trainer stops with it, never waits or skips.
pub struct Producer {
    rx: Option<Receiver<Result<RoomFeatures>>>,
    stop: Arc<AtomicBool>,
    handle: Option<std::thread::JoinHandle<()>>,
}

impl Producer {
    /// Starts rendering on `threads` worker threads (unset: one per core) of niceness `nice`.
    pub fn spawn(
        generator: Arc<dyn RoomSource>,
        rooms: Vec<usize>,
        featurizer: Featurizer,
        depth_threshold: f32,
        ahead: usize,
        threads: Option<usize>,
        nice: i32,
    ) -> Result<Producer> {
        let workers = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.unwrap_or(0))
            .thread_name(|i| format!("sneak-render-{i}"))
            .start_handler(move |_| lower_priority(nice))
            .build()
            .map_err(Error::Threads)?;
        let (tx, rx) = sync_channel(ahead.max(1));
        let stop = Arc::new(AtomicBool::new(false));
        let stopped = stop.clone();
        let featurizer = Arc::new(featurizer);
        let rooms_at_once = workers.current_num_threads() + SPARE_ROOMS;
        let handle = std::thread::spawn(move || {
            // Finished rooms come back tagged with their place in `rooms`, in any order.
            let (done_tx, done_rx) =
                channel::<(usize, std::thread::Result<Result<RoomFeatures>>)>();
            let mut queue = rooms.iter().copied().enumerate();
            let launch = |(i, k): (usize, usize)| {
                let (g, f, done) = (generator.clone(), featurizer.clone(), done_tx.clone());
                workers.spawn(move || {
                    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        g.render_room(k, depth_threshold)
                            .and_then(|room| featurize(room, &f))
                    }));
                    let _ = done.send((i, r)); // the receiver is gone once the run stopped
                });
            };
            // Rooms finished out of order wait here (features only, small) for their turn;
            // a new room starts whenever one finishes, not only when one is handed out.
            let mut finished = BTreeMap::new();
            let (mut in_flight, mut next) = (0, 0);
            loop {
                while in_flight < rooms_at_once && finished.len() < ahead.max(1) {
                    let Some(job) = queue.next() else { break };
                    launch(job);
                    in_flight += 1;
                }
                if in_flight == 0 {
                    return;
                }
                // A stopped run does not wait for its rooms in flight (they finish unseen).
                let (i, r) = match done_rx.recv_timeout(std::time::Duration::from_millis(50)) {
                    Ok(v) => v,
                    Err(RecvTimeoutError::Timeout) if !stopped.load(Ordering::Relaxed) => continue,
                    Err(_) => return,
                };
                in_flight -= 1;
                finished.insert(i, r);
                while let Some(r) = finished.remove(&next) {
                    if stopped.load(Ordering::Relaxed) {
                        return;
                    }
                    let r = r
                        .unwrap_or_else(|panic| Err(Error::Internal(panic_message(&*panic))))
                        .map_err(|e| Error::StreamedRoom {
                            room: generator.room_name(rooms[next]),
                            source: Box::new(e),
                        });
                    next += 1;
                    let failed = r.is_err();
                    if tx.send(r).is_err() || failed {
                        return;
                    }
                }
            }
        });
        Ok(Producer {
            rx: Some(rx),
            stop,
            handle: Some(handle),
        })
    }

    /// The next room (blocks until it is rendered).
    pub fn next_room(&self) -> Result<RoomFeatures> {
        self.rx
            .as_ref()
            .and_then(|rx| rx.recv().ok())
            .unwrap_or_else(|| {
                Err(Error::Empty(
                    "the room generator stopped before the last room".into(),
                ))
            })
    }
}

/// What a caught panic says.
fn panic_message(panic: &(dyn std::any::Any + Send)) -> String {
    let what = (panic.downcast_ref::<&str>().map(|s| s.to_string()))
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into());
    format!("the renderer panicked: {what}")
}

impl Drop for Producer {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        drop(self.rx.take()); // a send blocked on a full channel now fails
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

/// One side of a split made of whole rendered rooms: the rooms' clips in order through the
/// written dataset's subsampling and filtering ([`prepare_side`]), with their features.
/// Returns the side and its n_empty / n_person.
pub fn side_of_rooms<'a>(
    rooms: impl IntoIterator<Item = &'a RoomFeatures>,
    cfg: &DataConfig,
    featurizer: &Featurizer,
    symmetries: Vec<Symmetry>,
) -> Result<(ClipSet, f32)> {
    let mut clips = Vec::new();
    let mut by_path: HashMap<String, Arc<Vec<f32>>> = HashMap::new();
    let mut profiles = HashMap::new();
    for r in rooms {
        for (c, f) in r.clips.iter().zip(&r.features) {
            by_path.insert(c.path.clone(), f.clone());
            clips.push(c.clone());
        }
        profiles.extend(r.profiles.iter().cloned());
    }
    let side = prepare_side(clips, cfg);
    let features = side
        .clips
        .iter()
        .map(|c| by_path.remove(&c.path))
        .collect::<Option<Vec<_>>>()
        .ok_or_else(|| Error::Empty("a streamed clip path appears twice".into()))?;
    let set = ClipSet::from_features(side.clips, features, profiles, featurizer, symmetries)?;
    Ok((set, side.pos_weight))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::FeatureConfig;

    /// A room with nothing in it.
    fn empty_room(k: usize) -> RoomAudio {
        RoomAudio {
            room: k,
            clips: Vec::new(),
            emptycond: Vec::new(),
        }
    }

    /// Renders empty rooms, fails (error or panic) at room `bad`.
    struct Failing {
        bad: usize,
        panic: bool,
    }

    impl RoomSource for Failing {
        fn render_room(&self, k: usize, _depth_threshold: f32) -> Result<RoomAudio> {
            if k == self.bad {
                if self.panic {
                    panic!("image sources out of bounds");
                }
                return Err(Error::Internal("no footsteps in this room".into()));
            }
            Ok(empty_room(k))
        }
        fn room_name(&self, k: usize) -> String {
            format!("synth-{k:02}")
        }
    }

    fn chain(e: &Error) -> String {
        let mut s = e.to_string();
        let mut cause = std::error::Error::source(e);
        while let Some(c) = cause {
            s += &format!(": {c}");
            cause = c.source();
        }
        s
    }

    #[test]
    fn a_failing_room_ends_the_stream_with_an_error_naming_it() {
        for panic in [false, true] {
            let featurizer = Featurizer::new(&FeatureConfig::default(), 4, None).unwrap();
            let source = Arc::new(Failing { bad: 2, panic });
            let p =
                Producer::spawn(source, vec![0, 1, 2, 3], featurizer, 1.7, 1, Some(1), 0).unwrap();
            assert_eq!(p.next_room().unwrap().room, 0);
            assert_eq!(p.next_room().unwrap().room, 1);
            let e = chain(&p.next_room().err().expect("room 2 fails"));
            assert!(e.starts_with("streamed room synth-02 failed"), "{e}");
            let why = if panic {
                "panicked: image sources"
            } else {
                "no footsteps"
            };
            assert!(e.contains(why), "{e}");
            // Nothing after the failed room: the next call says so instead of waiting.
            let after = chain(&p.next_room().err().expect("the stream has ended"));
            assert!(after.contains("stopped before the last room"), "{after}");
        }
    }

    /// Room 0 finishes only once room 1 has: rooms render side by side and still arrive in order.
    struct Overlapping {
        room1_done: AtomicBool,
    }

    impl RoomSource for Overlapping {
        fn render_room(&self, k: usize, _depth_threshold: f32) -> Result<RoomAudio> {
            if k == 0 {
                let start = std::time::Instant::now();
                while !self.room1_done.load(Ordering::SeqCst) {
                    if start.elapsed().as_secs() > 20 {
                        return Err(Error::Internal(
                            "room 1 never rendered beside room 0".into(),
                        ));
                    }
                    std::thread::sleep(std::time::Duration::from_millis(1));
                }
            }
            if k == 1 {
                self.room1_done.store(true, Ordering::SeqCst);
            }
            Ok(empty_room(k))
        }
        fn room_name(&self, k: usize) -> String {
            format!("synth-{k:02}")
        }
    }

    #[test]
    fn rooms_render_side_by_side_and_arrive_in_order() {
        let featurizer = Featurizer::new(&FeatureConfig::default(), 4, None).unwrap();
        let source = Arc::new(Overlapping {
            room1_done: AtomicBool::new(false),
        });
        let p = Producer::spawn(source, (0..5).collect(), featurizer, 1.7, 2, Some(2), 0).unwrap();
        let order: Vec<usize> = (0..5).map(|_| p.next_room().unwrap().room).collect();
        assert_eq!(order, vec![0, 1, 2, 3, 4]);
    }
}
