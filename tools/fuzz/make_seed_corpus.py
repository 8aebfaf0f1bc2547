#!/usr/bin/env python3
"""Writes the small seed corpora of the libFuzzer targets into tools/fuzz/corpus/<target>/.

Seeds come from the real scenes in ../shared/scenes (the XML files and the small OBJ meshes) and
from tiny files made here for every format a reader accepts (PLY ascii / binary LE / binary BE,
Mitsuba serialized v3 and v4, PNG, Radiance HDR, .pgs, .pgq). The JPEG, EXR and saved-field
seeds need the project's own build: pass --build DIR (a build with the render and pg_train
tools) to make them too. Run it again after a format changes; the output is deterministic.
"""
import argparse
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CORPUS = os.path.join(ROOT, "tools", "fuzz", "corpus")
SHARED_SCENES = os.path.join(ROOT, "..", "shared", "scenes")


def target_dir(name):
    path = os.path.join(CORPUS, name)
    os.makedirs(path, exist_ok=True)
    return path


def write(target, name, data):
    with open(os.path.join(target_dir(target), name), "wb") as f:
        f.write(data)


def copy_shared(target, relative, name):
    src = os.path.join(SHARED_SCENES, relative)
    if os.path.exists(src):
        shutil.copyfile(src, os.path.join(target_dir(target), name))


# A unit quad (two triangles) with normals and uvs, used by every mesh format.
QUAD_POSITIONS = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
QUAD_NORMALS = [(0, 0, 1)] * 4
QUAD_UVS = [(0, 0), (1, 0), (1, 1), (0, 1)]
QUAD_TRIANGLES = [(0, 1, 2), (0, 2, 3)]


def mitsuba_xml_seeds():
    for relative in ["cornell-box/scene.xml", "veach-mis/scene.xml", "torus/scene.xml",
                     "matpreview/matpreview.xml", "cbox-mitsuba3/cbox.xml",
                     "cbox-mitsuba3/fragments/bsdfs-spectral.xml"]:
        copy_shared("fuzz_mitsuba_xml", relative, relative.replace("/", "_"))
    write("fuzz_mitsuba_xml", "small_0_6.xml", b"""<?xml version="1.0"?>
<scene version="0.6.0">
  <default name="spp" value="4"/>
  <integrator type="path"><integer name="maxDepth" value="3"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="45"/><string name="fovAxis" value="x"/>
    <transform name="toWorld"><lookat origin="0,0,5" target="0,0,0" up="0,1,0"/></transform>
    <sampler type="independent"><integer name="sampleCount" value="$spp"/></sampler>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
      <rfilter type="box"/></film>
  </sensor>
  <bsdf type="roughplastic" id="p"><float name="alpha" value="0.2"/>
    <srgb name="diffuseReflectance" value="#808040"/></bsdf>
  <shape type="rectangle"><transform name="toWorld"><scale value="2"/><rotate x="1" angle="30"/>
    <translate z="-1"/></transform><ref id="p"/></shape>
  <shape type="sphere"><point name="center" x="0" y="1" z="0"/><float name="radius" value="0.3"/>
    <emitter type="area"><spectrum name="radiance" value="400:1, 500:2, 600:3, 700:4"/></emitter></shape>
  <shape type="cube"><bsdf type="twosided"><bsdf type="conductor"><string name="material" value="Cu"/></bsdf></bsdf></shape>
  <shape type="disk"><boolean name="flipNormals" value="true"/><bsdf type="dielectric"/></shape>
  <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
  <emitter type="point"><point name="position" x="1" y="2" z="3"/><rgb name="intensity" value="5"/></emitter>
  <emitter type="spot"><float name="cutoffAngle" value="30"/><rgb name="intensity" value="5"/></emitter>
  <emitter type="directional"><vector name="direction" x="0" y="-1" z="0"/><rgb name="irradiance" value="1"/></emitter>
</scene>
""")
    write("fuzz_mitsuba_xml", "legacy_0_3.xml", b"""<?xml version="1.0"?>
<scene version="0.3.0">
  <camera type="perspective"><float name="fov" value="40"/><boolean name="mapSmallerSide" value="false"/>
    <transform name="toWorld"><lookAt origin="0, 0, -5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sampleCount" value="4"/></sampler>
    <film type="exrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></camera>
  <shape type="rectangle"><bsdf type="diffuse"/><luminaire type="area"><rgb name="intensity" value="4"/></luminaire></shape>
  <luminaire type="directional"><vector name="direction" x="0" y="-1" z="0"/><rgb name="intensity" value="2"/></luminaire>
</scene>
""")
    write("fuzz_mitsuba_xml", "materials_0_6.xml", b"""<?xml version="1.0"?>
<scene version="0.6.0">
  <bsdf type="roughconductor" id="b"><string name="distribution" value="Beckmann"/>
    <float name="alphaU" value="0.05"/><float name="alphaV" value="0.4"/></bsdf>
  <bsdf type="roughdielectric" id="g"><string name="distribution" value="ggx"/>
    <float name="alpha" value="0.3"/></bsdf>
  <bsdf type="roughplastic" id="p"><blackbody name="diffuseReflectance" temperature="3000K" scale="1e-4"/></bsdf>
  <shape type="cube"><ref id="b"/></shape>
  <shape type="sphere"><ref id="g"/></shape>
  <shape type="cylinder"><point name="p0" x="0" y="0" z="0"/><point name="p1" x="0" y="2" z="0"/>
    <float name="radius" value="0.3"/><ref id="b"/></shape>
  <shape type="rectangle"><ref id="p"/>
    <emitter type="area"><blackbody name="radiance" temperature="6500" scale="1e-5"/></emitter></shape>
</scene>
""")


