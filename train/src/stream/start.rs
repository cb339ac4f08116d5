//! Starting a stream ([`start`]): the generator configs of the training and held-out rooms,
//! the rig's features, the held-out side, and the [`Stream`] that hands out training sides.

use super::GenerateConfig;
use super::pool::{Producer, RoomFeatures, side_of_rooms};
use super::render::Generator;
use crate::config::{DataConfig, ExperimentConfig};
use crate::data::{self, ClipSet};
use crate::error::{Error, Result};
use crate::featurizer::{self, Featurizer};
use crate::layout::Layout;
use crate::symmetry::Symmetry;
use sneak_gen::config::GenConfig;
use sneak_gen::preset::Preset;
use std::sync::Arc;
use std::time::Instant;

/// What a stream renders: the training rooms' config, the held-out rooms' (when generated)
/// and the pool's window.
pub struct StreamConfigs {
    /// Every room the run will see, [`GenerateConfig::total_rooms`] (a fresh pool's:
    /// `epochs × rooms_per_epoch`).
    pub train: GenConfig,
    /// The generated held-out rooms (`heldout-NN`, seed `test_seed`), unless `test_data`.
    pub test: Option<GenConfig>,
    /// (rooms per epoch W, new rooms per epoch k), [`GenerateConfig::window`].
    pub window: (usize, usize),
}

/// The generator configs of a stream of `epochs` epochs.
pub fn generator_configs(g: &GenerateConfig, epochs: usize) -> Result<StreamConfigs> {
    let mut c = match &g.config {
        Some(p) => GenConfig::load(p)?,
        None => Preset::from_name(&g.preset)
            .ok_or_else(|| {
                Error::invalid(
                    "generate.preset",
                    &g.preset,
                    "is not a sneak-gen preset (default, tiny, large, pretrain)",
                )
            })?
            .config(),
    };
    if let Some(s) = g.seed {
        c.seed = s;
    }
    let window = g.window(c.rooms);
    c.rooms = g.total_rooms(c.rooms, epochs.max(1));
    c.validate()?;
    let test = (g.test_data.is_none() && g.test_rooms > 0)
        .then(|| {
            let mut t = c.clone();
            t.seed = g.test_seed;
            t.rooms = g.test_rooms;
            t.room_prefix = "heldout".into();
            t.validate().map(|_| t)
        })
        .transpose()?;
    Ok(StreamConfigs {
        train: c,
        test,
        window,
    })
}

/// Counts for progress lines.
#[derive(Clone, Debug, Default)]
pub struct StreamStats {
    /// Rooms rendered so far (training side).
    pub rooms: usize,
    /// Clips rendered so far.
    pub clips: usize,
}

/// Hands out the training side of each epoch: the rooms of its window, rendered in order.
pub struct Stream {
    producer: Producer,
    generator: Arc<Generator>,
    /// Rooms per window (W) and new rooms per epoch (k).
    window: (usize, usize),
    /// The current window's rooms, oldest first, and the index of the first.
    rooms: std::collections::VecDeque<RoomFeatures>,
    first_room: usize,
    data: DataConfig,
    featurizer: Featurizer,
    symmetries: Vec<Symmetry>,
    /// The last side built, reused while the window does not move (k = 0).
    last: Option<(Arc<ClipSet>, f32)>,
    progress: bool,
    /// What has been rendered so far.
    pub stats: StreamStats,
    started: Instant,
}

/// What [`start`] returns.
pub struct Streamed {
    /// The epochs' training sides.
    pub stream: Stream,
    /// The rig's layout (the run keeps it as `layout.json`).
    pub layout: Layout,
    /// The features, bound to the rig.
    pub featurizer: Featurizer,
    /// Mics.
    pub mics: usize,
    /// Every training room's name, in order.
    pub train_rooms: Vec<String>,
    /// The held-out side and its rooms.
    pub test: Option<(ClipSet, Vec<String>)>,
}

