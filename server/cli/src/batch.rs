//! Running one transformation (encode or decode) over many files: where each output goes,
//! writing it atomically (a temporary file renamed into place, so a failure never leaves a
//! half-written file or destroys the input of `--in-place`), gzip on request or by the output
//! name, several files in parallel, and a progress bar on a terminal.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use crate::input::{expand_inputs, read_scene};

/// Where results go.
#[derive(Clone, Debug)]
pub struct Outputs {
    /// `-o`: a file (one input) or a directory (several inputs, or a directory input).
    pub out: Option<PathBuf>,
    pub in_place: bool,
    /// Compress the output with gzip (also implied by an output name ending in .gz or .wrz).
    pub gzip: bool,
}

/// What a transformation made of one file.
pub struct Transformed {
    pub bytes: Vec<u8>,
    /// Lines for stderr (warnings, refusals, the summary).
    pub messages: Vec<String>,
}

/// One input and its destination (`None`: standard output).
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    pub input: String,
    pub output: Option<PathBuf>,
}

/// Plans the jobs, or says why the arguments do not fit together.
pub fn plan(args: &[String], outputs: &Outputs) -> Result<Vec<Job>, String> {
    let inputs = expand_inputs(args);
    if inputs.is_empty() {
        return Err(
            "no input files (directories are searched for .wrl, .wrz, .wrl.gz and .x3dv files)"
                .into(),
        );
    }
    let from_dir = args.iter().any(|a| Path::new(a).is_dir());
    if outputs.in_place {
        if outputs.out.is_some() {
            return Err("--in-place and -o cannot be used together".into());
        }
        if inputs.iter().any(|i| i == "-") {
            return Err("--in-place needs files, not standard input".into());
        }
        return Ok(inputs
            .into_iter()
            .map(|i| Job {
                output: Some(PathBuf::from(&i)),
                input: i,
            })
            .collect());
    }
    match &outputs.out {
        None if inputs.len() == 1 && !from_dir => Ok(vec![Job {
            input: inputs[0].clone(),
            output: None,
        }]),
        None => Err("several inputs need -o DIR or --in-place".into()),
        Some(out) if inputs.len() == 1 && !from_dir && !out.is_dir() => Ok(vec![Job {
            input: inputs[0].clone(),
            output: Some(out.clone()),
        }]),
        Some(dir) => {
            if dir.exists() && !dir.is_dir() {
                return Err(format!(
                    "{} is not a directory (several inputs need -o DIR)",
                    dir.display()
                ));
            }
            let base = common_base(args);
            Ok(inputs
                .into_iter()
                .map(|i| {
                    let rel = base
                        .as_ref()
                        .and_then(|b| Path::new(&i).strip_prefix(b).ok().map(Path::to_path_buf));
                    let rel = rel.unwrap_or_else(|| {
                        PathBuf::from(Path::new(&i).file_name().unwrap_or_default())
                    });
                    Job {
                        output: Some(dir.join(rel)),
                        input: i,
                    }
                })
                .collect())
        }
    }
}

/// A single directory argument keeps its layout below the output directory.
fn common_base(args: &[String]) -> Option<PathBuf> {
    match args {
        [one] if Path::new(one).is_dir() => Some(PathBuf::from(one)),
        _ => None,
    }
}

fn wants_gzip(outputs: &Outputs, path: Option<&Path>) -> bool {
    outputs.gzip
        || path.is_some_and(|p| {
            let name = p.to_string_lossy().to_ascii_lowercase();
            name.ends_with(".gz") || name.ends_with(".wrz")
        })
}

/// gzip at the best compression.
pub fn gzip(bytes: &[u8]) -> Vec<u8> {
    gzip_at(bytes, 9)
}

/// gzip at a deflate level from 0 to 9.
pub fn gzip_at(bytes: &[u8], level: u32) -> Vec<u8> {
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::new(level));
    enc.write_all(bytes).expect("writing to memory");
    enc.finish().expect("writing to memory")
}

/// Writes `bytes` to `path` through a temporary file in the same directory and a rename.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.wrlc-{}.tmp", std::process::id()));
    let result = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Runs `transform` on every job (in parallel when there are several) and writes the
