//! `sneak-gen` library (placeholder; see issue 4).