/// Starts rendering the training rooms of epochs `first_epoch..` on a background thread and
/// builds the held-out side (generated rooms are rendered here, before training starts).
pub fn start(cfg: &ExperimentConfig, first_epoch: usize, progress: bool) -> Result<Streamed> {
    let g = cfg.generate.as_ref().ok_or_else(|| {
        Error::invalid("generate", "none", "streaming needs a [generate] section")
    })?;
    if cfg.data.empty_aug && cfg.data.empty_aug_prob > 0.0 {
        return Err(Error::invalid(
            "data.empty_aug",
            true,
            "remixes clip audio with empty-room recordings, but streamed clips keep only their \
             features; set data.empty_aug = false (or --no-aug)",
        ));
    }
    let configs = generator_configs(g, cfg.optim.epochs)?;
    let generator = Arc::new(Generator::new(configs.train)?);
    let layout = generator.layout()?;
    let mics = layout.mics.len();
    let (featurizer, symmetries, _) =
        featurizer::for_data(&cfg.features, &cfg.data, mics, Some(layout.clone()))?;
    let tta = featurizer::tta(&cfg.model, &featurizer, Some(&layout));
    let thr = cfg.data.depth_threshold;

    let window = configs.window;
    let first_room = first_epoch * window.1;
    let train_rooms = (0..generator.rooms())
        .map(|k| generator.room_name(k))
        .collect();
    // The training rooms start rendering now, filling the cores while the held-out side is read.
    let started = Instant::now();
    let producer = Producer::spawn(
        generator.clone(),
        (first_room..generator.rooms()).collect(),
        featurizer.clone(),
        thr,
        g.prefetch_rooms,
        g.render_threads,
        g.render_nice,
    )?;
    let test = match (&g.test_data, configs.test) {
        (Some(dir), _) => Some(test_side_of_folder(cfg, dir, &featurizer, mics, &tta)?),
        (None, Some(tc)) => {
            let tg = Arc::new(Generator::new(tc)?);
            let names = (0..tg.rooms()).map(|k| tg.room_name(k)).collect();
            let p = Producer::spawn(
                tg.clone(),
                (0..tg.rooms()).collect(),
                featurizer.clone(),
                thr,
                2,
                g.render_threads,
                g.render_nice,
            )?;
            let rooms = (0..tg.rooms())
                .map(|_| p.next_room())
                .collect::<Result<Vec<_>>>()?;
            let (set, _) = side_of_rooms(&rooms, &cfg.data, &featurizer, Vec::new())?;
            Some((set.with_tta(tta), names))
        }
        (None, None) => None,
    };

    Ok(Streamed {
        stream: Stream {
            producer,
            generator,
            window,
            rooms: std::collections::VecDeque::new(),
            first_room,
            data: cfg.data.clone(),
            featurizer: featurizer.clone(),
            symmetries,
            last: None,
            progress,
            stats: StreamStats::default(),
            started,
        },
        layout,
        featurizer,
        mics,
        train_rooms,
        test,
    })
}

/// The held-out side read from a dataset folder: rooms `data.test_rooms` of it, all if empty.
fn test_side_of_folder(
    cfg: &ExperimentConfig,
    dir: &std::path::Path,
    featurizer: &Featurizer,
    mics: usize,
    tta: &[Symmetry],
) -> Result<(ClipSet, Vec<String>)> {
    let mut d = cfg.data.clone();
    d.data_dir = dir.to_path_buf();
    d.empty_dir = None;
    let rows = data::read_csv(dir, d.depth_threshold)?;
    if d.test_rooms.is_empty() {
        d.test_rooms = data::rooms(&rows);
    }
    let (_, side) = data::split(rows, &d)?;
    if side.clips.is_empty() {
        return Err(Error::invalid(
            "generate.test_data",
            dir.display(),
            "has no clips in the held-out rooms after subsampling",
        ));
    }
    let found = data::dataset_mics(dir, &side.clips)?;
    if found != mics {
        return Err(Error::invalid(
            "generate.test_data",
            dir.display(),
            &format!("has {found} channels; the generated rig has {mics} mics"),
        ));
    }
    let set = ClipSet::new(&d, side.clips, featurizer, Vec::new(), false)?.with_tta(tta.to_vec());
    Ok((set, d.test_rooms))
}

impl Stream {
    /// The training side of the next epoch and its n_empty / n_person: the window moved on
    /// by k rooms (the first call fills it). Blocks until its rooms are rendered.
    pub fn next_side(&mut self) -> Result<(Arc<ClipSet>, f32)> {
        let (w, k) = self.window;
        if let Some(last) = &self.last {
            if k == 0 {
                return Ok(last.clone());
            }
            for _ in 0..k.min(self.rooms.len()) {
                self.rooms.pop_front();
            }
            self.first_room += k;
        }
        let missing = w - self.rooms.len();
        let bar = crate::progress::bar(
            missing,
            self.progress,
            "rendering rooms [{bar:30}] {pos}/{len} {msg} ETA {eta}",
        );
        for _ in 0..missing {
            let r = self.producer.next_room()?;
            debug_assert_eq!(r.room, self.first_room + self.rooms.len());
            self.stats.rooms += 1;
            self.stats.clips += r.clips.len();
            self.rooms.push_back(r);
            bar.set_message(format!("{:.0} clips/s", self.clips_per_s()));
            bar.inc(1);
        }
        bar.finish_and_clear();
        let (set, pw) = side_of_rooms(
            self.rooms.iter(),
            &self.data,
            &self.featurizer,
            self.symmetries.clone(),
        )?;
        let side = (Arc::new(set), pw);
        self.last = Some(side.clone());
        Ok(side)
    }

    /// Clips rendered per second of the stream's life.
    pub fn clips_per_s(&self) -> f64 {
        self.stats.clips as f64 / self.started.elapsed().as_secs_f64().max(1e-9)
    }

    /// One line for the epoch log: rooms rendered of how many, clips/s.
    pub fn status_line(&self) -> String {
        format!(
            "streamed {} of {} rooms, {} clips ({:.0} clips/s)",
            self.stats.rooms,
            self.generator.rooms(),
            self.stats.clips,
            self.clips_per_s()
        )
    }
}
