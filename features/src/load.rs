//! Reading a model file: TOML parsing with every error mapped to a file line and column.

use std::path::Path;

use crate::error::{ModelError, ModelErrorKind};
use crate::model::{ModelSpec, SCHEMA_VERSION};

/// The text of a model file and where its lines start, for error locations.
#[derive(Clone, Debug)]
pub struct SourceFile {
    pub path: String,
    pub text: String,
    line_starts: Vec<usize>,
}

impl SourceFile {
    pub fn new(path: impl Into<String>, text: impl Into<String>) -> SourceFile {
        let text = text.into();
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        SourceFile {
            path: path.into(),
            text,
            line_starts,
        }
    }

    /// 1-based line and column of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let line = self.line_starts.partition_point(|&s| s <= offset).max(1);
        let col = offset - self.line_starts[line - 1] + 1;
        (line, col)
    }

    /// An error located at a byte offset.
    pub fn error_at(
        &self,
        offset: usize,
        context: Option<String>,
        kind: ModelErrorKind,
    ) -> ModelError {
        let (line, column) = self.line_col(offset);
        ModelError {
            file: self.path.clone(),
            line,
            column,
            context,
            kind,
        }
    }
}

/// A loaded model: the parsed specification and its source.
#[derive(Clone, Debug)]
pub struct Model {
    pub spec: ModelSpec,
    pub source: SourceFile,
}

impl Model {
    /// The part name: the file's `name`, else the file stem.
    pub fn name(&self) -> String {
        self.spec.name.clone().unwrap_or_else(|| {
            Path::new(&self.source.path)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "part".into())
        })
    }
}

/// Reads and parses a model file.
///
/// # Errors
/// An I/O error (reported at line 1) or any [`parse_model`] error.
pub fn load_model(path: &Path) -> Result<Model, ModelError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ModelError {
        file: shown.clone(),
        line: 0,
        column: 0,
        context: None,
        kind: ModelErrorKind::Syntax(format!("cannot read the file: {e}")),
    })?;
    parse_model(SourceFile::new(shown, text))
}

/// Parses model text and checks the schema version and id uniqueness.
pub fn parse_model(source: SourceFile) -> Result<Model, ModelError> {
    let spec: ModelSpec = toml::from_str(&source.text).map_err(|e| {
        let offset = e.span().map(|s| s.start).unwrap_or(0);
        source.error_at(
            offset,
            None,
            ModelErrorKind::Syntax(e.message().to_string()),
        )
    })?;
    if *spec.schema.get_ref() != SCHEMA_VERSION {
        return Err(source.error_at(
            spec.schema.span().start,
            None,
            ModelErrorKind::UnsupportedSchema {
                found: *spec.schema.get_ref(),
                supported: SCHEMA_VERSION,
            },
        ));
    }
    let mut seen = std::collections::BTreeSet::new();
    for s in &spec.sketches {
        if !seen.insert(s.get_ref().id.clone()) {
            return Err(source.error_at(
                s.span().start,
                None,
                ModelErrorKind::DuplicateId {
                    what: "sketch",
                    id: s.get_ref().id.clone(),
                },
            ));
        }
        let mut ents = std::collections::BTreeSet::new();
        for e in &s.get_ref().entities {
            if !ents.insert(e.get_ref().id().to_string()) {
                return Err(source.error_at(
                    e.span().start,
                    Some(format!("sketch '{}'", s.get_ref().id)),
                    ModelErrorKind::DuplicateId {
                        what: "entity",
                        id: e.get_ref().id().to_string(),
                    },
                ));
            }
        }
    }
    let mut fseen = std::collections::BTreeSet::new();
    for f in &spec.features {
        if !fseen.insert(f.get_ref().id().to_string()) {
            return Err(source.error_at(
                f.span().start,
                None,
                ModelErrorKind::DuplicateId {
                    what: "feature",
                    id: f.get_ref().id().to_string(),
                },
            ));
        }
    }
    Ok(Model { spec, source })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn syntax_errors_have_lines() {
        let src = SourceFile::new("m.toml", "schema = 1\n\n[parameters]\nw = = 3\n");
        let e = parse_model(src).unwrap_err();
        assert_eq!((e.file.as_str(), e.line), ("m.toml", 4));
    }

    #[test]
    fn unknown_keys_are_rejected_with_their_line() {
        let src = SourceFile::new(
            "m.toml",
            "schema = 1\n[[feature]]\nid = \"p\"\ntype = \"extrude\"\nsketch = \"s\"\ndistnce = 3\n",
        );
        let e = parse_model(src).unwrap_err();
        assert!(matches!(e.kind, ModelErrorKind::Syntax(_)));
        assert!(e.line >= 2, "{e}");
    }

    #[test]
    fn schema_version_checked() {
        let e = parse_model(SourceFile::new("m.toml", "schema = 7\n")).unwrap_err();
        assert_eq!(
            e.kind,
            ModelErrorKind::UnsupportedSchema {
                found: 7,
                supported: 1
            }
        );
        assert_eq!(e.line, 1);
    }

    #[test]
    fn line_col_maps_offsets() {
        let s = SourceFile::new("f", "ab\ncd\n");
        assert_eq!(s.line_col(0), (1, 1));
        assert_eq!(s.line_col(3), (2, 1));
        assert_eq!(s.line_col(4), (2, 2));
    }
}
