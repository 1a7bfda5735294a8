//! wrl-thumbnail: a small picture of a triangle mesh, as PNG bytes.
//!
//! One job: triangles in, PNG out. The view is orthographic from a fixed direction (by default
//! a three-quarter view: azimuth 45°, elevation 30°, +Y up), fitted to the projected bounding
//! box; faces are flat-shaded (Lambert, two-sided, one fixed light) and hidden surfaces are
//! removed with a z-buffer. The rasterizer is written here by hand because it is about a
//! hundred lines and a thumbnail needs nothing a GPU or a 3D crate would add.
//!
//! ```
//! let points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
//! let png = wrl_thumbnail::render_png(&points, &[[0, 1, 2]], &wrl_thumbnail::Options::default()).unwrap();
//! assert_eq!(&png[1..4], b"PNG");
//! ```

use std::fmt;

/// How to draw.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    pub width: u32,
    pub height: u32,
    /// Rotation of the viewer about +Y, from +Z towards +X, in degrees.
    pub azimuth_deg: f32,
    /// Height of the viewer above the XZ plane, in degrees.
    pub elevation_deg: f32,
    /// Empty pixels around the fitted picture, on each side.
    pub margin: u32,
    /// The surface colour at full light.
    pub color: [u8; 3],
    /// The pixels no triangle covers (transparent by default, so the picture suits light and
    /// dark backgrounds alike).
    pub background: [u8; 4],
}

impl Default for Options {
    fn default() -> Self {
        Options {
            width: 128,
            height: 128,
            azimuth_deg: 45.0,
            elevation_deg: 30.0,
            margin: 4,
            color: [205, 210, 225],
            background: [0, 0, 0, 0],
        }
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Error {
    /// No triangle to draw.
    Empty,
    /// A triangle names a point that is not there.
    BadIndex {
        triangle: usize,
        index: u32,
    },
    /// A point is NaN or infinite.
    NotFinite {
        point: usize,
    },
    /// Width or height is 0 or too large.
    Size,
    Png(String),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Empty => write!(f, "there is no triangle to draw"),
            Error::BadIndex { triangle, index } => write!(
                f,
                "triangle {triangle} names point {index}, which is not there"
            ),
            Error::NotFinite { point } => write!(f, "point {point} is not a finite number"),
            Error::Size => write!(f, "the picture must be 1 to 4096 pixels wide and high"),
            Error::Png(m) => write!(f, "PNG encoding failed: {m}"),
        }
    }
}

impl std::error::Error for Error {}

/// An RGBA picture, rows top to bottom.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

impl Image {
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ]
    }
}

type V3 = [f64; 3];

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn normalize(a: V3) -> Option<V3> {
    let l = dot(a, a).sqrt();
    (l > 0.0 && l.is_finite()).then(|| [a[0] / l, a[1] / l, a[2] / l])
}

/// The viewer's frame: `right` and `up` span the screen, `toward` points at the viewer.
struct View {
    right: V3,
    up: V3,
    toward: V3,
}

impl View {
    fn new(azimuth_deg: f32, elevation_deg: f32) -> View {
        let (az, el) = (
            (azimuth_deg as f64).to_radians(),
            (elevation_deg as f64).to_radians(),
        );
        let toward = [el.cos() * az.sin(), el.sin(), el.cos() * az.cos()];
        // Straight above or below, "up" on screen is -Z instead of +Y.
        let right = normalize(cross([0.0, 1.0, 0.0], toward)).unwrap_or([1.0, 0.0, 0.0]);
        let up = cross(toward, right);
        View { right, up, toward }
    }
}

