//! The samples a run draws: at most `[output] animation_frames` of them, evenly spread over the
//! run, for the animation and the plots, kept as the samples arrive (a long run's trajectory is
//! never held whole), with the corners of the desired path found on every sample.

use mobman_controllers::wrap_angle;

use crate::figures::Rows;

/// The index of frame `k` of `frames` spread evenly over `n` samples, the first and the last
/// included (`n ≥ frames ≥ 2`).
pub(crate) fn spread(k: usize, n: usize, frames: usize) -> usize {
    k * (n - 1) / (frames - 1)
}

/// Whether the desired heading jumps from `before` to `after` between two consecutive samples
/// (a corner of the square): a smooth path turns far less than 0.2 rad between two samples.
pub(crate) fn is_corner(before: f64, after: f64) -> bool {
    wrap_angle(after - before).abs() > 0.2
}

/// What is drawn of a run: the kept samples and the times of the corners of its desired path.
pub struct Drawn {
    /// At most the frame count of samples, the first and the last included.
    pub rows: Rows,
    /// The times at which the desired heading jumps, found on every sample.
    pub corners: Vec<f64>,
}

/// The samples of a run being kept as they arrive.
pub struct Thinning {
    rows: Rows,
    /// The number of samples expected.
    total: usize,
    frames: usize,
    /// Samples seen.
    seen: usize,
    /// The index of the next sample to keep.
    next: usize,
    /// Frames kept.
    kept: usize,
    /// The last sample seen if it was not kept (a run that ends before its last frame).
    last: Vec<f64>,
    /// Columns of the time and of the desired heading.
    t: Option<usize>,
    theta_d: Option<usize>,
    previous: Option<f64>,
    corners: Vec<f64>,
}

impl Thinning {
    /// Keeps at most `frames` (≥ 2) of the `total` samples expected, of the columns `columns`.
    pub fn new(columns: Vec<String>, total: usize, frames: usize) -> Self {
        let frames = frames.max(2);
        let position = |name: &str| columns.iter().position(|c| c == name);
        let (t, theta_d) = (position("t"), position("theta_d"));
        Self {
            rows: Rows::new(columns, total.min(frames)),
            total,
            frames,
            seen: 0,
            next: 0,
            kept: 0,
            last: Vec::new(),
            t,
            theta_d,
            previous: None,
            corners: Vec::new(),
        }
    }

    /// At most `frames` of the rows `rows`, the rest dropped.
    pub fn of(rows: &Rows, frames: usize) -> Drawn {
        let mut thinning = Self::new(rows.columns().to_vec(), rows.len(), frames);
        for row in rows.iter() {
            thinning.push(row);
        }
        thinning.finish()
    }

    /// Takes the next sample into account.
    pub fn push(&mut self, row: &[f64]) {
        if let (Some(t), Some(theta_d)) = (self.t, self.theta_d) {
            if self
                .previous
                .is_some_and(|before| is_corner(before, row[theta_d]))
            {
                self.corners.push(row[t]);
            }
            self.previous = Some(row[theta_d]);
        }
        if self.seen == self.next {
            self.rows.push(row);
            self.kept += 1;
            self.next = if self.total > self.frames {
                spread(self.kept, self.total, self.frames)
            } else {
                self.seen + 1
            };
            self.last.clear();
        } else {
            self.last.clear();
            self.last.extend_from_slice(row);
        }
        self.seen += 1;
    }

    /// The samples kept, and the last one seen if it was not.
    pub fn finish(mut self) -> Drawn {
        if !self.last.is_empty() {
            self.rows.push(&self.last);
        }
        Drawn {
            rows: self.rows,
            corners: self.corners,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(n: usize) -> Rows {
        let mut rows = Rows::new(vec!["t".into(), "theta_d".into()], n);
        for i in 0..n {
            // A quarter turn at sample 7.
            rows.push(&[i as f64, if i < 7 { 0.0 } else { 1.5 }]);
        }
        rows
    }

    #[test]
    fn a_short_run_is_kept_whole() {
        let drawn = Thinning::of(&rows(10), 20);
        assert_eq!(drawn.rows.len(), 10);
        assert_eq!(drawn.rows.signal("t"), rows(10).signal("t"));
        assert_eq!(drawn.corners, [7.0]);
    }

    #[test]
    fn a_long_run_keeps_evenly_spread_frames_and_every_corner() {
        let drawn = Thinning::of(&rows(1001), 11);
        let t = drawn.rows.signal("t");
        assert_eq!(t, (0..=10).map(|k| 100.0 * k as f64).collect::<Vec<_>>());
        // The corner lies between two kept frames; it is found on every sample.
        assert_eq!(drawn.corners, [7.0]);
    }

    #[test]
    fn a_run_that_ends_early_keeps_its_last_sample() {
        let mut thinning = Thinning::new(vec!["t".into()], 1001, 11);
        for i in 0..=250 {
            thinning.push(&[i as f64]);
        }
        let t = thinning.finish().rows.signal("t");
        assert_eq!(t, [0.0, 100.0, 200.0, 250.0]);
    }

    #[test]
    fn frames_are_spread_from_the_first_to_the_last_sample() {
        assert_eq!(spread(0, 6001, 48), 0);
        assert_eq!(spread(47, 6001, 48), 6000);
        // No overflow for the longest runs: 1e7 samples, 100,000 frames.
        assert_eq!(spread(99_999, 10_000_001, 100_000), 10_000_000);
    }
}
