//! Leave-one-room-out cross-validation: one run per room (`OUT/<room>/`), then the
//! count-weighted average of the per-room reports (`OUT/cv.json`, `OUT/cv.md`).

use crate::config::ExperimentConfig;
use crate::data;
use crate::error::{Error, Result};
use crate::eval::{self, EvalReport};
use crate::training::{self, TrainOptions};

/// Runs one fold per room (or per room of `rooms` when non-empty) and averages.
pub fn cross_validate(
    cfg: &ExperimentConfig,
    rooms: &[String],
    opts: &TrainOptions,
) -> Result<EvalReport> {
    let all = data::rooms(&data::read_csv(
        &cfg.data.data_dir,
        cfg.data.depth_threshold,
    )?);
    let rooms: Vec<String> = if rooms.is_empty() {
        all
    } else {
        rooms.to_vec()
    };
    if rooms.len() < 2 && cfg.data.test_rooms.is_empty() {
        return Err(Error::Empty(
            "cross-validation needs at least 2 rooms".into(),
        ));
    }
    let mut reports = Vec::new();
    for room in &rooms {
        let mut c = cfg.clone();
        c.data.test_rooms = vec![room.clone()];
        c.out = cfg.out.join(room);
        if !opts.quiet {
            eprintln!("== fold: test room {room} ==");
        }
        let s = training::train(&c, opts)?;
        if let Some(mut r) = s.test {
            r.name = room.clone();
            reports.push(r);
        }
    }
    let avg = EvalReport::average("cv mean", &reports);
    std::fs::create_dir_all(&cfg.out).map_err(Error::io(&cfg.out))?;
    let mut md = eval::table_markdown(
        &reports
            .iter()
            .cloned()
            .chain(std::iter::once(avg.clone()))
            .collect::<Vec<_>>(),
    );
    md += "\n";
    md += &avg.to_markdown();
    let p = cfg.out.join("cv.md");
    std::fs::write(&p, md).map_err(Error::io(&p))?;
    let p = cfg.out.join("cv.json");
    crate::json::write_json(&p, &(reports, &avg))?;
    Ok(avg)
}
