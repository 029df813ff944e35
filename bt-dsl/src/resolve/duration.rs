//! Duration literals: `250ms`, `2s`, `1.5s`, `0ms`, `100us`, `2min`.
//!
//! The parser reads them as numbers with a suffix; here the suffix becomes a unit and
//! the digits an exact count of nanoseconds, so `0.1s` is 100 ms, not the nearest float.

use std::time::Duration;

use crate::ast::{Arg, ArgKind};

/// The units, with the nanoseconds in one of each.
pub const UNITS: &[(&str, u128)] = &[
    ("ns", 1),
    ("us", 1_000),
    ("ms", 1_000_000),
    ("s", 1_000_000_000),
    ("min", 60_000_000_000),
    ("h", 3_600_000_000_000),
];

/// Why a duration literal was refused.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum DurationError {
    /// Not a number with a unit (a path, a string, `2` without unit, `2kg`).
    NotADuration,
    /// Written with a leading `-`.
    Negative,
    /// More than `Duration` holds (about 584 billion years).
    TooLarge,
    /// Finer than a nanosecond (`1.5ns`), or with an exponent.
    NotWhole,
}

/// The duration `arg` stands for.
pub fn parse(arg: &Arg) -> Result<Duration, DurationError> {
    match &arg.kind {
        ArgKind::Int {
            suffix: Some(_), ..
        }
        | ArgKind::Float { suffix: Some(_) } => parse_text(&arg.text),
        _ => Err(DurationError::NotADuration),
    }
}

/// The duration written `text`, as in a duration literal (`250ms`, `1.5s`); what
/// scripts give the clock as.
pub fn parse_text(text: &str) -> Result<Duration, DurationError> {
    let text = text.trim();
    let suffix_len = text
        .bytes()
        .rev()
        .take_while(u8::is_ascii_alphabetic)
        .count();
    let (number, suffix) = text.split_at(text.len() - suffix_len);
    let Some(&(_, unit)) = UNITS.iter().find(|(name, _)| *name == suffix) else {
        return Err(DurationError::NotADuration);
    };
    if number.starts_with('-') {
        return Err(DurationError::Negative);
    }
    let number = number.replace('_', "");
    let digits = |part: &str| !part.is_empty() && part.bytes().all(|b| b.is_ascii_digit());
    let well_formed = match number.split_once('.') {
        Some((whole, fraction)) => digits(whole) && (fraction.is_empty() || digits(fraction)),
        None => digits(&number),
    };
    if !well_formed {
        return Err(if number.contains(['e', 'E']) && !number.contains('x') {
            DurationError::NotWhole
        } else {
            DurationError::NotADuration
        });
    }
    let (whole, fraction) = number.split_once('.').unwrap_or((&number, ""));
    let whole: u128 = whole.parse().map_err(|_| DurationError::TooLarge)?;
    let mut nanos = whole.checked_mul(unit).ok_or(DurationError::TooLarge)?;
    let mut scale = unit;
    for digit in fraction.bytes() {
        let digit = u128::from(digit - b'0');
        if !scale.is_multiple_of(10) {
            if digit != 0 {
                return Err(DurationError::NotWhole);
            }
            continue;
        }
        scale /= 10;
        // The whole part can fit in a `u128` with no room left for the fraction
        // (`340282366920938463463374607431.999999999s`).
        nanos = nanos
            .checked_add(digit * scale)
            .ok_or(DurationError::TooLarge)?;
    }
    let secs = u64::try_from(nanos / 1_000_000_000).map_err(|_| DurationError::TooLarge)?;
    Ok(Duration::new(secs, (nanos % 1_000_000_000) as u32))
}

