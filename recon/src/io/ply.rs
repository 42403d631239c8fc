//! PLY reading and writing through the `ply-rs-bw` crate (the maintained fork; the original
//! `ply-rs` is unmaintained). Vertex properties may come in any order and any scalar type;
//! recognised names are `x y z`, `nx ny nz` (or `normal_x...`), `red green blue` (or `r g b`,
//! `diffuse_*`) and `label`. Before parsing a binary file the expected size of every element
//! up to `vertex` is checked against the file length, so a truncated file is reported at the
//! byte offset where it ends.

use crate::cloud::PointCloud;
use crate::error::{ReconError, Result};
use glam::DVec3;
use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{
    Addable, DefaultElement, ElementDef, Encoding, Header, Ply, PropertyAccess,
    PropertyAccessResult, PropertyDef, PropertyType, ScalarType,
};
use ply_rs_bw::writer::Writer;

/// PLY encodings the writer produces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlyEncoding {
    /// Text.
    Ascii,
    /// Little-endian binary (the usual choice: compact and fast).
    BinaryLittleEndian,
}

/// One vertex as the parser fills it (NaN for missing coordinates).
#[derive(Clone, Debug)]
struct Vertex {
    p: [f64; 3],
    n: [f64; 3],
    c: [u8; 3],
    label: u32,
    has: u8,
}

const HAS_N: u8 = 1;
const HAS_C: u8 = 2;
const HAS_L: u8 = 4;

impl Vertex {
    fn set(&mut self, name: &str, v: f64, is_int: bool) -> PropertyAccessResult {
        let chan = |v: f64| {
            if is_int {
                v.clamp(0.0, 255.0) as u8
            } else {
                (v.clamp(0.0, 1.0) * 255.0).round() as u8
            }
        };
        match name {
            "x" => self.p[0] = v,
            "y" => self.p[1] = v,
            "z" => self.p[2] = v,
            "nx" | "normal_x" => {
                self.n[0] = v;
                self.has |= HAS_N
            }
            "ny" | "normal_y" => {
                self.n[1] = v;
                self.has |= HAS_N
            }
            "nz" | "normal_z" => {
                self.n[2] = v;
                self.has |= HAS_N
            }
            "red" | "r" | "diffuse_red" => {
                self.c[0] = chan(v);
                self.has |= HAS_C
            }
            "green" | "g" | "diffuse_green" => {
                self.c[1] = chan(v);
                self.has |= HAS_C
            }
            "blue" | "b" | "diffuse_blue" => {
                self.c[2] = chan(v);
                self.has |= HAS_C
            }
            "label" => {
                self.label = v as u32;
                self.has |= HAS_L
            }
            _ => return PropertyAccessResult::Ignored,
        }
        PropertyAccessResult::Set
    }
}

impl PropertyAccess for Vertex {
    fn new() -> Self {
        Vertex {
            p: [f64::NAN; 3],
            n: [0.0; 3],
            c: [0; 3],
            label: 0,
            has: 0,
        }
    }
    fn set_char(&mut self, k: &str, v: i8) -> PropertyAccessResult {
        self.set(k, v as f64, true)
    }
    fn set_uchar(&mut self, k: &str, v: u8) -> PropertyAccessResult {
        self.set(k, v as f64, true)
    }
    fn set_short(&mut self, k: &str, v: i16) -> PropertyAccessResult {
        self.set(k, v as f64, true)
    }
    fn set_ushort(&mut self, k: &str, v: u16) -> PropertyAccessResult {
        self.set(k, v as f64, true)
    }
    fn set_int(&mut self, k: &str, v: i32) -> PropertyAccessResult {
        self.set(k, v as f64, true)
    }
    fn set_uint(&mut self, k: &str, v: u32) -> PropertyAccessResult {
        self.set(k, v as f64, true)
    }
    fn set_float(&mut self, k: &str, v: f32) -> PropertyAccessResult {
        self.set(k, v as f64, false)
    }
    fn set_double(&mut self, k: &str, v: f64) -> PropertyAccessResult {
        self.set(k, v, false)
    }
    fn get_double(&self, k: &str) -> Option<f64> {
        match k {
            "x" => Some(self.p[0]),
            "y" => Some(self.p[1]),
            "z" => Some(self.p[2]),
            "nx" => Some(self.n[0]),
            "ny" => Some(self.n[1]),
            "nz" => Some(self.n[2]),
            _ => None,
        }
    }
    fn get_uchar(&self, k: &str) -> Option<u8> {
        match k {
            "red" => Some(self.c[0]),
            "green" => Some(self.c[1]),
            "blue" => Some(self.c[2]),
            _ => None,
        }
    }
    fn get_uint(&self, k: &str) -> Option<u32> {
        (k == "label").then_some(self.label)
    }
}

