//! Errors of reading a URDF file into an arm.

use std::fmt;
use std::path::PathBuf;

/// What can go wrong between a URDF file and an arm. Every variant names the file (or
/// `(text)` for a string), the element, and what is allowed.
#[derive(Debug)]
#[non_exhaustive]
pub enum Error {
    /// The file could not be read.
    Read {
        /// The file.
        file: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The text is not a URDF robot (not XML, no `<robot>` root, a missing attribute, a number
    /// that does not parse).
    NotUrdf {
        /// The file.
        file: PathBuf,
        /// What is wrong, from the parser or from our checks.
        message: String,
    },
    /// The document uses xacro: it must be expanded into a URDF first.
    Xacro {
        /// The file.
        file: PathBuf,
        /// The 1-based line of the first use.
        line: usize,
        /// What was found there, e.g. `element <xacro:include>`.
        found: String,
    },
    /// An element of the robot is not allowed here.
    Invalid {
        /// The file.
        file: PathBuf,
        /// The element, e.g. `joint "elbow"` or `link "tool0"`.
        element: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// The chain has a number of movable joints this build cannot take.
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

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Read { file, source } => {
                write!(f, "cannot read URDF file {}: {source}", file.display())
            }
            Error::NotUrdf { file, message } => write!(
                f,
                "in URDF file {}: not a URDF robot: {message} (a URDF file has one <robot> element of <link> and <joint> elements; expand xacro files first)",
                file.display()
            ),
            Error::Xacro { file, line, found } => write!(
                f,
                "in URDF file {}: line {line}: unexpanded xacro: {found}; expand xacro files first (`xacro arm.urdf.xacro > arm.urdf`)",
                file.display()
            ),
            Error::Invalid {
                file,
                element,
                message,
            } => write!(f, "in URDF file {}: {element}: {message}", file.display()),
            Error::JointCount {
                file,
                chain,
                found,
                allowed,
            } => write!(
                f,
                "in URDF file {}: the chain {chain} has {found} movable joints; allowed: {allowed}",
                file.display()
            ),
        }
    }
}

impl std::error::Error for Error {
    // No `source`: the message of `Read` already ends with the read error's, and a chain
    // printer (anyhow's `{:#}`) would say it twice.
}
