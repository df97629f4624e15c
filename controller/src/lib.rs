//! LAVA controller library (work in progress).