def obj_seeds():
    for mesh in ["cbox_largebox.obj", "cbox_floor.obj", "cbox_luminaire.obj"]:
        copy_shared("fuzz_obj", "cbox-mitsuba3/meshes/" + mesh, mesh)
    lines = ["# quad with normals and uvs"]
    lines += ["v %g %g %g" % p for p in QUAD_POSITIONS]
    lines += ["vn %g %g %g" % n for n in QUAD_NORMALS]
    lines += ["vt %g %g" % t for t in QUAD_UVS]
    lines += ["f 1/1/1 2/2/2 3/3/3 4/4/4", "f -4 -3 -2"]
    write("fuzz_obj", "quad.obj", ("\n".join(lines) + "\n").encode())


def ply_seeds():
    header = ["ply", None, "element vertex 4",
              "property float x", "property float y", "property float z",
              "property float nx", "property float ny", "property float nz",
              "property float u", "property float v",
              "element face 1", "property list uchar int vertex_indices", "end_header"]
    def make_header(fmt):
        h = list(header)
        h[1] = "format %s 1.0" % fmt
        return ("\n".join(h) + "\n").encode()
    body = ""
    for p, n, t in zip(QUAD_POSITIONS, QUAD_NORMALS, QUAD_UVS):
        body += "%g %g %g %g %g %g %g %g\n" % (p + n + t)
    body += "4 0 1 2 3\n"
    write("fuzz_ply", "quad_ascii.ply", make_header("ascii") + body.encode())
    for fmt, order in [("binary_little_endian", "<"), ("binary_big_endian", ">")]:
        data = b""
        for p, n, t in zip(QUAD_POSITIONS, QUAD_NORMALS, QUAD_UVS):
            data += struct.pack(order + "8f", *(p + n + t))
        data += struct.pack(order + "B4i", 4, 0, 1, 2, 3)
        write("fuzz_ply", "quad_%s.ply" % fmt, make_header(fmt) + data)


def serialized_shape(version, name, double_precision):
    flags = 0x0001 | 0x0002 | (0x2000 if double_precision else 0x1000)
    real = "d" if double_precision else "f"
    payload = struct.pack("<I", flags)
    if version == 4:
        payload += name.encode() + b"\0"
    payload += struct.pack("<QQ", len(QUAD_POSITIONS), len(QUAD_TRIANGLES))
    for p in QUAD_POSITIONS:
        payload += struct.pack("<3" + real, *p)
    for n in QUAD_NORMALS:
        payload += struct.pack("<3" + real, *n)
    for t in QUAD_UVS:
        payload += struct.pack("<2" + real, *t)
    for tri in QUAD_TRIANGLES:
        payload += struct.pack("<3I", *tri)
    return struct.pack("<HH", 0x041C, version) + zlib.compress(payload, 9)


