"""Shared fixtures of the Python tests: the source tree, the CLI beside the module, helpers that
run it and decode its PNGs. Run with the build tree's package first on the path:
PYTHONPATH=build/python python3 -m pytest tests/python (ctest's python_api does)."""
import json
import os
import struct
import subprocess
import zlib
from pathlib import Path

import numpy as np
import pytest

import carom

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes"
THREE_CUSHION = SCENES / "han2005_three_cushion.json"
REAL3C = ROOT / ".." / "shared" / "data" / "real3c"


def _cli_path() -> Path:
    if os.environ.get("CAROM_BINARY"):
        return Path(os.environ["CAROM_BINARY"])
    # the package's build tree: build/python/carom -> build/carom
    return Path(carom.__file__).resolve().parents[2] / "carom"


@pytest.fixture(scope="session")
def cli():
    """Runs `carom ARGS...`; returns the CompletedProcess (text). check=False keeps failures."""
    exe = _cli_path()
    if not exe.exists():
        pytest.fail(f"the carom CLI is not built at {exe} (set CAROM_BINARY)")

    def run(*args, check=True):
        p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"carom {' '.join(map(str, args))} failed ({p.returncode}): {p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def three_cushion():
    return carom.Scene.load(THREE_CUSHION)


def cli_error(proc) -> str:
    """The CLI's one-line error without its "carom: error: " prefix."""
    lines = [l for l in proc.stderr.splitlines() if l.startswith("carom: error: ")]
    assert len(lines) == 1, proc.stderr
    return lines[0][len("carom: error: "):]


def read_png(path) -> np.ndarray:
    """Decodes an 8-bit RGB or RGBA, non-interlaced PNG (what carom writes) with zlib alone."""
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            width, height, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and ctype in (2, 6) and interlace == 0, (depth, ctype, interlace)
            channels = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    raw = zlib.decompress(idat)
    stride = width * channels
    assert len(raw) == height * (stride + 1)
    out = bytearray(height * stride)
    prev = bytes(stride)
    for r in range(height):
        f = raw[r * (stride + 1)]
        line = raw[r * (stride + 1) + 1:(r + 1) * (stride + 1)]
        cur = bytearray(line)
        if f == 1:
            for i in range(channels, stride):
                cur[i] = (cur[i] + cur[i - channels]) & 255
        elif f == 2:
            cur = bytearray((x + y) & 255 for x, y in zip(line, prev))
        elif f == 3:
            for i in range(stride):
                a = cur[i - channels] if i >= channels else 0
                cur[i] = (cur[i] + ((a + prev[i]) >> 1)) & 255
        elif f == 4:
            for i in range(stride):
                a = cur[i - channels] if i >= channels else 0
                b = prev[i]
                c = prev[i - channels] if i >= channels else 0
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                cur[i] = (cur[i] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255
        out[r * stride:(r + 1) * stride] = cur
        prev = cur
    return np.frombuffer(bytes(out), dtype=np.uint8).reshape(height, width, channels)


def load_json(path):
    with open(path) as f:
        return json.load(f)


def untimed(x):
    """A report without its wall-clock times ("seconds" keys): the rest must match exactly."""
    if isinstance(x, dict):
        return {k: untimed(v) for k, v in x.items() if k != "seconds"}
    if isinstance(x, list):
        return [untimed(v) for v in x]
    return x
