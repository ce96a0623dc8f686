//! The planning crate's one error type.

use std::path::PathBuf;

/// Everything that can go wrong in planning because of bad input or bad
/// configuration. Expected outcomes (a target not found, no side left to
/// re-push from, no feasible grasp) are values, not errors.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum PlanningError {
    /// A configuration value is outside its allowed range.
    #[error("invalid planning config: `{field}` = {value} is outside {range}")]
    InvalidConfig {
        /// Dotted path of the field, e.g. `map.voxel_size_m`.
        field: &'static str,
        /// The offending value, printed.
        value: String,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// A configuration file could not be read.
    #[error("cannot read planning config {path}: {source}")]
    ConfigRead {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A configuration file is not valid TOML for [`crate::PlanningConfig`].
    #[error("cannot parse planning config {path}: {message}")]
    ConfigParse {
        /// The file.
        path: PathBuf,
        /// The parser's message (names the line and the key).
        message: String,
    },
    /// An input number is NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// Which input, e.g. `frame 1 ray 7 origin`.
        what: String,
    },
    /// An input value is outside what the operation accepts.
    #[error("{what} = {value} is outside {range}")]
    InvalidInput {
        /// Which input.
        what: String,
        /// The value, printed.
        value: String,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// An operation that needs points was given none.
    #[error("{what} is empty")]
    Empty {
        /// Which input, e.g. `contact points`.
        what: &'static str,
    },
    /// The contact normal of eq. 3 is degenerate and no fallback direction
    /// was usable.
    #[error(
        "degenerate push normal: |p_hand - mean(p_contact)| = {length_m} m, \
         horizontal fraction {horizontal_fraction} (need >= {min_length_m} m and >= {min_horizontal_fraction})"
    )]
    DegenerateNormal {
        /// Length of `p_hand - mean(p_contact)`.
        length_m: f64,
        /// Horizontal component's share of that length.
        horizontal_fraction: f64,
        /// Configured minimum length.
        min_length_m: f64,
        /// Configured minimum horizontal fraction.
        min_horizontal_fraction: f64,
    },
    /// No contact voxel at or next to the given point, so there is no object
    /// to label there.
    #[error("no contact voxel at or next to ({x:.3}, {y:.3}, {z:.3}) m")]
    NoContactAt {
        /// x in metres.
        x: f64,
        /// y in metres.
        y: f64,
        /// z in metres.
        z: f64,
    },
    /// An object id that the map does not hold.
    #[error("no labelled object with id {id}")]
    UnknownObject {
        /// The id asked for.
        id: u32,
    },
    /// A planned path failed its own collision check. This is a planner bug
    /// or a region the hand cannot get around; the path is not returned.
    #[error("planned {what} collides with collision region {region} between waypoints {waypoint} and {next}")]
    PathCollides {
        /// Which path.
        what: &'static str,
        /// Index of the region hit.
        region: usize,
        /// Index of the first waypoint of the colliding segment.
        waypoint: usize,
        /// Index of the second waypoint.
        next: usize,
    },
    /// A path must cross a collision region that is too tall to pass over
    /// within `zigzag.max_lift_m`.
    #[error(
        "collision region {region} (top {top_m:.3} m) is too tall to pass over: the hand's \
         bottom would have to rise to {needed_m:.3} m, above zigzag.max_lift_m = {limit_m:.3} m \
         over the table at {table_m:.3} m"
    )]
    ObstacleTooTall {
        /// Index of the region.
        region: usize,
        /// The region's top, world z.
        top_m: f64,
        /// Height the hand's bottom would need, world z.
        needed_m: f64,
        /// The configured limit above the table.
        limit_m: f64,
        /// The table height, world z.
        table_m: f64,
    },
}
