//! Suggesting the name a user probably meant.

/// The candidate nearest to `name` by edit distance (case-insensitive), if it is close enough
/// to be a likely typo: within half the candidate's length.
pub(crate) fn nearest<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let length = name.chars().count();
    candidates
        .into_iter()
        // The edit distance is at least the difference in length: a name far longer than every
        // candidate (a 5 MB key) is no typo of any, and is not compared character by character.
        .filter(|candidate| {
            length.abs_diff(candidate.chars().count()) <= candidate.len().div_ceil(2).max(1)
        })
        .map(|candidate| (edit_distance(name, candidate), candidate))
        .filter(|(distance, candidate)| *distance <= candidate.len().div_ceil(2).max(1))
        .min_by_key(|(distance, _)| *distance)
        .map(|(_, candidate)| candidate)
}

/// Text a user gave, as a message quotes it: whole up to 40 characters, else its first 40 and
/// how long it was, so that a 5 MB key makes a one-line error.
pub fn excerpt(text: &str) -> String {
    const SHOWN: usize = 40;
    let count = text.chars().count();
    if count <= SHOWN {
        text.to_string()
    } else {
        let head: String = text.chars().take(SHOWN).collect();
        format!("{head}… ({count} characters)")
    }
}

/// Levenshtein distance between two short names, case-insensitive.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.to_lowercase().chars().collect();
    let b: Vec<char> = b.to_lowercase().chars().collect();
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut current = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            let substitution = previous[j] + usize::from(ca != cb);
            current.push(substitution.min(previous[j + 1] + 1).min(current[j] + 1));
        }
        previous = current;
    }
    previous[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_text_is_cut_to_a_line() {
        assert_eq!(excerpt("k_wz"), "k_wz");
        let long = "x".repeat(5_000_000);
        let shown = excerpt(&long);
        assert!(shown.starts_with(&"x".repeat(40)) && shown.ends_with("… (5000000 characters)"));
        assert_eq!(nearest(&long, ["k_wz", "k_w1z"]), None);
    }

    #[test]
    fn typos_find_their_name_and_nonsense_finds_none() {
        let names = ["r_dz_ddot", "r_dy_ddot", "theta_cx"];
        assert_eq!(nearest("r_dz_dot", names), Some("r_dz_ddot"));
        assert_eq!(nearest("theta_xc", names), Some("theta_cx"));
        assert_eq!(nearest("zzzzzzzzzzzzzz", names), None);
    }
}
