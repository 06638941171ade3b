//! Numbers as a reader reads them: a fixed number of decimals, and no
//! negative zero where round-off leaves −1e-17 of a value that is zero
//! (plots' tick labels, the CLI's tables).

/// `v` with `decimals` decimals, a leading `+` on positive values when
/// `signed`, and a value that rounds to zero shown as an unsigned zero.
pub fn fixed(v: f64, decimals: usize, signed: bool) -> String {
    let v = if format!("{v:.decimals$}").parse::<f64>().is_ok_and(|x| x == 0.0) {
        0.0
    } else {
        v
    };
    if signed {
        format!("{v:+.decimals$}")
    } else {
        format!("{v:.decimals$}")
    }
}

#[cfg(test)]
mod tests {
    use super::fixed;

    #[test]
    fn round_off_zeros_lose_their_sign_and_the_rest_keep_it() {
        assert_eq!(fixed(-1e-12, 3, true), "+0.000");
        assert_eq!(fixed(-0.0, 0, false), "0");
        assert_eq!(fixed(-0.0004, 3, false), "0.000");
        assert_eq!(fixed(-0.0006, 3, true), "-0.001");
        assert_eq!(fixed(2.5, 3, true), "+2.500");
        assert_eq!(fixed(1.0, 1, false), "1.0");
    }
}
