//! wrlc: check VRML97 scenes and serve them to editors (encode, decode and stats follow).

mod batch;
mod check_cmd;
mod input;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "wrlc", version, about = "Check VRML97 and X3D classic scenes")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Report syntax errors and mistakes; exit code 1 when any error is found.
    Check {
        /// Files or directories to check; `-` reads standard input. Gzip is detected by content.
        #[arg(required = true)]
        files: Vec<String>,
        /// Output format: one line per diagnostic, or one JSON object per line.
        #[arg(long, value_enum, default_value = "text")]
        format: check_cmd::Format,
    },
    /// Run the language server on standard input and output.
    Lsp,
}

fn main() {
    let cli = Cli::parse();
    let code = match cli.command {
        Command::Check { files, format } => check_cmd::run(&files, format),
        Command::Lsp => {
            wrl_lsp::run_stdio();
            0
        }
    };
    std::process::exit(code);
}