fn ply_err(e: ply_rs_bw::parser::ParseError) -> ReconError {
    ReconError::Ply {
        line: e.line(),
        message: e.to_string(),
    }
}

fn scalar_size(t: &ScalarType) -> usize {
    match t {
        ScalarType::Char | ScalarType::UChar => 1,
        ScalarType::Short | ScalarType::UShort => 2,
        ScalarType::Int | ScalarType::UInt | ScalarType::Float => 4,
        ScalarType::Double => 8,
    }
}

/// For a binary file whose elements up to `vertex` have only scalar properties, check the file
/// is long enough; report the offset where it ends otherwise.
fn check_binary_length(header: &Header, header_len: usize, file_len: usize) -> Result<()> {
    let mut need = header_len;
    for (name, el) in &header.elements {
        let mut rec = 0usize;
        for (_, p) in &el.properties {
            match &p.data_type {
                PropertyType::Scalar(t) => rec += scalar_size(t),
                PropertyType::List(..) => return Ok(()), // variable size: the parser checks
            }
        }
        need = rec
            .checked_mul(el.count)
            .and_then(|b| need.checked_add(b))
            .unwrap_or(usize::MAX);
        if name == "vertex" {
            break;
        }
    }
    if file_len < need {
        return Err(ReconError::Byte {
            offset: file_len as u64,
            message: format!("binary PLY ends here; its header needs {need} bytes"),
        });
    }
    Ok(())
}

/// Parse PLY bytes (ASCII or binary); only the `vertex` element is kept.
///
/// # Errors
/// [`ReconError::Ply`] from the parser, [`ReconError::Byte`] for a truncated binary file,
/// [`ReconError::Line`] when there is no `vertex` element with `x y z`.
pub fn read_ply(bytes: &[u8]) -> Result<PointCloud> {
    let mut reader = Reader::new(std::io::BufReader::new(bytes));
    let vparser = Parser::<Vertex>::new();
    let header = vparser.read_header(&mut reader).map_err(ply_err)?;
    if header.encoding != Encoding::Ascii {
        let consumed = bytes.len() - reader.get_ref().buffer().len() - remaining(&reader);
        check_binary_length(&header, consumed, bytes.len())?;
    }
    let vdef = header
        .elements
        .get("vertex")
        .ok_or_else(|| ReconError::Line {
            line: 1,
            message: "PLY has no vertex element".into(),
        })?;
    for axis in ["x", "y", "z"] {
        if !vdef.properties.contains_key(axis) {
            return Err(ReconError::Line {
                line: 1,
                message: format!("PLY vertex element has no {axis} property"),
            });
        }
    }
    let other = Parser::<DefaultElement>::new();
    let mut verts = Vec::new();
    for (name, el) in &header.elements {
        if name == "vertex" {
            verts = vparser
                .read_payload_for_element(&mut reader, el, &header)
                .map_err(ply_err)?;
            break;
        }
        other
            .read_payload_for_element(&mut reader, el, &header)
            .map_err(ply_err)?;
    }
    let has = verts
        .iter()
        .fold(if verts.is_empty() { 0 } else { 0xff }, |a, v| a & v.has);
    Ok(PointCloud {
        positions: verts.iter().map(|v| DVec3::from_array(v.p)).collect(),
        normals: (has & HAS_N != 0).then(|| verts.iter().map(|v| DVec3::from_array(v.n)).collect()),
        colors: (has & HAS_C != 0).then(|| verts.iter().map(|v| v.c).collect()),
        labels: (has & HAS_L != 0).then(|| verts.iter().map(|v| v.label).collect()),
    })
}

/// Bytes of the underlying slice not yet pulled into the BufReader.
fn remaining(reader: &Reader<std::io::BufReader<&[u8]>>) -> usize {
    reader.get_ref().get_ref().len()
}

