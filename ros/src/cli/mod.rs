//! The `formation-drag` command line: argument parsing and report printing.
//! Each subcommand lives in a module of its own.
pub mod live;
pub mod optimize;
pub mod paper;
mod paper_flight_tests;
mod prose;
pub mod replay;
pub mod solve;
pub mod sweep;

use std::path::Path;

use crate::bag::BagError;
use crate::node::params::LoadError;
use formation_drag::SceneFile;
use formation_drag::scene::{Scene, SceneError};

/// A command-line failure, printed as one line naming the file.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A file cannot be read.
    #[error("cannot read `{path}`: {source}")]
    Read {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A file or directory cannot be written.
    #[error("cannot write `{path}`: {source}")]
    Write {
        /// The file or directory.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A scene does not parse or validate.
    #[error("`{path}`: {source}")]
    Scene {
        /// The scene file, or the name of a built-in scene.
        path: String,
        /// Why the scene is refused.
        source: SceneError,
    },
    /// A scene cannot be solved.
    #[error("`{path}`: {source}")]
    Solve {
        /// The scene file, or what was being solved (`paper`).
        path: String,
        /// The model's error.
        source: formation_drag::solve::SolveError,
    },
    /// The advice cannot be computed for a scene.
    #[error("`{path}`: {source}")]
    Advice {
        /// The scene file, or what was being advised (`paper (wakes)`).
        path: String,
        /// The advice's error.
        source: formation_drag::advice::AdviceError,
    },
    /// A sweep cannot be computed or drawn; the field says why.
    #[error("sweep: {0}")]
    Sweep(String),
    /// The node's parameters (files, `-p`) are refused.
    #[error(transparent)]
    Params(#[from] LoadError),
    /// A bag cannot be read or written.
    #[error(transparent)]
    Bag(#[from] BagError),
    /// A replay failed part-way: what was written is removed.
    #[error("{0}; no output bag was written")]
    Replay(BagError),
    /// The DDS stack refused (a node, a topic, the domain).
    #[error("ROS 2: {0}")]
    Ros(String),
    /// An argument out of its range, or a wait that timed out.
    #[error("{0}")]
    Usage(String),
    /// A report cannot be serialized as JSON.
    #[error("cannot write JSON: {0}")]
    Json(#[from] serde_json::Error),
}

/// The report of a subcommand: pretty JSON, or the human-readable table.
pub fn render<T: serde::Serialize>(value: &T, json: bool, table: fn(&T) -> String) -> Result<String, CliError> {
    Ok(if json {
        serde_json::to_string_pretty(value)? + "\n"
    } else {
        table(value)
    })
}

/// Creates `dir` and writes `bytes` to `dir/name`.
pub fn write_file(dir: &std::path::Path, name: &str, bytes: impl AsRef<[u8]>) -> Result<std::path::PathBuf, CliError> {
    let write = |path: &std::path::Path, source| CliError::Write {
        path: path.display().to_string(),
        source,
    };
    std::fs::create_dir_all(dir).map_err(|e| write(dir, e))?;
    let path = dir.join(name);
    std::fs::write(&path, bytes).map_err(|e| write(&path, e))?;
    Ok(path)
}

/// Reads and validates a scene file.
pub fn read_scene(path: &Path) -> Result<Scene, CliError> {
    read_scene_file(path).map(|f| f.scene)
}

/// Reads and validates a scene file with its `advice` section.
pub fn read_scene_file(path: &Path) -> Result<SceneFile, CliError> {
    let name = path.display().to_string();
    let text = crate::bounded::read_text(path).map_err(|source| CliError::Read {
        path: name.clone(),
        source,
    })?;
    SceneFile::from_yaml(&text).map_err(|source| CliError::Scene { path: name, source })
}