/// `duration` in the largest unit that writes it as a whole number: `1500ms`, `2min`.
pub fn text(duration: Duration) -> String {
    let nanos = duration.as_nanos();
    let (name, unit) = UNITS
        .iter()
        .rev()
        .find(|(_, unit)| nanos.is_multiple_of(*unit) && (nanos != 0 || *unit == 1_000_000))
        .copied()
        .unwrap_or(("ns", 1));
    format!("{}{name}", nanos / unit)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lit(text: &str) -> Arg {
        let digits_end = text
            .find(|c: char| c.is_ascii_alphabetic() && c != 'e' && c != 'x')
            .unwrap_or(text.len());
        let suffix = (digits_end < text.len()).then(|| text[digits_end..].to_owned());
        let kind = if text.contains('.') {
            ArgKind::Float { suffix }
        } else {
            ArgKind::Int {
                negative: text.starts_with('-'),
                value: text[..digits_end].trim_start_matches('-').parse().ok(),
                suffix,
            }
        };
        Arg {
            kind,
            text: text.to_owned(),
            span: 0..text.len(),
        }
    }

    #[test]
    fn literals_are_exact() {
        let ms = Duration::from_millis;
        assert_eq!(parse(&lit("250ms")), Ok(ms(250)));
        assert_eq!(parse(&lit("2s")), Ok(ms(2000)));
        assert_eq!(parse(&lit("1.5s")), Ok(ms(1500)));
        assert_eq!(parse(&lit("0.1s")), Ok(ms(100)));
        assert_eq!(parse(&lit("0ms")), Ok(ms(0)));
        assert_eq!(parse(&lit("100us")), Ok(Duration::from_micros(100)));
        assert_eq!(parse(&lit("2min")), Ok(ms(120_000)));
        assert_eq!(parse(&lit("1_000ms")), Ok(ms(1000)));
        assert_eq!(parse(&lit("1.50ns")), Err(DurationError::NotWhole));
        assert_eq!(parse(&lit("1.5ns")), Err(DurationError::NotWhole));
        assert_eq!(parse(&lit("-5s")), Err(DurationError::Negative));
        assert_eq!(parse(&lit("5")), Err(DurationError::NotADuration));
        assert_eq!(parse(&lit("5kg")), Err(DurationError::NotADuration));
        assert_eq!(
            parse(&lit("18446744073709551615s")),
            Ok(Duration::from_secs(u64::MAX))
        );
        assert_eq!(
            parse(&lit("18446744073709551616s")),
            Err(DurationError::TooLarge)
        );
        assert_eq!(
            parse(&lit("6000000000000000h")),
            Err(DurationError::TooLarge)
        );
        // The whole part fits a u128 of nanoseconds, the fraction does not.
        assert_eq!(
            parse(&lit("340282366920938463463374607431.999999999s")),
            Err(DurationError::TooLarge)
        );
        assert_eq!(
            parse(&lit("340282366920938463463374607431s")),
            Err(DurationError::TooLarge)
        );
        assert_eq!(
            parse_text("340282366920938463463374607431.999999999s"),
            Err(DurationError::TooLarge)
        );
    }

    #[test]
    fn script_times_read_as_literals() {
        assert_eq!(parse_text("0.5s"), Ok(Duration::from_millis(500)));
        assert_eq!(parse_text(" 3s "), Ok(Duration::from_secs(3)));
        assert_eq!(parse_text("100"), Err(DurationError::NotADuration));
        assert_eq!(parse_text("S"), Err(DurationError::NotADuration));
        assert_eq!(parse_text("-1ms"), Err(DurationError::Negative));
        assert_eq!(parse_text("1e3ms"), Err(DurationError::NotWhole));
        assert_eq!(parse_text("0x10ms"), Err(DurationError::NotADuration));
    }

    #[test]
    fn text_picks_the_largest_whole_unit() {
        assert_eq!(text(Duration::from_millis(1500)), "1500ms");
        assert_eq!(text(Duration::from_secs(120)), "2min");
        assert_eq!(text(Duration::from_secs(2)), "2s");
        assert_eq!(text(Duration::ZERO), "0ms");
        assert_eq!(text(Duration::from_micros(100)), "100us");
        assert_eq!(text(Duration::from_nanos(7)), "7ns");
    }
}
