#!/usr/bin/env python3
"""Check a `wobble reproduce` report as its reader gets it (issue 20): every link and
image of index.html resolves offline (a file in the folder or an anchor on the page),
nothing is fetched from the network, the disagreement table's links reach their sections,
and — when a headless Chromium is installed — the page has no horizontal overflow at
1280 and 400 px; displayed PNGs are at most 1600 px wide and the HTML with the images it
shows weighs at most 6 MB. Usage: check-report.py REPORT_DIR. Exits 1 on the first kind of failure."""
import os
import re
import struct
import shutil
import subprocess
import sys
import tempfile


def main():
    d = sys.argv[1]
    h = open(os.path.join(d, "index.html"), encoding="utf-8").read()
    ids = set(re.findall(r'id="([^"]+)"', h))
    bad = []
    refs = re.findall(r'(?:href|src)="([^"]+)"', h)
    for r in refs:
        if r.startswith("#"):
            if r[1:] not in ids:
                bad.append(f"anchor {r} has no target")
        elif re.match(r"^[a-z]+:", r):
            bad.append(f"{r}: not offline")
        elif not os.path.isfile(os.path.join(d, r)):
            bad.append(f"{r}: no such file")
    verdict = h[h.index('id="verdict"'):h.index("<nav")]
    links = re.findall(r'href="#([^"]+)"', verdict)
    sections = set(re.findall(r'<section id="([^"]+)"', h))
    bad += [f"verdict link #{l} is not a section" for l in links if l not in sections]
    # Page weight (issue 20): the HTML plus every image it shows, PNGs ≤ 1600 px wide.
    weight = len(h.encode("utf-8"))
    for s in re.findall(r'<img[^>]*\ssrc="([^"]+)"', h):
        p = os.path.join(d, s)
        if not os.path.isfile(p):
            continue
        weight += os.path.getsize(p)
        if s.endswith(".png"):
            with open(p, "rb") as f:
                head = f.read(24)
            w = struct.unpack(">I", head[16:20])[0]
            if w > 1600:
                bad.append(f"{s}: {w} px wide, more than 1600")
    if weight > 6_000_000:
        bad.append(f"HTML + displayed images weigh {weight / 1e6:.1f} MB, more than 6 MB")
    if "name=\"viewport\"" not in h:
        bad.append("no viewport meta")
    chrome = shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")
    widths = []
    if chrome:
        probe = h.replace(
            "</body>",
            "<script>document.title='W'+document.documentElement.scrollWidth+'/'+window.innerWidth;</script></body>",
        )
        with tempfile.NamedTemporaryFile("w", suffix=".html", dir=d, delete=False, encoding="utf-8") as f:
            f.write(probe)
            path = f.name
        try:
            for w in (1280, 400):
                out = subprocess.run(
                    [chrome, "--headless", "--no-sandbox", "--disable-gpu", f"--window-size={w},900",
                     "--dump-dom", "file://" + os.path.abspath(path)],
                    capture_output=True, text=True, timeout=120,
                ).stdout
                m = re.search(r"<title>W(\d+)/(\d+)</title>", out)
                if not m:
                    bad.append(f"chromium at {w} px: no measurement")
                    continue
                sw, iw = int(m.group(1)), int(m.group(2))
                widths.append(f"{w} px: scroll width {sw}, viewport {iw}")
                if sw > iw:
                    bad.append(f"horizontal overflow at {w} px: {sw} > {iw}")
        finally:
            os.remove(path)
    if bad:
        print("\n".join(bad))
        sys.exit(1)
    print(f"{len(refs)} links and images resolve offline; {len(links)} disagreement links reach their sections; "
          f"HTML + displayed images {weight / 1e6:.1f} MB"
          + ("; " + "; ".join(widths) if widths else "; (no chromium: overflow not measured)"))


if __name__ == "__main__":
    main()
