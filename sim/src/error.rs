//! The simulator's error type.

use handsight_robot::RobotError;
use thiserror::Error;

/// What can go wrong building or running the simulated robot. Every variant
/// names the file and the field (and the line where one is known).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SimError {
    /// A file could not be read.
    #[error("{path}: cannot read: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// A file is not valid TOML or does not match the schema (the message
    /// carries the line and column from the parser).
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A value is outside its allowed range.
    #[error("{path}: {field} = {value}, allowed {range}")]
    Invalid {
        /// The file (or `<default>` for built-in values).
        path: String,
        /// The field, e.g. `hands.stiffness_n_per_m` or `object[2].position_m`.
        field: String,
        /// The value found.
        value: String,
        /// The allowed range.
        range: String,
    },
    /// A scene names an object or weight the catalogue does not have.
    #[error("{path}:{line}: {field}: unknown {what} `{name}` (known: {known})")]
    Unknown {
        /// The scene file.
        path: String,
        /// Line of the name in the file (1-based; 0 when not known).
        line: usize,
        /// Which entry, e.g. `object[1].name`.
        field: String,
        /// `object` or `weight`.
        what: &'static str,
        /// The name given.
        name: String,
        /// The names that exist.
        known: String,
    },
    /// Two placed objects overlap.
    #[error("{path}: {first} and {second} overlap")]
    Overlap {
        /// The scene file.
        path: String,
        /// The first entry, e.g. `object[0] (tomato_soup_can)`.
        first: String,
        /// The second entry.
        second: String,
    },
    /// A placement puts an object (partly) outside the workspace.
    #[error(
        "{path}: {field}: {name} reaches {extent_m:?} m, outside the workspace {workspace_m:?} m"
    )]
    OutsideWorkspace {
        /// The scene file.
        path: String,
        /// Which entry.
        field: String,
        /// The object.
        name: String,
        /// Its footprint `[x_min, x_max, y_min, y_max]`.
        extent_m: Box<[f64; 4]>,
        /// The workspace `[x_min, x_max, y_min, y_max]`.
        workspace_m: Box<[f64; 4]>,
    },
    /// A placement puts an object where a hand starts (its footprint
    /// overlaps a hand's at its start pose, `hands.start_positions_m`): the
    /// hand would start inside it and throw it.
    #[error(
        "{path}: {field}: {name} reaches {extent_m:?} m, into {what} {keep_m:?} m; objects must stand clear of where the hands start"
    )]
    InHandsWay {
        /// The scene file.
        path: String,
        /// Which entry.
        field: String,
        /// The object.
        name: String,
        /// Its footprint `[x_min, x_max, y_min, y_max]`.
        extent_m: Box<[f64; 4]>,
        /// What it reaches into, e.g. `the left hand's start
        /// (hands.start_positions_m[0])`.
        what: String,
        /// That footprint `[x_min, x_max, y_min, y_max]`.
        keep_m: Box<[f64; 4]>,
    },
    /// Scattering could not place all objects without overlap.
    #[error(
        "{path}: scatter could place only {placed} of {wanted} objects after {attempts} attempts"
    )]
    ScatterFailed {
        /// The scene file.
        path: String,
        /// How many were placed.
        placed: usize,
        /// How many were asked for.
        wanted: usize,
        /// How many attempts were made.
        attempts: usize,
    },
    /// An error at the robot boundary (bad command, bad step length).
    #[error(transparent)]
    Robot(#[from] RobotError),
}

impl SimError {
    pub(crate) fn invalid(
        path: &str,
        field: impl Into<String>,
        value: impl ToString,
        range: impl Into<String>,
    ) -> Self {
        SimError::Invalid {
            path: path.to_string(),
            field: field.into(),
            value: value.to_string(),
            range: range.into(),
        }
    }
}

/// 1-based line of byte `offset` in `text`.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())]
        .bytes()
        .filter(|b| *b == b'\n')
        .count()
        + 1
}
