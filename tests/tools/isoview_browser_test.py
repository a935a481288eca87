#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""isoview's page in headless Chromium (Debian's chromium, chromium-driver and python3-selenium):
it loads, a drag turns the view, the slider moves the isovalue, and each time the page settles
on the image of its state its pixels (read back from the page's canvas) equal those of the PNG
isorender writes for the command the page shows, and the bytes the page would save equal that
file. A screenshot of the page must not be blank and must show the controls; a second tab gets
its own images at the same time.

Usage: isoview_browser_test.py ISOVIEW ISORENDER TABLES_DIR (ctest passes them). Exits 77
(skipped, loudly) when selenium or chromedriver is absent.
"""
import base64
import os
import shlex
import struct
import subprocess
import sys
import tempfile
import time
import urllib.parse
import zlib

try:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.support.ui import Select
except ImportError:
    print("SKIPPED: python3-selenium is not installed (scripts/setup.sh installs it)")
    sys.exit(77)

ISOVIEW, ISORENDER, TABLES = (os.path.abspath(a) for a in sys.argv[1:4])
CHROMEDRIVER = "/usr/bin/chromedriver"
FAILURES = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        FAILURES.append(what)


def decode_png(data):
    """(width, height, channels, rows of bytes) of an 8-bit, non-interlaced PNG."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, head = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            head = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    w, h, depth, colour, _, _, interlace = head
    assert depth == 8 and interlace == 0 and colour in (2, 6), head
    ch = 4 if colour == 6 else 3
    raw, stride, rows, prev = zlib.decompress(idat), w * ch, [], bytearray(w * ch)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - ch] if i >= ch else 0
            b = prev[i]
            c = prev[i - ch] if i >= ch else 0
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
        rows.append(bytes(line))
        prev = line
    return w, h, ch, rows


def start_server(source, extra=()):
    proc = subprocess.Popen([ISOVIEW, source, "--threads", "2", "--port", "0", "--no-browser", "--tables", TABLES]
                            + list(extra), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    url = proc.stdout.readline().strip()
    assert urllib.parse.urlsplit(url).hostname == "127.0.0.1", url
    return proc, url


def browser():
    o = webdriver.ChromeOptions()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1280,900",
              "--force-color-profile=srgb", "--disable-dev-shm-usage"):
        o.add_argument(a)
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=o)


def wait_at_rest(d, after_seq=-1, timeout=60, error_shown=False):
    """Waits until the page shows the image of its own state at rest; returns window.isoview.resting."""
    t0 = time.time()
    while time.time() - t0 < timeout:
        r = d.execute_script(
            "const v = window.isoview; if (!v || !v.resting || (v.error && !arguments[1])) return v ? v.error || null : null;"
            "return v.resting.seq > arguments[0] && v.resting.seq === v.shownSeq && v.resting.key === v.restingKey()"
            " ? {seq: v.resting.seq, command: v.resting.command} : null;", after_seq, error_shown)
        if isinstance(r, dict):
            return r
        if isinstance(r, str) and r and not error_shown:
            raise RuntimeError("page error: " + r)
        time.sleep(0.05)
    raise RuntimeError("the page did not settle within %d s" % timeout)


def page_png_bytes(d):
    b64 = d.execute_async_script(
        "const done = arguments[0]; const fr = new FileReader();"
        "fr.onload = () => done(fr.result.split(',')[1]); fr.readAsDataURL(window.isoview.resting.blob);")
    return base64.b64decode(b64)


def canvas_pixels(d):
    w, h, b64 = d.execute_script(
        "const c = document.getElementById('frame'); const px = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;"
        "let s = ''; for (let i = 0; i < px.length; i += 32768) s += String.fromCharCode.apply(null, px.subarray(i, i + 32768));"
        "return [c.width, c.height, btoa(s)];")
    return w, h, base64.b64decode(b64)


def isorender_png(command, workdir):
    words = shlex.split(command)
    assert words[0] == "isorender" and words[-2:] == ["-o", "isoview.png"], command
    subprocess.run([ISORENDER, *words[1:], "--quiet"], cwd=workdir, check=True)
    with open(os.path.join(workdir, "isoview.png"), "rb") as f:
        return f.read()


def compare_with_isorender(d, rest, workdir, what):
    ref = isorender_png(rest["command"], workdir)
    check(page_png_bytes(d) == ref, what + ": the PNG the page saves is isorender's file byte for byte")
    w, h, ch, rows = decode_png(ref)
    cw, chh, px = canvas_pixels(d)
    same = (cw, chh) == (w, h)
    if same and ch == 4:
        same = px == b"".join(rows)
    check(same, "%s: the canvas shows isorender's %d x %d pixels exactly (canvas %d x %d)" % (what, w, h, cw, chh))


