//! `wrlc preview FILE`: a page on 127.0.0.1 that shows the scene in X_ITE and loads it again
//! when the file changes on disk (docs/preview.md).
//!
//! Routes: `/` the page; `/state` the file's version (modification time and size) as JSON, which
//! the page polls; `/scene/<path>` the files of the scene's folder (the scene itself among
//! them, so its relative URLs resolve there), read on every request; `/x_ite/<path>` the files of
//! a local X_ITE given with `--xite PATH`.

mod files;
mod http;

use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::UNIX_EPOCH;

use http::Response;

/// Where the page loads X_ITE from unless `--xite` says otherwise: the release that
/// tests/browser pins (server/cli/tests/preview_xite.rs checks that they agree).
pub const DEFAULT_XITE: &str = "https://cdn.jsdelivr.net/npm/x_ite@15.0.1/dist/x_ite.min.js";

/// How often the page asks for the file's version, in milliseconds.
const POLL_MS: u32 = 500;

const PAGE: &str = include_str!("page.html");

/// Where the page takes X_ITE from.
enum Xite {
    /// A URL the browser loads itself.
    Url(String),
    /// A local copy: its folder (served under /x_ite/, since X_ITE loads its components from
    /// beside its script) and the script's name in it.
    Local { dir: PathBuf, script: String },
}

impl Xite {
    fn parse(given: &str) -> Result<Xite, String> {
        if given.starts_with("http://") || given.starts_with("https://") {
            return Ok(Xite::Url(given.to_owned()));
        }
        let path = Path::new(given);
        let (dir, script) = if path.is_dir() {
            (path.to_path_buf(), "x_ite.min.js".to_owned())
        } else {
            let name = path
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or_default();
            let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
            (dir.unwrap_or(Path::new(".")).to_path_buf(), name.to_owned())
        };
        if !dir.join(&script).is_file() {
            return Err(format!(
                "--xite {given}: no {} (give x_ite.min.js, its dist folder, or a URL)",
                dir.join(&script).display()
            ));
        }
        let dir = dir
            .canonicalize()
            .map_err(|e| format!("--xite {given}: {e}"))?;
        Ok(Xite::Local { dir, script })
    }

    /// The script's URL as the page names it.
    fn script_url(&self) -> String {
        match self {
            Xite::Url(url) => url.clone(),
            Xite::Local { script, .. } => format!("/x_ite/{}", files::percent_encode(script)),
        }
    }
}

struct Preview {
    /// The scene file (canonical).
    scene: PathBuf,
    /// Its folder (canonical): everything under /scene/ comes from here.
    root: PathBuf,
    xite: Xite,
    page: String,
}

