//! Numbers for text: the one formatter of the text reports (`tetherdyn`'s stdout) and of the
//! analyses' notes that reach them. Compact at every scale (scientific notation instead of
//! hundreds of digits for 1e300, significant digits instead of `0.000` for 1e-7) and never `-0`.
//! Files meant for machines (CSV, JSON) do not use it: they keep the round-trip precision.

/// Largest magnitude the text reports print in fixed notation; from it on, scientific notation.
const FIXED_MAX: f64 = 1e6;
/// Smallest magnitude [`sig`] and [`short`] print in fixed notation; below it, scientific.
const FIXED_MIN: f64 = 1e-3;

/// A number for the text reports with `decimals` decimals, like `{:.N}`, but compact: from 1e6
/// on it is printed in scientific notation (at least 4 significant digits, at most 7) instead of
/// hundreds of digits, and a value that rounds to zero prints as zero without a sign (`0.00`,
/// never `-0.00`). `decimals` is the absolute resolution the report wants (percentages, angles,
/// altitudes); a quantity whose scale is free (a force, a nondimensional number) takes [`sig`].
/// NaN and the infinities print as `NaN`, `inf`, `-inf`.
pub fn num(x: f64, decimals: usize) -> String {
    if !x.is_finite() {
        return non_finite(x);
    }
    if x.abs() >= FIXED_MAX {
        return scientific(x, decimals.clamp(3, 6));
    }
    let s = format!("{x:.decimals$}");
    if s.starts_with('-') && s.bytes().all(|b| matches!(b, b'-' | b'0' | b'.')) {
        return s[1..].to_string();
    }
    // Rounding can carry up to FIXED_MAX (999999.996 at 2 decimals): keep the notation's promise.
    if s.trim_start_matches('-')
        .split('.')
        .next()
        .is_some_and(|i| i.len() > 6)
    {
        return scientific(x, decimals.clamp(3, 6));
    }
    s
}

/// A number for the text reports with `digits` significant digits (at least 1): fixed notation
/// for magnitudes in [1e-3, 1e6) (`17.50`, `0.001642`, `123457`), scientific notation outside it
/// (`1.235e6`, `-4.200e-12`); zero prints as `0`, never `-0`. NaN and the infinities print as
/// `NaN`, `inf`, `-inf`.
pub fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return non_finite(x);
    }
    let digits = digits.max(1);
    if x == 0.0 {
        return "0".into();
    }
    let e = format!("{x:.*e}", digits - 1);
    let exp: i32 = e.rsplit_once('e').and_then(|(_, p)| p.parse().ok()).unwrap_or(0);
    // The exponent after rounding to `digits` (999.96 at 4 digits is 1000), against the decades
    // of [FIXED_MIN, FIXED_MAX).
    if !(-3..6).contains(&exp) {
        return e;
    }
    let decimals = (digits as i32 - 1 - exp).max(0) as usize;
    format!("{x:.decimals$}")
}

/// A physical quantity for the text reports: [`num`] with `decimals` decimals where that shows at
/// least `digits` significant digits (`2850.000 m`, `8.003 m` at 3 decimals and 3 digits), else
/// [`sig`] with `digits` digits (`0.0123 m`, `1.00e-7 m`), so that a small value keeps its digits
/// instead of printing as `0.000`.
pub fn num_sig(x: f64, decimals: usize, digits: usize) -> String {
    let s = num(x, decimals);
    let shown = s
        .bytes()
        .skip_while(|b| matches!(b, b'-' | b'0' | b'.'))
        .take_while(|b| *b != b'e')
        .filter(u8::is_ascii_digit)
        .count();
    if x == 0.0 || s.contains('e') || shown >= digits {
        s
    } else {
        sig(x, digits)
    }
}

/// [`num`] with a sign always (`+0.44`, `-2.12`, `+0.00` for zero and values that round to it).
pub fn signed(x: f64, decimals: usize) -> String {
    let s = num(x, decimals);
    if s.starts_with('-') || x.is_nan() {
        s
    } else {
        format!("+{s}")
    }
}

/// A number for a label or a one-line summary: [`num`] with up to 4 decimals and [`sig`] with up
/// to 5 significant digits outside [1e-3, 1e6), trailing zeros dropped (`17.5`, `75`, `1e11`,
/// `2.5e-7`).
pub fn short(x: f64) -> String {
    let s = if x != 0.0 && x.is_finite() && !(FIXED_MIN..FIXED_MAX).contains(&x.abs()) {
        sig(x, 5)
    } else {
        num(x, 4)
    };
    trim_zeros(&s)
}

/// [`sig`] with the trailing zeros of its decimals dropped (`0.003`, `1.234567e-3` at 7 digits,
/// `2e-300`): a coefficient whose digits matter but not its width.
pub fn sig_trimmed(x: f64, digits: usize) -> String {
    trim_zeros(&sig(x, digits))
}

/// Drops the trailing zeros of a number's decimals (and the point when none is left), in fixed or
/// scientific notation: `17.5000` is `17.5`, `1.0000e11` is `1e11`.
fn trim_zeros(s: &str) -> String {
    let (m, e) = match s.split_once('e') {
        Some((m, e)) => (m, Some(e)),
        None => (s, None),
    };
    let m = if m.contains('.') {
        m.trim_end_matches('0').trim_end_matches('.')
    } else {
        m
    };
    match e {
        Some(e) => format!("{m}e{e}"),
        None => m.to_string(),
    }
}

