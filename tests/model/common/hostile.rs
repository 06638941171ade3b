//! Strategies for hostile input, shared by the `no_panic` tests of both
//! crates (included by path; each uses a part).
#![allow(dead_code)]

use proptest::prelude::*;

/// A bounded number of cases, so that CI stays short.
pub fn cases(n: u32) -> ProptestConfig {
    ProptestConfig {
        cases: n,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Numbers a hostile scene or pose would carry: zero, the extremes and the
/// non-finite.
pub fn special() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(1e-300),
        Just(-1e300),
        Just(f64::MAX),
        Just(f64::NAN),
        Just(f64::INFINITY),
    ]
}

/// An ordinary number of `range` nine times in ten, else a special one.
pub fn number_in(range: std::ops::Range<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![9 => range, 1 => special()]
}

pub fn number() -> impl Strategy<Value = f64> {
    number_in(-50.0..50.0)
}
