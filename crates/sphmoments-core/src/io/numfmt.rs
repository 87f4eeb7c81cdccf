//! Number text for CSV output, without going through `std::fmt`.
//!
//! [`push_f64`] appends exactly the bytes `format!("{}", x)` writes (shortest round-trip digits,
//! never an exponent, no trailing `.0`, `-0` for negative zero, `NaN`, `inf`, `-inf`). The
//! digits come from `zmij` (Schubfach), laid out as `Display` lays out its own. The two pick
//! the same shortest digits except at an exact tie between two of them, which `zmij` rounds to
//! even and `Display` up; values where a tie is possible (an exact decimal expansion of at most
//! 18 significant digits with a fraction: 0.5, 0.125, …) go through `Display` itself.
//! `tests/io_numbers.rs` compares the result with `format!("{}", x)` on random bit patterns
//! and edge cases.

use std::io::Write;

/// Append `x` as `format!("{}", x)` writes it.
#[inline]
pub fn push_f64(out: &mut Vec<u8>, x: f64) {
    if !x.is_finite() || x == 0.0 || may_tie(x) {
        return display(out, x);
    }
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format_finite(x).as_bytes();
    let magnitude = x.abs();
    if (1e-4..1e15).contains(&magnitude) {
        // The shortest digits are within 1e-16 relative of x, so zmij writes them without an
        // exponent (it does for decimal exponents −5 to 15): `ddd.ddd`, `0.000ddd` or, for an
        // integer, `ddd.0`, which is Display's form less the `.0`. Deciding from x rather than
        // from the text spares reading back bytes just written.
        let len = text.len() - if is_integer(magnitude) { 2 } else { 0 };
        out.extend_from_slice(&text[..len]);
        return;
    }
    // an exponent, `e-5` to `e+308`, is within the last 5 bytes
    let tail = text.len().saturating_sub(5);
    match text[tail..].iter().position(|&c| c == b'e') {
        None => out.extend_from_slice(text.strip_suffix(b".0").unwrap_or(text)),
        Some(at) => scientific(out, &text[..tail + at], &text[tail + at + 1..]),
    }
}

/// True when the finite `x` is an integer (its lowest set mantissa bit weighs at least 1).
#[inline]
fn is_integer(x: f64) -> bool {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let mantissa = (bits & ((1 << 52) - 1)) | (1 << 52);
    biased != 0 && biased - 1075 + mantissa.trailing_zeros() as i32 >= 0
}

/// `format!("{}", x)` itself.
#[cold]
fn display(out: &mut Vec<u8>, x: f64) {
    let _ = write!(out, "{x}"); // writing to a Vec cannot fail
}

/// Lay out `zmij`'s `[-]d[.ddd]` × 10^`exp` (`exp` as `[+-]dd`) as `Display` does.
#[cold]
fn scientific(out: &mut Vec<u8>, mantissa: &[u8], exp: &[u8]) {
    let (negative, mantissa) = match mantissa.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, mantissa),
    };
    let (exp_negative, exp) = match exp.split_first() {
        Some((b'-', rest)) => (true, rest),
        Some((b'+', rest)) => (false, rest),
        _ => (false, exp),
    };
    let magnitude = exp
        .iter()
        .fold(0i32, |acc, &c| acc * 10 + i32::from(c - b'0'));
    // |x| = 0.D × 10^e with D the digits without the point
    let e = if exp_negative { -magnitude } else { magnitude } + 1;
    let mut digits = [0u8; 24];
    let mut n = 0;
    for &c in mantissa {
        if c.is_ascii_digit() && n < digits.len() {
            digits[n] = c;
            n += 1;
        }
    }
    while n > 1 && digits[n - 1] == b'0' {
        n -= 1;
    }
    if negative {
        out.push(b'-');
    }
    lay_out(out, &digits[..n], e);
}

/// Lay out 0.`digits` × 10^`e` as `Display` does (no exponent, no trailing fraction zeros).
fn lay_out(out: &mut Vec<u8>, digits: &[u8], e: i32) {
    let n = digits.len() as i32;
    if e <= 0 {
        out.extend_from_slice(b"0.");
        out.resize(out.len() + (-e) as usize, b'0');
        out.extend_from_slice(digits);
    } else if e < n {
        let (int, frac) = digits.split_at(e as usize);
        out.extend_from_slice(int);
        out.push(b'.');
        out.extend_from_slice(frac);
    } else {
        out.extend_from_slice(digits);
        out.resize(out.len() + (e - n) as usize, b'0');
    }
}

/// True when `x` (finite, non-zero) could lie exactly halfway between two shortest decimals.
///
/// With x = odd · 2^e2, a tie at the decimal digit of weight 10^p needs x = (10·D + 5) · 10^p,
/// so e2 = p, and both neighbours D, D + 1 inside the round-trip interval, 10^p ≤ ulp(x) ≤
/// 2^e2, so p < 0 (p = 0 leaves the neighbours on the excluded bounds of an odd integer). Then
/// x = odd · 5^k / 10^k with k = −e2 has the exact decimal digits of odd · 5^k, and a tie needs
/// at most 18 of them (one more than the at most 17 shortest digits).
#[inline]
fn may_tie(x: f64) -> bool {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (mantissa, e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), biased - 1075)
    };
    let tz = mantissa.trailing_zeros();
    let e2 = e + tz as i32;
    if !(-26..0).contains(&e2) {
        return false; // 5^27 alone has 19 digits
    }
    let odd = u128::from(mantissa >> tz);
    odd * 5u128.pow((-e2) as u32) < 1_000_000_000_000_000_000
}

/// Append `x` in decimal, as `format!("{}", x)` writes it.
#[inline]
pub fn push_u64(out: &mut Vec<u8>, x: u64) {
    let mut buffer = itoa::Buffer::new();
    out.extend_from_slice(buffer.format(x).as_bytes());
}
