//! PCD, the Point Cloud Library's format, versions 0.5 to 0.7: an ASCII header (`FIELDS`,
//! `SIZE`, `TYPE`, `COUNT`, `WIDTH`, `HEIGHT`, `POINTS`, `DATA`) followed by `ascii`, `binary`
//! (row-major records) or `binary_compressed` data (two little-endian u32 sizes, then LZF data
//! that decompresses to the fields stored one after another, column-major).
//!
//! Recognised fields: `x y z`, `normal_x normal_y normal_z`, `rgb`/`rgba` (a packed 0x00RRGGBB
//! word stored as F or U) and `label`; other fields are skipped. The header is checked against
//! the data size before anything is decoded, so a lying header is an error at a byte offset.

use super::{lzf, text};
use crate::cloud::PointCloud;
use crate::error::{ReconError, Result};
use glam::DVec3;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    F,
    U,
    I,
}

#[derive(Clone, Debug)]
struct Field {
    name: String,
    size: usize,
    kind: Kind,
    count: usize,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Data {
    Ascii,
    Binary,
    Compressed,
}

struct Header {
    fields: Vec<Field>,
    points: usize,
    data: Data,
    /// Byte offset where the data starts; line number of the DATA line.
    data_offset: usize,
    data_line: usize,
}

/// Where each recognised attribute lives: (field index, element within the field).
#[derive(Default)]
struct Slots {
    xyz: [Option<usize>; 3],
    normal: [Option<usize>; 3],
    rgb: Option<usize>,
    label: Option<usize>,
}

fn line_err(line: usize, message: impl Into<String>) -> ReconError {
    ReconError::Line {
        line,
        message: message.into(),
    }
}

fn parse_header(bytes: &[u8]) -> Result<Header> {
    let mut names: Option<Vec<String>> = None;
    let mut sizes: Option<Vec<usize>> = None;
    let mut kinds: Option<Vec<Kind>> = None;
    let mut counts: Option<Vec<usize>> = None;
    let (mut width, mut height, mut points) = (None, None, None);
    let mut offset = 0usize;
    let mut line_no = 0usize;
    while offset < bytes.len() {
        line_no += 1;
        let end = bytes[offset..]
            .iter()
            .position(|b| *b == b'\n')
            .map_or(bytes.len(), |p| offset + p);
        let raw = &bytes[offset..end];
        let next = (end + 1).min(bytes.len());
        let s = std::str::from_utf8(raw)
            .map_err(|_| line_err(line_no, "header line is not text"))?
            .trim();
        offset = next;
        if s.is_empty() || s.starts_with('#') {
            continue;
        }
        let mut toks = s.split_whitespace();
        let key = toks.next().unwrap_or("").to_ascii_uppercase();
        let rest: Vec<&str> = toks.collect();
        let usizes = |v: &[&str]| -> Result<Vec<usize>> {
            v.iter()
                .map(|t| {
                    t.parse::<usize>()
                        .map_err(|_| line_err(line_no, format!("{t:?} is not a count")))
                })
                .collect()
        };
        match key.as_str() {
            "VERSION" | "VIEWPOINT" => {}
            "FIELDS" | "COLUMNS" => names = Some(rest.iter().map(|s| s.to_string()).collect()),
            "SIZE" => sizes = Some(usizes(&rest)?),
            "TYPE" => {
                kinds = Some(
                    rest.iter()
                        .map(|t| match *t {
                            "F" | "f" => Ok(Kind::F),
                            "U" | "u" => Ok(Kind::U),
                            "I" | "i" => Ok(Kind::I),
                            _ => Err(line_err(line_no, format!("unknown field type {t:?}"))),
                        })
                        .collect::<Result<_>>()?,
                )
            }
            "COUNT" => counts = Some(usizes(&rest)?),
            "WIDTH" => width = usizes(&rest)?.first().copied(),
            "HEIGHT" => height = usizes(&rest)?.first().copied(),
            "POINTS" => points = usizes(&rest)?.first().copied(),
            "DATA" => {
                let data = match rest.first().map(|s| s.to_ascii_lowercase()).as_deref() {
                    Some("ascii") => Data::Ascii,
                    Some("binary") => Data::Binary,
                    Some("binary_compressed") => Data::Compressed,
                    other => return Err(line_err(line_no, format!("unknown DATA kind {other:?}"))),
                };
                let names = names.ok_or_else(|| line_err(line_no, "DATA before FIELDS"))?;
                let n = names.len();
                let sizes = sizes.unwrap_or_else(|| vec![4; n]);
                let kinds = kinds.unwrap_or_else(|| vec![Kind::F; n]);
                let counts = counts.unwrap_or_else(|| vec![1; n]);
                if sizes.len() != n || kinds.len() != n || counts.len() != n {
                    return Err(line_err(
                        line_no,
                        format!(
                            "FIELDS has {n} entries but SIZE {}, TYPE {}, COUNT {}",
                            sizes.len(),
                            kinds.len(),
                            counts.len()
                        ),
                    ));
                }
                let mut fields = Vec::with_capacity(n);
                for i in 0..n {
                    let ok = match kinds[i] {
                        Kind::F => matches!(sizes[i], 4 | 8),
                        Kind::U | Kind::I => matches!(sizes[i], 1 | 2 | 4 | 8),
                    };
                    if !ok || counts[i] == 0 {
                        return Err(line_err(
                            line_no,
                            format!(
                                "field {} has unsupported size {} / count {}",
                                names[i], sizes[i], counts[i]
                            ),
                        ));
                    }
                    fields.push(Field {
                        name: names[i].clone(),
                        size: sizes[i],
                        kind: kinds[i],
                        count: counts[i],
                    });
                }
                let wh = match (width, height) {
                    (Some(w), Some(h)) => w.checked_mul(h),
                    (Some(w), None) => Some(w),
                    _ => None,
                };
                let points = match (points, wh) {
                    (Some(p), Some(wh)) if p != wh => {
                        return Err(line_err(
                            line_no,
                            format!("POINTS {p} disagrees with WIDTH x HEIGHT = {wh}"),
                        ))
                    }
                    (Some(p), _) => p,
                    (None, Some(wh)) => wh,
                    (None, None) => {
                        return Err(line_err(line_no, "header gives neither POINTS nor WIDTH"))
                    }
                };
                return Ok(Header {
                    fields,
                    points,
                    data,
                    data_offset: offset,
                    data_line: line_no,
                });
            }
            _ => return Err(line_err(line_no, format!("unknown header keyword {key:?}"))),
        }
    }
    Err(line_err(line_no.max(1), "header has no DATA line"))
}

fn slots(fields: &[Field]) -> Result<Slots> {
    let mut s = Slots::default();
    for (i, f) in fields.iter().enumerate() {
        match f.name.as_str() {
            "x" => s.xyz[0] = Some(i),
            "y" => s.xyz[1] = Some(i),
            "z" => s.xyz[2] = Some(i),
            "normal_x" | "nx" => s.normal[0] = Some(i),
            "normal_y" | "ny" => s.normal[1] = Some(i),
            "normal_z" | "nz" => s.normal[2] = Some(i),
            "rgb" | "rgba" if f.size == 4 => s.rgb = Some(i),
            "label" => s.label = Some(i),
            _ => {}
        }
    }
    if s.xyz.iter().any(Option::is_none) {
        return Err(ReconError::Line {
            line: 1,
            message: "PCD file has no x, y and z fields".into(),
        });
    }
    Ok(s)
}

/// Decode one scalar of a field from little-endian bytes.
fn scalar(b: &[u8], f: &Field) -> f64 {
    let mut a = [0u8; 8];
    a[..f.size].copy_from_slice(&b[..f.size]);
    match (f.kind, f.size) {
        (Kind::F, 4) => f32::from_le_bytes([a[0], a[1], a[2], a[3]]) as f64,
        (Kind::F, _) => f64::from_le_bytes(a),
        (Kind::U, _) => u64::from_le_bytes(a) as f64,
        (Kind::I, n) => {
            let shift = 64 - 8 * n as u32;
            ((i64::from_le_bytes(a) << shift) >> shift) as f64
        }
    }
}

fn packed_rgb(b: &[u8]) -> [u8; 3] {
    let v = u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    [(v >> 16) as u8, (v >> 8) as u8, v as u8]
}

struct Builder {
    pos: Vec<DVec3>,
    nrm: Option<Vec<DVec3>>,
    col: Option<Vec<[u8; 3]>>,
    lab: Option<Vec<u32>>,
}

impl Builder {
    fn new(s: &Slots, n: usize) -> Builder {
        let cap = n.min(1 << 24);
        Builder {
            pos: Vec::with_capacity(cap),
            nrm: s
                .normal
                .iter()
                .all(Option::is_some)
                .then(|| Vec::with_capacity(cap)),
            col: s.rgb.map(|_| Vec::with_capacity(cap)),
            lab: s.label.map(|_| Vec::with_capacity(cap)),
        }
    }
    fn finish(self) -> PointCloud {
        PointCloud {
            positions: self.pos,
            normals: self.nrm,
            colors: self.col,
            labels: self.lab,
        }
    }
}

/// Parse PCD bytes.
///
/// # Errors
/// [`ReconError::Line`] for a bad header or ASCII data line; [`ReconError::Byte`] when binary
/// data is shorter than the header promises or LZF data is corrupt.
pub fn read_pcd(bytes: &[u8]) -> Result<PointCloud> {
    let h = parse_header(bytes)?;
    let s = slots(&h.fields)?;
    let n = h.points;
    let mut b = Builder::new(&s, n);
    match h.data {
        Data::Ascii => read_ascii(bytes, &h, &s, &mut b)?,
        Data::Binary => {
            let rec: usize = h.fields.iter().map(|f| f.size * f.count).sum();
            let need = rec
                .checked_mul(n)
                .ok_or_else(|| line_err(h.data_line, "POINTS too large"))?;
            let data = &bytes[h.data_offset..];
            if data.len() < need {
                return Err(ReconError::Byte {
                    offset: bytes.len() as u64,
                    message: format!("binary data ends here; the header promises {n} points of {rec} bytes ({need} bytes from offset {})", h.data_offset),
                });
            }
            let offs: Vec<usize> = h
                .fields
                .iter()
                .scan(0, |o, f| {
                    let r = *o;
                    *o += f.size * f.count;
                    Some(r)
                })
                .collect();
            for r in data[..need].chunks_exact(rec.max(1)).take(n) {
                push_record(&mut b, &h.fields, &s, |fi| &r[offs[fi]..]);
            }
        }
        Data::Compressed => {
            let d0 = h.data_offset;
            let head = bytes.get(d0..d0 + 8).ok_or_else(|| ReconError::Byte {
                offset: bytes.len() as u64,
                message: "binary_compressed data lacks its two size words".into(),
            })?;
            let csize = u32::from_le_bytes([head[0], head[1], head[2], head[3]]) as usize;
            let usize_ = u32::from_le_bytes([head[4], head[5], head[6], head[7]]) as usize;
            let rec: usize = h.fields.iter().map(|f| f.size * f.count).sum();
            let need = rec
                .checked_mul(n)
                .ok_or_else(|| line_err(h.data_line, "POINTS too large"))?;
            if usize_ != need {
                return Err(ReconError::Byte {
                    offset: (d0 + 4) as u64,
                    message: format!("uncompressed size {usize_} disagrees with the header's {n} points of {rec} bytes ({need})"),
                });
            }
            let comp = bytes.get(d0 + 8..d0 + 8 + csize).ok_or_else(|| ReconError::Byte {
                offset: bytes.len() as u64,
                message: format!("compressed data ends here; the header promises {csize} bytes from offset {}", d0 + 8),
            })?;
            let raw = lzf::decompress(comp, need, (d0 + 8) as u64)?;
            // Column-major: field f occupies n * size * count bytes starting at col_off[f].
            let col_off: Vec<usize> = h
                .fields
                .iter()
                .scan(0, |o, f| {
                    let r = *o;
                    *o += f.size * f.count * n;
                    Some(r)
                })
                .collect();
            for i in 0..n {
                push_record(&mut b, &h.fields, &s, |fi| {
                    let f = &h.fields[fi];
                    &raw[col_off[fi] + i * f.size * f.count..]
                });
            }
        }
    }
    Ok(b.finish())
}

/// Append one point given a function from field index to that field's bytes for the point.
fn push_record<'a>(b: &mut Builder, fields: &[Field], s: &Slots, at: impl Fn(usize) -> &'a [u8]) {
    let get = |slot: Option<usize>| slot.map_or(f64::NAN, |fi| scalar(at(fi), &fields[fi]));
    b.pos
        .push(DVec3::new(get(s.xyz[0]), get(s.xyz[1]), get(s.xyz[2])));
    if let Some(v) = b.nrm.as_mut() {
        v.push(DVec3::new(
            get(s.normal[0]),
            get(s.normal[1]),
            get(s.normal[2]),
        ));
    }
    if let (Some(v), Some(fi)) = (b.col.as_mut(), s.rgb) {
        v.push(packed_rgb(at(fi)));
    }
    if let (Some(v), Some(fi)) = (b.lab.as_mut(), s.label) {
        v.push(get(Some(fi)) as u32);
    }
}

