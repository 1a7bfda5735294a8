//! wrlc: check, code and decode VRML97 scenes, and serve them to editors.

mod batch;
mod check_cmd;
mod code_cmd;
mod input;
mod preview;
mod stats_cmd;

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use wrl_scene::coded::protos::Decoders;
use wrl_scene::encode::{EncodeOptions, MeshFormat, Predictor, DEFAULT_TOLERANCE};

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
        /// Report X3D names in VRML97 files, vendor extensions and restated Script events as
        /// errors, not warnings (for a strict VRML97 browser).
        #[arg(long)]
        strict: bool,
    },
    /// Code every IndexedFaceSet, PointSet, PositionInterpolator and OrientationInterpolator
    /// that can be coded safely; everything else stays byte for byte.
    Encode {
        #[command(flatten)]
        io: Io,
        #[command(flatten)]
        coding: CodingArgs,
        /// Code only these nodes.
        #[arg(long, value_enum)]
        only: Option<Only>,
        /// Code a file with syntax errors anyway: only nodes whose own text parses cleanly.
        #[arg(long)]
        force: bool,
    },
    /// The paper's Tables 1-3 for each file (plain or coded), and its sizes before and after
    /// coding.
    Stats {
        /// Files or directories; `-` reads standard input.
        #[arg(required = true)]
        files: Vec<String>,
        #[command(flatten)]
        coding: CodingArgs,
        /// Print JSON (one object per file) instead of tables.
        #[arg(long)]
        json: bool,
    },
    /// Turn coded nodes back into plain nodes; remove the coded PROTOs when none is left.
    Decode {
        #[command(flatten)]
        io: Io,
    },
    /// Write the decoder file that `encode --decoders extern:URL` names (wrlc-decoders.wrl: the
    /// coded nodes' PROTOs with their JavaScript decoders), to host once beside coded scenes.
    Decoders {
        /// The directory to write wrlc-decoders.wrl into (created if missing).
        #[arg(short, long)]
        output: PathBuf,
    },
    /// Show the scene in X_ITE in a web browser, loaded again whenever the file is saved: serves
    /// a page on 127.0.0.1, prints its address on standard output and runs until stopped.
    ///
    /// The page reads the file from disk on every load; relative URLs in the scene (Inline,
    /// textures, EXTERNPROTO) are served from the file's folder and nothing outside it. X_ITE is
    /// not part of wrlc: the page loads it from --xite.
    Preview {
        /// The scene file (plain or coded; coded nodes decode in X_ITE with their decoders).
        file: PathBuf,
        /// The port to listen on; 0 takes any free one.
        #[arg(long, default_value_t = 0)]
        port: u16,
        /// Only print the address; do not open the system's browser.
        #[arg(long)]
        no_open: bool,
        /// Where the page loads X_ITE from: a URL, or a local x_ite.min.js or the dist folder
        /// of the npm package x_ite (served with its components, for use offline).
        #[arg(long, default_value = preview::DEFAULT_XITE)]
        xite: String,
    },
    /// Run the language server on standard input and output.
    Lsp,
}

/// How to code (encode, and stats of what coding would do).
#[derive(Args)]
struct CodingArgs {
    /// Bits for positions (mesh coordinates and position keyframes); default: chosen by --tolerance.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=24))]
    pos_bits: Option<u32>,
    /// Bits for texture coordinates.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=24), default_value_t = 10)]
    tex_bits: u32,
    /// Largest position error, as a fraction of the scene's bounding-box diagonal.
    #[arg(long, default_value_t = DEFAULT_TOLERANCE)]
    tolerance: f64,
    /// Largest turn of a mesh normal, in degrees; orientation keyframes are coded within a
    /// quarter of it, since their errors add up along a chain of animated joints.
    #[arg(long, default_value_t = 1.0)]
    angle_tolerance: f64,
    /// Keep mesh normals exactly as written (they are otherwise stored on an integer grid
    /// within --angle-tolerance; coded format version 2).
    #[arg(long)]
    raw_normals: bool,
    /// Decode to exactly the numbers written, where their decimals allow it.
    #[arg(long)]
    lossless: bool,
    /// The mesh predictor (default: per node, whichever costs less).
    #[arg(long, value_enum)]
    predictor: Option<PredictorArg>,
    /// How the coded nodes' decoders reach a browser: `embed` (a Script in each PROTO body),
    /// `extern:URL` (EXTERNPROTOs naming the file that `wrlc decoders` writes, hosted at URL), or
    /// `none` (empty PROTO bodies: only wrlc decodes the file).
    #[arg(long, default_value = "embed", value_parser = Decoders::parse)]
    decoders: Decoders,
    /// Coded format version of the meshes and interpolators: 1, 2, 3, or auto (per node the
    /// smaller after gzip of its version 2 (interpolators: 1) and version 3 forms, unless the
    /// whole file in version 2 or in version 3 is smaller still). The browser decoders read
    /// every version.
    #[arg(long, default_value = "auto", value_parser = |s: &str| s.parse::<MeshFormat>())]
    format: MeshFormat,
}

