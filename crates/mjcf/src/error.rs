//! What keeps a scenario's robot out of MJCF.

use mobman_scenario::ScenarioError;

/// Why a scenario cannot be written as MJCF.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The scenario itself is invalid (its checks, as `mobman run` makes them); transparent, so
    /// that a chain of causes (anyhow's `{:#}`) does not say it twice.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A valid scenario that MuJoCo cannot represent.
    #[error(
        "{}`{key}` = {value} cannot be represented in MuJoCo: it must be {reason}",
        file_prefix(.file)
    )]
    NotRepresentable {
        /// The scenario file, if the scenario came from one.
        file: Option<std::path::PathBuf>,
        /// The scenario's dotted key.
        key: &'static str,
        /// Its value.
        value: String,
        /// What MuJoCo needs instead, and why.
        reason: String,
    },
    /// A name of the arm's URDF is one the exporter gives its own elements.
    #[error(
        "`arm.urdf`: {element} is named \"{name}\", a name the MJCF export gives the platform, a \
         wheel or the floor; rename it in the URDF"
    )]
    NameClash {
        /// The URDF element (`link "platform"`, say).
        element: String,
        /// The name.
        name: String,
    },
}

/// `in scenario file F: ` for a scenario that came from the file `F`.
fn file_prefix(file: &Option<std::path::PathBuf>) -> String {
    file.as_ref().map_or(String::new(), |file| {
        format!("in scenario file {}: ", file.display())
    })
}

impl Error {
    /// The same error naming the scenario file `path` (for a scenario error).
    pub fn in_file(self, path: &std::path::Path) -> Self {
        match self {
            Error::Scenario(e) => Error::Scenario(e.in_file(path)),
            Error::NotRepresentable {
                key, value, reason, ..
            } => Error::NotRepresentable {
                file: Some(path.to_path_buf()),
                key,
                value,
                reason,
            },
            other => other,
        }
    }
}