fn read_ascii(bytes: &[u8], h: &Header, s: &Slots, b: &mut Builder) -> Result<()> {
    let cols: Vec<usize> = h
        .fields
        .iter()
        .scan(0, |o, f| {
            let r = *o;
            *o += f.count;
            Some(r)
        })
        .collect();
    let total: usize = h.fields.iter().map(|f| f.count).sum();
    let mut got = 0usize;
    let mut last_line = h.data_line;
    for item in text::lines(&bytes[h.data_offset..]) {
        let (k, line_s) = item?;
        let line = h.data_line + k;
        last_line = line;
        let t = line_s.trim();
        if t.is_empty() {
            continue;
        }
        if got == h.points {
            return Err(line_err(
                line,
                format!("more data lines than the header's POINTS {}", h.points),
            ));
        }
        let toks: Vec<&str> = t.split_whitespace().collect();
        if toks.len() != total {
            return Err(line_err(
                line,
                format!("{} values, the header's fields need {total}", toks.len()),
            ));
        }
        let val = |fi: Option<usize>| -> Result<f64> {
            fi.map_or(Ok(f64::NAN), |fi| text::float(toks[cols[fi]], line))
        };
        b.pos
            .push(DVec3::new(val(s.xyz[0])?, val(s.xyz[1])?, val(s.xyz[2])?));
        if let Some(v) = b.nrm.as_mut() {
            v.push(DVec3::new(
                val(s.normal[0])?,
                val(s.normal[1])?,
                val(s.normal[2])?,
            ));
        }
        if let (Some(v), Some(fi)) = (b.col.as_mut(), s.rgb) {
            let tok = toks[cols[fi]];
            let word = if h.fields[fi].kind == Kind::F {
                (text::float(tok, line)? as f32).to_bits()
            } else {
                tok.parse::<u32>()
                    .map_err(|_| line_err(line, format!("{tok:?} is not a colour word")))?
            };
            v.push(packed_rgb(&word.to_le_bytes()));
        }
        if let (Some(v), Some(fi)) = (b.lab.as_mut(), s.label) {
            v.push(val(Some(fi))? as u32);
        }
        got += 1;
    }
    if got != h.points {
        return Err(line_err(
            last_line,
            format!(
                "file ends after {got} points; the header promises {}",
                h.points
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(data: &str, points: usize) -> String {
        format!("VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH {points}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {points}\nDATA {data}\n")
    }

    fn binary_fixture() -> Vec<u8> {
        let mut b = header("binary", 2).into_bytes();
        for (p, c) in [
            ([1.0f32, 2.0, 3.0], 0x00ff8040u32),
            ([-1.5, 0.25, 8.0], 0x00010203),
        ] {
            for v in p {
                b.extend_from_slice(&v.to_le_bytes());
            }
            b.extend_from_slice(&c.to_le_bytes());
        }
        b
    }

    #[test]
    fn binary_records_decode_positions_and_packed_colour() {
        let c = read_pcd(&binary_fixture()).unwrap();
        assert_eq!(
            c.positions,
            vec![DVec3::new(1.0, 2.0, 3.0), DVec3::new(-1.5, 0.25, 8.0)]
        );
        assert_eq!(c.colors.unwrap(), vec![[0xff, 0x80, 0x40], [1, 2, 3]]);
    }

    #[test]
    fn header_that_promises_more_points_than_the_data_holds_is_a_byte_error() {
        let mut b = binary_fixture();
        let text = String::from_utf8_lossy(&b)
            .replace("WIDTH 2", "WIDTH 3")
            .replace("POINTS 2", "POINTS 3");
        b = text.into_bytes();
        let len = b.len() as u64;
        match read_pcd(&b) {
            Err(ReconError::Byte { offset, .. }) => assert_eq!(offset, len),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn points_disagreeing_with_width_is_a_line_error() {
        let t = header("ascii", 2).replace("POINTS 2", "POINTS 5") + "1 2 3 0\n4 5 6 0\n";
        assert!(matches!(
            read_pcd(t.as_bytes()),
            Err(ReconError::Line { line: 10, .. })
        ));
    }

    #[test]
    fn ascii_short_file_names_the_last_line() {
        let t = header("ascii", 3) + "1 2 3 0\n4 5 6 0\n";
        assert!(matches!(
            read_pcd(t.as_bytes()),
            Err(ReconError::Line { .. })
        ));
    }

    #[test]
    fn compressed_column_major_data_round_trips_through_a_literal_only_stream() {
        // Column-major payload for 2 points x,y,z,rgb, LZF-encoded as literal runs only.
        let pts = [[1.0f32, 2.0, 3.0], [4.0, 5.0, 6.0]];
        let rgb = [0x00102030u32, 0x00405060];
        let mut raw = Vec::new();
        for k in 0..3 {
            for p in &pts {
                raw.extend_from_slice(&p[k].to_le_bytes());
            }
        }
        for c in rgb {
            raw.extend_from_slice(&c.to_le_bytes());
        }
        let mut comp = Vec::new();
        for chunk in raw.chunks(32) {
            comp.push((chunk.len() - 1) as u8);
            comp.extend_from_slice(chunk);
        }
        let mut b = header("binary_compressed", 2).into_bytes();
        b.extend_from_slice(&(comp.len() as u32).to_le_bytes());
        b.extend_from_slice(&(raw.len() as u32).to_le_bytes());
        b.extend_from_slice(&comp);
        let c = read_pcd(&b).unwrap();
        assert_eq!(c.positions[1], DVec3::new(4.0, 5.0, 6.0));
        assert_eq!(c.colors.unwrap()[0], [0x10, 0x20, 0x30]);
        // Truncating the compressed block is a byte error, not a panic.
        assert!(matches!(
            read_pcd(&b[..b.len() - 5]),
            Err(ReconError::Byte { .. })
        ));
    }

    #[test]
    fn signed_scalars_sign_extend() {
        let f = Field {
            name: "v".into(),
            size: 2,
            kind: Kind::I,
            count: 1,
        };
        assert_eq!(scalar(&(-300i16).to_le_bytes(), &f), -300.0);
    }
}
