//! wrl-scenegen: generates valid VRML97 scenes.
//!
//! * [`ifs_scene`] builds a benchmark scene of a few big `IndexedFaceSet`s (bumpy terrain grids
//!   and bumpy spheres of quads and triangles, some with texture coordinates, normals or
//!   colours) sized to about a requested number of bytes.
//! * [`sample_scene`] builds the small, rich sample scene shipped as `samples/sample.wrl`.
//!
//! Output is deterministic: the same arguments give the same bytes. Randomness comes from a
//! small xorshift generator, so no extra crates are needed.

use std::f64::consts::PI;
use std::fmt::Write as _;

/// The VRML97 header line every generated file starts with.
pub const HEADER: &str = "#VRML V2.0 utf8";

/// A tiny xorshift64* generator: deterministic, seedable, good enough for bumps and choices.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        // Mix the seed so that 0 and small seeds still give a good state (never zero).
        let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        Rng(if z == 0 { 0x2545_F491_4F6C_DD1D } else { z })
    }

    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

// ---- meshes ---------------------------------------------------------------------------------

/// An indexed mesh: faces are lists of vertex indices (quads and triangles here).
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub points: Vec<[f64; 3]>,
    pub faces: Vec<Vec<u32>>,
    /// Per-vertex texture coordinates; `texCoordIndex` mirrors `coordIndex`.
    pub tex: Option<Vec<[f64; 2]>>,
    /// Per-vertex normals (written with `normalPerVertex TRUE`, indexed by `coordIndex`).
    pub normals: Option<Vec<[f64; 3]>>,
    /// Per-vertex colours.
    pub colors: Option<Vec<[f64; 3]>>,
}

impl Mesh {
    /// Checks that every index is in range and every optional array matches the points.
    pub fn check(&self) -> Result<(), String> {
        let n = self.points.len();
        for (i, f) in self.faces.iter().enumerate() {
            if f.len() < 3 {
                return Err(format!("face {i} has {} vertices", f.len()));
            }
            if let Some(&bad) = f.iter().find(|&&v| v as usize >= n) {
                return Err(format!("face {i} uses vertex {bad} of {n}"));
            }
        }
        let same = |what: &str, len: Option<usize>| match len {
            Some(l) if l != n => Err(format!("{what} has {l} entries for {n} points")),
            _ => Ok(()),
        };
        same("tex", self.tex.as_ref().map(Vec::len))?;
        same("normals", self.normals.as_ref().map(Vec::len))?;
        same("colors", self.colors.as_ref().map(Vec::len))?;
        Ok(())
    }
}

/// Smooth pseudo-random height field: a few sine waves with random phases plus small noise.
struct Bumps {
    waves: Vec<(f64, f64, f64, f64)>, // (amplitude, kx, kz, phase)
    noise: f64,
}

impl Bumps {
    fn new(rng: &mut Rng, amplitude: f64, noise: f64) -> Bumps {
        let waves = (0..5)
            .map(|i| {
                let k = (i + 1) as f64;
                (
                    amplitude / k,
                    rng.range(0.5, 1.5) * k,
                    rng.range(0.5, 1.5) * k,
                    rng.range(0.0, 2.0 * PI),
                )
            })
            .collect();
        Bumps { waves, noise }
    }

    fn at(&self, rng: &mut Rng, x: f64, z: f64) -> f64 {
        let smooth: f64 = self
            .waves
            .iter()
            .map(|&(a, kx, kz, p)| a * (kx * x + p).sin() * (kz * z + 0.7 * p).cos())
            .sum();
        smooth + self.noise * rng.range(-1.0, 1.0)
    }
}

/// Pushes one grid cell `a b c d` (counter-clockwise) as a quad, or sometimes as two
/// triangles, so both face sizes appear.
fn push_cell(
    faces: &mut Vec<Vec<u32>>,
    rng: &mut Rng,
    a: u32,
    b: u32,
    c: u32,
    d: u32,
    tri_share: f64,
) {
    if rng.unit() < tri_share {
        faces.push(vec![a, b, c]);
        faces.push(vec![a, c, d]);
    } else {
        faces.push(vec![a, b, c, d]);
    }
}

