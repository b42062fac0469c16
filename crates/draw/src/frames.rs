//! The samples a run draws: at most `[output] animation_frames` of them, evenly spread over the
//! run, for the animation and the plots, kept as the samples arrive (a long run's trajectory is
//! never held whole), with the corners of the desired path found on every sample.

use mobman_controllers::wrap_angle;
use mobman_sim::Columns;

/// The samples of a run as rows laid out as [`Columns`] says (those of `trajectory.csv`).
#[derive(Clone)]
pub struct Rows {
    columns: Columns,
    values: Vec<f64>,
}

impl Rows {
    /// No rows yet, room for `capacity` of them.
    pub fn new(columns: Columns, capacity: usize) -> Self {
        let values = Vec::with_capacity(columns.len() * capacity);
        Self { columns, values }
    }

    /// Appends a row, one value per column.
    pub fn push(&mut self, row: &[f64]) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.values.extend_from_slice(row);
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.values.len() / self.columns.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Where each signal sits in a row.
    pub fn columns(&self) -> &Columns {
        &self.columns
    }

    /// The rows, in order.
    pub fn iter(&self) -> impl Iterator<Item = &[f64]> {
        self.values.chunks_exact(self.columns.len())
    }

    /// The entry `k` of every row (`k` from [`Rows::columns`]).
    pub fn signal(&self, k: usize) -> Vec<f64> {
        self.iter().map(|row| row[k]).collect()
    }
}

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
    previous: Option<f64>,
    corners: Vec<f64>,
}

impl Thinning {
    /// Keeps at most `frames` (≥ 2) of the `total` samples expected, laid out as `columns`.
    pub fn new(columns: Columns, total: usize, frames: usize) -> Self {
        let frames = frames.max(2);
        Self {
            rows: Rows::new(columns, total.min(frames)),
            total,
            frames,
            seen: 0,
            next: 0,
            kept: 0,
            last: Vec::new(),
            previous: None,
            corners: Vec::new(),
        }
    }

    /// At most `frames` of the rows `rows` of a run that was to have `total` samples (more
    /// than `rows` if it ended early), the rest dropped.
    pub fn of(rows: &Rows, total: usize, frames: usize) -> Drawn {
        let mut thinning = Self::new(rows.columns().clone(), total, frames);
        for row in rows.iter() {
            thinning.push(row);
        }
        thinning.finish()
    }

    /// Takes the next sample into account.
    pub fn push(&mut self, row: &[f64]) {
        let (t, theta_d) = (row[self.rows.columns.t()], row[self.rows.columns.theta_d()]);
        if self
            .previous
            .is_some_and(|before| is_corner(before, theta_d))
        {
            self.corners.push(t);
        }
        self.previous = Some(theta_d);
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

    fn columns() -> Columns {
        Columns::new(1, &[])
    }

    /// `n` samples at t = 0, 1, …, with a quarter turn of the desired heading at sample 7.
    fn rows(n: usize) -> Rows {
        let c = columns();
        let mut rows = Rows::new(c.clone(), n);
        for i in 0..n {
            rows.push(&row(&c, i as f64, if i < 7 { 0.0 } else { 1.5 }));
        }
        rows
    }

    fn row(c: &Columns, t: f64, theta_d: f64) -> Vec<f64> {
        let mut row = vec![0.0; c.len()];
        row[c.t()] = t;
        row[c.theta_d()] = theta_d;
        row
    }

    #[test]
    fn a_short_run_is_kept_whole() {
        let drawn = Thinning::of(&rows(10), 10, 20);
        assert_eq!(drawn.rows.len(), 10);
        assert_eq!(drawn.rows.signal(0), rows(10).signal(0));
        assert_eq!(drawn.corners, [7.0]);
    }

    #[test]
    fn a_long_run_keeps_evenly_spread_frames_and_every_corner() {
        let drawn = Thinning::of(&rows(1001), 1001, 11);
        let t = drawn.rows.signal(0);
        assert_eq!(t, (0..=10).map(|k| 100.0 * k as f64).collect::<Vec<_>>());
        // The corner lies between two kept frames; it is found on every sample.
        assert_eq!(drawn.corners, [7.0]);
    }

    #[test]
    fn a_run_that_ends_early_keeps_its_last_sample() {
        let mut thinning = Thinning::new(columns(), 1001, 11);
        for i in 0..=250 {
            thinning.push(&row(&columns(), i as f64, 0.0));
        }
        let t = thinning.finish().rows.signal(0);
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
