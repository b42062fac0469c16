//! `[arm]`: the paper's 5R or an arm from a URDF file, with the keys of each kind (docs/cli.md,
//! Scenario files).

use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize};

use crate::sections::exact;

/// `[arm]`: the 5R arm (the keys of [`arm5r_model::ArmParams`]; arrays of exactly these lengths),
/// or with `urdf` a serial chain from a URDF file (docs/model.md, Arms from URDF); the 5R's
/// `link_lengths`, `link_masses`, `gripper_box` are then an error, and `base_link`, `tip_link`,
/// `mount_rpy` are without it.
#[derive(Clone, Debug, PartialEq)]
pub struct Arm {
    /// Position of joint 1 (5R) or of base_link's origin (URDF) in the platform frame \[m\].
    pub mount: [f64; 3],
    /// Lengths of links 1-4 \[m\] (5R).
    pub link_lengths: [f64; 4],
    /// Masses of links 1-4 \[kg\] (5R).
    pub link_masses: [f64; 4],
    /// Sides of the gripper box \[m\] (5R).
    pub gripper_box: [f64; 3],
    /// The URDF file; relative paths are relative to the scenario file ([`crate::Scenario::load`]
    /// makes them absolute) or, for text without a file, to the working directory.
    pub urdf: Option<String>,
    /// The chain's first link (URDF); default the root link.
    pub base_link: Option<String>,
    /// The chain's last link (URDF); required when the tree has several leaves.
    pub tip_link: Option<String>,
    /// base_link's orientation in the platform frame, URDF roll-pitch-yaw \[rad\] (URDF).
    pub mount_rpy: [f64; 3],
    /// Folders holding ROS packages, where the URDF's `package://NAME/...` meshes are looked
    /// for (as `FOLDER/NAME/...`), before those of `ROS_PACKAGE_PATH` (URDF; for drawing
    /// only). Relative paths are relative to the scenario file, like `urdf`.
    pub package_dirs: Vec<String>,
    /// A point mass at the tip (either kind of arm); `None`: not written.
    pub payload: Option<Payload>,
}

/// `[arm] payload = { mass, com }`: a point mass fixed in the tip link's frame, whose origin is
/// the tool point (docs/model.md, Payloads).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Payload {
    /// Its mass \[kg\], ≥ 0 (0 is no payload).
    pub mass: f64,
    /// Its position in the tip link's frame \[m\]; default the tool point.
    #[serde(default, deserialize_with = "exact")]
    pub com: [f64; 3],
}

impl Default for Arm {
    fn default() -> Self {
        let p = arm5r_model::ArmParams::default();
        Self {
            mount: p.mount,
            link_lengths: p.link_lengths,
            link_masses: p.link_masses,
            gripper_box: p.gripper_box,
            urdf: None,
            base_link: None,
            tip_link: None,
            mount_rpy: [0.0; 3],
            package_dirs: Vec::new(),
            payload: None,
        }
    }
}

/// `[arm]` as written: every key optional, so that the keys of the other kind of arm are seen.
#[derive(Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct ArmKeys {
    #[serde(default, deserialize_with = "some_exact")]
    #[serde(skip_serializing_if = "Option::is_none")]
    mount: Option<[f64; 3]>,
    #[serde(default, deserialize_with = "some_exact")]
    #[serde(skip_serializing_if = "Option::is_none")]
    link_lengths: Option<[f64; 4]>,
    #[serde(default, deserialize_with = "some_exact")]
    #[serde(skip_serializing_if = "Option::is_none")]
    link_masses: Option<[f64; 4]>,
    #[serde(default, deserialize_with = "some_exact")]
    #[serde(skip_serializing_if = "Option::is_none")]
    gripper_box: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    urdf: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    base_link: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    tip_link: Option<String>,
    #[serde(default, deserialize_with = "some_exact")]
    #[serde(skip_serializing_if = "Option::is_none")]
    mount_rpy: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    package_dirs: Option<Vec<String>>,
    payload: Option<Payload>,
}

impl Serialize for Arm {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        // Only the keys of this kind of arm, so that the text reads back.
        let keys = if self.urdf.is_some() {
            ArmKeys {
                mount: Some(self.mount),
                urdf: self.urdf.clone(),
                base_link: self.base_link.clone(),
                tip_link: self.tip_link.clone(),
                mount_rpy: Some(self.mount_rpy),
                // Not written when empty: a scenario without the key writes what it did before.
                package_dirs: (!self.package_dirs.is_empty()).then(|| self.package_dirs.clone()),
                payload: self.payload,
                ..ArmKeys::default()
            }
        } else {
            ArmKeys {
                mount: Some(self.mount),
                link_lengths: Some(self.link_lengths),
                link_masses: Some(self.link_masses),
                gripper_box: Some(self.gripper_box),
                payload: self.payload,
                ..ArmKeys::default()
            }
        };
        keys.serialize(s)
    }
}

impl<'de> Deserialize<'de> for Arm {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let k = ArmKeys::deserialize(d)?;
        let d = Arm::default();
        let given = |name: &'static str, present: bool| present.then_some(name);
        if k.urdf.is_some() {
            let five_r = [
                given("link_lengths", k.link_lengths.is_some()),
                given("link_masses", k.link_masses.is_some()),
                given("gripper_box", k.gripper_box.is_some()),
            ];
            if let Some(key) = five_r.into_iter().flatten().next() {
                return Err(D::Error::custom(format!(
                    "`{key}` is a key of the 5R arm and not allowed with `urdf`; with `urdf` the keys are `urdf`, `base_link`, `tip_link`, `mount`, `mount_rpy`, `package_dirs`, `payload`"
                )));
            }
        } else {
            let chain = [
                given("base_link", k.base_link.is_some()),
                given("tip_link", k.tip_link.is_some()),
                given("mount_rpy", k.mount_rpy.is_some()),
                given("package_dirs", k.package_dirs.is_some()),
            ];
            if let Some(key) = chain.into_iter().flatten().next() {
                return Err(D::Error::custom(format!(
                    "`{key}` is a key of an arm from a URDF file and needs `urdf`; the 5R's keys are `mount`, `link_lengths`, `link_masses`, `gripper_box`, `payload`"
                )));
            }
        }
        Ok(Arm {
            mount: k.mount.unwrap_or(d.mount),
            link_lengths: k.link_lengths.unwrap_or(d.link_lengths),
            link_masses: k.link_masses.unwrap_or(d.link_masses),
            gripper_box: k.gripper_box.unwrap_or(d.gripper_box),
            urdf: k.urdf,
            base_link: k.base_link,
            tip_link: k.tip_link,
            mount_rpy: k.mount_rpy.unwrap_or(d.mount_rpy),
            package_dirs: k.package_dirs.unwrap_or_default(),
            payload: k.payload,
        })
    }
}

fn some_exact<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<[f64; N]>, D::Error> {
    exact(d).map(Some)
}
