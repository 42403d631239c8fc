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

/// Writes `parts` to `path` in the format its extension names (`.step`/`.stp`, `.igs`/`.iges`;
/// case-insensitive). IGES uses `opts.iges_mode`.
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
        _ => Err(ExportError::UnknownFormat {
            path: path.to_path_buf(),
        }),
    }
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
