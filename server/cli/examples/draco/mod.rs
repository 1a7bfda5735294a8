//! The Rust half of the Draco comparison (docs/draco-comparison.md): meshes go to a directory
//! for tools/draco/compare.py, which runs DracoPy and leaves the buffers beside them.

pub mod mesh;
pub mod text;

use std::path::{Path, PathBuf};
use std::process::Command;

/// Quantization handed to Draco: the positions' and texture coordinates' bits of the coded
/// column compared, and normal bits whose octahedral grid stays within 1° (8 bits: at most
/// 0.88° measured on random unit vectors; 7 bits gave 1.85°).
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    pub pos_bits: u32,
    pub tex_bits: u32,
    pub normal_bits: u32,
}

/// The three buffers compare.py writes for a mesh.
pub struct Buffers {
    /// All attributes.
    pub full: Vec<u8>,
    /// Positions only.
    pub positions: Vec<u8>,
    /// Positions collapsed onto one grid point: connectivity and constant overhead.
    pub connectivity: Vec<u8>,
}

/// Collects meshes in a directory and runs compare.py over them.
pub struct Batch {
    dir: PathBuf,
    listed: Vec<serde_json::Value>,
    settings: Settings,
}

impl Batch {
    pub fn new(dir: &Path, settings: Settings) -> std::io::Result<Batch> {
        std::fs::create_dir_all(dir)?;
        Ok(Batch {
            dir: dir.to_path_buf(),
            listed: Vec::new(),
            settings,
        })
    }

    /// Writes one mesh; returns its id.
    pub fn add(&mut self, input: &mesh::DracoInput) -> std::io::Result<usize> {
        let id = self.listed.len();
        std::fs::write(self.dir.join(format!("{id}.bin")), mesh::to_bin(input))?;
        self.listed.push(serde_json::json!({
            "id": id,
            "points": input.positions.len(),
            "triangles": input.triangles.len(),
            "tex": input.tex.is_some(),
            "normals": input.normals.is_some(),
            "colors": input.colors.is_some(),
        }));
        Ok(id)
    }

    /// Runs compare.py (`python3`, or `$PYTHON`) over the meshes written; its last line.
    pub fn run(&self) -> Result<String, String> {
        let listing = serde_json::json!({
            "settings": {
                "pos_bits": self.settings.pos_bits,
                "tex_bits": self.settings.tex_bits,
                "normal_bits": self.settings.normal_bits,
            },
            "meshes": self.listed,
        });
        std::fs::write(self.dir.join("meshes.json"), listing.to_string())
            .map_err(|e| e.to_string())?;
        let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
        let out = Command::new(&python)
            .arg(script())
            .arg(&self.dir)
            .output()
            .map_err(|e| format!("{python}: {e}"))?;
        let stdout = String::from_utf8_lossy(&out.stdout);
        if !out.status.success() {
            return Err(format!(
                "compare.py failed: {stdout}{}",
                String::from_utf8_lossy(&out.stderr)
            ));
        }
        Ok(stdout.lines().last().unwrap_or_default().to_string())
    }

    /// The buffers of mesh `id`, or why Draco refused it.
    pub fn buffers(&self, id: usize) -> Result<Buffers, String> {
        if let Ok(why) = std::fs::read_to_string(self.dir.join(format!("{id}.error"))) {
            return Err(format!("Draco: {why}"));
        }
        let read = |what: &str| {
            let path = self.dir.join(format!("{id}.{what}.drc"));
            std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))
        };
        Ok(Buffers {
            full: read("full")?,
            positions: read("pos")?,
            connectivity: read("conn")?,
        })
    }
}

/// tools/draco/compare.py of this checkout.
pub fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tools/draco/compare.py")
}