def screenshot_check(d, path):
    png = d.get_screenshot_as_png()
    with open(path, "wb") as f:
        f.write(png)
    w, h, ch, rows = decode_png(png)
    colours = set()
    for y in range(0, h, 7):
        row = rows[y]
        for x in range(0, w, 7):
            colours.add(row[x * ch:x * ch + 3])
    check(len(colours) > 200, "the screenshot is not blank (%d colours in a 1/49 sample)" % len(colours))
    for id_ in ("frame", "iso-slider", "histogram", "iso", "save", "copy", "command", "az", "el", "r", "method", "pipeline"):
        e = d.find_element(By.ID, id_)
        check(e.is_displayed() and e.size["width"] > 0, "control #%s is shown" % id_)
    frame = d.find_element(By.ID, "frame").size
    check(frame["width"] > 100 and frame["height"] > 100, "the image is shown at %s" % frame)


def run(d, url, workdir):
    d.get(url)
    rest = wait_at_rest(d)
    check("--iso" in rest["command"] and "--view 30,20" in rest["command"], "first image at rest: " + rest["command"])
    # An opaque image: the canvas then holds the PNG's pixels exactly (no alpha to premultiply).
    d.find_element(By.ID, "bg-on").click()
    rest = wait_at_rest(d, rest["seq"])
    compare_with_isorender(d, rest, workdir, "first view, background")
    stage = d.find_element(By.ID, "stage")
    chain = ActionChains(d).move_to_element(stage).click_and_hold()
    for _ in range(12):
        chain.move_by_offset(9, 3).pause(0.03)
    chain.release().perform()
    rest = wait_at_rest(d, rest["seq"])
    log = d.execute_script("return window.isoview.log")
    check(any(e["fast"] for e in log), "frames from the fast pipeline while dragging (%d of %d)" %
          (sum(e["fast"] for e in log), len(log)))
    check("--view 30,20" not in rest["command"], "the drag turned the view: " + rest["command"])
    compare_with_isorender(d, rest, workdir, "after the drag")
    slider = d.find_element(By.ID, "iso-slider")
    before = d.execute_script("return window.isoview.state.iso")
    slider.send_keys(Keys.ARROW_RIGHT * 5)
    rest = wait_at_rest(d, rest["seq"])
    after = d.execute_script("return window.isoview.state.iso")
    check(after != before and "--iso " + after in rest["command"], "the slider moved the isovalue %s -> %s" % (before, after))
    compare_with_isorender(d, rest, workdir, "after the slider")
    Select(d.find_element(By.ID, "pipeline")).select_by_value("paper")
    rest = wait_at_rest(d, rest["seq"])
    check("--paper" in rest["command"], "pipeline --paper: " + rest["command"])
    compare_with_isorender(d, rest, workdir, "--paper")
    iso_box = d.find_element(By.ID, "iso")
    iso_box.send_keys(Keys.CONTROL, "a")
    iso_box.send_keys("abc\n")
    t0 = time.time()
    while time.time() - t0 < 30 and not d.execute_script("return window.isoview.error"):
        time.sleep(0.05)
    message = d.execute_script("return window.isoview.error")
    check("--iso" in message, "a bad isovalue shows the server's message: %r" % message)
    iso_box.send_keys(Keys.CONTROL, "a")
    iso_box.send_keys("90\n")
    rest = wait_at_rest(d, rest["seq"], error_shown=True)
    check(d.execute_script("return window.isoview.error") == "" and "--iso 90" in rest["command"],
          "a good isovalue after it clears the message: " + rest["command"])
    screenshot_check(d, os.path.join(workdir, "page.png"))
    first = d.current_window_handle
    d.switch_to.new_window("tab")
    d.get(url)
    rest2 = wait_at_rest(d)
    check(rest2["seq"] >= 1, "a second tab gets its own image")
    d.close()
    d.switch_to.window(first)
    # The refused isovalues above are the only errors expected (a 400 is logged by the browser).
    errors = [e for e in d.get_log("browser") if e.get("level") == "SEVERE" and "400 (Bad Request)" not in e["message"]]
    check(not errors, "no errors in the browser's console: %s" % errors[:3])


def serve_and_run(run, extra=lambda source: []):
    """Serves the engine CT (a built-in sphere without the shared data) with isoview and the
    options extra(source), and calls run(driver, url, workdir) in headless Chromium; the exit
    status of a test program (77: skipped)."""
    if not os.path.exists(CHROMEDRIVER):
        print("SKIPPED: %s is absent (scripts/setup.sh installs chromium-driver)" % CHROMEDRIVER)
        return 77
    here = os.path.dirname(os.path.abspath(__file__))
    engine = os.path.normpath(os.path.join(here, "..", "..", "..", "shared", "data", "engine", "engine.nhdr"))
    source = engine if os.path.exists(engine) else "builtin:sphere:128"
    proc, url = start_server(source, extra(source))
    with tempfile.TemporaryDirectory() as workdir:
        d = browser()
        try:
            run(d, url, workdir)
        finally:
            d.quit()
            proc.terminate()
            rc = proc.wait(timeout=20)
            check(rc == 0, "isoview stopped cleanly (%s)" % rc)
    print("%d failure(s)" % len(FAILURES))
    return 1 if FAILURES else 0


def main():
    return serve_and_run(run)

if __name__ == "__main__":
    sys.exit(main())