/// A terrain grid of `nx` by `nz` cells over `size` by `size` units, centred on the origin.
pub fn terrain(
    rng: &mut Rng,
    nx: usize,
    nz: usize,
    size: f64,
    height: f64,
    tri_share: f64,
) -> Mesh {
    let bumps = Bumps::new(rng, height, height * 0.03);
    let mut mesh = Mesh::default();
    let mut tex = Vec::new();
    for j in 0..=nz {
        for i in 0..=nx {
            let u = i as f64 / nx as f64;
            let v = j as f64 / nz as f64;
            let x = (u - 0.5) * size;
            let z = (v - 0.5) * size;
            let y = bumps.at(rng, x / size * 6.0, z / size * 6.0);
            mesh.points.push([x, y, z]);
            tex.push([u, 1.0 - v]);
        }
    }
    let row = (nx + 1) as u32;
    for j in 0..nz as u32 {
        for i in 0..nx as u32 {
            let a = j * row + i;
            // Counter-clockwise seen from above (+y).
            push_cell(
                &mut mesh.faces,
                rng,
                a,
                a + row,
                a + row + 1,
                a + 1,
                tri_share,
            );
        }
    }
    mesh.tex = Some(tex);
    mesh
}

/// A bumpy sphere of `nlat` rings by `nlon` segments; the pole rows are triangles. The seam
/// repeats its vertices so texture coordinates can wrap.
pub fn bumpy_sphere(
    rng: &mut Rng,
    nlat: usize,
    nlon: usize,
    radius: f64,
    bump: f64,
    tri_share: f64,
) -> Mesh {
    let bumps = Bumps::new(rng, bump, bump * 0.05);
    let mut mesh = Mesh::default();
    let mut tex = Vec::new();
    let mut normals = Vec::new();
    for i in 0..=nlat {
        let theta = PI * i as f64 / nlat as f64;
        for j in 0..=nlon {
            let phi = 2.0 * PI * (j % nlon) as f64 / nlon as f64;
            let n = [
                theta.sin() * phi.cos(),
                theta.cos(),
                -theta.sin() * phi.sin(),
            ];
            let pole = i == 0 || i == nlat;
            let r = radius
                + if pole {
                    0.0
                } else {
                    bumps.at(rng, theta * 2.0, phi * 2.0)
                };
            mesh.points.push([n[0] * r, n[1] * r, n[2] * r]);
            normals.push(n);
            tex.push([j as f64 / nlon as f64, 1.0 - i as f64 / nlat as f64]);
        }
    }
    let row = (nlon + 1) as u32;
    for i in 0..nlat as u32 {
        for j in 0..nlon as u32 {
            let a = i * row + j; // upper left
            let b = a + row; // lower left
            if i == 0 {
                faces_push(&mut mesh.faces, [a, b, b + 1]);
            } else if i == nlat as u32 - 1 {
                faces_push(&mut mesh.faces, [a, b, a + 1]);
            } else {
                push_cell(&mut mesh.faces, rng, a, b, b + 1, a + 1, tri_share);
            }
        }
    }
    mesh.tex = Some(tex);
    mesh.normals = Some(normals);
    mesh
}

fn faces_push(faces: &mut Vec<Vec<u32>>, f: [u32; 3]) {
    faces.push(f.to_vec());
}

/// A torus around the y axis: `nu` segments around, `nv` around the tube; all quads.
pub fn torus(nu: usize, nv: usize, major: f64, minor: f64) -> Mesh {
    let mut mesh = Mesh::default();
    let mut tex = Vec::new();
    for i in 0..=nu {
        let u = 2.0 * PI * (i % nu) as f64 / nu as f64;
        for j in 0..=nv {
            let v = 2.0 * PI * (j % nv) as f64 / nv as f64;
            let r = major + minor * v.cos();
            mesh.points
                .push([r * u.cos(), minor * v.sin(), -r * u.sin()]);
            tex.push([i as f64 / nu as f64, j as f64 / nv as f64]);
        }
    }
    let row = (nv + 1) as u32;
    for i in 0..nu as u32 {
        for j in 0..nv as u32 {
            let a = i * row + j;
            // Counter-clockwise seen from outside.
            mesh.faces.push(vec![a, a + row, a + row + 1, a + 1]);
        }
    }
    mesh.tex = Some(tex);
    mesh
}

