//! "Did you mean": the candidate one edit away (insert, delete, replace, or swap of two
//! neighbours) from a misspelled name.

/// Whether `a` and `b` differ by exactly one edit.
pub fn one_edit_apart(a: &str, b: &str) -> bool {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    if a == b {
        return false;
    }
    let prefix = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let (ra, rb) = (&a[prefix..], &b[prefix..]);
    match ra.len() as i64 - rb.len() as i64 {
        0 => {
            ra[1..] == rb[1..]
                || (ra.len() >= 2 && ra[0] == rb[1] && ra[1] == rb[0] && ra[2..] == rb[2..])
        }
        1 => ra[1..] == *rb,
        -1 => *ra == rb[1..],
        _ => false,
    }
}

/// The single candidate one edit away, or one that differs only in letter case.
pub fn suggest<'c>(name: &str, candidates: impl IntoIterator<Item = &'c str>) -> Option<&'c str> {
    let mut found = None;
    for c in candidates {
        if c.eq_ignore_ascii_case(name) && c != name {
            return Some(c);
        }
        if found.is_none() && one_edit_apart(name, c) {
            found = Some(c);
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_single_edits() {
        assert!(one_edit_apart("diffuseColour", "diffuseColor"));
        assert!(one_edit_apart("trnaslation", "translation"));
        assert!(one_edit_apart("Tranform", "Transform"));
        assert!(one_edit_apart("colr", "color"));
        assert!(!one_edit_apart("abc", "abc"));
        assert!(!one_edit_apart("coord", "color"));
        assert_eq!(suggest("shape", ["Shape", "Sphere"]), Some("Shape"));
        assert_eq!(suggest("Sphre", ["Shape", "Sphere"]), Some("Sphere"));
    }
}
