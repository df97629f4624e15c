//! Errors of building or driving the bowl world.

use thiserror::Error;

/// The world cannot be built or stepped.
#[derive(Debug, Error)]
pub enum SceneError {
    /// The configuration cannot be loaded.
    #[error(transparent)]
    Config(#[from] lava_config::ConfigError),
    /// The seeded placement could not put every chunk in the bowl.
    #[error("cannot place {wanted} chunks in the bowl: only {slots} slots of food.chunk_size")]
    NoRoom {
        /// Chunks asked for.
        wanted: usize,
        /// Slots found.
        slots: usize,
    },
    /// A fruit hull could not be built from its seeded points.
    #[error("fruit chunk {0}: degenerate convex hull")]
    DegenerateHull(usize),
    /// A lock holding the simulator's state was poisoned by a panicking thread.
    #[error("the simulator's state lock is poisoned")]
    Poisoned,
}
