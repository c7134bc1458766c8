#!/usr/bin/env python3
"""The Whipple shield's debris next to the axis, (r, z) against 3D at equal spacing
(docs/validation.md, "The bumper's debris in (r, z) and 3D at equal spacing"). Not a CI step.

Reads the snapshots of debris-rz.toml and debris-3d.toml (strike's .vtu files, every 1 us) and
prints, per run:
  - the debris front: the lowest particle in bands of radius, z (mm) / v_z (m/s), at 3 and 8 us;
  - the sphere's areal density within 1 and 2 mm of the axis (mg/mm^2), at 4 and 8 us;
  - the sphere's mass-weighted v_r in bands of radius (m/s), at 4 us.
A 3D quarter's masses count four times. Needs numpy.

  python3 validation/whipple/debris_axis.py OUT_DIR [OUT_DIR ...]
"""
import base64
import glob
import os
import re
import struct
import sys
import zlib

import numpy as np

TYPES = {"Float64": "<f8", "Float32": "<f4", "Int64": "<i8", "Int32": "<i4", "UInt32": "<u4", "UInt8": "u1"}


def inflate(data):
    """A vtkZLibDataCompressor array: a base64 header (u64 block count, block size, last block's
    size, each block's compressed size), then the base64 of the deflated blocks."""
    nblocks = struct.unpack("<Q", base64.b64decode(data[:12])[:8])[0]
    head_len = 4 * -(-8 * (3 + nblocks) // 3)
    head = struct.unpack("<%dQ" % (3 + nblocks), base64.b64decode(data[:head_len]))
    blob = base64.b64decode(data[head_len:])
    out, at = [], 0
    for size in head[3:]:
        out.append(zlib.decompress(blob[at : at + size]))
        at += size
    return b"".join(out)


def read_vtu(path):
    """Every inline base64 DataArray of a .vtu file, raw (a u64 byte count, then the bytes) or
    zlib-compressed (`vtu = "zlib"`, the default from 50 000 particles)."""
    text = open(path).read()
    zlibbed = 'compressor="vtkZLibDataCompressor"' in text[:400]
    out = {}
    pat = r'<DataArray type="(\w+)" Name="(\w+)"(?: NumberOfComponents="(\d+)")?[^>]*>\s*([^<]*)</DataArray>'
    for kind, name, comps, data in re.findall(pat, text):
        if zlibbed:
            raw = inflate(data.strip())
        else:
            raw = base64.b64decode(data.strip())
            raw = raw[8 : 8 + struct.unpack("<Q", raw[:8])[0]]
        a = np.frombuffer(raw, dtype=TYPES[kind])
        out[name] = a.reshape(-1, int(comps)) if comps else a
    return out


def snapshot(out_dir, k):
    files = sorted(glob.glob(os.path.join(out_dir, "*_%04d.vtu" % k)))
    if not files:
        sys.exit("no snapshot %d in %s" % (k, out_dir))
    a = read_vtu(files[0])
    p, v, m = a["Points"], a["velocity"], a["mass"]
    if np.all(p[:, 2] == 0.0):  # (r, z): component 0 is r, 1 is z; masses are ring masses
        r, z, vr, vz = np.abs(p[:, 0]), p[:, 1], v[:, 0] * np.sign(p[:, 0]), v[:, 1]
    else:  # a 3D quarter about the z axis
        r = np.hypot(p[:, 0], p[:, 1])
        z, vz = p[:, 2], v[:, 2]
        vr = (v[:, 0] * p[:, 0] + v[:, 1] * p[:, 1]) / np.maximum(r, 1e-300)
        m = 4.0 * m
    return r, z, vr, vz, m, a["body"]


def main(dirs):
    bands = [0.0, 0.5, 1.0, 1.5, 2.5, 4.0, 6.0]
    for d in dirs:
        print("%s" % d)
        snaps = {k: snapshot(d, k) for k in (3, 4, 8)}  # each file read once
        for k in (3, 8):
            r, z, _, vz, _, _ = snaps[k]
            row = []
            for b0, b1 in zip(bands[:-1], bands[1:]):
                s = (r >= b0 * 1e-3) & (r < b1 * 1e-3)
                if s.any():
                    i = np.argmin(np.where(s, z, np.inf))
                    row.append("%7.2f / %5.0f" % (z[i] * 1e3, vz[i]))
                else:
                    row.append("       -       ")
            print("  front at %d us, bands %s mm: %s" % (k, bands, " | ".join(row)))
        for k in (4, 8):
            r, _, _, _, m, body = snaps[k]
            dens = [m[(body == 0) & (r < R * 1e-3)].sum() * 1e6 / (np.pi * R * R) for R in (1.0, 2.0)]
            print("  sphere within 1 / 2 mm at %d us: %.2f / %.2f mg/mm^2" % (k, dens[0], dens[1]))
        r, _, vr, _, m, body = snaps[4]
        row = []
        for b0, b1 in zip([0, 1, 2, 3, 4], [1, 2, 3, 4, 6]):
            s = (body == 0) & (r >= b0 * 1e-3) & (r < b1 * 1e-3)
            row.append("%d-%d mm %.0f" % (b0, b1, (m[s] * vr[s]).sum() / m[s].sum()))
        print("  sphere's v_r at 4 us (m/s): %s" % ", ".join(row))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