fn scientific(x: f64, decimals: usize) -> String {
    format!("{x:.decimals$e}")
}

fn non_finite(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x > 0.0 {
        "inf".into()
    } else {
        "-inf".into()
    }
}

#[cfg(test)]
mod tests {
    use super::{num, num_sig, short, sig, sig_trimmed, signed};

    #[test]
    fn num_never_prints_minus_zero() {
        assert_eq!(num(-0.0, 2), "0.00");
        assert_eq!(num(0.0, 2), "0.00");
        assert_eq!(num(-1e-12, 2), "0.00");
        assert_eq!(num(-0.004, 2), "0.00");
        assert_eq!(num(-0.3, 0), "0");
        assert_eq!(num(-0.006, 2), "-0.01");
        assert_eq!(num(-1e-12, 0), "0");
    }

    #[test]
    fn num_is_fixed_below_a_million_and_scientific_from_it() {
        assert_eq!(num(123456.789, 2), "123456.79");
        assert_eq!(num(2850.0, 3), "2850.000");
        assert_eq!(num(65.9414, 2), "65.94");
        assert_eq!(num(1e300, 2), "1.000e300");
        assert_eq!(num(-1e300, 2), "-1.000e300");
        assert_eq!(num(1e6, 0), "1.000e6");
        assert_eq!(num(1234567.0, 1), "1.235e6");
        assert_eq!(num(1.0e11, 6), "1.000000e11");
        // Rounding up to a million switches too.
        assert_eq!(num(999999.996, 2), "1.000e6");
        assert!(num(f64::MAX, 2).len() < 16);
    }

    #[test]
    fn sig_keeps_significant_digits_at_every_scale() {
        assert_eq!(sig(17.5, 4), "17.50");
        assert_eq!(sig(1.6418293, 4), "1.642");
        assert_eq!(sig(0.0016418, 3), "0.00164");
        assert_eq!(sig(123456.789, 4), "123457");
        assert_eq!(sig(999.96, 4), "1000");
        assert_eq!(sig(1234567.0, 4), "1.235e6");
        assert_eq!(sig(-4.2e-12, 4), "-4.200e-12");
        assert_eq!(sig(1e300, 3), "1.00e300");
        assert_eq!(sig(1e-300, 3), "1.00e-300");
        assert_eq!(sig(-0.0, 4), "0");
        assert_eq!(sig(0.0, 4), "0");
        assert_eq!(sig(5.0, 0), "5");
    }

    #[test]
    fn num_sig_keeps_decimals_or_digits() {
        assert_eq!(num_sig(2850.0, 3, 3), "2850.000");
        assert_eq!(num_sig(8.0031, 3, 3), "8.003");
        assert_eq!(num_sig(0.012_34, 3, 3), "0.0123");
        assert_eq!(num_sig(1e-7, 3, 3), "1.00e-7");
        assert_eq!(num_sig(-1e-12, 5, 3), "-1.00e-12");
        assert_eq!(num_sig(0.0, 3, 3), "0.000");
        assert_eq!(num_sig(-0.0, 3, 3), "0.000");
        assert_eq!(num_sig(5e8, 3, 3), "5.000e8");
        assert_eq!(num_sig(1.641_829_3, 6, 4), "1.641829");
    }

    #[test]
    fn signed_has_one_sign() {
        assert_eq!(signed(-0.44, 2), "-0.44");
        assert_eq!(signed(2.0, 2), "+2.00");
        assert_eq!(signed(0.0, 2), "+0.00");
        assert_eq!(signed(-1e-12, 2), "+0.00");
        assert_eq!(signed(-0.0, 2), "+0.00");
    }

    #[test]
    fn short_drops_trailing_zeros() {
        assert_eq!(short(17.5), "17.5");
        assert_eq!(short(75.0), "75");
        assert_eq!(short(2.85), "2.85");
        assert_eq!(short(5.646_53), "5.6465");
        assert_eq!(short(1e11), "1e11");
        assert_eq!(short(1e12 * 1e3), "1e15");
        assert_eq!(short(2.5e-7), "2.5e-7");
        assert_eq!(short(-0.0), "0");
        assert_eq!(short(-1e-12), "-1e-12");
        assert_eq!(short(123456.789), "123456.789");
    }

    #[test]
    fn sig_trimmed_keeps_only_the_digits_that_count() {
        assert_eq!(sig_trimmed(0.003, 6), "0.003");
        assert_eq!(sig_trimmed(0.001_234_567, 6), "0.00123457");
        assert_eq!(sig_trimmed(2e-300, 6), "2e-300");
        assert_eq!(sig_trimmed(1500.0, 6), "1500");
        assert_eq!(sig_trimmed(-0.0, 6), "0");
    }

    #[test]
    fn nan_and_infinities_do_not_panic() {
        for f in [
            num(f64::NAN, 2),
            sig(f64::NAN, 4),
            short(f64::NAN),
            signed(f64::NAN, 2),
        ] {
            assert_eq!(f, "NaN");
        }
        assert_eq!(num(f64::INFINITY, 2), "inf");
        assert_eq!(sig(f64::NEG_INFINITY, 3), "-inf");
        assert_eq!(short(f64::INFINITY), "inf");
    }
}
