//! `inspect.png`: written atomically, deterministic, and its text is drawn.

use super::INSPECT_SIZE;
use crate::inspect::Inspection;
use std::collections::BTreeMap;

/// Two rooms: one seen all around at 1–3 m, one only from the front-left at 4 m.
fn inspection() -> Inspection {
    let around: Vec<f64> = (0..48).map(|i| i as f64 * 7.5).collect();
    let front: Vec<f64> = (0..20).map(|i| 10.0 + i as f64).collect();
    let mut ins = Inspection {
        theta_hist: vec![0; 12],
        r_hist: vec![0; 12],
        ..Default::default()
    };
    for (room, th, r) in [("room-a", &around, 2.0), ("room-b", &front, 4.0)] {
        ins.rooms.insert(room.into(), th.len() + 10);
        ins.room_theta_deg.insert(room.into(), th.clone());
        let d: Vec<f64> = th.iter().map(|t| r + (t / 360.0 - 0.5)).collect();
        for (t, d) in th.iter().zip(&d) {
            ins.theta_hist[(t / 30.0) as usize] += 1;
            ins.r_hist[((d / 0.5) as usize).min(11)] += 1;
        }
        ins.depths_m.extend(&d);
        ins.room_depths_m.insert(room.into(), d);
    }
    for (b, n) in [
        ("sneaky_static", 30),
        ("loud_dynamic", 38),
        ("empty_static", 20),
    ] {
        ins.buckets.insert(b.into(), n);
    }
    ins.pnr_db = BTreeMap::from([
        ("loud".to_string(), vec![12.0, 15.0, 18.0, 20.0]),
        ("sneaky".to_string(), vec![-3.0, 0.5, 2.0]),
    ]);
    ins
}

fn render(ins: &Inspection) -> Vec<u8> {
    sneak_plot::render_rgb(INSPECT_SIZE, |root| ins.draw(root)).unwrap()
}

/// Dark (text-coloured) pixels in `x0..x1` × `y0..y1`.
fn dark(buf: &[u8], xs: (u32, u32), ys: (u32, u32)) -> usize {
    sneak_plot::dark_pixels(buf, INSPECT_SIZE.0, xs, ys)
}

#[test]
fn inspect_png_is_written_atomically_and_deterministically() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.png"), dir.path().join("sub/b.png"));
    inspection().plot(&a).unwrap();
    inspection().plot(&b).unwrap();
    // Look at it: SNEAK_PLOT_DUMP=/tmp/inspect.png cargo test --release -p sneak-gen inspect_png
    if let Some(p) = std::env::var_os("SNEAK_PLOT_DUMP") {
        inspection().plot(std::path::Path::new(&p)).unwrap();
    }
    let bytes = std::fs::read(&a).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    assert_eq!(bytes, std::fs::read(&b).unwrap(), "same input, same bytes");
    let left: Vec<_> = walk(dir.path());
    assert_eq!(left.len(), 2, "no partial file left: {left:?}");
}

fn walk(d: &std::path::Path) -> Vec<std::path::PathBuf> {
    std::fs::read_dir(d)
        .unwrap()
        .flat_map(|e| {
            let p = e.unwrap().path();
            if p.is_dir() { walk(&p) } else { vec![p] }
        })
        .collect()
}

#[test]
fn titles_labels_and_key_numbers_are_drawn() {
    let (w, h) = INSPECT_SIZE;
    let buf = render(&inspection());
    assert!(
        dark(&buf, (w / 4, 3 * w / 4), (0, 34)) > 400,
        "figure title"
    );
    // Each panel's caption, in the strip under the figure title.
    let top = 34 + 8;
    for col in 0..3 {
        let x0 = col * w / 3;
        assert!(
            dark(&buf, (x0 + 40, x0 + w / 3 - 40), (top, top + 24)) > 150,
            "caption, column {col}"
        );
        let y2 = 34 + (h - 34) / 2 + 8;
        assert!(
            dark(&buf, (x0 + 40, x0 + w / 3 - 40), (y2, y2 + 24)) > 150,
            "caption, row 2, column {col}"
        );
    }
    // Bucket names left of the bars (the y label area of the first panel).
    assert!(
        dark(&buf, (20, 140), (top + 40, h / 2 - 40)) > 150,
        "bucket names"
    );
    // The key numbers move with the data: another distance median changes the last caption.
    let mut other = inspection();
    other.depths_m.iter_mut().for_each(|d| *d += 0.3);
    let buf2 = render(&other);
    let strip = |b: &[u8]| {
        let y2 = 34 + (h - 34) / 2;
        b[(y2 * w * 3) as usize..((y2 + 34) * w * 3) as usize].to_vec()
    };
    assert_ne!(
        strip(&buf),
        strip(&buf2),
        "the distance median is in the caption"
    );
}

#[test]
fn a_dataset_without_ratios_says_so_instead_of_an_empty_panel() {
    let mut ins = inspection();
    ins.pnr_db.clear();
    let with = render(&inspection());
    let without = render(&ins);
    let (w, h) = INSPECT_SIZE;
    let panel = |b: &[u8]| dark(b, (w / 3 + 80, 2 * w / 3 - 20), (h / 2 + 60, h - 60));
    assert!(panel(&without) > 100, "the note is drawn");
    assert_ne!(panel(&with), panel(&without));
}
