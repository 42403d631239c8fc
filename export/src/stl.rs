//! STL output of a tessellated body, binary (the default) or ASCII.
//!
//! STL has no shared vertices, so each facet repeats its three corners; because the kernel's
//! mesh is watertight by construction, equal corners are bit-identical `f32`s and any STL reader
//! that merges equal vertices recovers a closed mesh. Output is deterministic (no timestamps):
//! the same mesh and options give the same bytes. Files are written atomically.
//!
//! Binary layout: an 80-byte header (never starting with `solid`, which would make readers
//! take the file for ASCII), a little-endian `u32` facet count, then per facet the normal and
//! three corners as little-endian `f32` triples and a zero `u16` attribute.

use std::io::Write;
use std::path::{Path, PathBuf};

use kernel::tess::Mesh;

use crate::atomic::write_atomic_with;
use crate::error::{ExportError, Result};

/// Binary STL header size in bytes.
const HEADER_LEN: usize = 80;
/// What the binary header starts with (so it never starts with `solid`).
const HEADER_PREFIX: &str = "recad binary STL: ";
/// Bytes per binary facet: normal and three corners (12 `f32`) and the attribute `u16`.
const FACET_LEN: usize = 50;
/// The solid name used when the options give none.
pub const DEFAULT_NAME: &str = "recad";

/// STL encoding.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StlFormat {
    /// Binary STL (compact, exact `f32` round trip). The default.
    #[default]
    Binary,
    /// ASCII STL (`solid name ... endsolid name`); floats in shortest round-trip form.
    Ascii,
}

/// Options of [`write_stl`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StlOptions {
    pub format: StlFormat,
    /// The solid's name: in the binary header (after [`HEADER_PREFIX`], cut to 80 bytes) or on
    /// the ASCII `solid` line (whitespace replaced by `_`). Empty means [`DEFAULT_NAME`].
    pub name: String,
}

impl Default for StlOptions {
    fn default() -> Self {
        StlOptions {
            format: StlFormat::Binary,
            name: DEFAULT_NAME.to_string(),
        }
    }
}

/// Writes `mesh` to `path` atomically: either the whole new file is there, or (on error) the
/// previous file, if any, is untouched and no partial or temporary file is left.
///
/// # Errors
/// `Empty` for a mesh without triangles, `InvalidMesh` for out-of-range indices, `NonFinite`
/// for coordinates that are not finite `f32`s, `Io` naming `path` when it cannot be written
/// (missing directory, no permission, a directory in the way).
pub fn write_stl(mesh: &Mesh, path: &Path, opts: &StlOptions) -> Result<()> {
    validate(mesh)?;
    write_atomic_with(path, |w| encode(mesh, w, opts, path))
}

/// Checks `body` (an invalid solid is refused, as by every writer), tessellates it with `tess`
/// and writes the mesh to `path` atomically. `part` names the body in error messages.
///
/// # Errors
/// `InvalidSolid` for a body failing the checks, `Kernel` for a tessellation failure, and the
/// errors of [`write_stl`].
pub fn write_body_stl(
    part: &str,
    body: &kernel::Body,
    path: &Path,
    tess: &kernel::tess::TessOptions,
    opts: &StlOptions,
    tol: &kernel::Tolerance,
) -> Result<()> {
    crate::validity::ensure_valid(part, body, tol)?;
    let mesh = kernel::tess::tessellate(body, tess).map_err(kernel::KernelError::from)?;
    write_stl(&mesh, path, opts)
}

/// Writes `mesh` as STL to any writer (a buffer, a socket). Nothing is written if the mesh is
/// refused.
///
/// # Errors
/// As [`write_stl`]; `Io` errors name the path `<stream>`.
pub fn write_stl_to<W: Write>(mesh: &Mesh, w: &mut W, opts: &StlOptions) -> Result<()> {
    validate(mesh)?;
    encode(mesh, w, opts, Path::new("<stream>"))
}

/// The STL file of `mesh` in memory.
///
/// # Errors
/// As [`write_stl_to`].
pub fn stl_bytes(mesh: &Mesh, opts: &StlOptions) -> Result<Vec<u8>> {
    let mut out = Vec::with_capacity(HEADER_LEN + 4 + FACET_LEN * mesh.triangle_count());
    write_stl_to(mesh, &mut out, opts)?;
    Ok(out)
}

