//! `sneak-scenes` (placeholder; see issue 3).