/// A unit cube (edge 2, centred) with one colour per face.
pub fn cube() -> (Mesh, Vec<[f64; 3]>) {
    let mut mesh = Mesh::default();
    for &y in &[-1.0, 1.0] {
        for &(x, z) in &[(-1.0, 1.0), (1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
            mesh.points.push([x, y, z]);
        }
    }
    mesh.faces = vec![
        vec![0, 1, 2, 3].into_iter().rev().collect(), // bottom, facing -y
        vec![4, 5, 6, 7],                             // top
        vec![0, 1, 5, 4],                             // front (+z)
        vec![1, 2, 6, 5],                             // right
        vec![2, 3, 7, 6],                             // back
        vec![3, 0, 4, 7],                             // left
    ];
    let face_colors = vec![
        [0.9, 0.2, 0.2],
        [0.2, 0.9, 0.2],
        [0.2, 0.2, 0.9],
        [0.9, 0.9, 0.2],
        [0.2, 0.9, 0.9],
        [0.9, 0.2, 0.9],
    ];
    (mesh, face_colors)
}

// ---- writing ----------------------------------------------------------------------------------

/// Writes a number with up to `decimals` fractional digits and no trailing zeros, the way
/// exporters usually do (`0.5`, `-1`, `0.1234`).
fn num(out: &mut String, x: f64, decimals: usize) {
    let start = out.len();
    let _ = write!(out, "{x:.decimals$}");
    if out[start..].contains('.') {
        let trimmed = out[start..]
            .trim_end_matches('0')
            .trim_end_matches('.')
            .len();
        out.truncate(start + trimmed);
    }
    if &out[start..] == "-0" {
        out.truncate(start);
        out.push('0');
    }
}

fn indent(out: &mut String, level: usize) {
    for _ in 0..level {
        out.push_str("  ");
    }
}

/// Writes `name [ v v v, v v v, ... ]`, `per_line` vectors a line, comma-separated like many
/// exporters do.
fn vec_field<const N: usize>(
    out: &mut String,
    level: usize,
    name: &str,
    values: &[[f64; N]],
    decimals: usize,
    per_line: usize,
) {
    indent(out, level);
    out.push_str(name);
    out.push_str(" [\n");
    for (k, v) in values.iter().enumerate() {
        if k % per_line == 0 {
            indent(out, level + 1);
        }
        for (c, &x) in v.iter().enumerate() {
            if c > 0 {
                out.push(' ');
            }
            num(out, x, decimals);
        }
        if k + 1 < values.len() {
            out.push(',');
        }
        out.push(if k % per_line == per_line - 1 || k + 1 == values.len() {
            '\n'
        } else {
            ' '
        });
    }
    indent(out, level);
    out.push_str("]\n");
}

/// Writes `name [ a b c d -1 ... ]`, `per_line` faces a line.
fn index_field(out: &mut String, level: usize, name: &str, faces: &[Vec<u32>], per_line: usize) {
    indent(out, level);
    out.push_str(name);
    out.push_str(" [\n");
    for (k, f) in faces.iter().enumerate() {
        if k % per_line == 0 {
            indent(out, level + 1);
        }
        for &v in f {
            let _ = write!(out, "{v} ");
        }
        out.push_str("-1");
        out.push(if k % per_line == per_line - 1 || k + 1 == faces.len() {
            '\n'
        } else {
            ' '
        });
    }
    indent(out, level);
    out.push_str("]\n");
}

/// What to write of a mesh besides points and faces.
#[derive(Clone, Copy, Debug, Default)]
pub struct IfsOptions {
    pub tex: bool,
    pub normals: bool,
    pub colors: bool,
    pub solid: bool,
    pub crease_angle: Option<f64>,
}

/// Writes `geometry IndexedFaceSet { ... }` at `level`.
fn write_ifs(out: &mut String, level: usize, mesh: &Mesh, opts: IfsOptions) {
    debug_assert_eq!(mesh.check(), Ok(()));
    indent(out, level);
    out.push_str("geometry IndexedFaceSet {\n");
    let l = level + 1;
    indent(out, l);
    out.push_str("coord Coordinate {\n");
    vec_field(out, l + 1, "point", &mesh.points, 4, 3);
    indent(out, l);
    out.push_str("}\n");
    index_field(out, l, "coordIndex", &mesh.faces, 6);
    if opts.tex {
        if let Some(tex) = &mesh.tex {
            indent(out, l);
            out.push_str("texCoord TextureCoordinate {\n");
            vec_field(out, l + 1, "point", tex, 4, 6);
            indent(out, l);
            out.push_str("}\n");
            index_field(out, l, "texCoordIndex", &mesh.faces, 6);
        }
    }
    if opts.normals {
        if let Some(normals) = &mesh.normals {
            indent(out, l);
            out.push_str("normal Normal {\n");
            vec_field(out, l + 1, "vector", normals, 4, 3);
            indent(out, l);
            out.push_str("}\n");
            indent(out, l);
            out.push_str("normalPerVertex TRUE\n");
        }
    }
    if opts.colors {
        if let Some(colors) = &mesh.colors {
            indent(out, l);
            out.push_str("color Color {\n");
            vec_field(out, l + 1, "color", colors, 3, 4);
            indent(out, l);
            out.push_str("}\n");
            indent(out, l);
            out.push_str("colorPerVertex TRUE\n");
        }
    }
    indent(out, l);
    out.push_str(if opts.solid {
        "solid TRUE\n"
    } else {
        "solid FALSE\n"
    });
    indent(out, l);
    out.push_str("ccw TRUE\n");
    if let Some(a) = opts.crease_angle {
        indent(out, l);
        out.push_str("creaseAngle ");
        num(out, a, 3);
        out.push('\n');
    }
    indent(out, level);
    out.push_str("}\n");
}

/// Colours a terrain by height: green lowlands, brown slopes, white peaks.
fn height_colors(mesh: &Mesh) -> Vec<[f64; 3]> {
    let (lo, hi) = mesh
        .points
        .iter()
        .fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            (lo.min(p[1]), hi.max(p[1]))
        });
    let span = (hi - lo).max(1e-9);
    mesh.points
        .iter()
        .map(|p| {
            let t = (p[1] - lo) / span;
            if t < 0.5 {
                let s = t * 2.0;
                [0.2 + 0.3 * s, 0.6 - 0.2 * s, 0.15 + 0.05 * s]
            } else {
                let s = (t - 0.5) * 2.0;
                [0.5 + 0.45 * s, 0.4 + 0.55 * s, 0.2 + 0.75 * s]
            }
        })
        .collect()
}

