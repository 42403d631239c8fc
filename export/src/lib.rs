//! # recad export: STL, IGES 5.3 and STEP AP214 writers
//!
//! ```text
//! Part { name, &Body, colours } ──┬─ step::write_step  (AP214 exact B-rep)
//!                                 ├─ iges::write_iges  (186 solid or 144 faces)
//!                                 └─ (via kernel::tess::Mesh) stl::write_stl (binary or ASCII)
//! ```
//!
//! Every writer checks its bodies first ([`validity`]) and refuses an invalid solid, writes
//! deterministic text (fixed timestamp unless asked) and writes atomically ([`atomic`]).
//! [`write_by_extension`] picks the writer from the file extension.

pub mod atomic;
pub mod error;
pub mod iges;
pub mod options;
pub mod real;
pub mod step;
pub mod stl;
pub mod validity;

pub use error::{ExportError, Result};
pub use iges::write_iges;
pub use options::{Colour, ExportOptions, IgesMode, Part, Timestamp};
pub use step::write_step;
pub use stl::{stl_bytes, write_body_stl, write_stl, write_stl_to, StlFormat, StlOptions};

use std::path::Path;

/// Writes `parts` to `path` in the format its extension names (`.step`/`.stp`, `.igs`/`.iges`,
/// `.stl`; case-insensitive). IGES uses `opts.iges_mode`; STL is binary, tessellated with the
/// default `TessOptions` (chord 0.01 mm, 15 degrees), one part per file.
///
/// # Errors
/// `UnknownFormat` for another extension; otherwise the chosen writer's errors.
pub fn write_by_extension(path: &Path, parts: &[Part], opts: &ExportOptions) -> Result<()> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "step" | "stp" => write_step(parts, path, opts),
        "igs" | "iges" => write_iges(parts, path, opts),
        "stl" => write_parts_stl(parts, path, opts),
        _ => Err(ExportError::UnknownFormat {
            path: path.to_path_buf(),
        }),
    }
}

/// STL for [`write_by_extension`]: the single part's body through [`stl::write_body_stl`].
fn write_parts_stl(parts: &[Part], path: &Path, opts: &ExportOptions) -> Result<()> {
    check_parts(parts, opts)?;
    if parts.len() != 1 {
        return Err(ExportError::UnsupportedGeometry {
            format: "STL",
            what: format!("{} parts in one file (write one STL per part)", parts.len()),
        });
    }
    let p = &parts[0];
    let stl_opts = StlOptions {
        name: p.name.clone(),
        ..StlOptions::default()
    };
    write_body_stl(
        &p.name,
        p.body,
        path,
        &kernel::tess::TessOptions::default(),
        &stl_opts,
        &opts.tolerance,
    )
}

/// The checks every writer runs before writing anything: at least one part, valid colours,
/// and every body a valid solid.
pub(crate) fn check_parts(parts: &[Part], opts: &ExportOptions) -> Result<()> {
    if parts.is_empty() {
        return Err(ExportError::Empty("no parts given".into()));
    }
    for p in parts {
        if p.body.face_count() == 0 {
            return Err(ExportError::Empty(format!(
                "part '{}' has no faces",
                p.name
            )));
        }
        let bad_colour = p
            .colour
            .iter()
            .chain(p.face_colours.iter().flatten())
            .any(|c| !c.is_valid());
        if bad_colour {
            return Err(ExportError::NonFinite {
                what: format!("a colour of part '{}' (channels must be in [0, 1])", p.name),
            });
        }
        validity::ensure_valid(&p.name, p.body, &opts.tolerance)?;
    }
    Ok(())
}
