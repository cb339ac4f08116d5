//! `sneak-train` library (placeholder; see issue 5).
