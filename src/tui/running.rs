//! Running statistics the workbench keeps while a study goes on: mean and std of each shown
//! quantity (Welford 1962), pointwise mean and std of each waveform, and the sample rate.

use std::collections::VecDeque;
use std::time::{Duration, Instant};

/// Running mean and variance (Welford), unweighted over the samples so far.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Running {
    pub n: usize,
    pub mean: f64,
    m2: f64,
}

impl Running {
    pub fn push(&mut self, x: f64) {
        if !x.is_finite() {
            return;
        }
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
    }

    /// Sample standard deviation (0 below two samples).
    pub fn std(&self) -> f64 {
        if self.n < 2 {
            0.0
        } else {
            (self.m2 / (self.n - 1) as f64).sqrt()
        }
    }
}

/// Pointwise running mean and std of one waveform.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunningWave {
    pub points: Vec<Running>,
}

impl RunningWave {
    pub(super) fn push(&mut self, w: &[f64]) {
        if self.points.is_empty() {
            self.points = vec![Running::default(); w.len()];
        }
        if self.points.len() != w.len() {
            return;
        }
        for (r, x) in self.points.iter_mut().zip(w) {
            r.push(*x);
        }
    }

    pub fn mean(&self) -> Vec<f64> {
        self.points.iter().map(|r| r.mean).collect()
    }

    pub fn std(&self) -> Vec<f64> {
        self.points.iter().map(Running::std).collect()
    }

    pub fn n(&self) -> usize {
        self.points.first().map_or(0, |r| r.n)
    }
}

/// Samples per second over a sliding window of ticks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RateMeter {
    window: VecDeque<(Instant, usize)>,
}

impl RateMeter {
    const SPAN: Duration = Duration::from_secs(10);

    pub(super) fn tick(&mut self, now: Instant, done: usize) {
        self.window.push_back((now, done));
        while let Some(&(t, _)) = self.window.front() {
            if now.duration_since(t) > Self::SPAN && self.window.len() > 2 {
                self.window.pop_front();
            } else {
                break;
            }
        }
    }

    pub(super) fn reset(&mut self) {
        self.window.clear();
    }

    /// Samples per second, once the window spans some time.
    pub fn rate(&self) -> Option<f64> {
        let (t0, n0) = *self.window.front()?;
        let (t1, n1) = *self.window.back()?;
        let dt = t1.duration_since(t0).as_secs_f64();
        (dt >= 0.5).then(|| n1.saturating_sub(n0) as f64 / dt)
    }
}
