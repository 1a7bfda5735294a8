//! Face Fixer labels and their integer codes (spec §4.1).
//!
//! | label | code |            | label | code |
//! |-------|------|------------|-------|------|
//! | F_n   | n    | (n ≥ 3)    | R     | 1    |
//! | H_n   | -n   | (n ≥ 3)    | L     | -1   |
//! | E     | 2    |            | S     | 0    |
//! | M i k l | -2 i k l |      |       |      |
//!
//! The stored stream is the encoder's label sequence reversed (the decoder's order).

use super::error::DecodeError;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Label {
    /// A real face of the given degree.
    F(u32),
    /// A hole face of the given size.
    H(u32),
    R,
    L,
    S,
    E,
    /// Merge with the stacked loop at `depth` (0 = top); `offset` = succ steps from that loop's
    /// gate to the twin; `len` = that loop's length.
    M {
        depth: u32,
        offset: u32,
        len: u32,
    },
}

impl Label {
    /// Appends this label's integer code(s).
    #[inline]
    pub(crate) fn push_code(self, out: &mut Vec<i32>) {
        match self {
            Label::F(n) => out.push(n as i32),
            Label::H(n) => out.push(-(n as i32)),
            Label::R => out.push(1),
            Label::L => out.push(-1),
            Label::S => out.push(0),
            Label::E => out.push(2),
            Label::M { depth, offset, len } => {
                out.extend_from_slice(&[-2, depth as i32, offset as i32, len as i32])
            }
        }
    }
}

/// The forward label sequence of a stored stream (which must be valid).
pub fn read_forward(stream: &[i32]) -> Vec<Label> {
    let mut v: Vec<Label> = LabelReader::new(stream)
        .map(|r| r.expect("a valid label stream").1)
        .collect();
    v.reverse();
    v
}

/// Reads labels from the stored stream in decoder order. Yields `(token index, label)`.
pub struct LabelReader<'a> {
    stream: &'a [i32],
    pos: usize,
}

impl<'a> LabelReader<'a> {
    pub fn new(stream: &'a [i32]) -> Self {
        LabelReader { stream, pos: 0 }
    }
}

/// The label of a code other than −2.
#[inline]
pub fn simple(v: i32) -> Label {
    match v {
        3.. => Label::F(v as u32),
        ..=-3 => Label::H(v.unsigned_abs()),
        2 => Label::E,
        1 => Label::R,
        0 => Label::S,
        -1 => Label::L,
        _ => unreachable!("-2 is M, read by read_m"),
    }
}

/// The M label whose code −2 is at `at`, with its three parameters.
#[cold]
pub fn read_m(stream: &[i32], at: usize) -> Result<Label, DecodeError> {
    if stream.len() < at + 4 {
        return Err(DecodeError::at(
            "coordIndex",
            at,
            "the stream ends inside the parameters of an M label (-2 i k l)",
        ));
    }
    let p = &stream[at + 1..at + 4];
    for (j, name) in ["depth i", "offset k", "length l"].iter().enumerate() {
        if p[j] < 0 {
            return Err(DecodeError::at(
                "coordIndex",
                at + 1 + j,
                format!("M label {name} is negative ({})", p[j]),
            ));
        }
    }
    Ok(Label::M {
        depth: p[0] as u32,
        offset: p[1] as u32,
        len: p[2] as u32,
    })
}

impl Iterator for LabelReader<'_> {
    type Item = Result<(usize, Label), DecodeError>;

    fn next(&mut self) -> Option<Self::Item> {
        let at = self.pos;
        let v = *self.stream.get(at)?;
        if v != -2 {
            self.pos += 1;
            return Some(Ok((at, simple(v))));
        }
        let r = read_m(self.stream, at);
        self.pos = if r.is_ok() {
            at + 4
        } else {
            (at + 4).min(self.stream.len())
        };
        Some(r.map(|l| (at, l)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stored stream of a forward label sequence: reversed, as integers (the encoder
    /// writes its stream directly).
    fn write_stream(forward: &[Label]) -> Vec<i32> {
        let mut out = Vec::new();
        for &l in forward.iter().rev() {
            l.push_code(&mut out);
        }
        out
    }

    #[test]
    fn codes_round_trip() {
        let fwd = [
            Label::F(3),
            Label::H(7),
            Label::R,
            Label::L,
            Label::S,
            Label::M {
                depth: 1,
                offset: 2,
                len: 5,
            },
            Label::E,
        ];
        let s = write_stream(&fwd);
        assert_eq!(s, vec![2, -2, 1, 2, 5, 0, -1, 1, -7, 3]);
        let back: Vec<Label> = LabelReader::new(&s).map(|r| r.unwrap().1).collect();
        let mut rev = fwd.to_vec();
        rev.reverse();
        assert_eq!(back, rev);
    }

    #[test]
    fn truncated_m() {
        let s = [2, -2, 0, 1];
        let r: Vec<_> = LabelReader::new(&s).collect();
        assert!(r[1].as_ref().unwrap_err().message.contains("ends inside"));
        assert_eq!(r.len(), 2);
    }
}
