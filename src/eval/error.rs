//! Errors of an evaluation.

use thiserror::Error;

use crate::gait::GaitError;
use crate::stats::StatsError;

/// Why an evaluation cannot run or be summarised.
#[derive(Debug, Error)]
pub enum EvalError {
    /// No episodes were asked for.
    #[error("an evaluation needs at least one episode per cell")]
    NoEpisodes,
    /// Evaluation seeds overlap the seeds a controller was trained on.
    #[error("evaluation seeds {first}..={last} overlap the training seed {seed} of {controller} ({file}); choose a --seed past it")]
    SeedOverlap {
        /// Controller.
        controller: String,
        /// Its weights file.
        file: String,
        /// The training seed inside the range.
        seed: u64,
        /// First evaluation seed.
        first: u64,
        /// Last evaluation seed.
        last: u64,
    },
    /// A seed range past `u64::MAX`.
    #[error("seed range {first} + {episodes} episodes overflows")]
    SeedRange {
        /// First seed.
        first: u64,
        /// Episodes.
        episodes: u64,
    },
    /// The walk cannot be planned on a terrain.
    #[error("planning the walk on terrain `{terrain}`: {source}")]
    Plan {
        /// Terrain name.
        terrain: String,
        /// Planner's error.
        source: GaitError,
    },
    /// A controller could not be built from its parameters.
    #[error("{0}")]
    Controller(String),
    /// An episode failed for a reason other than falling (a systemic error).
    #[error("episode {seed} of {controller} on {terrain} ({scenario}): {reason}")]
    Episode {
        /// Controller.
        controller: String,
        /// Terrain.
        terrain: String,
        /// Scenario.
        scenario: String,
        /// Seed.
        seed: u64,
        /// What failed.
        reason: String,
    },
    /// A statistic could not be computed.
    #[error(transparent)]
    Stats(#[from] StatsError),
}
