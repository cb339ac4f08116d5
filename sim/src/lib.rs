//! `sneak-sim`: image-source room acoustics (placeholder; see issue 2).