impl CodingArgs {
    fn options(&self, only: Option<Only>) -> EncodeOptions {
        EncodeOptions {
            meshes: only != Some(Only::Interpolators),
            interpolators: only != Some(Only::Meshes),
            pos_bits: self.pos_bits,
            tex_bits: Some(self.tex_bits),
            tolerance: self.tolerance,
            angle_tolerance: self.angle_tolerance,
            raw_normals: self.raw_normals,
            lossless: self.lossless,
            only_if_smaller: true,
            scene_diagonal: None,
            decoders: self.decoders.clone(),
            format: self.format,
            predictor: self.predictor.map(|p| match p {
                PredictorArg::Delta => Predictor::Delta,
                PredictorArg::Parallelogram => Predictor::Parallelogram,
            }),
        }
    }
}

/// Inputs and outputs of encode and decode.
#[derive(Args)]
struct Io {
    /// Files or directories; `-` reads standard input. Gzip is detected by content.
    #[arg(required = true)]
    files: Vec<String>,
    /// Output file (one input) or directory (several); default: standard output.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Replace each input with its result (written atomically).
    #[arg(long)]
    in_place: bool,
    /// Compress the output with gzip (implied by an output name ending in .gz or .wrz).
    #[arg(long)]
    gzip: bool,
    /// Print the report as JSON (one object per file) instead of text.
    #[arg(long)]
    json: bool,
}

impl Io {
    fn outputs(&self) -> batch::Outputs {
        batch::Outputs {
            out: self.output.clone(),
            in_place: self.in_place,
            gzip: self.gzip,
        }
    }
    fn report(&self) -> code_cmd::Report {
        if self.json {
            code_cmd::Report::Json
        } else {
            code_cmd::Report::Text
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
enum PredictorArg {
    Delta,
    Parallelogram,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Only {
    /// IndexedFaceSets and PointSets.
    Meshes,
    Interpolators,
}

/// `wrlc decoders -o DIR`.
fn write_decoders(dir: &std::path::Path) -> i32 {
    let path = dir.join(DECODER_FILE);
    match std::fs::create_dir_all(dir)
        .and_then(|()| std::fs::write(&path, wrl_scene::coded::protos::decoder_file()))
    {
        Ok(()) => {
            eprintln!(
                "wrote {} (name it with --decoders extern:URL/{DECODER_FILE})",
                path.display()
            );
            0
        }
        Err(e) => {
            eprintln!("wrlc: {}: {e}", path.display());
            1
        }
    }
}

/// The name of the file `wrlc decoders` writes.
const DECODER_FILE: &str = "wrlc-decoders.wrl";

fn main() {
    let cli = Cli::parse();
    let code = match cli.command {
        Command::Check {
            files,
            format,
            strict,
        } => check_cmd::run(&files, format, strict),
        Command::Encode {
            io,
            coding,
            only,
            force,
        } => code_cmd::encode(
            &io.files,
            &io.outputs(),
            &coding.options(only),
            force,
            io.report(),
        ),
        Command::Stats {
            files,
            coding,
            json,
        } => stats_cmd::run(&files, &coding.options(None), json),
        Command::Decode { io } => code_cmd::decode(&io.files, &io.outputs(), io.report()),
        Command::Decoders { output } => write_decoders(&output),
        Command::Preview {
            file,
            port,
            no_open,
            xite,
        } => preview::run(&file, port, !no_open, &xite),
        Command::Lsp => wrl_lsp::run_stdio(),
    };
    std::process::exit(code);
}