// ---- the benchmark scene ------------------------------------------------------------------------

/// Builds the IFS scene at resolution `r` (the terrain has `r` by `r` cells).
fn ifs_scene_at(r: usize, seed: u64) -> String {
    let mut rng = Rng::new(seed);
    let r = r.max(2);
    let mut out = String::new();
    out.push_str(HEADER);
    out.push('\n');
    let _ = writeln!(
        out,
        "# Generated by wrl-scenegen: ifs_scene(resolution {r}, seed {seed})."
    );
    out.push_str(
        "# Big IndexedFaceSets for parser benchmarks: terrain grids and bumpy spheres of quads\n",
    );
    out.push_str(
        "# and triangles, with texture coordinates, normals and colours on some of them.\n\n",
    );
    out.push_str("WorldInfo {\n  title \"wrl-scenegen IFS benchmark scene\"\n  info [ \"generated\", \"deterministic\" ]\n}\n");
    out.push_str("NavigationInfo { type [ \"EXAMINE\", \"ANY\" ] headlight TRUE }\n");
    out.push_str(
        "Viewpoint { position 0 12 30 orientation 1 0 0 -0.38 description \"Overview\" }\n",
    );
    out.push_str("DirectionalLight { direction -0.4 -1 -0.3 intensity 0.8 }\n\n");

    // 1. A textured terrain with per-vertex colours; it defines the shared material.
    let mut ground = terrain(&mut rng, r, r, 20.0, 1.5, 0.3);
    ground.colors = Some(height_colors(&ground));
    out.push_str("# Terrain: textured grid with per-vertex colours.\n");
    out.push_str("DEF Terrain Transform {\n  translation 0 -2 0\n  children [\n    Shape {\n");
    out.push_str("      appearance Appearance {\n");
    out.push_str("        material DEF SharedMaterial Material {\n          diffuseColor 0.8 0.7 0.5\n          specularColor 0.2 0.2 0.2\n          shininess 0.15\n        }\n");
    out.push_str(
        "        texture ImageTexture { url [ \"terrain.png\" ] repeatS TRUE repeatT TRUE }\n",
    );
    out.push_str("      }\n");
    write_ifs(
        &mut out,
        3,
        &ground,
        IfsOptions {
            tex: true,
            colors: true,
            crease_angle: Some(1.2),
            ..Default::default()
        },
    );
    out.push_str("    }\n  ]\n}\n\n");
    drop(ground);

    // 2. A bumpy sphere with explicit normals.
    let ball = bumpy_sphere(&mut rng, (r / 2).max(3), r.max(3), 4.0, 0.3, 0.2);
    out.push_str("# Bumpy sphere with per-vertex normals.\n");
    out.push_str(
        "DEF Ball Transform {\n  translation -6 3 0\n  rotation 0 1 0 0.5\n  children Shape {\n",
    );
    out.push_str("    appearance Appearance {\n      material Material { diffuseColor 0.3 0.5 0.9 shininess 0.6 }\n    }\n");
    write_ifs(
        &mut out,
        2,
        &ball,
        IfsOptions {
            normals: true,
            solid: true,
            ..Default::default()
        },
    );
    out.push_str("  }\n}\n\n");
    drop(ball);

    // 3. A second, smaller terrain that reuses the material.
    let half = (r / 2).max(2);
    let hill = terrain(&mut rng, half, half, 8.0, 2.0, 0.5);
    out.push_str("# A small hill reusing the shared material.\n");
    out.push_str("Transform {\n  translation 8 0 -4\n  scale 1 1.5 1\n  children [\n    Shape {\n");
    out.push_str("      appearance Appearance { material USE SharedMaterial }\n");
    write_ifs(&mut out, 3, &hill, IfsOptions::default());
    out.push_str("    }\n  ]\n}\n\n");
    drop(hill);

    // 4. A textured bumpy sphere.
    let moon = bumpy_sphere(&mut rng, (r / 2).max(3), r.max(3), 2.5, 0.15, 0.1);
    out.push_str("# Textured bumpy sphere.\n");
    out.push_str("DEF Moon Transform {\n  translation 6 6 -2\n  children [\n    Shape {\n");
    out.push_str("      appearance Appearance {\n        material USE SharedMaterial\n");
    out.push_str("        texture ImageTexture { url \"moon.jpg\" }\n");
    out.push_str("        textureTransform TextureTransform { scale 2 1 }\n      }\n");
    write_ifs(
        &mut out,
        3,
        &moon,
        IfsOptions {
            tex: true,
            crease_angle: Some(0.8),
            ..Default::default()
        },
    );
    out.push_str("    }\n  ]\n}\n");
    out.push_str("# end of scene\n");
    out
}

