#!/usr/bin/env python3
"""Draco side of the corpus comparison (docs/draco-comparison.md).

Usage: compare.py DIR

DIR/meshes.json lists the meshes that server/cli/examples/draco_compare.rs wrote, each with
its id, point and triangle counts and which attributes it has; DIR/<id>.bin holds, little
endian, the positions (f32 x 3 per point), then the texture coordinates (f32 x 2), normals
(f32 x 3) and colours (f32 x 3, 0..1) that it has, then the triangles (u32 x 3). Each
point is one distinct combination of the corner's VRML indices, so every attribute is per
point, as DracoPy takes them.

For every mesh three Draco buffers are written next to it:

* <id>.full.drc: the mesh with all its attributes, at the bits given on the command line of
  the Rust side (in meshes.json), compression level 10;
* <id>.pos.drc: the same triangles with positions only;
* <id>.conn.drc: positions only, quantized over a range so large that every position falls
  on the same grid point, so the position attribute costs a few constant bytes and what is
  left is connectivity. Draco removes duplicate positions before it quantizes, so the
  connectivity is the same as in the other two.

Every buffer is decoded again and checked: the same number of triangles, and every decoded
position within the bounding box of the input grown by one quantization step. The last line
printed is `DracoPy VERSION: encoded N meshes, T triangles, D dropped by Draco; R meshes refused`.
A mesh that Draco refuses to encode gets <id>.error with the reason instead of buffers.
"""

import json
import os
import sys

import DracoPy
import numpy as np

COMPRESSION_LEVEL = 10


def read_mesh(directory, mesh):
    raw = np.fromfile(os.path.join(directory, f"{mesh['id']}.bin"), dtype="<u4")
    points, triangles = mesh["points"], mesh["triangles"]
    at = 0

    def take(count, width, dtype):
        nonlocal at
        part = raw[at : at + count * width]
        at += count * width
        return part.view(dtype).reshape(count, width)

    arrays = {"points": take(points, 3, "<f4")}
    for name, width in (("tex", 2), ("normals", 3), ("colors", 3)):
        if mesh[name]:
            arrays[name] = take(points, width, "<f4")
    arrays["faces"] = take(triangles, 3, "<u4")
    if at != raw.size:
        raise SystemExit(f"mesh {mesh['id']}: {raw.size - at} words left over in the .bin")
    return arrays


def encode(arrays, settings, positions_only=False, collapsed=False):
    points = arrays["points"].astype(np.float64)
    options = dict(
        quantization_bits=settings["pos_bits"],
        compression_level=COMPRESSION_LEVEL,
    )
    if collapsed:
        low = points.min(axis=0)
        extent = max(float(np.ptp(points, axis=0).max()), 1.0)
        options["quantization_range"] = extent * 1e12
        options["quantization_origin"] = low
    if not positions_only:
        if "tex" in arrays:
            # DracoPy asks for float64 texture coordinates and normals.
            options["tex_coord"] = arrays["tex"].astype(np.float64)
            options["tex_coord_quantization_bits"] = settings["tex_bits"]
        if "normals" in arrays:
            options["normals"] = arrays["normals"].astype(np.float64)
            options["normal_quantization_bits"] = settings["normal_bits"]
        if "colors" in arrays:
            rgb = np.clip(np.rint(arrays["colors"] * 255.0), 0, 255)
            options["colors"] = rgb.astype(np.uint8)
    return DracoPy.encode(points, arrays["faces"], **options)


def check(buffer, arrays, settings, what):
    mesh = DracoPy.decode(buffer)
    faces = np.asarray(mesh.faces).reshape(-1, 3)
    decoded = np.asarray(mesh.points, dtype=np.float64).reshape(-1, 3)
    points = arrays["points"].astype(np.float64)
    if what != "conn" and len(decoded):
        extent = float(np.ptp(points, axis=0).max())
        step = extent / (2 ** settings["pos_bits"] - 1) + 1e-6 * max(1.0, extent)
        low, high = points.min(axis=0) - step, points.max(axis=0) + step
        if (decoded < low).any() or (decoded > high).any():
            raise SystemExit(f"{what}: a decoded position lies outside the input's box")
    return len(arrays["faces"]) - len(faces)


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    directory = sys.argv[1]
    with open(os.path.join(directory, "meshes.json")) as f:
        listing = json.load(f)
    settings = listing["settings"]
    triangles = dropped = refused = 0
    for mesh in listing["meshes"]:
        arrays = read_mesh(directory, mesh)
        try:
            variants = {
                "full": encode(arrays, settings),
                "pos": encode(arrays, settings, positions_only=True),
                "conn": encode(arrays, settings, positions_only=True, collapsed=True),
            }
        except DracoPy.EncodingFailedException as e:
            # Draco refuses some meshes (all triangles of zero area): the Rust side leaves them
            # as text and reports them.
            with open(os.path.join(directory, f"{mesh['id']}.error"), "w") as f:
                f.write(str(e) or type(e).__name__)
            refused += 1
            continue
        lost = {name: check(b, arrays, settings, name) for name, b in variants.items()}
        if len(set(lost.values())) != 1 or lost["full"] < 0:
            raise SystemExit(f"mesh {mesh['id']}: the three buffers disagree on faces: {lost}")
        for name, buffer in variants.items():
            with open(os.path.join(directory, f"{mesh['id']}.{name}.drc"), "wb") as f:
                f.write(buffer)
        triangles += len(arrays["faces"])
        dropped += lost["full"]
    print(
        f"DracoPy {dracopy_version()}: encoded {len(listing['meshes']) - refused} meshes, "
        f"{triangles} triangles, {dropped} dropped by Draco; {refused} meshes refused"
    )


def dracopy_version():
    from importlib.metadata import version

    return version("DracoPy")


if __name__ == "__main__":
    main()
