//! Errors of reading a URDF file into an arm.

use std::path::PathBuf;

/// What can go wrong between a URDF file and an arm. Every variant names the file (or
/// `(text)` for a string), the element, and what is allowed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The file could not be read.
    #[error("cannot read URDF file {}: {io}", .file.display())]
    Read {
        /// The file.
        file: PathBuf,
        /// The operating system's reason, in the message (not a `source`: a chain printer,
        /// anyhow's `{:#}`, would say it twice).
        io: std::io::Error,
    },
    /// The text is not a URDF robot (not XML, no `<robot>` root, a missing attribute, a number
    /// that does not parse).
    #[error(
        "in URDF file {}: not a URDF robot: {message} (a URDF file has one <robot> element of \
         <link> and <joint> elements; expand xacro files first)",
        .file.display()
    )]
    NotUrdf {
        /// The file.
        file: PathBuf,
        /// What is wrong, from the parser or from our checks.
        message: String,
    },
    /// The document uses xacro: it must be expanded into a URDF first.
    #[error(
        "in URDF file {}: line {line}: unexpanded xacro: {found}; expand xacro files first \
         (`xacro arm.urdf.xacro > arm.urdf`)",
        .file.display()
    )]
    Xacro {
        /// The file.
        file: PathBuf,
        /// The 1-based line of the first use.
        line: usize,
        /// What was found there, e.g. `element <xacro:include>`.
        found: String,
    },
    /// An element of the robot is not allowed here.
    #[error("in URDF file {}: {element}: {message}", .file.display())]
    Invalid {
        /// The file.
        file: PathBuf,
        /// The element, e.g. `joint "elbow"` or `link "tool0"`.
        element: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// The chain has a number of movable joints this build cannot take.
    #[error(
        "in URDF file {}: the chain {chain} has {found} movable joints; allowed: {allowed}",
        .file.display()
    )]
    JointCount {
        /// The file.
        file: PathBuf,
        /// The chain, `base → tip`.
        chain: String,
        /// Movable joints found on it.
        found: usize,
        /// What is allowed (`1 to 7`, or the size a caller asked for).
        allowed: String,
    },
}

impl Error {
    pub(crate) fn invalid(file: &std::path::Path, element: String, message: String) -> Self {
        Error::Invalid {
            file: file.to_path_buf(),
            element,
            message,
        }
    }
}