/// A valid VRML97 scene of a few big IndexedFaceSets, about `target_bytes` long (within about
/// one percent for targets of a few MB and more, a few percent at a few hundred KB; small targets give a small minimum scene of ~25 KB).
pub fn ifs_scene(target_bytes: usize, seed: u64) -> Vec<u8> {
    // Size is a quadratic in the resolution: fit it from three small trials, then solve.
    let trials = [8usize, 16, 32];
    let sizes: Vec<f64> = trials
        .iter()
        .map(|&r| ifs_scene_at(r, seed).len() as f64)
        .collect();
    let target = target_bytes as f64;
    if target <= sizes[0] {
        return ifs_scene_at(trials[0], seed).into_bytes();
    }
    // s(r) = a r^2 + b r + c through the three points (r = 8, 16, 32).
    let (r0, r1, r2) = (8.0, 16.0, 32.0);
    let (s0, s1, s2) = (sizes[0], sizes[1], sizes[2]);
    let d01 = (s1 - s0) / (r1 - r0);
    let d12 = (s2 - s1) / (r2 - r1);
    let a = (d12 - d01) / (r2 - r0);
    let b = d01 - a * (r0 + r1);
    let c = s0 - a * r0 * r0 - b * r0;
    let r = if a > 0.0 {
        (-b + (b * b - 4.0 * a * (c - target)).max(0.0).sqrt()) / (2.0 * a)
    } else {
        r0 * target / s0
    };
    // Index numbers get longer as the mesh grows, so the fit undershoots a little at large
    // sizes: correct once with the measured size (the size grows about with r squared).
    let r = r.round().max(2.0) as usize;
    let first = ifs_scene_at(r, seed);
    let ratio = target / first.len() as f64;
    if (ratio - 1.0).abs() <= 0.01 {
        return first.into_bytes();
    }
    let corrected = ((r as f64) * ratio.sqrt()).round().max(2.0) as usize;
    if corrected == r {
        return first.into_bytes();
    }
    drop(first);
    ifs_scene_at(corrected, seed).into_bytes()
}

