# SPDX-License-Identifier: BSD-3-Clause
"""A tiny scatter/line plotter that writes PNG with the standard library only (zlib + struct), so
the speed-against-error report needs no matplotlib. Text uses a built-in 5 x 7 bitmap font
(upper-case letters, digits and a few signs; lower case is drawn as upper case)."""

import math
import os
import struct
import zlib

# 5 x 7 glyphs, one string of 7 rows of 5 bits per character.
_FONT = {
    "0": "01110 10001 10011 10101 11001 10001 01110", "1": "00100 01100 00100 00100 00100 00100 01110",
    "2": "01110 10001 00001 00010 00100 01000 11111", "3": "11110 00001 00001 01110 00001 00001 11110",
    "4": "00010 00110 01010 10010 11111 00010 00010", "5": "11111 10000 11110 00001 00001 10001 01110",
    "6": "00110 01000 10000 11110 10001 10001 01110", "7": "11111 00001 00010 00100 01000 01000 01000",
    "8": "01110 10001 10001 01110 10001 10001 01110", "9": "01110 10001 10001 01111 00001 00010 01100",
    "A": "01110 10001 10001 11111 10001 10001 10001", "B": "11110 10001 10001 11110 10001 10001 11110",
    "C": "01110 10001 10000 10000 10000 10001 01110", "D": "11110 10001 10001 10001 10001 10001 11110",
    "E": "11111 10000 10000 11110 10000 10000 11111", "F": "11111 10000 10000 11110 10000 10000 10000",
    "G": "01110 10001 10000 10111 10001 10001 01111", "H": "10001 10001 10001 11111 10001 10001 10001",
    "I": "01110 00100 00100 00100 00100 00100 01110", "J": "00111 00010 00010 00010 00010 10010 01100",
    "K": "10001 10010 10100 11000 10100 10010 10001", "L": "10000 10000 10000 10000 10000 10000 11111",
    "M": "10001 11011 10101 10101 10001 10001 10001", "N": "10001 10001 11001 10101 10011 10001 10001",
    "O": "01110 10001 10001 10001 10001 10001 01110", "P": "11110 10001 10001 11110 10000 10000 10000",
    "Q": "01110 10001 10001 10001 10101 10010 01101", "R": "11110 10001 10001 11110 10100 10010 10001",
    "S": "01111 10000 10000 01110 00001 00001 11110", "T": "11111 00100 00100 00100 00100 00100 00100",
    "U": "10001 10001 10001 10001 10001 10001 01110", "V": "10001 10001 10001 10001 10001 01010 00100",
    "W": "10001 10001 10001 10101 10101 10101 01010", "X": "10001 10001 01010 00100 01010 10001 10001",
    "Y": "10001 10001 01010 00100 00100 00100 00100", "Z": "11111 00001 00010 00100 01000 10000 11111",
    ".": "00000 00000 00000 00000 00000 01100 01100", "-": "00000 00000 00000 11111 00000 00000 00000",
    "+": "00000 00100 00100 11111 00100 00100 00000", "=": "00000 00000 11111 00000 11111 00000 00000",
    "(": "00010 00100 01000 01000 01000 00100 00010", ")": "01000 00100 00010 00010 00010 00100 01000",
    ",": "00000 00000 00000 00000 01100 00100 01000", ":": "00000 01100 01100 00000 01100 01100 00000",
    "/": "00001 00010 00010 00100 01000 01000 10000", "_": "00000 00000 00000 00000 00000 00000 11111",
    " ": "00000 00000 00000 00000 00000 00000 00000", "%": "11001 11010 00010 00100 01000 01011 10011",
}


