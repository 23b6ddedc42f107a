//! Numbers as Sea-Bird writes them: a check that a field looks numeric and an exact fast parser.

/// Whether a token looks like a number Sea-Bird writes (digits, sign, point, exponent).
pub(super) fn numeric_bytes(tok: &[u8]) -> bool {
    !tok.is_empty()
        && tok
            .iter()
            .all(|b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E'))
        && tok.iter().any(u8::is_ascii_digit)
}

/// Exact powers of ten representable in f64 (10^0 .. 10^22).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Fast path for the decimals Sea-Bird writes (`-12.345`, `1.3097e-10`): the digits as an
/// integer below 2^53 times or divided by an exact power of ten ≤ 10^22 — one correctly
/// rounded operation, so the result equals `str::parse` (Clinger 1990). None: use the slow path.
fn fast_number(tok: &[u8]) -> Option<f64> {
    let (neg, rest) = match tok.first()? {
        b'-' => (true, &tok[1..]),
        b'+' => (false, &tok[1..]),
        _ => (false, tok),
    };
    let (mut mant, mut digits, mut frac, mut dot, mut i) = (0u64, 0u32, 0i32, false, 0usize);
    while let Some(&b) = rest.get(i) {
        if b.is_ascii_digit() {
            if digits >= 18 {
                return None;
            }
            mant = mant * 10 + u64::from(b - b'0');
            digits += 1;
            if dot {
                frac += 1;
            }
        } else if b == b'.' && !dot {
            dot = true;
        } else {
            break;
        }
        i += 1;
    }
    if digits == 0 {
        return None;
    }
    let mut exp = 0i32;
    if let Some(&b) = rest.get(i) {
        if b != b'e' && b != b'E' {
            return None;
        }
        i += 1;
        let eneg = match rest.get(i) {
            Some(b'-') => {
                i += 1;
                true
            }
            Some(b'+') => {
                i += 1;
                false
            }
            _ => false,
        };
        let start = i;
        while let Some(&d) = rest.get(i) {
            if !d.is_ascii_digit() || i - start >= 3 {
                return None;
            }
            exp = exp * 10 + i32::from(d - b'0');
            i += 1;
        }
        if i == start {
            return None;
        }
        if eneg {
            exp = -exp;
        }
    }
    if mant >= 1 << 53 {
        return None;
    }
    let m = mant as f64;
    let e = exp - frac;
    let v = match usize::try_from(e.unsigned_abs()) {
        Ok(k) if k < POW10.len() => {
            if e >= 0 {
                m * POW10[k]
            } else {
                m / POW10[k]
            }
        }
        _ => return None,
    };
    Some(if neg { -v } else { v })
}

/// A number from a field: the fast path, else the standard parser.
pub(super) fn number(tok: &[u8]) -> Option<f64> {
    fast_number(tok).or_else(|| std::str::from_utf8(tok).ok()?.parse::<f64>().ok())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_numbers_equal_the_standard_parser() {
        let cases = [
            "0",
            "-0.695",
            "2346.504",
            "1.3097e-10",
            "0.000e+00",
            "-9.990e-29",
            "2.7658e+03",
            "98.66",
            "+1.5",
            "5000.000",
            "0.0416667",
            "123456789.012345",
            "1e22",
            "1e-22",
            "-5507.15344",
            "20605",
            "1.",
            ".5",
        ];
        for c in cases {
            let want: f64 = c.parse().expect("std parses");
            assert_eq!(number(c.as_bytes()), Some(want), "{c}");
        }
        for bad in ["", "-", "1e", "1.2.3", "abc", "1e+", "--1"] {
            assert_eq!(number(bad.as_bytes()), None, "{bad}");
        }
        // Outside the fast path: the standard parser still answers.
        assert_eq!(number(b"1e300"), Some(1e300));
        assert_eq!(
            number(b"12345678901234567890"),
            Some(12345678901234567890.0)
        );
    }
}