/// Draws the mesh into an RGBA picture.
pub fn render(points: &[[f32; 3]], triangles: &[[u32; 3]], opts: &Options) -> Result<Image, Error> {
    if opts.width == 0 || opts.height == 0 || opts.width > 4096 || opts.height > 4096 {
        return Err(Error::Size);
    }
    if triangles.is_empty() {
        return Err(Error::Empty);
    }
    for (t, tri) in triangles.iter().enumerate() {
        if let Some(&index) = tri.iter().find(|&&i| i as usize >= points.len()) {
            return Err(Error::BadIndex { triangle: t, index });
        }
    }
    if let Some(point) = points.iter().position(|p| p.iter().any(|c| !c.is_finite())) {
        return Err(Error::NotFinite { point });
    }
    let view = View::new(opts.azimuth_deg, opts.elevation_deg);
    let world = |i: u32| -> V3 {
        let p = points[i as usize];
        [p[0] as f64, p[1] as f64, p[2] as f64]
    };
    // Screen x, y and depth (larger is nearer) of every point a triangle uses.
    let project = |p: V3| [dot(p, view.right), dot(p, view.up), dot(p, view.toward)];
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for &i in triangles.iter().flatten() {
        let s = project(world(i));
        for k in 0..2 {
            lo[k] = lo[k].min(s[k]);
            hi[k] = hi[k].max(s[k]);
        }
    }
    let (w, h) = (opts.width as f64, opts.height as f64);
    let avail_w = (w - 2.0 * opts.margin as f64).max(1.0);
    let avail_h = (h - 2.0 * opts.margin as f64).max(1.0);
    let extent = [hi[0] - lo[0], hi[1] - lo[1]];
    // One scale for both axes keeps the proportions; a mesh with no extent draws nothing.
    let scale = [avail_w / extent[0], avail_h / extent[1]]
        .into_iter()
        .filter(|s| s.is_finite())
        .fold(f64::INFINITY, f64::min);
    let scale = if scale.is_finite() { scale } else { 1.0 };
    let center = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
    let to_pixel = |s: [f64; 3]| {
        [
            w / 2.0 + (s[0] - center[0]) * scale,
            h / 2.0 - (s[1] - center[1]) * scale,
            s[2],
        ]
    };

    // The light comes from over the viewer's left shoulder.
    let light = normalize([
        view.toward[0] + 0.5 * view.up[0] - 0.4 * view.right[0],
        view.toward[1] + 0.5 * view.up[1] - 0.4 * view.right[1],
        view.toward[2] + 0.5 * view.up[2] - 0.4 * view.right[2],
    ])
    .expect("a unit light");

    let (pw, ph) = (opts.width as usize, opts.height as usize);
    let mut depth = vec![f64::NEG_INFINITY; pw * ph];
    let mut rgba: Vec<u8> = opts
        .background
        .iter()
        .copied()
        .cycle()
        .take(pw * ph * 4)
        .collect();
    for tri in triangles {
        let [a, b, c] = tri.map(world);
        let Some(n) = normalize(cross(sub(b, a), sub(c, a))) else {
            continue;
        };
        // Two-sided: VRML meshes often have no consistent orientation (solid FALSE).
        let shade = 0.25 + 0.75 * dot(n, light).abs();
        let color = opts
            .color
            .map(|c| (c as f64 * shade).round().clamp(0.0, 255.0) as u8);
        let [p0, p1, p2] = [a, b, c].map(|p| to_pixel(project(p)));
        let area = edge(p0, p1, p2);
        if area == 0.0 {
            continue;
        }
        let x0 = p0[0].min(p1[0]).min(p2[0]).floor().max(0.0) as usize;
        let x1 = (p0[0].max(p1[0]).max(p2[0]).ceil() as usize).min(pw);
        let y0 = p0[1].min(p1[1]).min(p2[1]).floor().max(0.0) as usize;
        let y1 = (p0[1].max(p1[1]).max(p2[1]).ceil() as usize).min(ph);
        for y in y0..y1 {
            for x in x0..x1 {
                let q = [x as f64 + 0.5, y as f64 + 0.5, 0.0];
                let (w0, w1, w2) = (
                    edge(p1, p2, q) / area,
                    edge(p2, p0, q) / area,
                    edge(p0, p1, q) / area,
                );
                if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                    continue;
                }
                let z = w0 * p0[2] + w1 * p1[2] + w2 * p2[2];
                let i = y * pw + x;
                if z > depth[i] {
                    depth[i] = z;
                    rgba[i * 4..i * 4 + 4].copy_from_slice(&[color[0], color[1], color[2], 255]);
                }
            }
        }
    }
    Ok(Image {
        width: opts.width,
        height: opts.height,
        rgba,
    })
}

/// Twice the signed area of (a, b, c) in screen coordinates.
fn edge(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// An RGBA picture as PNG bytes.
pub fn encode_png(image: &Image) -> Result<Vec<u8>, Error> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, image.width, image.height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().map_err(|e| Error::Png(e.to_string()))?;
    writer
        .write_image_data(&image.rgba)
        .map_err(|e| Error::Png(e.to_string()))?;
    writer.finish().map_err(|e| Error::Png(e.to_string()))?;
    Ok(out)
}

