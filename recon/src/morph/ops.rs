//! Morphological operators on a [`TriangleComplex`]: erosion (min over the vertex-sharing
//! neighbourhood), dilation (max), their compositions, and the complement.
//!
//! Values are `u8`: binary maps use {0, 1} and grey maps 0..=255 go through the same code,
//! since min/max need only an order. Because the neighbourhood relation is symmetric,
//! `(erosion, dilation)` is an adjunction: `f <= erosion(g)` iff `dilation(f) <= g`.

use super::TriangleComplex;
use crate::{ReconError, Result};

fn check(complex: &TriangleComplex, phi: &[u8]) -> Result<()> {
    if phi.len() == complex.len() {
        Ok(())
    } else {
        Err(ReconError::AttributeLength {
            attribute: "phi (one value per triangle)",
            expected: complex.len(),
            got: phi.len(),
        })
    }
}

fn fold(complex: &TriangleComplex, phi: &[u8], pick: fn(u8, u8) -> u8, start: u8) -> Vec<u8> {
    (0..complex.len())
        .map(|t| {
            complex
                .vertex_neighbours(t)
                .iter()
                .fold(start, |acc, &s| pick(acc, phi[s]))
        })
        .collect()
}

/// Erosion: `e(phi)_T = min { phi_S : S shares a vertex with T }` (T included).
///
/// # Errors
/// [`ReconError::AttributeLength`] when `phi` does not have one value per triangle.
pub fn erosion(complex: &TriangleComplex, phi: &[u8]) -> Result<Vec<u8>> {
    check(complex, phi)?;
    Ok(fold(complex, phi, u8::min, u8::MAX))
}

/// Dilation: `d(phi)_T = max { phi_S : S shares a vertex with T }` (T included).
///
/// # Errors
/// [`ReconError::AttributeLength`] when `phi` does not have one value per triangle.
pub fn dilation(complex: &TriangleComplex, phi: &[u8]) -> Result<Vec<u8>> {
    check(complex, phi)?;
    Ok(fold(complex, phi, u8::max, u8::MIN))
}

/// Order-`n` opening `d^n(e^n(phi))`: removes every group of triangles that the `n`-fold
/// neighbourhood does not fit in. `n = 0` returns `phi` unchanged.
///
/// # Errors
/// [`ReconError::AttributeLength`] when `phi` does not have one value per triangle.
pub fn opening_n(complex: &TriangleComplex, phi: &[u8], n: usize) -> Result<Vec<u8>> {
    check(complex, phi)?;
    let mut f = phi.to_vec();
    for _ in 0..n {
        f = fold(complex, &f, u8::min, u8::MAX);
    }
    for _ in 0..n {
        f = fold(complex, &f, u8::max, u8::MIN);
    }
    Ok(f)
}

/// Opening `d(e(phi))`.
///
/// # Errors
/// [`ReconError::AttributeLength`] when `phi` does not have one value per triangle.
pub fn opening(complex: &TriangleComplex, phi: &[u8]) -> Result<Vec<u8>> {
    opening_n(complex, phi, 1)
}

/// Closing `e(d(phi))`: fills holes and gaps narrower than the neighbourhood.
///
/// # Errors
/// [`ReconError::AttributeLength`] when `phi` does not have one value per triangle.
pub fn closing(complex: &TriangleComplex, phi: &[u8]) -> Result<Vec<u8>> {
    let d = dilation(complex, phi)?;
    erosion(complex, &d)
}

/// Complement `top - phi` (`top = 1` for a binary map, 255 for full grey levels).
///
/// # Errors
/// [`ReconError::InvalidParameter`] when a value exceeds `top`.
pub fn complement(phi: &[u8], top: u8) -> Result<Vec<u8>> {
    phi.iter()
        .map(|&v| {
            top.checked_sub(v).ok_or(ReconError::InvalidParameter {
                name: "phi",
                value: f64::from(v),
                reason: "a value is above the complement's top level",
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    /// A strip of unit squares, each split in two: triangle neighbourhoods are small and known.
    fn strip() -> TriangleComplex {
        let p: Vec<DVec2> = (0..6)
            .flat_map(|i| [DVec2::new(i as f64, 0.0), DVec2::new(i as f64 + 0.5, 1.0)])
            .collect();
        TriangleComplex::new(&p).unwrap()
    }

    #[test]
    fn a_single_triangle_dilates_to_its_neighbourhood_and_erodes_away() {
        let c = strip();
        for t in 0..c.len() {
            let mut phi = vec![0u8; c.len()];
            phi[t] = 1;
            let d = dilation(&c, &phi).unwrap();
            let on: Vec<usize> = (0..c.len()).filter(|&s| d[s] == 1).collect();
            assert_eq!(on, c.vertex_neighbours(t));
            assert_eq!(erosion(&c, &phi).unwrap(), vec![0; c.len()]);
        }
    }

    #[test]
    fn wrong_length_and_bad_complement_are_errors() {
        let c = strip();
        assert!(erosion(&c, &[1, 0]).is_err());
        assert!(complement(&[0, 2], 1).is_err());
        assert_eq!(complement(&[0, 1, 1], 1).unwrap(), vec![1, 0, 0]);
    }
}
