//! How the paper report writes its numbers in prose: per cent, whole or
//! to a tenth, ranges that collapse when both ends read alike, halves. One
//! place for both of the report's writers (`paper`, `paper_flight_tests`),
//! so that a figure reads the same wherever it is quoted.

/// A percentage of the span.
pub(crate) fn pct(x: f64) -> String {
    format!("{:.1}", 100.0 * x)
}

/// A percentage, whole.
pub(crate) fn pct0(x: f64) -> String {
    format!("{:.0}", 100.0 * x)
}

/// `lo–hi`, or one figure when both read the same.
pub(crate) fn range(lo: String, hi: String) -> String {
    if lo == hi { lo } else { format!("{lo}–{hi}") }
}

/// The least and the greatest of `values`.
pub(crate) fn extent(values: impl IntoIterator<Item = f64>) -> [f64; 2] {
    (values.into_iter()).fold([f64::MAX, f64::MIN], |[lo, hi], v| [lo.min(v), hi.max(v)])
}

/// [`range`] of `values` each written by `write`.
pub(crate) fn range_of(values: impl IntoIterator<Item = f64>, write: fn(f64) -> String) -> String {
    let [lo, hi] = extent(values);
    range(write(lo), write(hi))
}

/// `x` in whole halves, by `to` (round, floor or ceil), as plainly as it
/// reads: 1.5, 4.
pub(crate) fn halves(x: f64, to: fn(f64) -> f64) -> String {
    format!("{}", to(2.0 * x) / 2.0)
}

/// Fails naming the first of `figures` that `prose` lacks (for the tests
/// of the paragraphs that write them).
#[cfg(test)]
pub(crate) fn writes(prose: &str, figures: &[&str]) {
    for f in figures {
        assert!(prose.contains(f), "{f:?} missing from:\n{prose}");
    }
}
