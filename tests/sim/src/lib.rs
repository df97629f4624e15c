//! lava-sim library (work in progress).
