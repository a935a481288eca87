#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""isoview's scene controls in headless Chromium: a layer added (and what the renderer refuses with
layers disabled, with its reason shown), a clip plane turned on and its offset slider moved, the
cap, a crop box, the perspective camera turned on, dollied with the wheel, flown with W and
orbited by a drag. Each time the page settles, the bytes it would save and the pixels of its
canvas equal the PNG isorender writes for the command the page shows, and while moving the frames
come at a reduced size from the state's own pipeline. A screenshot of each mode is checked (not
blank) and kept in $ISOVIEW_SCREENSHOTS when that is set.

Usage: isoview_scene_browser_test.py ISOVIEW ISORENDER TABLES_DIR (ctest passes them). Exits 77
(skipped, loudly) when selenium or chromedriver is absent.
"""
import os
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
try:
    import isoview_browser_test as base
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.support.ui import Select
except ImportError:
    print("SKIPPED: python3-selenium is not installed (scripts/setup.sh installs it)")
    sys.exit(77)

check = base.check


def settle(d, rest, what, workdir):
    rest = base.wait_at_rest(d, rest["seq"])
    base.compare_with_isorender(d, rest, workdir, what)
    return rest


def shot(d, workdir, name):
    path = os.path.join(workdir, name)
    png = d.get_screenshot_as_png()
    with open(path, "wb") as f:
        f.write(png)
    w, h, ch, rows = base.decode_png(png)
    colours = {rows[y][x * ch:x * ch + 3] for y in range(0, h, 7) for x in range(0, w, 7)}
    check(len(colours) > 200, "screenshot %s is not blank (%d colours)" % (name, len(colours)))
    keep = os.environ.get("ISOVIEW_SCREENSHOTS")
    if keep:
        os.makedirs(keep, exist_ok=True)
        shutil.copy(path, os.path.join(keep, name))


def drag(d, steps=10, dx=9, dy=3):
    chain = ActionChains(d).move_to_element(d.find_element(By.ID, "stage")).click_and_hold()
    for _ in range(steps):
        chain.move_by_offset(dx, dy).pause(0.03)
    chain.release().perform()


def fast_frames_since(d, seq):
    return [e for e in d.execute_script("return window.isoview.log") if e["fast"] and e["seq"] > seq]


def layers(d, rest, workdir):
    d.find_element(By.ID, "add-layer").click()
    rest = settle(d, rest, "a layer added", workdir)
    check(rest["command"].count("--surface") == 2 and "--iso" not in rest["command"],
          "two --surface layers instead of --iso: " + rest["command"])
    check(d.find_element(By.CLASS_NAME, "layer-slider").is_displayed(), "the layer's slider is shown")
    why = d.find_element(By.ID, "why-cut").text
    check(d.find_element(By.ID, "clip-on").get_attribute("disabled") is not None and "--surface" in why,
          "with layers the clip plane is disabled, the renderer's reason shown: %r" % why)
    paper = d.find_element(By.CSS_SELECTOR, "#pipeline option[value=paper]")
    check(paper.get_attribute("disabled") is not None, "with layers --paper is disabled")
    before = rest["seq"]
    drag(d)
    rest = settle(d, rest, "layers after a drag", workdir)
    fast = fast_frames_since(d, before)
    check(fast and all(e["factor"] < 1 and e["composite"] == "over" and e["coarse"] for e in fast),
          "moving frames of layers with 'over' at a reduced scale, from every second sample: %s" %
          [(e["factor"], e["composite"], e["coarse"]) for e in fast][:6])
    slider = d.find_element(By.CLASS_NAME, "layer-slider")
    slider.send_keys(Keys.ARROW_RIGHT * 4)
    rest = settle(d, rest, "the layer's slider moved", workdir)
    shot(d, workdir, "isoview-layers.png")
    d.find_element(By.CLASS_NAME, "layer-remove").click()
    rest = settle(d, rest, "the layer removed", workdir)
    check("--iso" in rest["command"] and "--surface" not in rest["command"], "one opaque layer is --iso again")
    return rest


def cutaways(d, rest, workdir):
    d.find_element(By.ID, "clip-on").click()
    rest = settle(d, rest, "clip plane on", workdir)
    first = rest["command"]
    offset = d.find_element(By.ID, "clip-offset")
    offset.send_keys(Keys.ARROW_LEFT * 40)
    rest = settle(d, rest, "clip slider moved", workdir)
    check("--clip" in rest["command"] and rest["command"] != first, "the slider moved the plane: " + rest["command"])
    d.find_element(By.ID, "cap").click()
    rest = settle(d, rest, "cap on", workdir)
    check("--cap" in rest["command"], "--cap: " + rest["command"])
    why = d.find_element(By.ID, "why-layers").text
    check(d.find_element(By.ID, "add-layer").get_attribute("disabled") is not None and why,
          "with a cut no layer can be added, the reason shown: %r" % why)
    shot(d, workdir, "isoview-clip.png")
    d.find_element(By.ID, "clip-on").click()
    d.find_element(By.ID, "crop-on").click()
    d.find_element(By.ID, "crop-x1").send_keys(Keys.ARROW_LEFT * 60)
    rest = settle(d, rest, "crop box", workdir)
    check("--crop" in rest["command"] and "--clip" not in rest["command"], "--crop: " + rest["command"])
    d.find_element(By.ID, "cap").click()
    d.find_element(By.ID, "crop-on").click()
    rest = settle(d, rest, "no cut", workdir)
    check("--crop" not in rest["command"] and "--cap" not in rest["command"], "cut-aways off: " + rest["command"])
    return rest


def perspective(d, rest, workdir):
    Select(d.find_element(By.ID, "camera")).select_by_value("perspective")
    rest = settle(d, rest, "perspective on", workdir)
    check("--eye" in rest["command"] and "--look-at" in rest["command"] and "--view" not in rest["command"],
          "perspective: " + rest["command"])
    first = rest["command"]
    for _ in range(6):
        d.execute_script("document.getElementById('stage').dispatchEvent(new WheelEvent('wheel',"
                         " {deltaY: -200, bubbles: true, cancelable: true}))")
        time.sleep(0.03)
    rest = settle(d, rest, "dollied", workdir)
    check(rest["command"] != first, "the wheel moved the eye: " + rest["command"])
    stage = d.find_element(By.ID, "stage")
    stage.click()
    before = rest["seq"]
    ActionChains(d).send_keys_to_element(stage, "w" * 8).perform()
    rest = settle(d, rest, "flown forward with W", workdir)
    drag(d, 8, 7, 2)
    rest = settle(d, rest, "orbited", workdir)
    fast = fast_frames_since(d, before)
    check(fast and all(e["width"] < 512 and e["composite"] == "coverage" for e in fast),
          "moving perspective frames at a reduced size (%d, widths %s)" % (len(fast), sorted({e["width"] for e in fast})[:4]))
    paper = d.find_element(By.CSS_SELECTOR, "#pipeline option[value=paper]")
    check(paper.get_attribute("disabled") is not None and d.find_element(By.ID, "why-pipeline").text,
          "in perspective --paper is disabled with the reason")
    shot(d, workdir, "isoview-perspective.png")
    return rest


def run(d, url, workdir):
    d.get(url)
    rest = base.wait_at_rest(d)  # opaque (--background): the canvas holds the PNG's pixels exactly
    base.compare_with_isorender(d, rest, workdir, "first image")
    rest = layers(d, rest, workdir)
    rest = cutaways(d, rest, workdir)
    rest = perspective(d, rest, workdir)
    errors = [e for e in d.get_log("browser") if e.get("level") == "SEVERE"]
    check(not errors, "no errors in the browser's console (no refused request): %s" % errors[:3])


def main():
    def options(source):
        engine = source.endswith("engine.nhdr")
        return ["--scale", "1.6", "--background", "0.12,0.12,0.14"] + (["--iso", "80"] if engine else [])
    return base.serve_and_run(run, options)

if __name__ == "__main__":
    sys.exit(main())
