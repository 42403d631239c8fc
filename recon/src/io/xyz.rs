//! ASCII XYZ: one point per line, `x y z`, optionally followed by a normal `nx ny nz` and/or a
//! colour `r g b` (0-255 integers or 0-1 floats). The column count is fixed by the first data
//! line: 3 = positions, 6 = positions + normals when the last three form a unit vector, else
//! positions + colour, 9 = positions + normals + colour. Lines starting with `#` or `//` and
//! blank lines are skipped.

use super::text;
use crate::cloud::PointCloud;
use crate::error::{ReconError, Result};
use glam::DVec3;
use std::fmt::Write as _;

/// How far from 1 the length of a 3-vector may be to count as a unit normal when guessing the
/// meaning of six columns (files print normals with 4-8 digits).
const UNIT_NORMAL_SLACK: f64 = 1e-2;

#[derive(Clone, Copy, PartialEq, Debug)]
enum Layout {
    Xyz,
    XyzNormal,
    XyzColor,
    XyzNormalColor,
}

fn color_channel(v: f64, float_scale: bool, line: usize) -> Result<u8> {
    let c = if float_scale { v * 255.0 } else { v };
    if !(0.0..=255.5).contains(&c) {
        return Err(ReconError::Line {
            line,
            message: format!("colour value {v} out of range"),
        });
    }
    Ok(c.round() as u8)
}

/// Parse ASCII XYZ bytes.
///
/// # Errors
/// [`ReconError::Line`] for a line with the wrong number of columns or a non-number.
pub fn read_xyz(bytes: &[u8]) -> Result<PointCloud> {
    let mut layout = None;
    let mut float_colors = false;
    let mut pos = Vec::new();
    let mut nrm = Vec::new();
    let mut col = Vec::new();
    for item in text::lines(bytes) {
        let (line, s) = item?;
        let s = s.trim();
        if s.is_empty() || s.starts_with('#') || s.starts_with("//") {
            continue;
        }
        let toks: Vec<&str> = s
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|t| !t.is_empty())
            .collect();
        let vals: Vec<f64> = toks
            .iter()
            .map(|t| text::float(t, line))
            .collect::<Result<_>>()?;
        let lay = match layout {
            Some(l) => l,
            None => {
                let l = match vals.len() {
                    3 => Layout::Xyz,
                    6 => {
                        let v = DVec3::new(vals[3], vals[4], vals[5]);
                        if (v.length() - 1.0).abs() < UNIT_NORMAL_SLACK {
                            Layout::XyzNormal
                        } else {
                            Layout::XyzColor
                        }
                    }
                    9 => Layout::XyzNormalColor,
                    n => {
                        return Err(ReconError::Line {
                            line,
                            message: format!(
                                "{n} columns; expected 3 (xyz), 6 (xyz + normal or colour) or 9"
                            ),
                        })
                    }
                };
                if matches!(l, Layout::XyzColor | Layout::XyzNormalColor) {
                    let c0 = if l == Layout::XyzColor { 3 } else { 6 };
                    float_colors = vals[c0..c0 + 3].iter().all(|v| *v <= 1.0)
                        && vals[c0..].iter().any(|v| v.fract() != 0.0);
                }
                layout = Some(l);
                l
            }
        };
        let want = match lay {
            Layout::Xyz => 3,
            Layout::XyzNormal | Layout::XyzColor => 6,
            Layout::XyzNormalColor => 9,
        };
        if vals.len() != want {
            return Err(ReconError::Line {
                line,
                message: format!("{} columns, the file's first point has {want}", vals.len()),
            });
        }
        pos.push(DVec3::new(vals[0], vals[1], vals[2]));
        match lay {
            Layout::Xyz => {}
            Layout::XyzNormal => nrm.push(DVec3::new(vals[3], vals[4], vals[5])),
            Layout::XyzColor => col.push([
                color_channel(vals[3], float_colors, line)?,
                color_channel(vals[4], float_colors, line)?,
                color_channel(vals[5], float_colors, line)?,
            ]),
            Layout::XyzNormalColor => {
                nrm.push(DVec3::new(vals[3], vals[4], vals[5]));
                col.push([
                    color_channel(vals[6], float_colors, line)?,
                    color_channel(vals[7], float_colors, line)?,
                    color_channel(vals[8], float_colors, line)?,
                ]);
            }
        }
    }
    let lay = layout.unwrap_or(Layout::Xyz);
    Ok(PointCloud {
        positions: pos,
        normals: matches!(lay, Layout::XyzNormal | Layout::XyzNormalColor).then_some(nrm),
        colors: matches!(lay, Layout::XyzColor | Layout::XyzNormalColor).then_some(col),
        labels: None,
    })
}

/// Format a cloud as ASCII XYZ (`x y z [nx ny nz] [r g b]`, shortest round-trip floats).
pub fn write_xyz(cloud: &PointCloud) -> Vec<u8> {
    let mut s = String::with_capacity(cloud.len() * 40);
    for i in 0..cloud.len() {
        let p = cloud.positions[i];
        let _ = write!(s, "{} {} {}", p.x, p.y, p.z);
        if let Some(n) = cloud.normals.as_ref().and_then(|v| v.get(i)) {
            let _ = write!(s, " {} {} {}", n.x, n.y, n.z);
        }
        if let Some(c) = cloud.colors.as_ref().and_then(|v| v.get(i)) {
            let _ = write!(s, " {} {} {}", c[0], c[1], c[2]);
        }
        s.push('\n');
    }
    s.into_bytes()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn six_columns_with_unit_vectors_are_normals() {
        let c = read_xyz(b"# comment\n1 2 3 0 0 1\n4 5 6 0.6 0.8 0\n").unwrap();
        assert_eq!(c.positions[1], DVec3::new(4.0, 5.0, 6.0));
        assert_eq!(c.normals.unwrap()[1], DVec3::new(0.6, 0.8, 0.0));
        assert!(c.colors.is_none());
    }

    #[test]
    fn six_columns_of_bytes_are_colours() {
        let c = read_xyz(b"1 2 3 255 0 10\n").unwrap();
        assert_eq!(c.colors.unwrap()[0], [255, 0, 10]);
    }

    #[test]
    fn bad_line_is_reported_with_its_number() {
        match read_xyz(b"1 2 3\n4 5\n") {
            Err(ReconError::Line { line: 2, .. }) => {}
            other => panic!("expected line 2 error, got {other:?}"),
        }
        match read_xyz(b"1 2 3\n\n4 five 6\n") {
            Err(ReconError::Line { line: 3, .. }) => {}
            other => panic!("expected line 3 error, got {other:?}"),
        }
    }

    #[test]
    fn write_then_read_round_trips_exactly() {
        let c = PointCloud {
            positions: vec![
                DVec3::new(0.1, -2.5e-7, 1234.5678901234),
                DVec3::new(1.0 / 3.0, 2.0, 3.0),
            ],
            normals: Some(vec![DVec3::Z, DVec3::new(0.6, 0.0, 0.8)]),
            colors: Some(vec![[1, 2, 3], [250, 251, 252]]),
            labels: None,
        };
        assert_eq!(read_xyz(&write_xyz(&c)).unwrap(), c);
    }
}
