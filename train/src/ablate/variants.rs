//! The rows of an ablation: one [`Variant`] per layout, plus [`Factor`] rows that switch one of
//! the paper's components off on the first layout.

use serde::{Deserialize, Serialize};
use std::path::Path;

/// An extra row on the first layout that switches one of the paper's components off.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Factor {
    /// Without the learned background subtraction (`model.background_sub = false`).
    NoBackSub,
    /// Without empty-room augmentation (`data.empty_aug = false`).
    NoAug,
}

impl Factor {
    /// Parses `backsub` / `no-backsub` or `aug` / `no-aug`.
    pub fn parse(s: &str) -> Option<Factor> {
        match s.trim() {
            "backsub" | "no-backsub" | "background-sub" => Some(Factor::NoBackSub),
            "aug" | "no-aug" | "empty-aug" => Some(Factor::NoAug),
            _ => None,
        }
    }
    /// The row-name suffix.
    pub fn suffix(self) -> &'static str {
        match self {
            Factor::NoBackSub => "no-backsub",
            Factor::NoAug => "no-aug",
        }
    }
}

/// One row: a layout and the two switches.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Variant {
    /// Row name (also the run folder's name).
    pub name: String,
    /// Layout preset name or layout file path.
    pub layout: String,
    /// Learned background subtraction.
    pub background_sub: bool,
    /// Empty-room augmentation.
    pub empty_aug: bool,
}

/// A short file-system-safe name of a layout: the preset name, or a layout file's stem.
pub fn layout_label(layout: &str) -> String {
    let p = Path::new(layout);
    let base = if p.is_file() || layout.ends_with(".toml") {
        p.file_stem()
            .map_or(layout.to_string(), |s| s.to_string_lossy().to_string())
    } else {
        layout.to_string()
    };
    base.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect()
}

/// The rows of a run: one per layout (both switches on), then one per factor on the first layout.
pub fn variants(layouts: &[String], factors: &[Factor]) -> Vec<Variant> {
    let mut v: Vec<Variant> = layouts
        .iter()
        .map(|l| Variant {
            name: layout_label(l),
            layout: l.clone(),
            background_sub: true,
            empty_aug: true,
        })
        .collect();
    if let Some(first) = layouts.first() {
        for f in factors {
            v.push(Variant {
                name: format!("{}-{}", layout_label(first), f.suffix()),
                layout: first.clone(),
                background_sub: *f != Factor::NoBackSub,
                empty_aug: *f != Factor::NoAug,
            });
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variants_add_factor_rows_on_the_first_layout() {
        let v = variants(
            &["stretch4".into(), "front2".into()],
            &[Factor::NoBackSub, Factor::NoAug],
        );
        let names: Vec<&str> = v.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "stretch4",
                "front2",
                "stretch4-no-backsub",
                "stretch4-no-aug"
            ]
        );
        assert!(!v[2].background_sub && v[2].empty_aug);
        assert!(v[3].background_sub && !v[3].empty_aug);
        assert_eq!(layout_label("my arrays/ring 6.toml"), "ring-6");
    }
}
