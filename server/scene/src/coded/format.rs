//! How coded fields are written (coding-spec §4.3, §6.7): integers in decimal, one space
//! apart, a line break every 24; raw floats as the shortest decimal that reads back as the
//! same f32, with `.0` when it would otherwise look like an integer.

/// Integers per line in written arrays.
pub const INTS_PER_LINE: usize = 24;

/// The shortest text that parses back to `v` as an f32, marked as a float.
pub fn f32_text(v: f32) -> String {
    // Debug prints the shortest round-trip form and always shows a `.` or an exponent.
    let s = format!("{v:?}");
    if s == "-0.0" {
        "0.0".to_string()
    } else {
        s
    }
}

/// Writes `values` as a bracketed list: `[a b c ...]`, breaking lines every `per_line` values
/// with `indent` before each continued line.
pub fn int_list(values: &[i64], per_line: usize, indent: &str, line_end: &str) -> String {
    let mut out = String::with_capacity(values.len() * 3 + 2);
    out.push('[');
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            if i % per_line == 0 {
                out.push_str(line_end);
                out.push_str(indent);
            } else {
                out.push(' ');
            }
        }
        out.push_str(&v.to_string());
    }
    out.push(']');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_and_lists() {
        assert_eq!(f32_text(1.0), "1.0");
        assert_eq!(f32_text(0.07298413), "0.07298413");
        assert_eq!(f32_text(-0.725), "-0.725");
        assert_eq!(f32_text(-0.0), "0.0");
        assert_eq!("0.022784313".parse::<f32>().unwrap(), f32_text(0.022784313).parse::<f32>().unwrap());
        assert_eq!(int_list(&[2, 1, 1, 4, -1], 2, "  ", "\n"), "[2 1\n  1 4\n  -1]");
        assert_eq!(int_list(&[], 24, "", "\n"), "[]");
    }
}