/// results. Returns the exit code: 0 when every file was transformed, 1 otherwise.
pub fn run<F>(jobs: &[Job], outputs: &Outputs, transform: F) -> i32
where
    F: Fn(&str, &[u8]) -> Result<Transformed, String> + Sync,
{
    let progress = (jobs.len() > 1 && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(jobs.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {wide_msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let failed = AtomicUsize::new(0);
    let next = AtomicUsize::new(0);
    let stderr = Mutex::new(());
    let say = |lines: &[String]| {
        let _guard = stderr.lock().unwrap_or_else(|e| e.into_inner());
        for l in lines {
            match &progress {
                Some(bar) => bar.println(l),
                None => eprintln!("{l}"),
            }
        }
    };
    let one = |job: &Job| -> Result<Vec<String>, String> {
        let bytes = read_scene(&job.input).map_err(|e| format!("{}: error: {e}", job.input))?;
        let done = transform(&job.input, &bytes)?;
        // --in-place keeps a gzip file gzip, whatever its name.
        let was_gzip = outputs.in_place
            && std::fs::read(&job.input).is_ok_and(|b| wrl_scene::gzip::is_gzip(&b));
        let out = if was_gzip || wants_gzip(outputs, job.output.as_deref()) {
            gzip(&done.bytes)
        } else {
            done.bytes
        };
        match &job.output {
            None => {
                let mut stdout = std::io::stdout().lock();
                stdout
                    .write_all(&out)
                    .and_then(|_| stdout.flush())
                    .map_err(|e| format!("{}: error: cannot write the output: {e}", job.input))?;
            }
            Some(path) => write_atomically(path, &out).map_err(|e| {
                format!("{}: error: cannot write {}: {e}", job.input, path.display())
            })?,
        }
        Ok(done.messages)
    };
    let workers = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(jobs.len())
        .max(1);
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(job) = jobs.get(i) else { break };
                match one(job) {
                    Ok(messages) => say(&messages),
                    Err(message) => {
                        failed.fetch_add(1, Ordering::Relaxed);
                        say(&[message]);
                    }
                }
                if let Some(bar) = &progress {
                    bar.set_message(job.input.clone());
                    bar.inc(1);
                }
            });
        }
    });
    if let Some(bar) = progress {
        bar.finish_and_clear();
    }
    i32::from(failed.load(Ordering::Relaxed) > 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outputs(out: Option<&str>, in_place: bool) -> Outputs {
        Outputs {
            out: out.map(PathBuf::from),
            in_place,
            gzip: false,
        }
    }

    #[test]
    fn plans_outputs_for_each_way_of_calling() {
        let dir = std::env::temp_dir().join(format!("wrlc-plan-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        for f in ["a.wrl", "sub/b.wrl.gz", "notes.txt"] {
            std::fs::write(dir.join(f), b"#VRML V2.0 utf8\n").unwrap();
        }
        let d = dir.to_string_lossy().to_string();
        let single = plan(&["x.wrl".into()], &outputs(None, false)).unwrap();
        assert_eq!(
            single,
            vec![Job {
                input: "x.wrl".into(),
                output: None
            }]
        );
        let to_file = plan(&["x.wrl".into()], &outputs(Some("y.wrz"), false)).unwrap();
        assert_eq!(to_file[0].output, Some(PathBuf::from("y.wrz")));
        assert!(wants_gzip(
            &outputs(None, false),
            to_file[0].output.as_deref()
        ));
        let tree = plan(std::slice::from_ref(&d), &outputs(Some("/tmp/out"), false)).unwrap();
        let outs: Vec<_> = tree.iter().map(|j| j.output.clone().unwrap()).collect();
        assert_eq!(
            outs,
            vec![
                PathBuf::from("/tmp/out/a.wrl"),
                PathBuf::from("/tmp/out/sub/b.wrl.gz")
            ]
        );
        assert!(
            plan(std::slice::from_ref(&d), &outputs(None, false)).is_err(),
            "a directory needs -o or --in-place"
        );
        assert!(plan(&["-".into()], &outputs(None, true)).is_err());
        let in_place = plan(&[d], &outputs(None, true)).unwrap();
        assert!(in_place
            .iter()
            .all(|j| j.output.as_deref() == Some(Path::new(&j.input))));
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn atomic_write_replaces_the_file_whole() {
        let dir = std::env::temp_dir().join(format!("wrlc-write-{}", std::process::id()));
        let path = dir.join("deep/out.wrl");
        write_atomically(&path, b"one").unwrap();
        write_atomically(&path, b"two").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        assert_eq!(
            std::fs::read_dir(path.parent().unwrap()).unwrap().count(),
            1,
            "no temporary file left"
        );
        std::fs::remove_dir_all(dir).unwrap();
    }
}