def serialized_seeds():
    # The fuzz target takes the shape index from the first byte.
    for version in (3, 4):
        shapes = [serialized_shape(version, "quad%d" % i, i == 1) for i in range(2)]
        data, offsets = b"", []
        for shape in shapes:
            offsets.append(len(data))
            data += shape
        offset_format = "<Q" if version == 4 else "<I"
        for offset in offsets:
            data += struct.pack(offset_format, offset)
        data += struct.pack("<I", len(shapes))
        for index in range(2):
            write("fuzz_serialized", "quads_v%d_shape%d.bin" % (version, index),
                  bytes([index]) + data)


def png_bytes(width, height, rgb_rows):
    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body +
                struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF))
    raw = b"".join(b"\0" + bytes(row) for row in rgb_rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def image_seeds():
    rows = [[(x * 60 + c * 20) % 256 for x in range(4) for c in range(3)] for _ in range(4)]
    write("fuzz_image", "rgb4x4.png", png_bytes(4, 4, rows))
    # Radiance HDR, flat (uncompressed) RGBE scanlines.
    header = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 2\n"
    pixels = bytes([128, 64, 32, 129, 10, 200, 100, 130, 255, 255, 255, 128, 0, 0, 0, 0])
    write("fuzz_image", "rgbe2x2.hdr", header + pixels)


def pgs_bytes(batches):
    data = b"PGSAMPv1" + struct.pack("<II", 40, len(batches))
    data += b"".join(struct.pack("<Q", len(b)) for b in batches)
    for batch in batches:
        for record in batch:
            data += struct.pack("<9fI", *record)
    return data


def guiding_seeds():
    batches = []
    for b in range(2):
        batch = []
        for i in range(6):
            theta = 0.3 + 0.4 * i
            direction = (math.sin(theta), 0.0, math.cos(theta))
            distance = float("inf") if i == 5 else 1.0 + i
            batch.append((0.1 * i, 0.2 * b, 0.0) + direction + (0.5, 1.0 + i, distance, i & 1))
        batches.append(batch)
    write("fuzz_pgs", "two_batches.pgs", pgs_bytes(batches))
    queries = b"PGQUERY1" + struct.pack("<Q", 3)
    for i in range(3):
        queries += struct.pack("<6f", 0.1 * i, 0, 0, 0, 0, 1)
    write("fuzz_pgq", "three.pgq", queries)


def build_seeds(build_dir):
    """Seeds that need the project's own writers: EXR (render), saved field (pg_train), JPEG."""
    with tempfile.TemporaryDirectory() as tmp:
        exr = os.path.join(tmp, "tiny.exr")
        subprocess.run([os.path.join(build_dir, "render"), "--res", "4x4", "--spp", "1",
                        "--out", exr], check=True, stdout=subprocess.DEVNULL)
        shutil.copyfile(exr, os.path.join(target_dir("fuzz_image"), "tiny.exr"))
        pgs = os.path.join(CORPUS, "fuzz_pgs", "two_batches.pgs")
        field = os.path.join(tmp, "tiny.pgf")
        subprocess.run([os.path.join(build_dir, "pg_train"), pgs, "--out", field],
                       check=True, stdout=subprocess.DEVNULL)
        shutil.copyfile(field, os.path.join(target_dir("fuzz_field"), "tiny.pgf"))
        # JPEG through stb_image_write (the same library family the reader uses).
        source = os.path.join(tmp, "jpeg.c")
        with open(source, "w") as f:
            f.write('#define STB_IMAGE_WRITE_IMPLEMENTATION\n#include <stb/stb_image_write.h>\n'
                    'int main(int c, char** v) { unsigned char p[4*4*3];\n'
                    ' for (int i = 0; i < 48; ++i) p[i] = (unsigned char)(i * 5);\n'
                    ' return !stbi_write_jpg(v[1], 4, 4, 3, p, 90); }\n')
        binary = os.path.join(tmp, "jpeg")
        subprocess.run(["cc", source, "-o", binary, "-lm"], check=True)
        subprocess.run([binary, os.path.join(target_dir("fuzz_image"), "rgb4x4.jpg")], check=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--build", help="build directory with render and pg_train")
    args = parser.parse_args()
    mitsuba_xml_seeds()
    obj_seeds()
    ply_seeds()
    serialized_seeds()
    image_seeds()
    guiding_seeds()
    if args.build:
        build_seeds(args.build)
    for name in sorted(os.listdir(CORPUS)):
        print("%-20s %d seeds" % (name, len(os.listdir(os.path.join(CORPUS, name)))))


if __name__ == "__main__":
    sys.exit(main())
