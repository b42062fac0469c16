//! The platform's heading with its sine and cosine, computed once and handed on.

/// A heading θ with `sin θ` and `cos θ`. The platform, the arm and the terrain all need the
/// trigonometry of the same θ at every evaluation; one value carries it so it is computed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heading {
    /// θ \[rad\], not wrapped.
    pub theta: f64,
    /// `sin θ`.
    pub sin: f64,
    /// `cos θ`.
    pub cos: f64,
}

impl Heading {
    /// The heading θ with its trigonometry.
    pub fn new(theta: f64) -> Self {
        let (sin, cos) = theta.sin_cos();
        Self { theta, sin, cos }
    }
}
