//! The commands of `workspace/executeCommand`, each with its protocol name in one place.

/// A command the server executes; the first argument is the document's URI. [`Command::Encode`]
/// and [`Command::Decode`] take a range as the second (the nodes it overlaps, as the code
/// actions for a selection do). [`Command::AnalyzeFile`] reads the file from disk, for files
/// too big for the client to send; it publishes the diagnostics and answers with a summary
/// (see [`crate::analyze`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Command {
    EncodeAll,
    DecodeAll,
    AnalyzeFile,
    Encode,
    Decode,
}

impl Command {
    /// Every command, in the order the server's capabilities list them.
    pub const ALL: [Command; 5] = [
        Command::EncodeAll,
        Command::DecodeAll,
        Command::AnalyzeFile,
        Command::Encode,
        Command::Decode,
    ];

    /// The name clients send.
    pub fn name(self) -> &'static str {
        match self {
            Command::EncodeAll => "wrlc.encodeAll",
            Command::DecodeAll => "wrlc.decodeAll",
            Command::AnalyzeFile => "wrlc.analyzeFile",
            Command::Encode => "wrlc.encode",
            Command::Decode => "wrlc.decode",
        }
    }

    /// The command of a name clients send; `None` for names the server does not know.
    pub fn parse(name: &str) -> Option<Command> {
        Command::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The command works on the nodes of a range, its second argument.
    pub fn takes_range(self) -> bool {
        matches!(self, Command::Encode | Command::Decode)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back_to_their_command() {
        for c in Command::ALL {
            assert_eq!(Command::parse(c.name()), Some(c));
        }
        assert_eq!(Command::parse("wrlc.format"), None);
    }
}