class Canvas:
    def __init__(self, width, height, background=(255, 255, 255)):
        self.w, self.h = width, height
        self.px = bytearray(bytes(background) * (width * height))

    def set(self, x, y, color):
        if 0 <= x < self.w and 0 <= y < self.h:
            i = (y * self.w + x) * 3
            self.px[i:i + 3] = bytes(color)

    def rect(self, x0, y0, x1, y1, color):
        for y in range(max(0, int(y0)), min(self.h, int(y1) + 1)):
            for x in range(max(0, int(x0)), min(self.w, int(x1) + 1)):
                self.set(x, y, color)

    def line(self, x0, y0, x1, y1, color, width=1):
        n = int(max(abs(x1 - x0), abs(y1 - y0))) + 1
        for k in range(n + 1):
            t = k / n
            x, y = x0 + (x1 - x0) * t, y0 + (y1 - y0) * t
            if width <= 1:
                self.set(int(round(x)), int(round(y)), color)
            else:
                self.rect(x - width / 2, y - width / 2, x + width / 2 - 1, y + width / 2 - 1, color)

    def marker(self, x, y, shape, color, size=4):
        x, y = int(round(x)), int(round(y))
        for dy in range(-size, size + 1):
            for dx in range(-size, size + 1):
                if shape == "circle" and dx * dx + dy * dy > size * size:
                    continue
                if shape == "triangle" and (abs(dx) * 2 > (dy + size) + 1):
                    continue
                if shape == "diamond" and abs(dx) + abs(dy) > size:
                    continue
                if shape == "star" and not (dx == 0 or dy == 0 or abs(dx) == abs(dy)):
                    continue
                self.set(x + dx, y + dy, color)

    def text(self, x, y, s, color=(0, 0, 0), scale=1, anchor="left"):
        s = str(s).upper()
        width = len(s) * 6 * scale
        if anchor == "center":
            x -= width // 2
        elif anchor == "right":
            x -= width
        for ch in s:
            glyph = _FONT.get(ch, _FONT[" "]).split()
            for row, bits in enumerate(glyph):
                for col, b in enumerate(bits):
                    if b == "1":
                        self.rect(x + col * scale, y + row * scale, x + col * scale + scale - 1,
                                  y + row * scale + scale - 1, color)
            x += 6 * scale

    def vtext(self, x, y, s, color=(0, 0, 0)):
        """Text rotated 90 degrees counter-clockwise, centred vertically on y."""
        s = str(s).upper()
        y += len(s) * 6 // 2
        for ch in s:
            glyph = _FONT.get(ch, _FONT[" "]).split()
            for row, bits in enumerate(glyph):
                for col, b in enumerate(bits):
                    if b == "1":
                        self.set(x + row, y - col, color)
            y -= 6

    def save(self, path):
        rows = b"".join(b"\x00" + bytes(self.px[y * self.w * 3:(y + 1) * self.w * 3]) for y in range(self.h))

        def chunk(tag, body):
            return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body) & 0xFFFFFFFF)

        data = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", self.w, self.h, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))
        tmp = f"{path}.tmp{os.getpid()}"
        with open(tmp, "wb") as f:
            f.write(data)
        os.replace(tmp, path)


def nice_ticks(lo, hi, count=5):
    span = hi - lo
    if span <= 0:
        return [lo]
    step = 10 ** math.floor(math.log10(span / count))
    for m in (1, 2, 5, 10):
        if span / (step * m) <= count:
            step *= m
            break
    t = math.ceil(lo / step) * step
    out = []
    while t <= hi + 1e-12 * span:
        out.append(round(t, 10))
        t += step
    return out


def fmt_tick(v):
    if abs(v) >= 100 or v == int(v):
        return f"{v:.0f}"
    if abs(v) >= 1:
        return f"{v:.1f}".rstrip("0").rstrip(".")
    return f"{v:.3g}"


class Panel:
    """One x-y plot area on a canvas; series are drawn in data coordinates."""

    def __init__(self, canvas, x0, y0, x1, y1, xr, yr, title, xlabel, ylabel, log_x=False):
        self.c, self.box = canvas, (x0, y0, x1, y1)
        self.log_x = log_x
        self.xr = tuple(math.log10(v) for v in xr) if log_x else xr
        self.yr = yr
        canvas.rect(x0, y0, x1, y0, (0, 0, 0))
        canvas.rect(x0, y1, x1, y1, (0, 0, 0))
        canvas.rect(x0, y0, x0, y1, (0, 0, 0))
        canvas.rect(x1, y0, x1, y1, (0, 0, 0))
        canvas.text((x0 + x1) // 2, y0 - 14, title, anchor="center")
        canvas.text((x0 + x1) // 2, y1 + 22, xlabel, anchor="center")
        canvas.vtext(x0 - 44, (y0 + y1) // 2, ylabel)
        if log_x:
            xt = [v for v in (1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000)
                  if xr[0] <= v <= xr[1]]
        else:
            xt = nice_ticks(*xr)
        for t in xt:
            px = self.px(t)
            canvas.rect(px, y1 - 3, px, y1, (0, 0, 0))
            canvas.line(px, y0 + 1, px, y1 - 4, (225, 225, 225))
            canvas.text(px, y1 + 6, fmt_tick(t), anchor="center")
        for t in nice_ticks(*yr):
            py = self.py(t)
            canvas.rect(x0, py, x0 + 3, py, (0, 0, 0))
            canvas.line(x0 + 4, py, x1 - 1, py, (225, 225, 225))
            canvas.text(x0 - 4, py - 3, fmt_tick(t), anchor="right")

    def px(self, x):
        x0, _, x1, _ = self.box
        if self.log_x:
            x = math.log10(max(x, 1e-12))
        return x0 + (x - self.xr[0]) / (self.xr[1] - self.xr[0]) * (x1 - x0)

    def py(self, y):
        _, y0, _, y1 = self.box
        return y1 - (y - self.yr[0]) / (self.yr[1] - self.yr[0]) * (y1 - y0)

    def inside(self, x, y):
        x0, y0, x1, y1 = self.box
        return x0 <= x <= x1 and y0 <= y <= y1

    def series(self, points, color, shape, line=True):
        pts = [(self.px(x), self.py(y)) for x, y in points if x is not None and y is not None]
        pts = [(x, min(max(y, self.box[1]), self.box[3])) for x, y in pts]
        if line:
            for a, b in zip(pts, pts[1:]):
                self.c.line(a[0], a[1], b[0], b[1], color)
        for x, y in pts:
            if self.inside(x, y):
                self.c.marker(x, y, shape, color)
