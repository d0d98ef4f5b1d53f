#!/usr/bin/env python3
"""Writes the image fuzzer's seeds (corpus/image/): tiny valid PNG, BMP and PNM prints in every
sample layout the decode path accepts (gray, gray+alpha, palette, RGB, RGBA; 1, 8 and 16 bit).
Run once; the outputs are committed. Usage: make_image_seeds.py OUT_DIR"""
import struct
import sys
import zlib
from pathlib import Path


def png(w, h, color_type, depth, rows, palette=None):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    raw = b"".join(b"\0" + r for r in rows)
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, color_type, 0, 0, 0))
    if palette:
        out += chunk(b"PLTE", b"".join(bytes(c) for c in palette))
    return out + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def bmp(w, h, bpp, rows, palette=None):
    stride = (w * bpp + 31) // 32 * 4
    pixels = b"".join(r.ljust(stride, b"\0") for r in reversed(rows))  # bottom-up
    pal = b"".join(bytes([b, g, r, 0]) for (r, g, b) in (palette or []))
    off = 14 + 40 + len(pal)
    header = b"BM" + struct.pack("<IHHI", off + len(pixels), 0, 0, off)
    info = struct.pack("<IiiHHIIiiII", 40, w, h, 1, bpp, 0, len(pixels), 2835, 2835, len(palette or []), 0)
    return header + info + pal + pixels


def main(out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    w, h = 6, 4
    gray = [bytes((255 if (x + y) % 3 else 0) for x in range(w)) for y in range(h)]
    seeds = {
        "gray8.png": png(w, h, 0, 8, gray),
        "gray16.png": png(w, h, 0, 16, [b"".join(struct.pack(">H", v * 257) for v in r) for r in gray]),
        "gray1.png": png(8, 2, 0, 1, [b"\xa5", b"\x5a"]),
        "gray_alpha.png": png(w, h, 4, 8, [b"".join(bytes((v, 255 - v)) for v in r) for r in gray]),
        "palette.png": png(w, h, 3, 8, [bytes(v % 2 for v in r) for r in gray], [(255, 255, 255), (0, 0, 128)]),
        "rgb.png": png(w, h, 2, 8, [b"".join(bytes((v, 0, v)) for v in r) for r in gray]),
        "rgba.png": png(w, h, 6, 8, [b"".join(bytes((v, v, 0, 128)) for v in r) for r in gray]),
        "mono1.bmp": bmp(8, 2, 1, [b"\xa5", b"\x5a"], [(255, 255, 255), (0, 0, 0)]),
        "gray8.bmp": bmp(w, h, 8, gray, [(i, i, i) for i in range(256)]),
        "rgb24.bmp": bmp(w, h, 24, [b"".join(bytes((v, v, 0)) for v in r) for r in gray]),
        "p5.pgm": b"P5\n# map_saver\n%d %d\n255\n" % (w, h) + b"".join(gray),
        "p5_16.pgm": b"P5 %d %d 65535\n" % (w, h) + b"".join(struct.pack(">H", v * 257) for r in gray for v in r),
        "p2.pgm": b"P2\n%d %d\n255\n" % (w, h) + b"\n".join(b" ".join(b"%d" % v for v in r) for r in gray) + b"\n",
        "p4.pbm": b"P4\n8 2\n\xa5\x5a",
        "p6.ppm": b"P6\n%d %d\n255\n" % (w, h) + b"".join(bytes((v, 0, v)) for r in gray for v in r),
    }
    for name, data in seeds.items():
        (out / name).write_bytes(data)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "corpus/image")
