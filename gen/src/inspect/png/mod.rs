//! The PNG of [`Inspection`]: clips per bucket, each room's person-angle and distance
//! distributions, each room's constant-front oracle error, the person-to-noise ratio per style
//! and the distance histogram of all rooms, in a 3 × 2 grid under one title.

mod counts;
mod pnr;
mod rooms;

use super::Inspection;
use crate::error::Result;
use plotters::coord::Shift;
use plotters::coord::ranged1d::SegmentedCoord;
use plotters::coord::types::RangedCoordusize;
use plotters::prelude::*;
use sneak_plot::{DrawResult, PALETTE, TITLE_PX};
use std::path::Path;

/// Size of `inspect.png` (px).
pub const INSPECT_SIZE: (u32, u32) = (1800, 1040);

impl Inspection {
    /// Writes the figure as a PNG at `path`, atomically ([`sneak_plot::write_png`]).
    pub fn plot(&self, path: &Path) -> Result<()> {
        Ok(sneak_plot::write_png(path, INSPECT_SIZE, |root| {
            self.draw(root)
        })?)
    }

    /// Draws the figure on any plotters drawing area.
    pub fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        sneak_plot::register_font();
        root.fill(&WHITE)?;
        let total: usize = self.buckets.values().sum();
        let person: usize = self.theta_hist.iter().sum();
        let title = format!(
            "Dataset: {total} clips (1-s windows) in {} rooms, {person} with a person",
            self.rooms.len()
        );
        let root = root.titled(&title, ("sans-serif", TITLE_PX + 6))?;
        let p = root.split_evenly((2, 3));
        counts::buckets(&p[0], self)?;
        rooms::azimuth(&p[1], self)?;
        rooms::distance(&p[2], self)?;
        rooms::spread(&p[3], self)?;
        pnr::pnr(&p[4], self)?;
        counts::distance_all(&p[5], self)
    }

    /// A room's colour, the same in every panel (rooms in name order).
    fn room_colour(&self, room: &str) -> RGBColor {
        let i = self.rooms.keys().position(|r| r == room).unwrap_or(0);
        PALETTE[i % PALETTE.len()]
    }
}

/// The bucket order of the paper's tables, then empties, then anything else by name.
fn bucket_order(names: impl Iterator<Item = String>) -> Vec<String> {
    let known: Vec<String> = ["sneaky", "normal", "loud", "still", "empty"]
        .iter()
        .flat_map(|m| [format!("{m}_static"), format!("{m}_dynamic")])
        .collect();
    let mut v: Vec<String> = names.collect();
    v.sort_by_key(|b| {
        (
            known.iter().position(|k| k == b).unwrap_or(known.len()),
            b.clone(),
        )
    });
    v
}

/// A category axis of `n` slots (plotters' integer ranges include their end, so `0..n - 1`).
fn slots(n: usize) -> SegmentedCoord<RangedCoordusize> {
    (0..n.max(1) - 1).into_segmented()
}

/// The caption style of every panel.
fn caption() -> (&'static str, u32) {
    ("sans-serif", TITLE_PX)
}

#[cfg(test)]
mod tests;
