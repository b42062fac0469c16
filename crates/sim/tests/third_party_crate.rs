//! `examples/toy-arm` is a third party's crate outside mobman's workspace (its own workspace
//! table and lockfile): a planar 2R arm and a controller with a two-entry state, written against
//! the public traits of rex-model, mobman-dynamics, mobman-controllers and mobman-sim. Its own
//! tests run the closed loop. This test builds it the way its author would, with its own
//! `cargo test`, so a change to a public API that breaks a user's crate fails here.

use std::path::Path;
use std::process::Command;

#[test]
fn the_toy_arm_crate_outside_the_workspace_builds_and_passes_its_tests() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let manifest = root.join("examples/toy-arm/Cargo.toml");
    // Its own target directory: this test's cargo holds the workspace's target lock while the
    // tests run, and the crate's artifacts (another lockfile, other features) must not mix with
    // the workspace's.
    let target = root.join("target/toy-arm");
    let output = Command::new(env!("CARGO"))
        .args(["test", "--locked", "--manifest-path"])
        .arg(&manifest)
        .env("CARGO_TARGET_DIR", &target)
        // A user's crate should build without a warning against the public API (missing docs,
        // deprecated items): warnings are errors here.
        .env("RUSTFLAGS", "-D warnings")
        .env("RUSTDOCFLAGS", "-D warnings")
        .output()
        .expect("cargo runs");
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        output.status.success(),
        "cargo test of {} failed:\n{stdout}\n{stderr}",
        manifest.display()
    );
    // The crate's closed-loop and arm tests ran (not an empty crate that passes trivially).
    for name in [
        "the_platform_and_the_joints_track_and_the_cost_is_the_integral_of_the_error",
        "m_dot_minus_2c_is_skew_symmetric",
    ] {
        assert!(
            stdout.contains(&format!("test {name} ... ok")),
            "{name} did not run:\n{stdout}"
        );
    }
}
