//! The times at which a run evaluates its loop: the output's samples and the metrics' grid.

/// The period of the grid on which a run's metrics are taken when its output is coarser \[s\]
/// (the default `output.sample_period`).
pub const METRICS_PERIOD: f64 = 0.01;

/// `k · period` from 0 up to `duration` (see [`decimal_multiples`]), and `duration` last, also
/// where the period does not divide it.
pub(crate) fn grid(duration: f64, period: f64) -> Vec<f64> {
    let n = (duration / period * (1.0 + 1e-12)).floor() as usize;
    let at = decimal_multiples(period);
    let mut times: Vec<f64> = (0..=n).map(at).collect();
    match times.last_mut() {
        Some(last) if n > 0 && (duration - *last).abs() <= 1e-12 * duration => {
            *last = duration;
        }
        _ => times.push(duration),
    }
    times
}

/// `k ↦ k · period`, as the double nearest the decimal `k · period` has at the period's
/// precision (the decimals of its shortest representation): with the period `P / 10^d` for
/// integers `P`, `d`, the integer `k P` divided by `10^d` is correctly rounded while both are
/// exact doubles. Otherwise (a period such as 1/3, or `k P` beyond 2^53) the product itself.
fn decimal_multiples(period: f64) -> impl Fn(usize) -> f64 {
    const EXACT: f64 = 9_007_199_254_740_992.0; // 2^53
    // Shortest representation, as `<digits>[.<digits>]e<exponent>`.
    let text = format!("{period:e}");
    let (mantissa, exponent) = text.split_once('e').expect("`{:e}` writes an exponent");
    let exponent: i32 = exponent.parse().expect("an integer exponent");
    let fraction = mantissa.split_once('.').map_or(0, |(_, f)| f.len());
    let decimals = (i32::try_from(fraction).unwrap_or(i32::MAX) - exponent).max(0);
    // 10^d is exact up to 10^22.
    let scale: f64 = format!("1e{decimals}").parse().unwrap_or(f64::INFINITY);
    let units = (period * scale).round();
    let exact = decimals <= 22 && units < EXACT;
    move |k| {
        let k_units = k as f64 * units;
        if exact && k_units < EXACT {
            k_units / scale
        } else {
            k as f64 * period
        }
    }
}

/// What a time of [`Points`] is for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Use {
    /// A sample of the output.
    pub sample: bool,
    /// A time of the metrics' grid.
    pub metric: bool,
}

/// The sample times and the metric times, merged in time order; a time on both comes once.
pub(crate) struct Points {
    samples: Vec<f64>,
    /// `None`: the metrics are taken at the samples.
    metrics: Option<Vec<f64>>,
    next: [usize; 2],
}

impl Points {
    /// The times `samples` and `metrics`, each sorted; `metrics` equal to `samples` is kept once.
    pub fn new(samples: Vec<f64>, metrics: Vec<f64>) -> Self {
        let metrics = (metrics != samples).then_some(metrics);
        Self {
            samples,
            metrics,
            next: [0, 0],
        }
    }

    /// The next time, if `until` holds for it, and what it is for; it is then passed.
    pub fn next_if(&mut self, until: impl Fn(f64) -> bool) -> Option<(f64, Use)> {
        let sample = self.samples.get(self.next[0]).copied();
        let Some(metrics) = &self.metrics else {
            let t = sample.filter(|&t| until(t))?;
            self.next[0] += 1;
            let both = Use {
                sample: true,
                metric: true,
            };
            return Some((t, both));
        };
        let metric = metrics.get(self.next[1]).copied();
        let t = match (sample, metric) {
            (Some(s), Some(m)) => s.min(m),
            (Some(t), None) | (None, Some(t)) => t,
            (None, None) => return None,
        };
        if !until(t) {
            return None;
        }
        let used = Use {
            sample: sample == Some(t),
            metric: metric == Some(t),
        };
        self.next[0] += usize::from(used.sample);
        self.next[1] += usize::from(used.metric);
        Some((t, used))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_merge_the_two_grids_and_take_a_shared_time_once() {
        let mut points = Points::new(grid(1.0, 0.5), grid(1.0, 0.25));
        let mut seen = Vec::new();
        while let Some(p) = points.next_if(|t| t <= 0.75) {
            seen.push(p);
        }
        let (m, both) = (
            Use {
                sample: false,
                metric: true,
            },
            Use {
                sample: true,
                metric: true,
            },
        );
        assert_eq!(seen, [(0.0, both), (0.25, m), (0.5, both), (0.75, m)]);
        assert_eq!(points.next_if(|_| true), Some((1.0, both)));
        assert_eq!(points.next_if(|_| true), None);
        let mut coarse = Points::new(grid(0.7, 0.5), grid(0.7, 0.25));
        let times: Vec<_> = std::iter::from_fn(|| coarse.next_if(|_| true)).collect();
        assert_eq!(times[2], (0.5, both));
        assert_eq!(times.last(), Some(&(0.7, both)));
    }

    #[test]
    fn one_grid_serves_both_when_they_are_equal() {
        let mut points = Points::new(grid(0.02, 0.01), grid(0.02, 0.01));
        let all: Vec<_> = std::iter::from_fn(|| points.next_if(|_| true)).collect();
        assert_eq!(all.len(), 3);
        assert!(all.iter().all(|(_, u)| u.sample && u.metric));
    }
}
