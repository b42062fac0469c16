//! The desired motions of `[trajectory]` and `[arm_trajectory]`, built and checked; a table's
//! file is read here (docs/cli.md, Scenario files).

use mobman_controllers as ctl;

use crate::build::{keyed, per_joint};
use crate::check::check;
use crate::error::Number;
use crate::table::{self, Samples};
use crate::{ArmTrajectory, Error, Scenario, Trajectory};

/// The most corners a square may turn in a run, as many as the samples of a run may be.
const MAX_CORNERS: f64 = 1e7;

/// The desired platform motion of `[trajectory]`.
pub(crate) fn platform(s: &Scenario) -> Result<Box<dyn ctl::PlatformTrajectory>, Error> {
    Ok(match &s.trajectory {
        Trajectory::Circle { radius, rate } => {
            Box::new(ctl::Circle::new(*radius, *rate).map_err(keyed("trajectory"))?)
        }
        Trajectory::Square { side, speed } => {
            let square = ctl::Square::new(*side, *speed).map_err(keyed("trajectory"))?;
            // Every corner of the run is listed (a discontinuity of the desired motion): a
            // side driven in no time (1e-300 m at 1e300 m/s) would list them without end.
            if s.duration / (side / speed) > MAX_CORNERS {
                return Err(Error::invalid(
                    "trajectory.speed",
                    Number(*speed),
                    "at most 1e7 × `trajectory.side` / `duration` (1e7 corners of the square)",
                ));
            }
            Box::new(square)
        }
        Trajectory::Line { speed } => {
            Box::new(ctl::Line::new(*speed).map_err(keyed("trajectory"))?)
        }
        Trajectory::Waypoints {
            points,
            speed,
            start_at_rest,
            end_at_rest,
            acceleration,
        } => {
            // Far beyond any floor, the spline through the points overflows (1e300 m did).
            for (i, point) in points.iter().enumerate() {
                for (j, &v) in point.iter().enumerate() {
                    let allowed = "a number of magnitude at most 1e6 (m)";
                    check(
                        &format!("trajectory.points.{i}.{j}"),
                        v,
                        v.abs() <= 1e6,
                        allowed,
                    )?;
                }
            }
            let path = ctl::SplinePath::waypoints(
                points,
                *speed,
                *start_at_rest,
                *end_at_rest,
                *acceleration,
            )
            .map_err(|e| waypoints_error(e, *speed))?;
            let (_, end) = path.span();
            if end < s.duration {
                let message = format!(
                    "the path through the points ends at t = {} s at this speed, before the \
                     duration {} s: end at rest (true), or lower the speed or add points",
                    Number(end),
                    Number(s.duration)
                );
                let value = Some("false".into());
                return Err(Error::schema("trajectory.end_at_rest", value, message));
            }
            Box::new(path)
        }
        Trajectory::Table { file } => {
            let header = |theta: bool| {
                let mut names = vec!["t", "x", "y"];
                names.extend(theta.then_some("theta"));
                names.into_iter().map(String::from).collect::<Vec<_>>()
            };
            let samples = table::read("trajectory.file", file, &[header(false), header(true)])?;
            let c = &samples.columns;
            let theta = c.get(2).map(Vec::as_slice);
            let path = ctl::SplinePath::table(&samples.times, &c[0], &c[1], theta)
                .map_err(|e| samples.error(e))?;
            samples.covers(path.span(), s.duration)?;
            Box::new(path)
        }
    })
}

/// An error of the path through `trajectory.points`, keyed where it is.
fn waypoints_error(e: ctl::Error, speed: f64) -> Error {
    match e {
        ctl::Error::NotFiniteSample { index, column } => Error::invalid(
            format!("trajectory.points.{index}.{column}"),
            "(not finite)",
            "a finite number",
        ),
        ctl::Error::RepeatedPoint { index } => {
            Error::schema(format!("trajectory.points.{index}"), None, e.to_string())
        }
        ctl::Error::TooShort { .. } => Error::schema(
            "trajectory.speed",
            Some(Number(speed).to_string()),
            e.to_string(),
        ),
        ctl::Error::TooFewSamples { got, needed } => Error::schema(
            "trajectory.points",
            None,
            format!("{got} points: at least {needed} are needed (a quintic spline through them)"),
        ),
        ctl::Error::InvalidParameter { .. } => keyed("trajectory")(e),
        other => Error::schema("trajectory.points", None, other.to_string()),
    }
}

/// The desired joint motion of `[arm_trajectory]` for an arm of `N` joints.
pub(crate) fn joints<const N: usize>(
    s: &Scenario,
) -> Result<Box<dyn ctl::JointTrajectory<N>>, Error> {
    match &s.arm_trajectory {
        ArmTrajectory::Sine {
            offset,
            amplitude,
            frequency,
        } => Ok(Box::new(ctl::SineArm::<N> {
            offset: per_joint::<N>("arm_trajectory.offset", offset.as_deref())?,
            amplitude: per_joint::<N>("arm_trajectory.amplitude", amplitude.as_deref())?,
            frequency: per_joint::<N>("arm_trajectory.frequency", frequency.as_deref())?,
        })),
        ArmTrajectory::Table { file } => {
            let mut header = vec!["t".to_string()];
            header.extend((1..=N).map(|i| format!("q{i}")));
            let samples: Samples = table::read("arm_trajectory.file", file, &[header])?;
            let arm = ctl::TableArm::<N>::new(&samples.times, &samples.columns)
                .map_err(|e| samples.error(e))?;
            samples.covers(arm.span(), s.duration)?;
            Ok(Box::new(arm))
        }
    }
}