/// Draws the mesh and encodes it as PNG.
pub fn render_png(
    points: &[[f32; 3]],
    triangles: &[[u32; 3]],
    opts: &Options,
) -> Result<Vec<u8>, Error> {
    encode_png(&render(points, triangles, opts)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Looking straight down -Z: screen x is world x, screen y is world y.
    fn front(size: u32) -> Options {
        Options {
            width: size,
            height: size,
            azimuth_deg: 0.0,
            elevation_deg: 0.0,
            margin: 0,
            ..Options::default()
        }
    }

    fn covered(img: &Image) -> Vec<(u32, u32)> {
        (0..img.height)
            .flat_map(|y| (0..img.width).map(move |x| (x, y)))
            .filter(|&(x, y)| img.pixel(x, y)[3] == 255)
            .collect()
    }

    #[test]
    fn one_triangle_covers_the_lower_left_half() {
        let points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let img = render(&points, &[[0, 1, 2]], &front(16)).unwrap();
        // Fitted to the whole picture: a pixel is covered when its centre is below the
        // diagonal from the top-left to the bottom-right corner (image y grows down).
        for y in 0..16 {
            for x in 0..16 {
                let (cx, cy) = (x as f64 + 0.5, 16.0 - (y as f64 + 0.5));
                let inside = cx + cy <= 16.0;
                assert_eq!(img.pixel(x, y)[3] == 255, inside, "pixel ({x}, {y})");
            }
        }
        // x <= y: the 16 centres on the diagonal lie on the edge and count as inside.
        assert_eq!(covered(&img).len(), 16 * 17 / 2);
        // Lit, not black, and never brighter than the surface colour.
        let p = img.pixel(1, 14);
        assert!(p[0] > 50 && p[0] <= 205, "{p:?}");
    }

    #[test]
    fn the_nearer_triangle_wins_whatever_the_order() {
        // A square facing the viewer at z = 0 and a tilted one in front of it at z = 1.
        let points = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.25, 0.25, 1.0],
            [0.75, 0.25, 1.5],
            [0.75, 0.75, 1.5],
            [0.25, 0.75, 1.0],
        ];
        let back = [[0, 1, 2], [0, 2, 3]];
        let near = [[4, 5, 6], [4, 6, 7]];
        let one: Vec<[u32; 3]> = back.iter().chain(near.iter()).copied().collect();
        let two: Vec<[u32; 3]> = near.iter().chain(back.iter()).copied().collect();
        let (a, b) = (
            render(&points, &one, &front(32)).unwrap(),
            render(&points, &two, &front(32)).unwrap(),
        );
        assert_eq!(a, b);
        assert_ne!(
            a.pixel(16, 16),
            a.pixel(2, 2),
            "the middle shows the tilted square, shaded differently"
        );
    }

    #[test]
    fn empty_and_bad_input_are_errors() {
        assert_eq!(render(&[], &[], &Options::default()), Err(Error::Empty));
        assert_eq!(
            render(&[[0.0; 3]], &[[0, 0, 1]], &Options::default()),
            Err(Error::BadIndex {
                triangle: 0,
                index: 1
            })
        );
        assert_eq!(
            render(
                &[[f32::NAN, 0.0, 0.0]; 3],
                &[[0, 1, 2]],
                &Options::default()
            ),
            Err(Error::NotFinite { point: 0 })
        );
        assert_eq!(
            render(
                &[[0.0; 3]; 3],
                &[[0, 1, 2]],
                &Options {
                    width: 0,
                    ..Options::default()
                }
            ),
            Err(Error::Size)
        );
        // All points in one place: nothing to see, a blank (transparent) picture.
        let img = render(&[[1.0; 3]; 3], &[[0, 1, 2]], &Options::default()).unwrap();
        assert!(covered(&img).is_empty());
    }

    #[test]
    fn png_decodes_to_the_right_size() {
        // A unit cube in the default three-quarter view.
        let p = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [1.0, 1.0, 1.0],
            [0.0, 1.0, 1.0],
        ];
        let quads = [
            [0, 1, 2, 3],
            [4, 5, 6, 7],
            [0, 1, 5, 4],
            [3, 2, 6, 7],
            [0, 3, 7, 4],
            [1, 2, 6, 5],
        ];
        let tris: Vec<[u32; 3]> = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        let bytes = render_png(&p, &tris, &Options::default()).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(&bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (128, 128));
        assert_eq!(info.color_type, png::ColorType::Rgba);
        let img = render(&p, &tris, &Options::default()).unwrap();
        assert_eq!(&buf[..info.buffer_size()], &img.rgba[..]);
        // Three faces show, with three different shades; the corners stay transparent.
        let mut shades: Vec<[u8; 4]> = covered(&img)
            .iter()
            .map(|&(x, y)| img.pixel(x, y))
            .collect();
        shades.sort();
        shades.dedup();
        assert_eq!(shades.len(), 3, "{shades:?}");
        assert_eq!(img.pixel(0, 0)[3], 0);
    }
}
