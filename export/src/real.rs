//! Text form of reals for STEP and IGES: the shortest decimal that parses back to the same
//! `f64` (Rust's round-trip formatting, at most 17 significant digits), always with a decimal
//! point and an upper-case `E` exponent, as ISO 10303-21 and IGES 5.3 require (`5.`, `1.E-07`
//! is written `1.E-7`). Negative zero is written `0.` so output does not depend on the sign of
//! a computed zero.

/// Formats a finite real; callers reject non-finite values before writing.
pub fn fmt_real(x: f64) -> String {
    if x == 0.0 {
        return "0.".to_string();
    }
    let s = format!("{x:?}");
    let (mant, exp) = match s.find(['e', 'E']) {
        Some(i) => (&s[..i], Some(&s[i + 1..])),
        None => (s.as_str(), None),
    };
    let mut m = if mant.contains('.') {
        mant.to_string()
    } else {
        format!("{mant}.")
    };
    // "5.0" -> "5." (shorter, still a real).
    if m.ends_with(".0") {
        m.pop();
    }
    match exp {
        Some(e) => format!("{m}E{e}"),
        None => m,
    }
}

#[cfg(test)]
mod tests {
    use super::fmt_real;

    #[test]
    fn always_has_a_point_and_round_trips() {
        let cases = [
            0.0,
            -0.0,
            1.0,
            -2.5,
            1e-7,
            1.2246467991473532e-16,
            std::f64::consts::TAU,
            1e300,
            123456789.0,
            0.1,
        ];
        for x in cases {
            let s = fmt_real(x);
            assert!(s.contains('.'), "{s}");
            assert!(!s.contains('e'), "{s}");
            let back: f64 = s.replace("E", "e").parse().unwrap();
            assert_eq!(back, if x == 0.0 { 0.0 } else { x }, "{s}");
        }
        assert_eq!(fmt_real(5.0), "5.");
        assert_eq!(fmt_real(1e-7), "1.E-7");
        assert_eq!(fmt_real(-0.0), "0.");
        assert_eq!(fmt_real(0.25), "0.25");
    }
}
