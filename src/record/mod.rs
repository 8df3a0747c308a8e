//! Recording layer: writes episodes and optimiser runs to Rerun (`.rrd` files or a live viewer).
//!
//! ## Entity layout
//!
//! `<ctl>` is a controller root (`anffopid`, `mciwo_nn`, `pid`); both controllers of a
//! comparison live in one recording so one blueprint can put them side by side.
//! Timelines: `sim_time` (duration, s) for episodes, `iteration` (sequence) for optimisers.
//!
//! | entity path | archetype | time | content |
//! |---|---|---|---|
//! | `/` | ViewCoordinates | static | RIGHT_HAND_Z_UP (x forward, y left, z up) |
//! | `world/terrain` | Boxes3D | static | terrain boxes |
//! | `world/reference_line` | LineStrips3D | static | route, cyan |
//! | `top/terrain`, `top/reference_line` | LineStrips2D | static | top view (x right, y left drawn up) |
//! | `top/<ctl>/feet` | Points2D | sim_time | accumulated foot markers, top view (Figs. 12/14/15) |
//! | `<ctl>/robot/<link>` | Transform3D | sim_time | link pose in the world |
//! | `<ctl>/robot/<link>/shapes/<i>` | Boxes3D / Cylinders3D / Ellipsoids3D | static | link geometry in the link frame |
//! | `<ctl>/feet/markers` | Points3D | sim_time | accumulated touchdown positions |
//! | `<ctl>/com` | Points3D | sim_time | centre of mass |
//! | `<ctl>/zmp/measured`, `<ctl>/zmp/planned` | Points3D | sim_time | ZMP (measured empty in flight) |
//! | `<ctl>/support_polygon` | LineStrips3D | sim_time | closed support polygon |
//! | `<ctl>/zmp/{x,y}` | Scalars ×3 | sim_time | measured ZMP and the support polygon's bounds along the axis (Fig. 16) |
//! | `<ctl>/joints/<joint>/{error,torque}` | Scalars | sim_time | tracking error q_des − q and torque, leg joints (Figs. 9–10) |
//! | `<ctl>/schedule/firing` | Scalars ×36 | sim_time | normalised rule firing strengths (eq. 17), ANFFOPID; instance 3j + m = leg joint j, term m |
//! | `<ctl>/schedule/gains/{kp,ki,kd}` | Scalars ×4 | sim_time | scheduled gains of the joint groups (eq. 23; MCIWO-NN's network output) |
//! | `<ctl>/metrics` | TextDocument | static | markdown table of episode metrics |
//! | `optimizers/<name>/best_cost` | Scalars | iteration | mean best-so-far cost (Fig. 7) |
//! | `optimizers/<name>/torque` | BarChart | static | histogram of the runs' mean \|τ\|, bins shared by all optimisers (Fig. 8) |
//!
//! Colours are fixed per name (see [`style`]): ANFFOPID/ISMA orange, MCIWO-NN/MCIWO blue, CMA-ES brown,
//! PID grey, reference cyan.

mod blueprint;
mod chunks;
mod episode;
mod error;
mod file;
mod observer;
mod outbox;
pub mod paths;
mod read_back;
mod recorder;
mod series;
mod shapes;
mod sink;
mod stable_ids;
pub mod style;

pub use episode::EpisodeRecorder;
pub use error::{RecordError, Result};
pub use observer::{collision_shapes, link_shapes, EpisodeObserver};
pub use read_back::{read_back, ReadBack};
pub use recorder::{Recorder, DEFAULT_FLUSH_INTERVAL, TORQUE_BINS};
pub use series::{ITERATION, SIM_TIME};
pub use shapes::{LinkShape, ViewerMesh};
pub use sink::{Sink, DEFAULT_VIEWER_URL};
