//! Atomic file output: write to a temporary file in the target's directory, flush it to disk,
//! then rename it over the target. A reader never sees a partial file, and a failed export
//! leaves no file behind (the temporary is deleted when dropped).

use std::io::Write;
use std::path::Path;

use crate::error::{ExportError, Result};

/// Writes `bytes` to `path` atomically.
///
/// # Errors
/// `Io` naming `path` when the directory is missing or not writable, or the rename fails.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |source| ExportError::Io {
        path: path.to_path_buf(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::Builder::new()
        .prefix(".recad-export-")
        .tempfile_in(dir)
        .map_err(io)?;
    tmp.write_all(bytes).map_err(io)?;
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

/// Streams a file to `path` atomically: `write` fills a buffered temporary file in the same
/// directory, which is flushed, synced to disk and renamed over `path`; the directory is then
/// synced so the rename itself survives a crash. If `write` (or any step) fails, the temporary
/// file is removed and an existing file at `path` is left as it was.
///
/// # Errors
/// `Io` naming `path` for a missing or unwritable directory or a failed write, sync or rename;
/// any error `write` returns is passed through.
pub fn write_atomic_with<F>(path: &Path, write: F) -> Result<()>
where
    F: FnOnce(&mut dyn Write) -> Result<()>,
{
    let io = |source| ExportError::Io {
        path: path.to_path_buf(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let tmp = tempfile::Builder::new()
        .prefix(".recad-export-")
        .tempfile_in(dir)
        .map_err(io)?;
    let mut buf = std::io::BufWriter::new(tmp);
    write(&mut buf)?;
    let tmp = buf.into_inner().map_err(|e| io(e.into_error()))?;
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    sync_dir(dir).map_err(io)?;
    Ok(())
}

/// Syncs a directory's entries to disk (a no-op where directories cannot be opened as files).
fn sync_dir(dir: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        std::fs::File::open(dir)?.sync_all()?;
    }
    #[cfg(not(unix))]
    let _ = dir;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_whole_file_and_leaves_no_temporary() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.txt");
        write_atomic(&p, b"hello").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"hello");
        write_atomic(&p, b"bye").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"bye");
        assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 1);
    }

    #[test]
    fn missing_directory_is_an_io_error_naming_the_path() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("no/such/dir/a.txt");
        let e = write_atomic(&p, b"x").unwrap_err();
        assert!(
            matches!(&e, ExportError::Io { path, .. } if path == &p),
            "{e}"
        );
        assert!(!p.exists());
    }

    #[test]
    fn streaming_write_that_fails_keeps_the_old_file_and_leaves_no_temporary() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.bin");
        write_atomic_with(&p, |w| {
            w.write_all(b"good").map_err(|e| ExportError::Io {
                path: p.clone(),
                source: e,
            })
        })
        .unwrap();
        let e = write_atomic_with(&p, |w| {
            w.write_all(&[7u8; 100_000]).unwrap();
            Err(ExportError::Empty("stopped half way".into()))
        })
        .unwrap_err();
        assert!(matches!(e, ExportError::Empty(_)), "{e}");
        assert_eq!(std::fs::read(&p).unwrap(), b"good");
        assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 1);
    }
}
