//! Vector types (glam, f64) and small helpers shared by geometry and operations.

pub use glam::{DAffine3, DMat3, DQuat, DVec2, DVec3};

/// A right-handed orthonormal frame: `origin` and axes `x`, `y`, `z = x × y`.
///
/// Analytic curves and surfaces are placed by a frame, exactly as STEP's `AXIS2_PLACEMENT_3D`
/// places them, so exporters can write them without conversion.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Frame {
    pub origin: DVec3,
    pub x: DVec3,
    pub y: DVec3,
    pub z: DVec3,
}

impl Frame {
    /// The world frame.
    pub const WORLD: Frame = Frame {
        origin: DVec3::ZERO,
        x: DVec3::X,
        y: DVec3::Y,
        z: DVec3::Z,
    };

    /// A frame from an origin, a normal (`z`) and a reference direction (projected to be
    /// perpendicular to `z` to give `x`). Returns `None` when either is degenerate or they are
    /// parallel.
    pub fn from_z_x(origin: DVec3, z: DVec3, x_ref: DVec3) -> Option<Frame> {
        let z = z.try_normalize()?;
        let x = (x_ref - z * x_ref.dot(z)).try_normalize()?;
        let y = z.cross(x);
        Some(Frame { origin, x, y, z })
    }

    /// A frame with the given `z` axis and an arbitrary but deterministic `x` axis.
    pub fn from_z(origin: DVec3, z: DVec3) -> Option<Frame> {
        let z = z.try_normalize()?;
        Self::from_z_x(origin, z, any_perpendicular(z))
    }

    /// World coordinates of the local point `(a, b, c)`.
    #[inline]
    pub fn to_world(&self, a: f64, b: f64, c: f64) -> DVec3 {
        self.origin + self.x * a + self.y * b + self.z * c
    }

    /// Local coordinates of the world point `p`.
    #[inline]
    pub fn to_local(&self, p: DVec3) -> DVec3 {
        let d = p - self.origin;
        DVec3::new(d.dot(self.x), d.dot(self.y), d.dot(self.z))
    }

    /// The frame moved by a rigid motion or mirror `t`. A mirror makes the image of `(x, y, z)`
    /// left-handed; the result keeps `x` and `y` and recomputes `z = x × y`, so callers that
    /// mirror must also flip the sense of faces (see `ops::transform`).
    pub fn transformed(&self, t: &DAffine3) -> Frame {
        let origin = t.transform_point3(self.origin);
        let x = t.transform_vector3(self.x).normalize();
        let y = t.transform_vector3(self.y).normalize();
        Frame {
            origin,
            x,
            y,
            z: x.cross(y),
        }
    }

    /// The frame moved by `t` keeping the images of `x` and `z` and recomputing `y = z × x`.
    /// For a rigid motion this equals [`Frame::transformed`]; under a mirror `y` is minus its
    /// image. Surfaces of revolution use it so their axis keeps its direction.
    pub fn transformed_keep_z(&self, t: &DAffine3) -> Frame {
        let origin = t.transform_point3(self.origin);
        let x = t.transform_vector3(self.x).normalize();
        let z = t.transform_vector3(self.z).normalize();
        Frame {
            origin,
            x,
            y: z.cross(x),
            z,
        }
    }
}

/// A unit vector perpendicular to the unit vector `v`, chosen deterministically.
pub fn any_perpendicular(v: DVec3) -> DVec3 {
    let a = if v.x.abs() <= v.y.abs() && v.x.abs() <= v.z.abs() {
        DVec3::X
    } else if v.y.abs() <= v.z.abs() {
        DVec3::Y
    } else {
        DVec3::Z
    };
    v.cross(a).normalize()
}

/// Whether `t` reverses orientation (a mirror).
pub fn is_mirror(t: &DAffine3) -> bool {
    t.matrix3.determinant() < 0.0
}

/// Wraps `x` into `[lo, lo + period)`.
#[inline]
pub fn wrap(x: f64, lo: f64, period: f64) -> f64 {
    let r = (x - lo).rem_euclid(period);
    lo + r
}