// ---- the sample scene -----------------------------------------------------------------------------

/// A small PixelTexture: a `w` by `h` RGB image given by `pixel(x, y)`.
fn pixel_texture(
    out: &mut String,
    level: usize,
    w: usize,
    h: usize,
    pixel: impl Fn(usize, usize) -> u32,
) {
    indent(out, level);
    let _ = writeln!(out, "texture PixelTexture {{");
    indent(out, level + 1);
    let _ = write!(out, "image {w} {h} 3");
    for y in 0..h {
        out.push('\n');
        indent(out, level + 2);
        for x in 0..w {
            let _ = write!(out, " 0x{:06X}", pixel(x, y) & 0xFFFFFF);
        }
    }
    out.push('\n');
    indent(out, level);
    out.push_str("}\n");
}

/// The sample scene shipped as `samples/sample.wrl`: a textured terrain, a textured torus
/// spinning under an OrientationInterpolator, a colour-per-face cube moved by a
/// PositionInterpolator, both driven by one TimeSensor through ROUTEs, two Viewpoints,
/// DEF/USE and a small PROTO. About 50 KB.
pub fn sample_scene() -> Vec<u8> {
    let mut rng = Rng::new(97);
    let mut out = String::new();
    out.push_str(HEADER);
    out.push('\n');
    out.push_str(
        "# wrlc sample scene, generated by `wrl-scenegen --sample samples/sample.wrl`.\n\
         # A textured terrain, a spinning textured torus, a cube that travels around it,\n\
         # marker posts made from a PROTO, and two viewpoints.\n\n",
    );
    out.push_str(
        r#"WorldInfo {
  title "wrlc sample scene"
  info [ "Generated by wrl-scenegen", "VRML97 (ISO/IEC 14772-1)" ]
}

NavigationInfo {
  type [ "EXAMINE", "ANY" ]
  headlight TRUE
  speed 2
}

Background {
  skyColor [ 0.1 0.2 0.5, 0.5 0.7 1, 0.85 0.9 1 ]
  skyAngle [ 1.2, 1.57 ]
  groundColor [ 0.2 0.15 0.1, 0.35 0.3 0.2 ]
  groundAngle [ 1.57 ]
}

DEF Overview Viewpoint {
  position 0 9 22
  orientation 1 0 0 -0.4
  fieldOfView 0.785398
  description "Overview"
}

DEF Close Viewpoint {
  position 6 3 8
  orientation 0 1 0 0.6
  description "Close to the torus"
}

DirectionalLight {
  direction -0.5 -1 -0.4
  intensity 0.9
  ambientIntensity 0.2
}

# A marker post: a cylinder with a coloured sphere on top.
PROTO Marker [
  field SFVec3f position 0 0 0
  field SFColor color 1 0.5 0
  field SFFloat height 2
] {
  Transform {
    translation IS position
    children [
      Shape {
        appearance Appearance {
          material DEF PostMaterial Material { diffuseColor 0.6 0.6 0.6 }
        }
        geometry Cylinder { radius 0.08 height IS height bottom FALSE }
      }
      Transform {
        translation 0 1 0
        children Shape {
          appearance Appearance {
            material Material { diffuseColor IS color emissiveColor 0.1 0.05 0 }
          }
          geometry Sphere { radius 0.25 }
        }
      }
    ]
  }
}

"#,
    );

    // The terrain: a textured grid with a checker PixelTexture.
    let ground = terrain(&mut rng, 16, 16, 24.0, 0.8, 0.25);
    out.push_str("# Terrain: a 16 x 16 grid of quads and triangles with a checker texture.\n");
    out.push_str("DEF Ground Transform {\n  translation 0 -1 0\n  children Shape {\n    appearance Appearance {\n");
    out.push_str("      material DEF Matte Material {\n        diffuseColor 0.55 0.75 0.45\n        specularColor 0 0 0\n        shininess 0\n      }\n");
    pixel_texture(&mut out, 3, 8, 8, |x, y| {
        if (x + y) % 2 == 0 {
            0x4CA03C
        } else {
            0x8CC864
        }
    });
    out.push_str("      textureTransform TextureTransform { scale 4 4 }\n");
    out.push_str("    }\n");
    write_ifs(
        &mut out,
        2,
        &ground,
        IfsOptions {
            tex: true,
            crease_angle: Some(1.0),
            ..Default::default()
        },
    );
    out.push_str("  }\n}\n\n");

    // The torus: textured with stripes, spun by an OrientationInterpolator.
    let ring = torus(24, 12, 2.0, 0.6);
    out.push_str("# Torus: stripes texture; its rotation is animated.\n");
    out.push_str("DEF TorusSpin Transform {\n  translation 0 2 0\n  children Shape {\n    appearance Appearance {\n");
    out.push_str("      material DEF Shiny Material {\n        diffuseColor 0.9 0.85 0.8\n        specularColor 0.8 0.8 0.8\n        shininess 0.7\n      }\n");
    pixel_texture(&mut out, 3, 4, 4, |x, _| {
        [0xD93B2B, 0xF2C12E, 0x2B6CD9, 0xF0F0F0][x]
    });
    out.push_str("    }\n");
    write_ifs(
        &mut out,
        2,
        &ring,
        IfsOptions {
            tex: true,
            solid: true,
            crease_angle: Some(0.9),
            ..Default::default()
        },
    );
    out.push_str("  }\n}\n\n");

    // The cube: untextured, one colour per face, moved by a PositionInterpolator.
    let (cube, face_colors) = cube();
    out.push_str("# Cube: untextured, one colour per face; it travels around the torus.\n");
    out.push_str("DEF Traveller Transform {\n  translation 5 1 0\n  scale 0.6 0.6 0.6\n  children DEF CubeShape Shape {\n");
    out.push_str("    appearance Appearance { material USE Shiny }\n");
    out.push_str("    geometry IndexedFaceSet {\n      coord Coordinate {\n");
    vec_field(&mut out, 4, "point", &cube.points, 1, 4);
    out.push_str("      }\n");
    index_field(&mut out, 3, "coordIndex", &cube.faces, 3);
    out.push_str("      color Color {\n");
    vec_field(&mut out, 4, "color", &face_colors, 2, 3);
    out.push_str("      }\n      colorPerVertex FALSE\n      solid TRUE\n    }\n  }\n}\n\n");

    // A second, smaller cube sharing the geometry and appearance through USE.
    out.push_str("# The same cube again, through USE.\n");
    out.push_str("Transform {\n  translation -7 0.5 -6\n  rotation 0 1 0 0.785398\n  children [ USE CubeShape ]\n}\n\n");

    // Marker posts from the PROTO.
    out.push_str("# Marker posts.\n");
    for (k, &(x, z)) in [(-9.0, -9.0), (9.0, -9.0), (9.0, 9.0), (-9.0, 9.0)]
        .iter()
        .enumerate()
    {
        let colors = ["1 0.2 0.2", "0.2 1 0.2", "0.2 0.4 1", "1 0.9 0.2"];
        let _ = writeln!(
            out,
            "Marker {{ position {x} 0 {z} color {} height {} }}",
            colors[k],
            1.5 + 0.25 * k as f64
        );
    }
    out.push('\n');

    // Animation: one clock, two interpolators.
    out.push_str("# Animation: one 8 second clock drives the torus spin and the cube's path.\n");
    out.push_str("DEF Clock TimeSensor {\n  cycleInterval 8\n  loop TRUE\n  startTime 0\n  stopTime -1\n}\n\n");
    let steps = 16;
    out.push_str("DEF Spin OrientationInterpolator {\n  key [");
    for k in 0..=4 {
        out.push(' ');
        num(&mut out, k as f64 / 4.0, 3);
    }
    out.push_str(" ]\n  keyValue [\n");
    for k in 0..=4 {
        out.push_str("    0 1 0 ");
        num(&mut out, k as f64 * PI / 2.0, 5);
        out.push_str(if k < 4 { ",\n" } else { "\n" });
    }
    out.push_str("  ]\n}\n\n");
    out.push_str("DEF Path PositionInterpolator {\n  key [\n   ");
    for k in 0..=steps {
        out.push(' ');
        num(&mut out, k as f64 / steps as f64, 4);
    }
    out.push_str("\n  ]\n  keyValue [\n");
    for k in 0..=steps {
        let a = 2.0 * PI * k as f64 / steps as f64;
        let p = [5.0 * a.cos(), 1.0 + 0.8 * (2.0 * a).sin(), -5.0 * a.sin()];
        out.push_str("   ");
        for c in p {
            out.push(' ');
            num(&mut out, c, 4);
        }
        out.push_str(if k < steps { ",\n" } else { "\n" });
    }
    out.push_str("  ]\n}\n\n");
    out.push_str("ROUTE Clock.fraction_changed TO Spin.set_fraction\n");
    out.push_str("ROUTE Spin.value_changed TO TorusSpin.set_rotation\n");
    out.push_str("ROUTE Clock.fraction_changed TO Path.set_fraction\n");
    out.push_str("ROUTE Path.value_changed TO Traveller.set_translation\n");
    out.into_bytes()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn num_formats_compactly() {
        let mut s = String::new();
        for x in [0.5, -1.0, 0.12345, -0.00001, 3.0, 10.25] {
            num(&mut s, x, 4);
            s.push(' ');
        }
        assert_eq!(s, "0.5 -1 0.1235 0 3 10.25 ");
    }

    #[test]
    fn meshes_are_consistent() {
        let mut rng = Rng::new(1);
        terrain(&mut rng, 7, 5, 10.0, 1.0, 0.4).check().unwrap();
        bumpy_sphere(&mut rng, 6, 9, 1.0, 0.1, 0.4).check().unwrap();
        torus(10, 6, 2.0, 0.5).check().unwrap();
        cube().0.check().unwrap();
    }

    #[test]
    fn rng_is_deterministic_and_spread() {
        let mut a = Rng::new(0);
        let mut b = Rng::new(0);
        let xs: Vec<f64> = (0..1000).map(|_| a.unit()).collect();
        let ys: Vec<f64> = (0..1000).map(|_| b.unit()).collect();
        assert_eq!(xs, ys);
        let mean = xs.iter().sum::<f64>() / 1000.0;
        assert!((0.4..0.6).contains(&mean), "mean {mean}");
        assert!(xs.iter().all(|x| (0.0..1.0).contains(x)));
    }
}
