//! "Did you mean …?" for names a user types: targets, steps, parameters, run ids.
//!
//! The closest candidate by Levenshtein distance (`strsim`, the crate clap itself uses for its
//! suggestions), if it is close enough to be a typo: at most a third of the longer name's
//! characters changed, or the typed name is a prefix of exactly one candidate.

/// The candidate `typed` most plausibly misspells, if any.
pub fn closest<'a>(typed: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(usize, &'a str)> = None;
    let mut prefixed: Vec<&'a str> = Vec::new();
    for c in candidates {
        if c == typed {
            return Some(c);
        }
        if !typed.is_empty() && c.starts_with(typed) {
            prefixed.push(c);
        }
        let d = strsim::levenshtein(typed, c);
        let longer = typed.chars().count().max(c.chars().count());
        if d * 3 <= longer && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c).or(match prefixed.as_slice() {
        [one] => Some(*one),
        _ => None,
    })
}

/// `; did you mean 'x'?` or nothing: to append to an "unknown …" message.
pub fn did_you_mean<'a>(typed: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    closest(typed, candidates)
        .map(|c| format!("; did you mean '{c}'?"))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typos_are_matched_and_strangers_are_not() {
        let names = ["logistic", "velocity_logistic", "bending", "fig3b", "fig3c"];
        assert_eq!(closest("logistc", names), Some("logistic"));
        assert_eq!(closest("bendnig", names), Some("bending"));
        assert_eq!(
            closest("fig3", names),
            Some("fig3b"),
            "one edit: the first wins"
        );
        assert_eq!(
            closest("velocity", names),
            Some("velocity_logistic"),
            "unique prefix"
        );
        assert_eq!(closest("xyz", names), None);
        assert_eq!(closest("", names), None);
        assert_eq!(did_you_mean("logistc", names), "; did you mean 'logistic'?");
        assert_eq!(did_you_mean("quux", names), "");
    }
}
