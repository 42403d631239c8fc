//! Tessellation options: how far a mesh may stray from the exact surfaces.
//!
//! Both tolerances are enforced on edges (by the shared edge discretisation) and on face
//! interiors (by the refinement), so one value controls the whole mesh.

use super::error::TessError;

/// The default chord tolerance (mm): the largest distance allowed between the mesh and the
/// exact surface. 0.01 mm is below the repeatability of most scanners and machines we export for.
pub const DEFAULT_CHORD_TOL: f64 = 0.01;

/// The default angle tolerance (degrees): the largest turning of the exact tangent or normal
/// over one mesh segment or triangle. 15 degrees keeps shading smooth on large radii.
pub const DEFAULT_ANGLE_TOL_DEG: f64 = 15.0;

/// The largest angle tolerance accepted (radians). Above a quarter turn a closed circle or a
/// half-circle arc could collapse to a chord that another edge already uses.
pub const MAX_ANGLE_TOL: f64 = std::f64::consts::FRAC_PI_2;

/// Options of [`super::tessellate`]. Every field is a length in mm or an angle in radians.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TessOptions {
    /// Largest distance (mm) from any mesh point to the exact surface, and from any segment of
    /// an edge's polyline to the exact edge curve. Default [`DEFAULT_CHORD_TOL`] (0.01 mm).
    /// Must be finite and positive.
    pub chord_tol: f64,
    /// Largest turning angle (radians) of the exact curve tangent over one edge segment, and
    /// largest angle between a triangle's normal and the exact surface normal at its corners
    /// and centroid. Default 15 degrees ([`DEFAULT_ANGLE_TOL_DEG`]). Must lie in
    /// `(0, MAX_ANGLE_TOL]`.
    pub angle_tol: f64,
    /// Optional upper bound (mm) on the length of mesh edges (straight edges are split too, and
    /// planar faces get interior points). `None` (the default) means no bound.
    pub max_edge_len: Option<f64>,
}

impl Default for TessOptions {
    fn default() -> Self {
        TessOptions {
            chord_tol: DEFAULT_CHORD_TOL,
            angle_tol: DEFAULT_ANGLE_TOL_DEG.to_radians(),
            max_edge_len: None,
        }
    }
}

impl TessOptions {
    /// Options with the given chord tolerance (mm) and the other defaults.
    pub fn with_chord_tol(chord_tol: f64) -> TessOptions {
        TessOptions {
            chord_tol,
            ..TessOptions::default()
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`TessError::InvalidOption`] naming the first bad field and its value.
    pub fn validate(&self) -> Result<(), TessError> {
        if !(self.chord_tol.is_finite() && self.chord_tol > 0.0) {
            return Err(TessError::InvalidOption {
                what: "chord_tol",
                value: self.chord_tol,
            });
        }
        if !(self.angle_tol.is_finite() && self.angle_tol > 0.0 && self.angle_tol <= MAX_ANGLE_TOL)
        {
            return Err(TessError::InvalidOption {
                what: "angle_tol",
                value: self.angle_tol,
            });
        }
        if let Some(l) = self.max_edge_len {
            if !(l.is_finite() && l > 0.0) {
                return Err(TessError::InvalidOption {
                    what: "max_edge_len",
                    value: l,
                });
            }
        }
        Ok(())
    }

    /// The largest arc length (mm) of a segment on a curve of curvature `kappa` (1/mm) that
    /// keeps the sagitta within `chord_tol`, the turning within `angle_tol` and the length
    /// within `max_edge_len`. Infinite for a straight curve without a length bound.
    pub fn arc_step(&self, kappa: f64) -> f64 {
        let cap = self.max_edge_len.unwrap_or(f64::INFINITY);
        if !(kappa > 0.0) || !kappa.is_finite() {
            return cap;
        }
        let x = self.chord_tol * kappa;
        // Sagitta r (1 - cos(theta / 2)) = tol  <=>  theta = 4 asin(sqrt(tol kappa / 2)),
        // written this way to stay accurate when tol * kappa is tiny.
        let theta_chord = if x >= 1.0 {
            std::f64::consts::PI
        } else {
            4.0 * (0.5 * x).sqrt().asin()
        };
        let theta = theta_chord.min(self.angle_tol);
        (theta / kappa).min(cap)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_documented_values() {
        let o = TessOptions::default();
        assert_eq!(o.chord_tol, 0.01);
        assert!((o.angle_tol - 15.0 * std::f64::consts::PI / 180.0).abs() < 1e-15);
        assert!(o.validate().is_ok());
    }

    #[test]
    fn arc_step_meets_the_sagitta_exactly() {
        // On a circle of radius r the sagitta of an arc of length L is r (1 - cos(L / 2r)).
        let o = TessOptions {
            angle_tol: MAX_ANGLE_TOL,
            ..TessOptions::with_chord_tol(0.01)
        };
        for r in [0.5, 4.0, 100.0, 1e6] {
            let l = o.arc_step(1.0 / r);
            let sagitta = r * (1.0 - (l / (2.0 * r)).cos());
            assert!(
                (sagitta - 0.01).abs() < 1e-9 * r.max(1.0),
                "r {r}: sagitta {sagitta}"
            );
        }
        // The angle bound wins on small radii.
        let d = TessOptions::default();
        assert!((d.arc_step(1.0 / 0.05) - d.angle_tol * 0.05).abs() < 1e-15);
        assert!(d.arc_step(0.0).is_infinite());
    }

    #[test]
    fn rejects_bad_values() {
        assert!(TessOptions::with_chord_tol(0.0).validate().is_err());
        assert!(TessOptions::with_chord_tol(f64::NAN).validate().is_err());
        assert!(TessOptions {
            angle_tol: 2.0,
            ..Default::default()
        }
        .validate()
        .is_err());
        assert!(TessOptions {
            max_edge_len: Some(-1.0),
            ..Default::default()
        }
        .validate()
        .is_err());
    }
}
