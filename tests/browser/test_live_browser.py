#!/usr/bin/python3
"""`magchain live` in a real browser: headless Chromium (Debian's chromium, driven through
chromium-driver by python3-selenium). The page is opened, frames are waited for, and the
panel is worked through real pointer events on the page's image element, aimed at the
rectangles /ui.json takes from ImGui after each frame, mapped through the element's
displayed size (the window is smaller than the frame, so the page scales it).

  test_live_browser.py MAGCHAIN CHECK     CHECK: pause_step, slider_breaks, view, save_resume,
                                          playback, lossless

The playback checks play a stream back (`magchain live STREAM --lossless`): the page's
pixels, read from its image element through a canvas, are compared byte for byte with the
PNG `magchain play STREAM --out DIR --frame K` writes for the same frame (decoded here
with zlib: no imaging module is needed).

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
import base64
import struct
import zlib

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

    def __init__(self, magchain, workdir, args, out=True):
        self.workdir = workdir
        self.out = open(os.path.join(workdir, "live.out"), "w+")
        self.err = open(os.path.join(workdir, "live.err"), "w+")
        size = "%dx%d" % FRAME
        where = ["--out", os.path.join(workdir, "out")] if out else []  # a playback writes nothing
        self.proc = subprocess.Popen([magchain, "live", *args, "--port", "0", "--size", size, *where],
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

    def frame_js(self, body, seconds=10):
        """body's value, evaluated with the frame the page shows drawn on a canvas c (its 2D
        context x). While the page loads its next frame the image element has no size
        (naturalWidth 0; the page's framePos says so too): then this tries again."""
        end = time.time() + seconds
        while True:
            got = self.js("""(() => {
              const img = document.getElementById('frame');
              if (!img.complete || !img.naturalWidth) return null;
              const c = document.createElement('canvas');
              c.width = img.naturalWidth; c.height = img.naturalHeight;
              const x = c.getContext('2d'); x.drawImage(img, 0, 0);
              """ + body + " })()")
            if got is not None:
                return got
            if time.time() > end:
                raise Failure("waited %g s for a loaded frame on the page" % seconds)
            time.sleep(0.05)

    def white_fraction(self):
        """The fraction of near-white pixels in the left 60 % of the frame the page shows
        (the panel is at the right): Fig. 4's background is white, Fig. 2's a coloured field."""
        return self.frame_js("""
          const d = x.getImageData(0, 0, Math.floor(0.6 * c.width), c.height).data;
          let white = 0;
          for (let i = 0; i < d.length; i += 4) if (d[i] > 235 && d[i + 1] > 235 && d[i + 2] > 235) white++;
          return white / (d.length / 4);""")

    def pixels(self):
        """The RGBA bytes of the frame the page shows (its image element drawn on a canvas)."""
        data = self.frame_js("""
          const d = x.getImageData(0, 0, c.width, c.height).data;
          let s = '';
          for (let i = 0; i < d.length; i += 0x8000) s += String.fromCharCode.apply(null, d.subarray(i, i + 0x8000));
          return [c.width, c.height, btoa(s)];""")
        return data[0], data[1], base64.b64decode(data[2])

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
    # The engine runs on between the page seeing step 500 and the save (over 40 000 steps of
    # this bead-level run on a fast machine), so the run is long enough that the checkpoint
    # is always far from its end: the resumed run must have samples after it (it runs the
    # rest in a few seconds without frames).
    live = Live(magchain, workdir, ["quick", "--paused", "--samples-per-frame", "3", "--set", "time.rotations=100"])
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


def read_png(path):
    """(width, height, RGBA bytes) of an 8-bit RGB or RGBA PNG, non-interlaced (what magchain writes)."""
    data = open(path, "rb").read()
    check(data[:8] == b"\x89PNG\r\n\x1a\n", path + " is not a PNG")
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            check(depth == 8 and colour in (2, 6) and interlace == 0, "%s: PNG kind %d/%d" % (path, depth, colour))
            bpp = 4 if colour == 6 else 3
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw, stride = zlib.decompress(idat), w * bpp
    out, prev = bytearray(), bytearray(stride)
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
        out += line if bpp == 4 else b"".join(bytes(line[i:i + 3]) + b"\xff" for i in range(0, stride, 3))
        prev = line
    return w, h, bytes(out)


def record_stream(magchain, workdir):
    r = subprocess.run([magchain, "run", "quick", "--out", os.path.join(workdir, "run"), "-q", "--no-frames",
                        "--set", "time.rotations=0.1"], cwd=workdir, capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, "run failed: " + r.stderr)
    return os.path.join(workdir, "run", "run.mcs")


def play_frame(magchain, workdir, stream, k, args=()):
    """What `magchain play STREAM --out DIR --frame K` renders for frame K: (w, h, RGBA)."""
    out = os.path.join(workdir, "play_%d_%s" % (k, "_".join(args) or "fig2"))
    r = subprocess.run([magchain, "play", stream, "--out", out, "--frame", str(k), "--size", "%dx%d" % FRAME,
                        *args], cwd=workdir, capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, "play failed: " + r.stderr)
    return read_png(os.path.join(out, "frame_%06d.png" % k))


def differing(a, b, skip=None):
    """Pixels that differ between two (w, h, RGBA) images, outside the rectangle skip."""
    check(a[:2] == b[:2], "sizes differ: %r and %r" % (a[:2], b[:2]))
    w, h = a[:2]
    n = 0
    for y in range(h):
        row_a, row_b = a[2][4 * w * y:4 * w * (y + 1)], b[2][4 * w * y:4 * w * (y + 1)]
        if row_a == row_b:
            continue
        for x in range(w):
            if skip and skip[0] <= x <= skip[2] and skip[1] <= y <= skip[3]:
                continue
            if row_a[4 * x:4 * x + 4] != row_b[4 * x:4 * x + 4]:
                n += 1
    return n


def playback(magchain, workdir):
    stream = record_stream(magchain, workdir)
    live = Live(magchain, workdir, [stream, "--paused", "--lossless", "--fps", "4"], out=False)
    page = Page(live.url)
    try:
        ui = live.ui_when(lambda u: u.get("mode") == "playback" and u["frame"] == 0, what="the playback at frame 0")
        n = ui["frames"]
        check(n >= 8, "the stream has %d frames" % n)
        time.sleep(0.5)
        check(live.ui()["frame"] == 0, "paused, the frame moved on")
        page.click(ui, widget(ui, "forward"))
        ui = live.ui_when(lambda u: u["frame"] != 0, what="one frame forward")
        check(ui["frame"] == 1, "Frame > went to frame %d, not 1" % ui["frame"])
        page.click(ui, widget(ui, "forward"))
        ui = live.ui_when(lambda u: u["frame"] != 1, what="one more frame forward")
        check(ui["frame"] == 2, "Frame > went to frame %d, not 2" % ui["frame"])
        page.click(ui, widget(ui, "back"))
        ui = live.ui_when(lambda u: u["frame"] != 2, what="one frame back")
        check(ui["frame"] == 1, "< Frame went to frame %d, not 1" % ui["frame"])
        # The seek slider dragged from its grab to 0.6 of its track.
        s = widget(ui, "seek")
        y = 0.5 * (s["y0"] + s["y1"])
        span = s["frame_x1"] - s["x0"]
        page.drag(ui, s["x0"] + span * s["value"] / s["max"] + 4, y, s["x0"] + 0.6 * span, y)
        ui = live.ui_when(lambda u: u["frame"] > 2 and widget(u, "seek")["value"] == u["frame"],
                          what="the frame under the seek slider")
        k = ui["frame"]
        check(n // 3 < k < n - 1, "the slider dragged to 0.6 shows frame %d of %d" % (k, n))
        time.sleep(0.5)
        check(live.ui()["frame"] == k, "paused, the frame moved on from the slider's")
        page.wait_js("window.live.step === %d" % ui["step"], 10, "frame %d on the page" % k)
        got = page.pixels()
        p = live.ui()["panel_rect"]
        skip = (int(p["x0"]), int(p["y0"]), int(p["x1"]) + 1, int(p["y1"]) + 1)
        want = play_frame(magchain, workdir, stream, k)
        d = differing(got, want, skip)
        check(d == 0, "frame %d: %d pixels outside the panel differ from play --out's" % (k, d))
        check(differing(got, want) > 0, "the panel is not in the frame")
        # Play advances; Pause holds.
        page.click(ui, widget(ui, "play"))
        ui = live.ui_when(lambda u: u["playing"] and u["frame"] > k, what="playing on from frame %d" % k)
        ui = live.ui_when(lambda u: widget(u, "play")["label"] == "Pause", what="the Pause label")
        page.click(ui, widget(ui, "play"))
        ui = live.ui_when(lambda u: not u["playing"], what="paused again")
        f = ui["frame"]
        time.sleep(0.6)
        check(live.ui()["frame"] == f, "paused, the frame moved on from %d" % f)
    finally:
        page.close()
    check(live.stop() == 0, "live did not end cleanly: " + live.stderr())


def lossless(magchain, workdir):
    stream = record_stream(magchain, workdir)
    for k, args in ((6, ()), (3, ("--view", "fig4"))):
        live = Live(magchain, workdir, [stream, "--paused", "--lossless", "--no-panel", "--frame", str(k), *args],
                    out=False)
        page = Page(live.url)
        try:
            ui = live.ui_when(lambda u: u["frame"] == k, what="frame %d" % k)
            check(ui["widgets"] == [], "--no-panel lists widgets")
            page.wait_js("window.live.lossless && window.live.step === %d" % ui["step"], 10, "frame %d" % k)
            got = page.pixels()
        finally:
            page.close()
        check(live.stop() == 0, "live did not end cleanly: " + live.stderr())
        want = play_frame(magchain, workdir, stream, k, args)
        d = differing(got, want)
        check(d == 0, "frame %d %s: %d pixels differ from play --out's" % (k, " ".join(args), d))


CHECKS = {"pause_step": pause_step, "slider_breaks": slider_breaks, "view": view, "save_resume": save_resume,
          "playback": playback, "lossless": lossless}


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