impl Preview {
    fn new(file: &Path, xite: Xite) -> Result<Preview, String> {
        let scene = file
            .canonicalize()
            .map_err(|e| format!("{}: {e}", file.display()))?;
        if !scene.is_file() {
            return Err(format!("{}: not a file", file.display()));
        }
        let root = scene.parent().expect("a file has a folder").to_path_buf();
        let name = scene
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| format!("{}: the file name is not UTF-8", file.display()))?
            .to_owned();
        let config = serde_json::json!({
            "name": name,
            "scene": format!("/scene/{}", files::percent_encode(&name)),
            "xite": xite.script_url(),
            "pollMs": POLL_MS,
        });
        // `</` cannot end the script early when written as `<\/`.
        let config = config.to_string().replace("</", "<\\/");
        let page = PAGE
            .replace("{{TITLE}}", &html_escape(&name))
            .replace("{{XITE}}", &html_escape(&xite.script_url()))
            .replace("{{CONFIG}}", &config);
        Ok(Preview {
            scene,
            root,
            xite,
            page,
        })
    }

    /// The file's version as the page compares it: modification time (ns) and size.
    fn state(&self) -> Response {
        let body = match std::fs::metadata(&self.scene) {
            Ok(m) => {
                let modified = m
                    .modified()
                    .ok()
                    .and_then(|t| t.duration_since(UNIX_EPOCH).ok())
                    .map_or(0, |d| d.as_nanos());
                serde_json::json!({ "version": format!("{modified}-{}", m.len()) })
            }
            Err(e) => serde_json::json!({ "error": format!("cannot read the file: {e}") }),
        };
        Response::ok("application/json", body.to_string().into_bytes())
    }

    fn answer(&self, path: &str) -> Response {
        if path == "/" {
            return Response::ok("text/html; charset=utf-8", self.page.clone().into_bytes());
        }
        if path == "/state" {
            return self.state();
        }
        let (root, rest, cacheable) = if let Some(rest) = path.strip_prefix("/scene/") {
            (&self.root, rest, false)
        } else if let (Some(rest), Xite::Local { dir, .. }) =
            (path.strip_prefix("/x_ite/"), &self.xite)
        {
            (dir, rest, true)
        } else if path
            .split('/')
            .any(|p| p == ".." || p.eq_ignore_ascii_case("%2e%2e"))
        {
            return Response::error(403);
        } else {
            return Response::error(404);
        };
        match files::resolve(root, rest) {
            Ok(file) => match std::fs::read(&file) {
                Ok(body) => Response {
                    cacheable,
                    ..Response::ok(files::content_type(&file), body)
                },
                Err(_) => Response::error(404),
            },
            Err(files::Refused::Outside) => Response::error(403),
            Err(files::Refused::Missing) => Response::error(404),
        }
    }

    fn serve(&self, stream: &TcpStream) {
        // A connection that sends nothing does not keep its thread for ever.
        let _ = stream.set_read_timeout(Some(std::time::Duration::from_secs(10)));
        let Some(request) = http::read_request(stream) else {
            http::write_response(stream, false, &Response::error(400));
            return;
        };
        let head_only = request.method == "HEAD";
        let response = if request.method != "GET" && !head_only {
            Response::error(405)
        } else if !request.host.as_deref().is_some_and(local_host) {
            // A page of another site whose name was made to point at 127.0.0.1 sends its own
            // host name: it reads nothing here.
            Response::error(403)
        } else {
            self.answer(&request.path)
        };
        http::write_response(stream, head_only, &response);
    }
}

/// Whether a Host header names this machine's loopback (any port: an editor may forward one).
fn local_host(host: &str) -> bool {
    let name = match host.strip_prefix('[') {
        Some(v6) => v6.split(']').next().unwrap_or_default(),
        None => host.rsplit_once(':').map_or(host, |(name, _)| name),
    };
    matches!(name, "127.0.0.1" | "localhost" | "::1")
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Opens `url` in the system's browser; a failure is only reported.
fn open_browser(url: &str) {
    let mut command = if cfg!(target_os = "macos") {
        std::process::Command::new("open")
    } else if cfg!(windows) {
        let mut c = std::process::Command::new("cmd");
        c.args(["/C", "start", ""]);
        c
    } else {
        std::process::Command::new("xdg-open")
    };
    command
        .arg(url)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null());
    if let Err(e) = command.spawn() {
        eprintln!("wrlc preview: could not open a browser ({e}); open {url} yourself");
    }
}

/// `wrlc preview`: serves until the process is stopped. Returns the exit code when it cannot
/// start.
pub fn run(file: &Path, port: u16, open: bool, xite: &str) -> i32 {
    let preview = match Xite::parse(xite).and_then(|xite| Preview::new(file, xite)) {
        Ok(p) => Arc::new(p),
        Err(e) => {
            eprintln!("wrlc preview: {e}");
            return 1;
        }
    };
    let listener = match TcpListener::bind(("127.0.0.1", port)) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("wrlc preview: cannot listen on 127.0.0.1:{port}: {e}");
            return 1;
        }
    };
    let port = listener.local_addr().map(|a| a.port()).unwrap_or(port);
    let url = format!("http://127.0.0.1:{port}/");
    {
        use std::io::Write;
        let mut out = std::io::stdout().lock();
        // Editors read this line to find the page.
        let _ = writeln!(out, "{url}");
        let _ = out.flush();
    }
    eprintln!(
        "wrlc preview: showing {} at {url} (X_ITE from {}); stop with Ctrl-C",
        preview.scene.display(),
        match &preview.xite {
            Xite::Url(u) => u.clone(),
            Xite::Local { dir, script } => dir.join(script).display().to_string(),
        }
    );
    if open {
        open_browser(&url);
    }
    for stream in listener.incoming() {
        let Ok(stream) = stream else { continue };
        let preview = Arc::clone(&preview);
        std::thread::spawn(move || preview.serve(&stream));
    }
    0
}
