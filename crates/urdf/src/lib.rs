//! Serial arms from URDF files, as [`mobman_dynamics::Arm`]s on the skid-steering platform.
//!
//! [`Chain`] reads a URDF robot (with `urdf-rs`) and extracts the serial chain from a base link
//! to a tip link ([`ChainSpec`]): its movable joints (revolute, continuous, prismatic) become the
//! arm's coordinates `q1..qn` in order; links fixed to the chain, and branches off it locked at
//! zero, ride on the chain link they hang from; base_link and whatever is fixed to it or above
//! it ride on the platform. Every rejected input (unexpanded xacro, a floating joint on the
//! chain, a mimic joint on it, a cycle, an unknown link) is an [`Error`] naming the file, the
//! element and what is allowed. The links' `<visual>` elements come along, placed on the
//! bodies they ride on ([`LinkVisual`]), for viewers; [`resolve_mesh`] finds a mesh's file.
//!
//! [`UrdfArm`] is the numeric model of a chain of `N` joints on the moving base, in the body
//! coordinates `(x, y, θ, q1..qN)` (`W = N + 3`): the mass matrix by composite rigid bodies, the
//! Christoffel-consistent Coriolis matrix (so `Ṁ − 2C` is skew-symmetric) by the body Coriolis
//! matrices of Echeandia & Wensing (2021), and gravity, in one pass without allocation.
//!
//! ```
//! use std::path::Path;
//! use mobman_dynamics::Arm;
//! use mobman_urdf::{Chain, ChainSpec, UrdfArm};
//! use nalgebra::SVector;
//! use rex_model::Heading;
//!
//! // A 2 kg point mass on a 0.5 m massless stick, turning about the platform's z axis.
//! let urdf = r#"<robot name="stick">
//!   <link name="base"/>
//!   <link name="stick"><inertial><origin xyz="0.5 0 0"/><mass value="2"/>
//!     <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
//!   <joint name="turn" type="continuous"><parent link="base"/><child link="stick"/>
//!     <axis xyz="0 0 1"/></joint>
//! </robot>"#;
//! let spec = ChainSpec { mount: [0.1, 0.0, 0.3], ..ChainSpec::default() };
//! let chain = Chain::parse(urdf, Path::new("stick.urdf"), &spec)?;
//! let arm = UrdfArm::<1, 4>::new(chain)?;
//! let (q, dq) = (SVector::<f64, 4>::zeros(), SVector::<f64, 4>::zeros());
//! let terms = arm.dynamics(9.81, Heading::new(0.0), &q, &dq);
//! assert!((terms.m[(0, 0)] - 2.0).abs() < 1e-15); // the whole mass moves with x
//! assert!((terms.m[(3, 3)] - 2.0 * 0.25).abs() < 1e-15); // m r² about the joint
//! // The mass sits 0.6 m ahead of the platform's centre: turning the platform moves it too.
//! assert!((terms.m[(2, 2)] - 2.0 * 0.36).abs() < 1e-15);
//! assert!((arm.tool_point(&SVector::zeros()) - nalgebra::Vector3::new(0.1, 0.0, 0.3)).norm() < 1e-15);
//! # Ok::<(), mobman_urdf::Error>(())
//! ```
#![deny(missing_docs)]

mod chain;
mod error;
mod model;
mod payload;
mod spatial;
mod tree;
mod visual;
mod xacro;

pub use chain::{Chain, ChainJoint, ChainSpec, JointKind, MAX_JOINTS, pose};
pub use error::Error;
pub use model::UrdfArm;
pub use payload::{LoadedFiveR, Payload, five_r_chain};
pub use spatial::Inertia;
pub use visual::{Geometry, LinkVisual, resolve_mesh};
