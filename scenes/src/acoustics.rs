//! Conversion of scenes to `sneak-sim` types (rooms with occluders, mics).
//!
//! (Filled in as `sneak-sim`'s API lands.)
