#!/usr/bin/python3
"""Checks what headless Chromium made of the test site (site_browser_test.sh):
the DOM of the index, a category page and a scan page after their scripts
ran, the browser's logs, and the screenshots. Exits non-zero naming the
first problem found."""
import html.parser
import os
import re
import struct
import sys
import zlib

work = sys.argv[1]
site = os.path.join(work, "site")
problems = []


def check(ok, what):
    if not ok:
        problems.append(what)
    return ok


class Dom(html.parser.HTMLParser):
    """The elements of a dumped DOM: attributes by id, links, and text by id."""

    def __init__(self, text):
        super().__init__()
        self.by_id, self.links, self.text, self.classes = {}, [], {}, {}
        self._open = []
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for k in ("href", "src"):
            if a.get(k):
                self.links.append(a[k])
        for c in (a.get("class") or "").split():
            self.classes[c] = self.classes.get(c, 0) + 1
        if "id" in a:
            self.by_id[a["id"]] = a
            self.text[a["id"]] = ""
        self._open.append(a.get("id"))

    def handle_endtag(self, tag):
        if self._open:
            self._open.pop()

    def handle_data(self, data):
        for i in self._open:
            if i is not None:
                self.text[i] += data


def load(name, page):
    with open(os.path.join(work, name)) as f:
        text = f.read()
    check("<body" in text, f"{name}: Chromium dumped no DOM")
    dom = Dom(text)
    body = re.search(r"<body([^>]*)>", text)
    check(body and "data-errors" not in body.group(1), f"{name}: script errors: {body.group(1) if body else ''}")
    # Every relative link resolves to a file of the site (external ones and the local data are left alone).
    base = os.path.dirname(os.path.join(site, page))
    for link in dom.links:
        if re.match(r"^[a-z]+:", link) or link.startswith("#"):
            continue
        target = os.path.normpath(os.path.join(base, link))
        if not target.startswith(site):
            check(os.path.exists(target), f"{name}: the link {link} (outside the site) does not resolve")
            continue
        check(os.path.exists(target), f"{name}: the link {link} does not resolve")
    return dom, text


def console_errors(name):
    with open(os.path.join(work, name + ".log"), errors="replace") as f:
        lines = f.read().splitlines()
    return [l for l in lines if "CONSOLE" in l and ("rror" in l or "Uncaught" in l)]


def png_pixels(path):
    """Decodes an 8-bit RGB or RGBA, non-interlaced PNG (Chromium's screenshots): width, height, rows of (r, g, b)."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and ctype in (2, 6) and interlace == 0, (depth, ctype, interlace)
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[i:i + 3]) for i in range(0, stride, bpp)])
        prev = line
    return w, h, rows


index, _ = load("index.dom", "index.html")
check(index.text.get("count-ids", "").strip() == "2", f"index: {index.text.get('count-ids')!r} scan ids, expected 2")
check(index.text.get("count-categories", "").strip() == "1", "index: expected 1 category")
check(index.text.get("count-reconstructed", "").startswith("2 of 2"), f"index: reconstructed {index.text.get('count-reconstructed')!r}")
check(index.text.get("count-selected", "").strip() == "2", f"index: selected {index.text.get('count-selected')!r}, expected 2")
check(index.classes.get("category") == 1, "index: expected one category link")
check(index.classes.get("tile") == 2, f"index: expected 2 gallery tiles, found {index.classes.get('tile')}")

category, _ = load("category.dom", "categories/" + [f for f in os.listdir(os.path.join(site, "categories")) if "potted" in f][0])
check(category.classes.get("scan") == 2, "category: expected 2 scan rows")
check(category.text.get("count-selected", "").strip() == "2", "category: expected 2 selected")

scan, scan_text = load("scan.dom", "scans/a.html")
viewer = scan.by_id.get("viewer", {})
check(viewer.get("data-viewer") == "ready", f"scan: viewer state {viewer.get('data-viewer')!r}, expected ready")
check(int(viewer.get("data-vertices", "0")) > 1000, f"scan: the viewer shows {viewer.get('data-vertices')} vertices")
check("<canvas" in scan_text, "scan: no canvas")
check("accept (score" in scan_text, "scan: no verdict")
for name in ("index", "category", "scan", "index-shot", "scan-shot"):
    errors = console_errors(name)
    check(not errors, f"{name}: console errors: {errors[:3]}")

# The viewer's screenshot: the canvas area has many colours (a shaded, coloured mesh), not a blank rectangle.
w, h, rows = png_pixels(os.path.join(work, "scan.png"))
canvas = [rows[y][x] for y in range(h * 2 // 3, h - 20, 4) for x in range(40, min(w, 900), 4)]
colours = len(set(canvas))
check(colours > 200, f"scan.png: the viewer area has {colours} colours: nothing rendered?")
w, h, rows = png_pixels(os.path.join(work, "index.png"))
check(len(set(p for r in rows[::8] for p in r[::8])) > 20, "index.png looks blank")

if problems:
    print("check_site: " + "\n  ".join(problems))
    sys.exit(1)
print(f"check_site: ok (viewer area {colours} colours)")
