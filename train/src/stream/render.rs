//! One room of a generator config rendered in memory ([`Generator::render_room`]): its clips
//! with their labels and 1-s audio — the samples `sneak-gen generate` writes for them, cut
//! the same way — and its background (`emptycond`) recordings.

use crate::data::{CLIP_SAMPLES, Clip};
use crate::error::{Error, Result};
use crate::layout::Layout;
use sneak_format::Audio;
use sneak_gen::config::{FS_HZ, GenConfig};
use sneak_gen::dataset::writer::clip_frames;
use sneak_gen::plan::{Recording, RecordingKind, plan};
use sneak_gen::render::{Renderer, layout_json};
use std::ops::Range;
use std::path::Path;

/// A room's clips and background recordings, in plan order.
pub struct RoomAudio {
    /// Room index in the generator config.
    pub room: usize,
    /// Clips (in `data.csv` order) with their audio, one `Vec` per mic.
    pub clips: Vec<(Clip, Vec<Vec<f32>>)>,
    /// `emptycond` key → the whole background recording.
    pub emptycond: Vec<(String, Audio)>,
}

/// A generator config ready to render rooms on demand (any order, any thread).
pub struct Generator {
    cfg: GenConfig,
    renderer: Renderer,
    plan: Vec<Recording>,
    rooms: Vec<Range<usize>>,
}

impl Generator {
    /// Loads the config's layouts and sample banks and plans its recordings.
    pub fn new(cfg: GenConfig) -> Result<Generator> {
        cfg.validate()?;
        let renderer = Renderer::new(&cfg)?;
        let plan = plan(&cfg);
        let mut rooms = vec![0..0; cfg.rooms];
        for (i, r) in plan.iter().enumerate() {
            let span = &mut rooms[r.room];
            if span.start == span.end {
                *span = i..i + 1;
            } else {
                span.end = i + 1;
            }
        }
        Ok(Generator {
            cfg,
            renderer,
            plan,
            rooms,
        })
    }

    /// The config it renders.
    pub fn config(&self) -> &GenConfig {
        &self.cfg
    }

    /// Number of rooms.
    pub fn rooms(&self) -> usize {
        self.rooms.len()
    }

    /// The name of room `k` as clip paths spell it.
    pub fn room_name(&self, k: usize) -> String {
        self.cfg.room_name(k)
    }

    /// The rig's mic layout, as `meta/layout.json` of the written dataset holds it.
    pub fn layout(&self) -> Result<Layout> {
        let json = layout_json(&self.renderer)?;
        Ok(Layout::from_json(&json, Path::new("<generator layout>"))?)
    }

    /// Renders room `k`'s recordings one after the other on the calling thread and cuts them
    /// into clips; labels read as `data.csv` gives them (near/far at `depth_threshold`, m).
    /// Streaming runs rooms side by side ([`super::pool::Producer`]): parallel loops inside a
    /// room would leave a worker waiting on the other's long recording.
    pub fn render_room(&self, k: usize, depth_threshold: f32) -> Result<RoomAudio> {
        let span = self.rooms.get(k).cloned().ok_or_else(|| {
            Error::invalid("generate.rooms", k, "no such room in the generator config")
        })?;
        let rendered = self.plan[span]
            .iter()
            .map(|r| self.renderer.render(r))
            .collect::<std::result::Result<Vec<_>, _>>()?;
        let (clip_len, hop) = clip_frames(FS_HZ);
        debug_assert_eq!(clip_len, CLIP_SAMPLES);
        let mut out = RoomAudio {
            room: k,
            clips: Vec::new(),
            emptycond: Vec::new(),
        };
        for r in rendered {
            if let RecordingKind::EmptyCond { .. } = r.recording.kind {
                out.emptycond.push((
                    r.info.emptycond.clone(),
                    Audio {
                        channels: r.audio,
                        sample_rate: FS_HZ,
                    },
                ));
                continue;
            }
            for (i, c) in r.clips.iter().enumerate() {
                let start = i * hop;
                let audio: Vec<Vec<f32>> = r
                    .audio
                    .iter()
                    .map(|ch| {
                        ch.get(start..start + clip_len)
                            .map(<[f32]>::to_vec)
                            .ok_or_else(|| {
                                Error::Internal(format!(
                                    "recording {} is {} samples long; clip {i} needs {}",
                                    r.recording.index,
                                    ch.len(),
                                    start + clip_len
                                ))
                            })
                    })
                    .collect::<Result<_>>()?;
                let clip = Clip::from_record(c.label.record::<f32>(&c.path)?, depth_threshold);
                out.clips.push((clip, audio));
            }
        }
        Ok(out)
    }
}
