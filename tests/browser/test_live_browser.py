#!/usr/bin/python3
"""`magchain live` in a real browser: headless Chromium (Debian's chromium, driven through
chromium-driver by python3-selenium). The page is opened, frames are waited for, and the
panel is worked through real pointer events on the page's image element, aimed at the
rectangles /ui.json takes from ImGui after each frame, mapped through the element's
displayed size (the window is smaller than the frame, so the page scales it).

  test_live_browser.py MAGCHAIN CHECK     CHECK: pause_step, slider_breaks, view, save_resume

MAGCHAIN_LIVE_SCREENSHOT=PATH (with the check `slider_breaks`): a screenshot of the page
after the chain broke, for the README (docs/figures/live.png).
Run with /usr/bin/python3: Debian's selenium module is not in other Pythons.
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.request

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By

FRAME = (960, 540)    # the session's frame size
WINDOW = (800, 620)   # the browser's window: the image is shown scaled down


class Failure(Exception):
    pass


def check(cond, message):
    if not cond:
        raise Failure(message)


class Live:
    """A `magchain live` child process and its HTTP answers."""
    started = []

    def __init__(self, magchain, workdir, args):
        self.workdir = workdir
        self.out = open(os.path.join(workdir, "live.out"), "w+")
        self.err = open(os.path.join(workdir, "live.err"), "w+")
        size = "%dx%d" % FRAME
        self.proc = subprocess.Popen([magchain, "live", *args, "--port", "0", "--size", size, "--out",
                                      os.path.join(workdir, "out")],
                                     cwd=workdir, stdout=self.out, stderr=self.err)
        Live.started.append(self)
        self.url = None
        for _ in range(200):
            self.out.seek(0)
            m = re.search(r"http://127\.0\.0\.1:(\d+)/", self.out.read())
            if m:
                self.url = m.group(0)
                break
            if self.proc.poll() is not None:
                break
            time.sleep(0.1)
        check(self.url, "live did not start: " + self.stderr())

    def stderr(self):
        self.err.seek(0)
        return self.err.read()

    def ui(self):
        with urllib.request.urlopen(self.url + "ui.json", timeout=10) as r:
            return json.loads(r.read())

    def ui_when(self, ok, seconds=20, what="a condition"):
        end = time.time() + seconds
        ui = None
        while time.time() < end:
            ui = self.ui()
            if "widgets" in ui and ok(ui):
                return ui
            time.sleep(0.05)
        raise Failure("waited %g s for %s; /ui.json: %s" % (seconds, what, json.dumps(ui)[:2000]))

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode


def widget(ui, wid):
    for w in ui["widgets"]:
        if w["id"] == wid:
            return w
    raise Failure("no widget %r in /ui.json (%s)" % (wid, [w["id"] for w in ui["widgets"]]))


class Page:
    def __init__(self, url):
        o = webdriver.ChromeOptions()
        o.binary_location = "/usr/bin/chromium"
        for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--disable-dev-shm-usage", "--window-size=%d,%d" % WINDOW):
            o.add_argument(a)
        self.profile = tempfile.mkdtemp(prefix="magchain_chromium_")
        o.add_argument("--user-data-dir=" + self.profile)
        self.driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)
        self.driver.set_window_size(*WINDOW)
        self.driver.get(url)
        self.img = self.driver.find_element(By.ID, "frame")
        self.wait_js("window.live && window.live.frames >= 1", 20, "a frame on the page")

    def js(self, code):
        return self.driver.execute_script("return " + code)

    def wait_js(self, code, seconds, what):
        end = time.time() + seconds
        while time.time() < end:
            if self.js(code):
                return
            time.sleep(0.05)
        raise Failure("waited %g s for %s (%s)" % (seconds, what, code))

    def wait_frame_after(self, seq, seconds=10):
        self.wait_js("window.live.seq > %d" % seq, seconds, "a frame after %d" % seq)

    def offset(self, ui, fx, fy):
        """Frame pixels -> Selenium's offset from the image element's centre (CSS pixels)."""
        r = self.img.rect
        sx, sy = r["width"] / ui["width"], r["height"] / ui["height"]
        return int(round(fx * sx - r["width"] / 2)), int(round(fy * sy - r["height"] / 2))

    def click(self, ui, w):
        x = 0.5 * (w["x0"] + w["frame_x1"])
        y = 0.5 * (w["y0"] + w["y1"])
        ox, oy = self.offset(ui, x, y)
        ActionChains(self.driver).move_to_element_with_offset(self.img, ox, oy).pause(0.1) \
            .click_and_hold().pause(0.15).release().perform()

    def drag(self, ui, fx0, fy0, fx1, fy1, steps=8):
        a = ActionChains(self.driver).move_to_element_with_offset(self.img, *self.offset(ui, fx0, fy0))
        a.pause(0.1).click_and_hold().pause(0.1)
        for i in range(1, steps + 1):
            t = i / steps
            a.move_to_element_with_offset(self.img, *self.offset(ui, fx0 + t * (fx1 - fx0), fy0 + t * (fy1 - fy0)))
            a.pause(0.05)
        a.pause(0.1).release().perform()

    def white_fraction(self):
        """The fraction of near-white pixels in the left 60 % of the frame the page shows
        (the panel is at the right): Fig. 4's background is white, Fig. 2's a coloured field."""
        return self.js("""(() => {
          const img = document.getElementById('frame'), c = document.createElement('canvas');
          c.width = img.naturalWidth; c.height = img.naturalHeight;
          const x = c.getContext('2d'); x.drawImage(img, 0, 0);
          const d = x.getImageData(0, 0, Math.floor(0.6 * c.width), c.height).data;
          let white = 0;
          for (let i = 0; i < d.length; i += 4) if (d[i] > 235 && d[i + 1] > 235 && d[i + 2] > 235) white++;
          return white / (d.length / 4); })()""")

    def close(self):
        try:
            self.driver.quit()
        finally:
            shutil.rmtree(self.profile, ignore_errors=True)


def pause_step(magchain, workdir):
    live = Live(magchain, workdir, ["quick", "--set", "time.rotations=100"])
    page = Page(live.url)
    try:
        ui = live.ui_when(lambda u: not u["engine"]["paused"] and u["engine"]["step"] > 0, what="running")
        check(widget(ui, "run")["label"] == "Pause", "the run button says %r" % widget(ui, "run")["label"])
        page.click(ui, widget(ui, "run"))
        ui = live.ui_when(lambda u: u["engine"]["paused"] and not u["engine"]["busy"], what="paused")
        s1 = ui["engine"]["step"]
        time.sleep(1.0)
        s2 = live.ui()["engine"]["step"]
        check(s1 == s2, "paused, the step count went on: %d -> %d" % (s1, s2))
        every = ui["engine"]["sample_every"]
        ui = live.ui_when(lambda u: widget(u, "run")["label"] == "Run", what="the Run label")
        page.click(ui, widget(ui, "step_sample"))
        ui = live.ui_when(lambda u: u["engine"]["step"] != s1 and not u["engine"]["busy"], what="one sample")
        time.sleep(0.5)
        s3 = live.ui()["engine"]["step"]
        check(s3 == s1 + every, "Step sample went from step %d to %d, not %d" % (s1, s3, s1 + every))
        # A second page views only and says so.
        page.driver.switch_to.new_window("tab")
        page.driver.get(live.url)
        page.wait_js("document.getElementById('role').textContent.startsWith('Viewing only')", 10,
                     "the second page to say it views only")
        check(not page.js("window.live.control"), "the second page got control")
    finally:
        page.close()
    check(live.stop() == 0, "live did not end cleanly: " + live.stderr())


def slider_breaks(magchain, workdir):
    live = Live(magchain, workdir, ["quick", "--set", "field.omega_ratio=0.6", "--set", "time.rotations=100",
                                    "--samples-per-frame", "5"])
    page = Page(live.url)
    try:
        # Below w_c the chain follows the field whole (Sec. IV): no breakup in a quarter turn.
        ui = live.ui_when(lambda u: u["engine"]["t"] > 1500, seconds=25, what="t > 1500 at 0.6 w_c")
        check(ui["engine"]["breakups"] == 0, "the chain broke below w_c")
        w = widget(ui, "omega_ratio")
        y = 0.5 * (w["y0"] + w["y1"])
        span = w["frame_x1"] - w["x0"]
        x_from = w["x0"] + span * 0.6 / w["max"]   # the grab, at 0.6
        x_to = w["x0"] + span * 0.62                # about 1.86
        page.drag(ui, x_from, y, x_to, y)
        ui = live.ui_when(lambda u: u["engine"]["omega_ratio"] > 1.0, what="omega/w_c above 1")
        ui = live.ui_when(lambda u: abs(u["engine"]["omega_ratio"] - widget(u, "omega_ratio")["value"]) < 1e-9,
                          what="the engine's omega/w_c equal to the slider's value")
        value = widget(ui, "omega_ratio")["value"]
        check(1.5 < value < 2.3, "the slider's value %g is not near where it was dragged (1.86)" % value)
        omega = ui["engine"]["omega"]
        check(abs(omega - value * ui["engine"]["omega_c"]) <= 1e-12 * omega,
              "omega %r is not the slider's %r times w_c %r" % (omega, value, ui["engine"]["omega_c"]))
        live.ui_when(lambda u: u["engine"]["breakups"] > 0, seconds=25, what="the chain to break above w_c")
        shot = os.environ.get("MAGCHAIN_LIVE_SCREENSHOT")
        if shot:
            time.sleep(1.5)  # the page's status line has caught up
            page.driver.save_screenshot(shot)
    finally:
        page.close()
    check(live.stop() == 0, "live did not end cleanly: " + live.stderr())
    log = open(os.path.join(workdir, "out", "commands.txt")).read()
    check("set omega_ratio " in log, "the slider's change is not in commands.txt:\n" + log)


def view(magchain, workdir):
    live = Live(magchain, workdir, ["quick", "--paused"])
    page = Page(live.url)
    try:
        ui = live.ui_when(lambda u: True)
        page.click(ui, widget(ui, "step_frame"))
        live.ui_when(lambda u: u["engine"]["step"] > 0 and not u["engine"]["busy"], what="a step")
        before = page.white_fraction()
        check(before < 0.05, "the Fig. 2 view is %.0f %% white" % (100 * before))
        ui = live.ui()
        page.click(ui, widget(ui, "view"))
        ui = live.ui_when(lambda u: any(w["id"] == "view:fig4" for w in u["widgets"]), what="the view combo open")
        page.click(ui, widget(ui, "view:fig4"))
        ui = live.ui_when(lambda u: u["view"] == "fig4", what="the fig4 view")
        seq = ui["frame"]
        page.wait_frame_after(seq - 1)
        page.wait_js("window.live.seq >= %d" % seq, 10, "the fig4 frame on the page")
        after = page.white_fraction()
        check(after > 0.5, "the Fig. 4 view is only %.0f %% white" % (100 * after))
    finally:
        page.close()
    check(live.stop() == 0, "live did not end cleanly: " + live.stderr())


def series_rows(path):
    """series.csv rows by step, without the substeps column (a count of the process's own steps)."""
    lines = open(path).read().splitlines()
    header = lines[0].split(",")
    keep = [i for i, h in enumerate(header) if h != "substeps"]
    rows = {}
    for line in lines[1:]:
        f = line.split(",")
        rows[int(f[header.index("step")])] = ",".join(f[i] for i in keep)
    return rows


def save_resume(magchain, workdir):
    live = Live(magchain, workdir, ["quick", "--paused", "--samples-per-frame", "3", "--set", "time.rotations=6"])
    page = Page(live.url)
    try:
        ui = live.ui()
        page.click(ui, widget(ui, "run"))
        ui = live.ui_when(lambda u: u["engine"]["step"] > 500, what="step 500")
        page.click(ui, widget(ui, "save"))
        ui = live.ui_when(lambda u: u["message"].startswith("saved "), what="the checkpoint saved")
        name = ui["message"].split()[1]
        saved_step = int(re.search(r"checkpoint_(\d+)\.mcp", name).group(1))
        live.ui_when(lambda u: u["engine"]["step"] > saved_step + 3000, what="3000 steps past the checkpoint")
    finally:
        page.close()
    check(live.stop() == 0, "live did not end cleanly: " + live.stderr())
    ckpt = os.path.join(workdir, "out", name)
    r = subprocess.run([magchain, "run", "--resume", ckpt, "--out", os.path.join(workdir, "resumed"), "-q",
                        "--no-frames"], cwd=workdir, capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, "run --resume failed: " + r.stderr)
    a = series_rows(os.path.join(workdir, "out", "series.csv"))
    b = series_rows(os.path.join(workdir, "resumed", "series.csv"))
    common = sorted(s for s in b if s in a and s > saved_step)
    check(len(common) >= 50, "only %d samples after the checkpoint in both runs" % len(common))
    for s in common:
        check(a[s] == b[s], "step %d: the live session's row\n  %s\nand run --resume's\n  %s\ndiffer" % (s, a[s], b[s]))


CHECKS = {"pause_step": pause_step, "slider_breaks": slider_breaks, "view": view, "save_resume": save_resume}


def main():
    if len(sys.argv) != 3 or sys.argv[2] not in CHECKS:
        print(__doc__, file=sys.stderr)
        return 2
    workdir = tempfile.mkdtemp(prefix="magchain_live_browser_")
    try:
        CHECKS[sys.argv[2]](os.path.abspath(sys.argv[1]), workdir)
    except Failure as e:
        print("FAILED: %s" % e, file=sys.stderr)
        return 1
    finally:
        for live in Live.started:  # a failed check leaves no session running
            live.stop()
        shutil.rmtree(workdir, ignore_errors=True)
    print("passed: " + sys.argv[2])
    return 0


if __name__ == "__main__":
    sys.exit(main())