/// Format a cloud as PLY: `x y z` (double), `nx ny nz` (double) when the cloud has normals,
/// `red green blue` (uchar) when it has colours, `label` (uint) when it has labels.
///
/// # Errors
/// [`ReconError::Internal`] if the PLY writer rejects the data (a bug).
pub fn write_ply(cloud: &PointCloud, encoding: PlyEncoding) -> Result<Vec<u8>> {
    cloud.validate()?;
    let mut ply = Ply::<Vertex>::new();
    ply.header.encoding = match encoding {
        PlyEncoding::Ascii => Encoding::Ascii,
        PlyEncoding::BinaryLittleEndian => Encoding::BinaryLittleEndian,
    };
    ply.header.comments.push("written by recad".into());
    let mut el = ElementDef::new("vertex".into());
    let mut add = |n: &str, t: ScalarType| {
        el.properties
            .add(PropertyDef::new(n.into(), PropertyType::Scalar(t)))
    };
    for n in ["x", "y", "z"] {
        add(n, ScalarType::Double);
    }
    if cloud.normals.is_some() {
        for n in ["nx", "ny", "nz"] {
            add(n, ScalarType::Double);
        }
    }
    if cloud.colors.is_some() {
        for n in ["red", "green", "blue"] {
            add(n, ScalarType::UChar);
        }
    }
    if cloud.labels.is_some() {
        add("label", ScalarType::UInt);
    }
    el.count = cloud.len();
    ply.header.elements.add(el);
    let verts: Vec<Vertex> = (0..cloud.len())
        .map(|i| Vertex {
            p: cloud.positions[i].to_array(),
            n: cloud.normals.as_ref().map_or([0.0; 3], |v| v[i].to_array()),
            c: cloud.colors.as_ref().map_or([0; 3], |v| v[i]),
            label: cloud.labels.as_ref().map_or(0, |v| v[i]),
            has: 0,
        })
        .collect();
    ply.payload.insert("vertex".into(), verts);
    let mut out = Vec::with_capacity(cloud.len() * 60 + 256);
    Writer::new()
        .write_ply_unchecked(&mut out, &ply)
        .map_err(|e| ReconError::Internal(format!("PLY writer: {e}")))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cloud() -> PointCloud {
        PointCloud {
            positions: vec![DVec3::new(1.0, 2.0, 3.0), DVec3::new(-0.1, 1e-9, 12345.678)],
            normals: Some(vec![DVec3::Z, DVec3::X]),
            colors: Some(vec![[1, 2, 3], [200, 100, 0]]),
            labels: Some(vec![7, 9]),
        }
    }

    #[test]
    fn binary_and_ascii_round_trip() {
        let c = cloud();
        assert_eq!(
            read_ply(&write_ply(&c, PlyEncoding::BinaryLittleEndian).unwrap()).unwrap(),
            c
        );
        assert_eq!(
            read_ply(&write_ply(&c, PlyEncoding::Ascii).unwrap()).unwrap(),
            c
        );
    }

    #[test]
    fn any_property_order_and_float_types() {
        let t = "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nelement vertex 2\nproperty uchar red\nproperty float z\nproperty uchar green\nproperty float y\nproperty uchar blue\nproperty float x\nend_header\n3 0 1 0\n10 3 20 2 30 1\n40 6 50 5 60 4\n";
        let c = read_ply(t.as_bytes()).unwrap();
        assert_eq!(
            c.positions,
            vec![DVec3::new(1.0, 2.0, 3.0), DVec3::new(4.0, 5.0, 6.0)]
        );
        assert_eq!(c.colors.unwrap(), vec![[10, 20, 30], [40, 50, 60]]);
    }

    #[test]
    fn truncated_binary_is_a_byte_error_at_the_end_of_file() {
        let b = write_ply(&cloud(), PlyEncoding::BinaryLittleEndian).unwrap();
        let cut = &b[..b.len() - 7];
        match read_ply(cut) {
            Err(ReconError::Byte { offset, .. }) => assert_eq!(offset, cut.len() as u64),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn missing_coordinate_is_an_error() {
        let t = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n";
        assert!(matches!(
            read_ply(t.as_bytes()),
            Err(ReconError::Line { .. })
        ));
    }
}
