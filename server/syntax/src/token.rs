//! Token kinds of the VRML97 / X3D classic lexical grammar.

/// What a token is. Whitespace (including commas) and comments are tokens too, so the tree
/// covers every byte of the input.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
#[repr(u8)]
pub enum TokenKind {
    /// Spaces, tabs, line ends and commas (commas are whitespace in VRML).
    Whitespace,
    /// `#` to the end of the line. The first line's comment is the header.
    Comment,
    /// A UTF-8 byte-order mark before the header.
    Bom,
    Ident,
    Number,
    /// A number run into letters (`1.0f`, `12abc`): kept as one token so it is reported once.
    BadNumber,
    String,
    /// A string with no closing quote: runs to the end of its first line.
    UnterminatedString,
    LBrace,
    RBrace,
    LBracket,
    RBracket,
    Dot,
    /// A whole `[ ... ]` holding only numbers, whitespace and comments: one opaque token whose
    /// element count is found by a fast scan. Its numbers are parsed only on demand.
    NumArray,
    /// A byte that cannot start any token (`'`, `\`, a control character, a stray `+`).
    Unknown,
    KwDef,
    KwUse,
    KwProto,
    KwExternProto,
    KwIs,
    KwRoute,
    KwTo,
    KwNull,
    KwTrue,
    KwFalse,
    KwField,
    KwExposedField,
    KwEventIn,
    KwEventOut,
}

impl TokenKind {
    pub fn is_trivia(self) -> bool {
        matches!(
            self,
            TokenKind::Whitespace | TokenKind::Comment | TokenKind::Bom
        )
    }

    /// The VRML97 keyword spelled by `text`, if any.
    pub fn keyword(text: &[u8]) -> Option<TokenKind> {
        Some(match text {
            b"DEF" => TokenKind::KwDef,
            b"USE" => TokenKind::KwUse,
            b"PROTO" => TokenKind::KwProto,
            b"EXTERNPROTO" => TokenKind::KwExternProto,
            b"IS" => TokenKind::KwIs,
            b"ROUTE" => TokenKind::KwRoute,
            b"TO" => TokenKind::KwTo,
            b"NULL" => TokenKind::KwNull,
            b"TRUE" => TokenKind::KwTrue,
            b"FALSE" => TokenKind::KwFalse,
            b"field" => TokenKind::KwField,
            b"exposedField" => TokenKind::KwExposedField,
            b"eventIn" => TokenKind::KwEventIn,
            b"eventOut" => TokenKind::KwEventOut,
            _ => return None,
        })
    }

    pub fn is_access_keyword(self) -> bool {
        matches!(
            self,
            TokenKind::KwField
                | TokenKind::KwExposedField
                | TokenKind::KwEventIn
                | TokenKind::KwEventOut
        )
    }

    /// How the token is named in error messages.
    pub fn describe(self) -> &'static str {
        match self {
            TokenKind::Whitespace => "whitespace",
            TokenKind::Comment => "a comment",
            TokenKind::Bom => "a byte-order mark",
            TokenKind::Ident => "a name",
            TokenKind::Number => "a number",
            TokenKind::BadNumber => "a malformed number",
            TokenKind::String => "a string",
            TokenKind::UnterminatedString => "an unterminated string",
            TokenKind::LBrace => "'{'",
            TokenKind::RBrace => "'}'",
            TokenKind::LBracket => "'['",
            TokenKind::RBracket => "']'",
            TokenKind::Dot => "'.'",
            TokenKind::NumArray => "a number array",
            TokenKind::Unknown => "an unexpected character",
            TokenKind::KwDef => "'DEF'",
            TokenKind::KwUse => "'USE'",
            TokenKind::KwProto => "'PROTO'",
            TokenKind::KwExternProto => "'EXTERNPROTO'",
            TokenKind::KwIs => "'IS'",
            TokenKind::KwRoute => "'ROUTE'",
            TokenKind::KwTo => "'TO'",
            TokenKind::KwNull => "'NULL'",
            TokenKind::KwTrue => "'TRUE'",
            TokenKind::KwFalse => "'FALSE'",
            TokenKind::KwField => "'field'",
            TokenKind::KwExposedField => "'exposedField'",
            TokenKind::KwEventIn => "'eventIn'",
            TokenKind::KwEventOut => "'eventOut'",
        }
    }
}

/// Facts the array scan finds about a [`TokenKind::NumArray`] token.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, Default)]
pub struct ArrayInfo {
    /// Number of whitespace-separated numbers between the brackets.
    pub count: u32,
    /// Some number has a `.` or an exponent, so the array is not an integer array.
    pub has_fraction: bool,
    /// The brackets hold a `#` comment (the incremental rescan must then look at whole lines).
    pub has_comment: bool,
    /// Some word is made of number characters but is not a number (`1.5f`, `1.2.3`).
    pub has_bad: bool,
}
