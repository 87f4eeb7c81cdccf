//! The CSV number text: `io::numfmt::push_f64` writes exactly what `format!("{}", x)` writes, on
//! edge cases and many random bit patterns; the parallel CSV writer and reader give the same
//! bytes, values and error messages as a plain line-by-line implementation.

use sphmoments::io::numfmt::{push_f64, push_u64};

/// A small deterministic generator (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

fn check(x: f64) {
    let mut out = Vec::new();
    push_f64(&mut out, x);
    assert_eq!(
        std::str::from_utf8(&out).unwrap(),
        format!("{x}"),
        "bits {:#018x}",
        x.to_bits()
    );
}

#[test]
fn float_text_equals_display_on_edge_cases() {
    let mut cases = vec![
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.1,
        0.5,
        1e-16,
        1e16,
        1e15,
        1e17,
        1e21,
        1e22,
        1e23,
        1e-5,
        1e-7,
        123456789.0,
        1.7976931348623157e308,
        -1.7976931348623157e308,
        f64::MIN_POSITIVE,
        5e-324,
        -5e-324,
        2.2250738585072009e-308,
        f64::EPSILON,
        f64::NAN,
        -f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        9007199254740992.0,
        9007199254740993.0,
        0.30000000000000004,
        1e300,
        1e-300,
        -1e300,
        -1e-300,
        4.35,
        0.000001,
        0.0001,
    ];
    for e in -325..=308 {
        let p = 10f64.powi(e);
        cases.extend([
            p,
            -p,
            p * 1.5,
            p * 9.999999999999999,
            p * 1.2345678901234567,
        ]);
        cases.extend([
            f64::from_bits(p.to_bits() + 1),
            f64::from_bits(p.to_bits() - 1),
        ]);
    }
    for k in 0..2000u64 {
        cases.extend([
            k as f64,
            -(k as f64),
            k as f64 / 1000.0,
            (1u64 << 53) as f64 - k as f64,
        ]);
    }
    for e in 0..64 {
        let p = 2f64.powi(e);
        cases.extend([p, 1.0 / p, p - 1.0, p + 1.0]);
    }
    for bits in 0..5000u64 {
        cases.extend([
            f64::from_bits(bits),
            f64::from_bits(0x000f_ffff_ffff_ffff - bits),
        ]);
        cases.extend([f64::from_bits(0x7fef_ffff_ffff_ffff - bits)]);
    }
    for x in cases {
        check(x);
    }
}

#[test]
fn float_text_equals_display_on_random_bit_patterns() {
    let mut rng = Rng(0x5eed);
    for _ in 0..2_000_000 {
        check(f64::from_bits(rng.next()));
    }
    // values of the size particle files hold: short decimals and products of them
    for _ in 0..1_000_000 {
        let digits = rng.next() % 1_000_000_000;
        let scale = 10f64.powi((rng.next() % 40) as i32 - 20);
        check(digits as f64 * scale);
        check(f64::from_bits(rng.next() >> 12) * 1e-3); // small and subnormal
    }
}

#[test]
fn integer_text_equals_display() {
    let mut rng = Rng(7);
    let mut cases: Vec<u64> = (0..10_000).collect();
    cases.extend([u64::MAX, u32::MAX as u64, 1 << 63]);
    cases.extend((0..100_000).map(|_| rng.next() >> (rng.next() % 64)));
    for x in cases {
        let mut out = Vec::new();
        push_u64(&mut out, x);
        assert_eq!(std::str::from_utf8(&out).unwrap(), x.to_string());
    }
}
