//! ISO 10303-21 exchange structure text: entity numbering, strings, reals, lists.
//!
//! Entities are appended in order and numbered `#1, #2, ...`; references are only ever to
//! entities already written, so a file can never hold a dangling reference. Points and
//! directions with identical text are written once (smaller files, same meaning). Non-finite
//! reals are recorded and turned into an error when the file is finished, never written.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use crate::error::{ExportError, Result};
use crate::real::fmt_real;

/// A reference to an entity instance (`#n`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Ref(pub usize);

impl std::fmt::Display for Ref {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "#{}", self.0)
    }
}

/// The DATA section being built.
#[derive(Default)]
pub struct Writer {
    data: String,
    count: usize,
    shared: BTreeMap<String, Ref>,
    non_finite: Option<String>,
}

impl Writer {
    pub fn new() -> Writer {
        Writer::default()
    }

    /// Appends `text` (an entity without `#n=` and `;`) and returns its reference.
    pub fn add(&mut self, text: impl AsRef<str>) -> Ref {
        self.count += 1;
        let _ = writeln!(self.data, "#{}={};", self.count, text.as_ref());
        Ref(self.count)
    }

    /// Like [`Writer::add`] but returns the existing instance when the same text was written
    /// before. Only for entities whose identity does not matter (points, directions, colours).
    pub fn add_shared(&mut self, text: String) -> Ref {
        if let Some(r) = self.shared.get(&text) {
            return *r;
        }
        let r = self.add(&text);
        self.shared.insert(text, r);
        r
    }

    /// A real in Part 21 form; a non-finite value is remembered as an error for [`Writer::finish`].
    pub fn real(&mut self, x: f64, what: &str) -> String {
        if !x.is_finite() {
            self.non_finite.get_or_insert_with(|| what.to_string());
            return "0.".to_string();
        }
        fmt_real(x)
    }

    /// A parenthesised list of reals.
    pub fn reals(&mut self, xs: &[f64], what: &str) -> String {
        let parts: Vec<String> = xs.iter().map(|&x| self.real(x, what)).collect();
        format!("({})", parts.join(","))
    }

    /// The DATA section's entity lines.
    ///
    /// # Errors
    /// `NonFinite` when a NaN or infinite real was passed to [`Writer::real`].
    pub fn finish(self) -> Result<String> {
        match self.non_finite {
            Some(what) => Err(ExportError::NonFinite { what }),
            None => Ok(self.data),
        }
    }
}

/// A parenthesised list of references.
pub fn refs(rs: &[Ref]) -> String {
    let parts: Vec<String> = rs.iter().map(|r| r.to_string()).collect();
    format!("({})", parts.join(","))
}

/// A Part 21 string literal: quotes doubled, backslashes doubled, characters outside printable
/// ASCII encoded as `\X2\hhhh...\X0\` (UTF-16 code units), as ISO 10303-21 section 6.4.3 says.
pub fn string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('\'');
    let mut wide: Vec<u16> = Vec::new();
    let flush = |out: &mut String, wide: &mut Vec<u16>| {
        if !wide.is_empty() {
            out.push_str("\\X2\\");
            for u in wide.iter() {
                let _ = write!(out, "{u:04X}");
            }
            out.push_str("\\X0\\");
            wide.clear();
        }
    };
    for c in s.chars() {
        if (' '..='~').contains(&c) {
            flush(&mut out, &mut wide);
            match c {
                '\'' => out.push_str("''"),
                '\\' => out.push_str("\\\\"),
                _ => out.push(c),
            }
        } else {
            let mut buf = [0u16; 2];
            wide.extend_from_slice(c.encode_utf16(&mut buf));
        }
    }
    flush(&mut out, &mut wide);
    out.push('\'');
    out
}

/// A Part 21 boolean.
pub fn boolean(b: bool) -> &'static str {
    if b {
        ".T."
    } else {
        ".F."
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strings_escape_quotes_backslashes_and_unicode() {
        assert_eq!(string("a'b"), "'a''b'");
        assert_eq!(string("a\\b"), "'a\\\\b'");
        // U+00E9 and U+1F600 (a surrogate pair) per ISO 10303-21 \X2\ encoding.
        assert_eq!(string("caf\u{e9}"), "'caf\\X2\\00E9\\X0\\'");
        assert_eq!(string("\u{1F600}x"), "'\\X2\\D83DDE00\\X0\\x'");
    }

    #[test]
    fn numbering_and_sharing() {
        let mut w = Writer::new();
        let a = w.add_shared("CARTESIAN_POINT('',(0.,0.,0.))".into());
        let b = w.add("X()");
        let c = w.add_shared("CARTESIAN_POINT('',(0.,0.,0.))".into());
        assert_eq!((a, b, c), (Ref(1), Ref(2), Ref(1)));
        assert_eq!(
            w.finish().unwrap(),
            "#1=CARTESIAN_POINT('',(0.,0.,0.));\n#2=X();\n"
        );
    }

    #[test]
    fn non_finite_is_an_error() {
        let mut w = Writer::new();
        let s = w.real(f64::NAN, "radius");
        w.add(format!("CIRCLE('',#1,{s})"));
        assert!(matches!(w.finish(), Err(ExportError::NonFinite { .. })));
    }
}