/// Checks everything that could make us stop half way, before any byte is written.
fn validate(mesh: &Mesh) -> Result<()> {
    if mesh.triangles.is_empty() {
        return Err(ExportError::Empty("the mesh has no triangles".into()));
    }
    if u32::try_from(mesh.triangles.len()).is_err() {
        return Err(ExportError::InvalidMesh(format!(
            "{} triangles exceed binary STL's u32 count",
            mesh.triangles.len()
        )));
    }
    let n = mesh.positions.len();
    for (i, t) in mesh.triangles.iter().enumerate() {
        if let Some(&bad) = t.iter().find(|&&v| v as usize >= n) {
            return Err(ExportError::InvalidMesh(format!(
                "triangle {i} uses vertex {bad} of {n}"
            )));
        }
    }
    for (i, p) in mesh.positions.iter().enumerate() {
        if !p.is_finite() || p.abs().max_element() > f32::MAX as f64 {
            return Err(ExportError::NonFinite {
                what: format!("STL vertex {i} ({p}) as a 32-bit float"),
            });
        }
    }
    Ok(())
}

fn encode(mesh: &Mesh, w: &mut dyn Write, opts: &StlOptions, path: &Path) -> Result<()> {
    let io = |source| ExportError::Io {
        path: PathBuf::from(path),
        source,
    };
    match opts.format {
        StlFormat::Binary => encode_binary(mesh, w, &opts.name).map_err(io),
        StlFormat::Ascii => encode_ascii(mesh, w, &opts.name).map_err(io),
    }
}

/// The 80-byte binary header holding `name`.
pub fn binary_header(name: &str) -> [u8; HEADER_LEN] {
    let name = if name.is_empty() { DEFAULT_NAME } else { name };
    let mut text = String::from(HEADER_PREFIX);
    for ch in name.chars() {
        if text.len() + ch.len_utf8() > HEADER_LEN {
            break;
        }
        text.push(if ch.is_control() { '_' } else { ch });
    }
    let mut h = [0u8; HEADER_LEN];
    h[..text.len()].copy_from_slice(text.as_bytes());
    h
}

/// The name as one ASCII-STL token.
fn ascii_name(name: &str) -> String {
    let name = if name.trim().is_empty() {
        DEFAULT_NAME
    } else {
        name.trim()
    };
    name.chars()
        .map(|c| {
            if c.is_whitespace() || c.is_control() {
                '_'
            } else {
                c
            }
        })
        .collect()
}

fn corners(mesh: &Mesh, i: usize) -> [[f32; 3]; 4] {
    let n = mesh.facet_normal(i);
    let [a, b, c] = mesh.triangle(i);
    let f = |v: kernel::math::DVec3| [v.x as f32, v.y as f32, v.z as f32];
    [f(n), f(a), f(b), f(c)]
}

fn encode_binary(mesh: &Mesh, w: &mut dyn Write, name: &str) -> std::io::Result<()> {
    w.write_all(&binary_header(name))?;
    w.write_all(&(mesh.triangle_count() as u32).to_le_bytes())?;
    let mut facet = [0u8; FACET_LEN];
    for i in 0..mesh.triangle_count() {
        for (k, v) in corners(mesh, i).iter().flatten().enumerate() {
            facet[4 * k..4 * k + 4].copy_from_slice(&v.to_le_bytes());
        }
        // Attribute byte count: zero (bytes 48..50 stay zero).
        w.write_all(&facet)?;
    }
    Ok(())
}

fn encode_ascii(mesh: &Mesh, w: &mut dyn Write, name: &str) -> std::io::Result<()> {
    let name = ascii_name(name);
    writeln!(w, "solid {name}")?;
    for i in 0..mesh.triangle_count() {
        let [n, a, b, c] = corners(mesh, i);
        writeln!(w, "  facet normal {:e} {:e} {:e}", n[0], n[1], n[2])?;
        writeln!(w, "    outer loop")?;
        for v in [a, b, c] {
            writeln!(w, "      vertex {:e} {:e} {:e}", v[0], v[1], v[2])?;
        }
        writeln!(w, "    endloop")?;
        writeln!(w, "  endfacet")?;
    }
    writeln!(w, "endsolid {name}")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_never_starts_with_solid_and_holds_the_name() {
        let h = binary_header("solid part");
        assert!(!h.starts_with(b"solid"));
        let text = String::from_utf8_lossy(&h);
        assert!(text.contains("solid part"), "{text}");
        // Long names are cut to 80 bytes at a character boundary.
        let long = "é".repeat(100);
        let h = binary_header(&long);
        assert!(std::str::from_utf8(h.split(|&b| b == 0).next().unwrap()).is_ok());
    }

    #[test]
    fn ascii_names_are_one_token() {
        assert_eq!(ascii_name("my part\n2"), "my_part_2");
        assert_eq!(ascii_name("  "), DEFAULT_NAME);
    }
}
