//! Numbers as a person reads them: three significant digits and a unit
//! prefix (`4.07 mm`, `1.25 kN`, `16 µrad`), not `4.074e0 mm`.
//!
//! What a file says is echoed exactly elsewhere (`hexgen check`'s summary,
//! the CSV); this is for what the command computed and reports.

/// Significant digits shown.
const DIGITS: i32 = 3;

/// `x` with [`DIGITS`] significant digits, trailing zeros dropped: plain
/// from 1e-3 up to 1e6, in scientific notation (`1.5e-7`) outside.
pub fn number(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let magnitude = x.abs().log10().floor() as i32;
    if (-3..6).contains(&magnitude) {
        let decimals = (DIGITS - 1 - magnitude).max(0) as usize;
        trim(&format!("{x:.decimals$}"))
    } else {
        let text = format!("{:.*e}", (DIGITS - 1) as usize, x);
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        format!("{}e{exponent}", trim(mantissa))
    }
}

/// `1.500` as `1.5`, `2.000` as `2`; integers untouched.
fn trim(text: &str) -> String {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text.to_string()
    }
}

/// `x` in `unit` with the SI prefix that leaves one to three digits before
/// the point (`0.00407` m is `4.07 mm`), from nano to giga.
pub fn quantity(x: f64, unit: &str) -> String {
    const PREFIXES: [(f64, &str); 7] = [
        (1e9, "G"),
        (1e6, "M"),
        (1e3, "k"),
        (1.0, ""),
        (1e-3, "m"),
        (1e-6, "µ"),
        (1e-9, "n"),
    ];
    if !x.is_finite() || x == 0.0 {
        return format!("{} {unit}", number(x));
    }
    // Rounded first, so that 0.99996 m reads 1 m and not 1000 mm.
    let rounded: f64 = number(x).parse().unwrap_or(x);
    let (scale, prefix) = PREFIXES
        .iter()
        .find(|(scale, _)| rounded.abs() >= *scale)
        .copied()
        .unwrap_or(PREFIXES[PREFIXES.len() - 1]);
    format!("{} {prefix}{unit}", number(x / scale))
}

/// Degrees, as a number and `°`.
pub fn degrees(x: f64) -> String {
    format!("{}°", number(x))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_significant_digits_plain_or_scientific() {
        let cases = [
            (4.074, "4.07"),
            (0.012345, "0.0123"),
            (-0.5, "-0.5"),
            (2.0, "2"),
            (123.456, "123"),
            (98765.4, "98765"),
            (0.001, "0.001"),
            (1.5e-7, "1.5e-7"),
            (1e-9, "1e-9"),
            (2.5e8, "2.5e8"),
            (0.0, "0"),
        ];
        for (x, text) in cases {
            assert_eq!(number(x), text, "{x}");
        }
        assert_eq!(number(f64::NAN), "NaN");
    }

    #[test]
    fn a_prefix_leaves_one_to_three_digits() {
        let cases = [
            (0.004074, "m", "4.07 mm"),
            (0.3, "m", "300 mm"),
            (1.25, "m", "1.25 m"),
            (1250.0, "N", "1.25 kN"),
            (1.6e-5, "rad", "16 µrad"),
            (-0.0037, "m", "-3.7 mm"),
            (0.99996, "m", "1 m"),
            (2e-12, "m", "0.002 nm"),
            (0.0, "N", "0 N"),
        ];
        for (x, unit, text) in cases {
            assert_eq!(quantity(x, unit), text, "{x} {unit}");
        }
        assert_eq!(degrees(10.0), "10°");
    }
}
