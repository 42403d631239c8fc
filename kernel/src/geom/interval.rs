//! Closed parameter intervals.

/// A closed interval `[lo, hi]`; either end may be infinite for unbounded domains.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    pub const INFINITE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    pub const fn new(lo: f64, hi: f64) -> Interval {
        Interval { lo, hi }
    }
    pub fn len(&self) -> f64 {
        self.hi - self.lo
    }
    pub fn is_empty(&self) -> bool {
        !(self.hi >= self.lo)
    }
    pub fn mid(&self) -> f64 {
        0.5 * (self.lo + self.hi)
    }
    pub fn contains(&self, t: f64) -> bool {
        t >= self.lo && t <= self.hi
    }
    pub fn clamp(&self, t: f64) -> f64 {
        t.max(self.lo).min(self.hi)
    }
    pub fn is_finite(&self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }
    /// The parameter at fraction `s` in `[0, 1]`.
    pub fn lerp(&self, s: f64) -> f64 {
        self.lo + (self.hi - self.lo) * s
    }
}
