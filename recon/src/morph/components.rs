//! Connected components of a binarised triangle map (triangles with `phi > 0`), counted
//! only above a size threshold: after an opening, what remains are the solid parts of the
//! point set, one component per object.

use super::TriangleComplex;
use crate::{ReconError, Result};

/// How two triangles of a component touch.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Connectivity {
    /// Through a shared edge (the stricter choice: two blobs touching at one vertex stay apart).
    Edge,
    /// Through a shared vertex (the same neighbourhood as erosion and dilation).
    Vertex,
}

/// One connected component.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Component {
    /// Its triangles, sorted.
    pub triangles: Vec<usize>,
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

/// Connected components of the triangles with `phi[t] > 0`, keeping those with at least
/// `min_size` triangles; sorted by size (largest first), ties by smallest triangle index.
///
/// # Errors
/// [`ReconError::AttributeLength`] when `phi` does not have one value per triangle.
pub fn components(
    complex: &TriangleComplex,
    phi: &[u8],
    connectivity: Connectivity,
    min_size: usize,
) -> Result<Vec<Component>> {
    if phi.len() != complex.len() {
        return Err(ReconError::AttributeLength {
            attribute: "phi (one value per triangle)",
            expected: complex.len(),
            got: phi.len(),
        });
    }
    let mut parent: Vec<usize> = (0..phi.len()).collect();
    for t in (0..phi.len()).filter(|&t| phi[t] > 0) {
        let nb = match connectivity {
            Connectivity::Edge => complex.edge_neighbours(t),
            Connectivity::Vertex => complex.vertex_neighbours(t),
        };
        for &s in nb.iter().filter(|&&s| phi[s] > 0) {
            let (a, b) = (find(&mut parent, t), find(&mut parent, s));
            if a != b {
                parent[a.max(b)] = a.min(b);
            }
        }
    }
    // Roots are the smallest index of their set, so grouping by root in index order is
    // deterministic.
    let mut by_root: Vec<Vec<usize>> = vec![Vec::new(); phi.len()];
    for t in (0..phi.len()).filter(|&t| phi[t] > 0) {
        let r = find(&mut parent, t);
        by_root[r].push(t);
    }
    let mut out: Vec<Component> = by_root
        .into_iter()
        .filter(|c| !c.is_empty() && c.len() >= min_size)
        .map(|triangles| Component { triangles })
        .collect();
    out.sort_by(|a, b| {
        b.triangles
            .len()
            .cmp(&a.triangles.len())
            .then(a.triangles[0].cmp(&b.triangles[0]))
    });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn two_fans_touching_at_a_vertex_are_one_vertex_component_and_two_edge_components() {
        // Two squares with centres, sharing the corner (2, 2); the bridging triangles are off.
        let mut p = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(0.0, 2.0),
            DVec2::new(1.0, 1.0),
        ];
        p.extend(p.clone().iter().map(|q| *q + DVec2::splat(2.0)).skip(1));
        let c = TriangleComplex::new(&p).unwrap();
        // Keep the triangles that use one of the two centres.
        let centres = [c.vertex_of_point(4).unwrap(), c.vertex_of_point(8).unwrap()];
        let phi: Vec<u8> = c
            .triangles()
            .iter()
            .map(|t| u8::from(t.iter().any(|v| centres.contains(v))))
            .collect();
        assert_eq!(phi.iter().filter(|&&v| v == 1).count(), 8);
        let e = components(&c, &phi, Connectivity::Edge, 1).unwrap();
        assert_eq!(
            e.iter().map(|c| c.triangles.len()).collect::<Vec<_>>(),
            vec![4, 4]
        );
        let v = components(&c, &phi, Connectivity::Vertex, 1).unwrap();
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].triangles.len(), 8);
        assert!(components(&c, &phi, Connectivity::Edge, 5)
            .unwrap()
            .is_empty());
    }
}
