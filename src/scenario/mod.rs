//! Scenarios: families of held-out conditions an evaluation runs the controllers under.
//!
//! A scenario is data (a TOML file under `scenarios/`, like a terrain): a name and one family
//! table with the ranges its parameters are drawn from. Each episode of a scenario draws one
//! [`Variation`] from the scenario, the episode index and the evaluation seed, so an episode is
//! the same for every controller (the comparisons are paired) and reproducible on its own.
//!
//! | family | what changes |
//! |---|---|
//! | `nominal` | nothing but the initial pose (as in training, other seeds) |
//! | `push` | a force on the torso for 0.1 s mid-walk, swept over directions and impulses |
//! | `payload` | the torso gains a point mass (fraction of the robot's mass) off its CoM |
//! | `model-error` | each link's mass and inertia, each joint's damping and armature scaled |
//! | `friction` | the terrain's friction coefficient |
//! | `sensing` | the real plant's sensor noise and latency (no effect on the ideal plant) |
//! | `terrain` | the terrains: its own list (unseen slopes, uneven floor, stairs) |
//!
//! The gait is always planned on the nominal model and terrain: the controllers and the
//! planner do not know what changed (except, for the `terrain` family, the terrain itself).

mod error;
mod schema;
mod variation;

pub use error::ScenarioError;
pub use schema::{Direction, Family, Range, Scenario, SHIPPED};
pub use variation::Variation;
