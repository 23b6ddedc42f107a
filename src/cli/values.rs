//! Parsing command-line values with the mission's rules and message style: a value is read as
//! a number first and then checked against the same range a mission file's value is, so
//! `--spheres 99999999999` and `--spheres -1` both say "from 1 to 1000". Clap's own errors are
//! turned into one line `lander: error: …` ([`one_line`]).

use crate::mission::validate;

/// A whole number in `lo..=hi`, in the mission's words (`must be a whole number from 1 to
/// 1000`). Anything else (negative, too large, a fraction, a word) gets the same message.
fn whole_in(text: &str, lo: u64, hi: u64, unit: &str) -> Result<u64, String> {
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    let message = format!("must be a whole number from {lo} to {hi}{unit}");
    match text.trim().parse::<i128>() {
        Ok(n) if (i128::from(lo)..=i128::from(hi)).contains(&n) => Ok(n as u64),
        _ => Err(message),
    }
}

/// `--spheres`: 1 to [`validate::MAX_SPHERES`].
pub fn spheres(text: &str) -> Result<u32, String> {
    whole_in(text, 1, u64::from(validate::MAX_SPHERES), "").map(|n| n as u32)
}

/// `--monte-carlo`: 1 to [`crate::montecarlo::MAX_SAMPLES`] samples.
pub fn samples(text: &str) -> Result<usize, String> {
    whole_in(text, 1, crate::montecarlo::MAX_SAMPLES as u64, "samples").map(|n| n as usize)
}

/// `--monte-carlo` where `0` turns it off: 0 to [`crate::montecarlo::MAX_SAMPLES`].
pub fn samples_or_none(text: &str) -> Result<usize, String> {
    whole_in(text, 0, crate::montecarlo::MAX_SAMPLES as u64, "samples").map(|n| n as usize)
}

/// `--population`: [`validate::POPULATION`].
pub fn population(text: &str) -> Result<usize, String> {
    let (lo, hi) = validate::POPULATION;
    whole_in(text, lo as u64, hi as u64, "").map(|n| n as usize)
}

/// `--evaluations`: [`validate::EVALUATIONS`].
pub fn evaluations(text: &str) -> Result<usize, String> {
    let (lo, hi) = validate::EVALUATIONS;
    whole_in(text, lo as u64, hi as u64, "").map(|n| n as usize)
}

/// `--max-iterations`: 1 to [`MAX_ITERATIONS`].
pub fn iterations(text: &str) -> Result<usize, String> {
    whole_in(text, 1, MAX_ITERATIONS as u64, "").map(|n| n as usize)
}

/// Most Levenberg–Marquardt iterations a user may ask for.
pub const MAX_ITERATIONS: usize = 10_000;

/// `--seed`: any whole number from 0 to 2⁶⁴ − 1.
pub fn seed(text: &str) -> Result<u64, String> {
    text.trim()
        .parse::<u64>()
        .map_err(|_| format!("must be a whole number from 0 to {}", u64::MAX))
}

/// A number checked by a mission rule (`check(key, value)`); text that is not a number gets
/// the rule's own message.
fn checked(
    text: &str,
    check: fn(&str, f64) -> Result<(), crate::mission::FieldError>,
) -> Result<f64, String> {
    let v = text.trim().parse::<f64>().unwrap_or(f64::NAN);
    check("", v).map(|()| v).map_err(|e| e.allowed)
}

/// `--depth`: [`validate::depth`].
pub fn depth(text: &str) -> Result<f64, String> {
    checked(text, validate::depth)
}

/// `--ballast`: [`validate::ballast`].
pub fn ballast(text: &str) -> Result<f64, String> {
    checked(text, validate::ballast)
}

/// `--plate`: [`validate::plate_area`].
pub fn plate(text: &str) -> Result<f64, String> {
    checked(text, validate::plate_area)
}

/// One line for a clap error: `--flag = value: what is allowed` for a bad value (echoed
/// short), clap's first line otherwise, with the subcommand's `--help` named.
pub fn one_line(e: &clap::Error) -> String {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    let get = |k: ContextKind| match e.get(k) {
        Some(ContextValue::String(s)) => Some(s.clone()),
        _ => None,
    };
    if matches!(e.kind(), ErrorKind::ValueValidation)
        && let (Some(arg), Some(value)) =
            (get(ContextKind::InvalidArg), get(ContextKind::InvalidValue))
    {
        let flag = arg.split_whitespace().next().unwrap_or(&arg).to_string();
        let reason = std::error::Error::source(e)
            .map(ToString::to_string)
            .unwrap_or_else(|| "is not valid".to_string());
        return format!("{flag} = {}: {reason}", crate::input::echo(&value));
    }
    if matches!(e.kind(), ErrorKind::MissingRequiredArgument)
        && let Some(ContextValue::Strings(missing)) = e.get(ContextKind::InvalidArg)
    {
        let usage = match e.get(ContextKind::Usage) {
            Some(ContextValue::StyledStr(u)) => u.to_string(),
            _ => String::new(),
        };
        let command = usage_command(&usage);
        // A required group shows as `<--udp <ADDR:PORT>|--tcp <HOST:PORT>>`: one of them.
        let names: Vec<String> = missing
            .iter()
            .map(
                |m| match m.strip_prefix('<').and_then(|g| g.strip_suffix('>')) {
                    Some(group) if group.contains('|') => {
                        format!(
                            "(one of {})",
                            group.split('|').collect::<Vec<_>>().join(", ")
                        )
                    }
                    _ => m.clone(),
                },
            )
            .collect();
        let names = names.join(", ");
        let what = if missing.len() == 1 {
            "argument"
        } else {
            "arguments"
        };
        return crate::input::echo_line(&format!(
            "{command}: missing the required {what} {names} (see {command} --help)"
        ));
    }
    let rendered = e.to_string();
    let first = rendered
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("bad arguments");
    let first = first.strip_prefix("error: ").unwrap_or(first);
    let tip: String = rendered
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("tip:") || l.starts_with("[possible values"))
        .map(|t| format!(" {t}"))
        .collect();
    crate::input::echo_line(&format!("{first}{tip} (see --help)"))
}

/// The command a clap usage line names (`Usage: lander sweep <X> <Y>` gives `lander sweep`).
fn usage_command(usage: &str) -> String {
    let line = usage
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("");
    let line = line.strip_prefix("Usage:").unwrap_or(line).trim();
    let words: Vec<&str> = line
        .split_whitespace()
        .take_while(|w| {
            !w.starts_with('<') && !w.starts_with('[') && !w.starts_with('-') && *w != "|"
        })
        .collect();
    if words.is_empty() {
        "lander".to_string()
    } else {
        words.join(" ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_numbers_use_the_missions_range() {
        assert_eq!(spheres("5"), Ok(5));
        for bad in ["0", "-1", "99999999999", "2.5", "five", ""] {
            assert_eq!(
                spheres(bad),
                Err("must be a whole number from 1 to 1000".to_string()),
                "{bad}"
            );
        }
        assert!(iterations("0").is_err());
        assert!(evaluations("1000000000000").is_err());
    }
}
