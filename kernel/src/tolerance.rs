//! The one tolerance value passed to every operation (never literals scattered in code).

/// Modelling tolerances. Defaults: linear 1e-7 mm, angular 1e-12 rad.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tolerance {
    /// Distance below which two points are the same (mm).
    pub linear: f64,
    /// Angle below which two directions are the same (rad).
    pub angular: f64,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance {
            linear: 1e-7,
            angular: 1e-12,
        }
    }
}

impl Tolerance {
    /// Whether two points coincide within the linear tolerance.
    #[inline]
    pub fn same_point(&self, a: glam::DVec3, b: glam::DVec3) -> bool {
        a.distance_squared(b) <= self.linear * self.linear
    }
}
