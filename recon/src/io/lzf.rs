//! LZF decompression (the format of liblzf, used by PCD `binary_compressed`).
//!
//! The `lzf` crate on crates.io is marked deprecated, so this is a small decoder written from
//! the format description: a control byte below 32 starts a literal run of `ctrl + 1` bytes;
//! otherwise its top three bits give a back-reference length (7 means "add the next byte"),
//! plus 2, and its low five bits with the next byte give the distance back minus one. Every
//! read and write is bounds-checked, so a corrupt stream is an error, never a panic.

use crate::error::{ReconError, Result};

/// Decompress `input` into exactly `expected_len` bytes.
///
/// `base_offset` is the byte offset of `input` inside the file, used in error messages.
///
/// # Errors
/// [`ReconError::Byte`] when the stream is truncated, refers before the start of the output,
/// or does not produce exactly `expected_len` bytes.
pub fn decompress(input: &[u8], expected_len: usize, base_offset: u64) -> Result<Vec<u8>> {
    let err = |at: usize, message: String| ReconError::Byte {
        offset: base_offset + at as u64,
        message,
    };
    let mut out: Vec<u8> = Vec::with_capacity(expected_len);
    let mut ip = 0usize;
    while ip < input.len() {
        let ctrl = input[ip] as usize;
        let at = ip;
        ip += 1;
        if ctrl < 32 {
            let len = ctrl + 1;
            let src = input.get(ip..ip + len).ok_or_else(|| {
                err(
                    at,
                    format!("LZF literal run of {len} bytes runs past the end of the data"),
                )
            })?;
            if out.len() + len > expected_len {
                return Err(err(
                    at,
                    format!("LZF output exceeds the declared {expected_len} bytes"),
                ));
            }
            out.extend_from_slice(src);
            ip += len;
        } else {
            let mut len = ctrl >> 5;
            if len == 7 {
                len += *input
                    .get(ip)
                    .ok_or_else(|| err(at, "LZF back-reference length is truncated".into()))?
                    as usize;
                ip += 1;
            }
            len += 2;
            let low = *input
                .get(ip)
                .ok_or_else(|| err(at, "LZF back-reference distance is truncated".into()))?
                as usize;
            ip += 1;
            let dist = ((ctrl & 0x1f) << 8) + low + 1;
            if dist > out.len() {
                return Err(err(
                    at,
                    format!("LZF back-reference {dist} bytes before the start of the output"),
                ));
            }
            if out.len() + len > expected_len {
                return Err(err(
                    at,
                    format!("LZF output exceeds the declared {expected_len} bytes"),
                ));
            }
            let start = out.len() - dist;
            for k in 0..len {
                let b = out[start + k];
                out.push(b);
            }
        }
    }
    if out.len() != expected_len {
        return Err(err(
            input.len(),
            format!(
                "LZF data gives {} bytes, the header declares {expected_len}",
                out.len()
            ),
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literal_and_overlapping_back_reference() {
        // "abc" as a literal run, then a back-reference of length 7 (ctrl len 5) at distance 3:
        // the copy overlaps its own output and repeats "abc".
        let stream = [2u8, b'a', b'b', b'c', (5 << 5) as u8, 2];
        assert_eq!(decompress(&stream, 10, 0).unwrap(), b"abcabcabca");
    }

    #[test]
    fn long_back_reference_uses_the_extra_length_byte() {
        // Literal 'x', then len = 7 + 3 + 2 = 12 copies at distance 1.
        let stream = [0u8, b'x', 7 << 5, 3, 0];
        assert_eq!(decompress(&stream, 13, 0).unwrap(), vec![b'x'; 13]);
    }

    #[test]
    fn corrupt_streams_are_errors_with_offsets() {
        // Literal run that claims 4 bytes but only 2 follow.
        match decompress(&[3u8, 1, 2], 4, 100) {
            Err(ReconError::Byte { offset: 100, .. }) => {}
            other => panic!("{other:?}"),
        }
        // Back-reference before the start.
        assert!(matches!(
            decompress(&[0u8, 1, 1 << 5, 5], 4, 0),
            Err(ReconError::Byte { offset: 2, .. })
        ));
        // Output shorter than declared.
        assert!(matches!(
            decompress(&[0u8, 1], 2, 0),
            Err(ReconError::Byte { .. })
        ));
        // Output longer than declared.
        assert!(matches!(
            decompress(&[1u8, 1, 2], 1, 0),
            Err(ReconError::Byte { .. })
        ));
    }
}
