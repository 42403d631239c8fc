//! Options of the mass-properties integrator.

use crate::error::{KernelError, Result};

/// How [`super::mass_properties`] integrates.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PropsOptions {
    /// Gauss-Legendre points per piece, in both the inner (`u`) and the boundary integrals.
    /// Default 12: exact for polynomials of degree 23, and ~1e-16 relative on the pi/4 pieces of
    /// trigonometric integrands (see `breaks::ANGLE_STEP`).
    pub order: usize,
    /// A second, cheaper order evaluated to estimate the error (`None`: no estimate and no
    /// refinement). Default `Some(8)`. The estimate is the difference between the two results,
    /// an upper estimate of the lower order's error, so a conservative one for `order`.
    pub reference_order: Option<usize>,
    /// Target relative error: while the estimate is above it, every piece is halved and the
    /// integral recomputed (up to `max_refinements` times). Default 1e-10 (the issue asks 1e-9).
    pub rtol: f64,
    /// How many times pieces may be halved. Default 4.
    pub max_refinements: u32,
}

impl Default for PropsOptions {
    fn default() -> Self {
        PropsOptions {
            order: 12,
            reference_order: Some(8),
            rtol: 1e-10,
            max_refinements: 4,
        }
    }
}

/// The largest order accepted (the node computation in `quadrature` is accurate up to 100).
pub const MAX_ORDER: usize = 64;

impl PropsOptions {
    /// A fast setting for sign decisions (`check`): order 8, no estimate.
    pub fn quick() -> PropsOptions {
        PropsOptions {
            order: 8,
            reference_order: None,
            ..PropsOptions::default()
        }
    }

    /// # Errors
    /// `InvalidParameter` when an order is 0 or above [`MAX_ORDER`] or `rtol` is not positive.
    pub fn validate(&self) -> Result<()> {
        let bad =
            |what: &'static str, v: String| Err(KernelError::InvalidParameter { what, value: v });
        if self.order == 0 || self.order > MAX_ORDER {
            return bad("props order", self.order.to_string());
        }
        if let Some(r) = self.reference_order {
            if r == 0 || r > MAX_ORDER || r == self.order {
                return bad("props reference order", r.to_string());
            }
        }
        if !(self.rtol > 0.0) {
            return bad("props rtol", self.rtol.to_string());
        }
        Ok(())
    }
}
