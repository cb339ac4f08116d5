//! Footstep sound synthesis and sample banks (placeholder; see issue 3).
