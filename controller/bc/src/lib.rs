//! Behaviour cloning (placeholder; see issue 3).
