#!/usr/bin/python3
"""Benchmark of `magchain live` (docs/performance.md): frames per second delivered to one
headless Chromium page at 1280 x 720 (the stokes quick chain, and a 30 k-particle SPH
chain), input-to-picture latency (a click on Run/Pause sent as the page sends it, to the
first frame received that shows the button's new state), and the SPH engine's step rate
in a `magchain live` session with the page attached against the same session with no
client (no frames made; the engine and its recording only), and with a client that only
downloads the frames over one kept-alive connection, as the page's fetch() does (no page,
no decoding: a browser on another machine, through ssh -L, costs this one no more).

  /usr/bin/python3 scripts/bench_live.py [MAGCHAIN] [--seconds S] [--rounds R] [--sph STEPS:FPS...]

The SPH engine's rate with the frames pulled is taken in R windows, each set against the
mean of the windows with no client just before and just after it.

Prints two Markdown tables (the second: the SPH engine threads' run and run-queue time and the
other threads' CPU a frame, from /proc/PID/task/TID/schedstat). Wall-clock figures: on a
shared machine, say so.
Goals: >= 15 frames/s, <= 150 ms latency, <= 10 % SPH slowdown.
"""
import argparse
import http.client
import json
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request

from selenium import webdriver
from selenium.webdriver.chrome.service import Service

SPH = ["sph_fig3_1.6w", "--set", "box.ly=9.5"]  # 40 x 19 x 40 = 30 400 lattice sites


STARTED = []


def start_live(magchain, workdir, args):
    out = open(os.path.join(workdir, "live.out"), "w+")
    proc = subprocess.Popen([magchain, "live", *args, "--port", "0", "--size", "1280x720", "--out",
                             os.path.join(workdir, "out")], cwd=workdir, stdout=out, stderr=subprocess.DEVNULL)
    STARTED.append(proc)
    for _ in range(600):
        out.seek(0)
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", out.read())
        if m:
            return proc, m.group(0)
        time.sleep(0.1)
    proc.kill()
    raise SystemExit("live did not start")


def stop(proc):
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        proc.wait(60)


def get(url, timeout=10):
    with urllib.request.urlopen(url, timeout=timeout) as r:
        return r.status, dict(r.headers), r.read()


def ui(url):
    return json.loads(get(url + "ui.json")[2])


def browser(url):
    o = webdriver.ChromeOptions()
    o.binary_location = "/usr/bin/chromium"
    profile = tempfile.mkdtemp(prefix="magchain_bench_chromium_")
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-sync",
              "--disable-background-networking", "--disable-component-update", "--disable-dev-shm-usage",
              "--window-size=1300,800", "--user-data-dir=" + profile):
        o.add_argument(a)
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)
    d.get(url)
    end = time.time() + 60
    while time.time() < end and not d.execute_script("return window.live && window.live.frames > 0"):
        time.sleep(0.1)
    return d, profile


def page_rate(url, seconds):
    """Frames the page shows per second, and the engine's steps per second meanwhile."""
    d, profile = browser(url)
    try:
        time.sleep(1.0)
        f0, u0, t0 = d.execute_script("return window.live.frames"), ui(url), time.time()
        time.sleep(seconds)
        f1, u1, t1 = d.execute_script("return window.live.frames"), ui(url), time.time()
    finally:
        d.quit()
        shutil.rmtree(profile, ignore_errors=True)
    return (f1 - f0) / (t1 - t0), (u1["engine"]["step"] - u0["engine"]["step"]) / (t1 - t0)


def thread_times(proc):
    """{tid: (run ns, run-queue wait ns)} of every thread of proc (/proc/PID/task/*/schedstat)."""
    out = {}
    for tid in os.listdir("/proc/%d/task" % proc.pid):
        try:
            run, wait, _ = open("/proc/%d/task/%s/schedstat" % (proc.pid, tid)).read().split()
            out[int(tid)] = (int(run), int(wait))
        except (OSError, ValueError):
            pass  # a thread that ended meanwhile
    return out


def cores(t0, t1, tids, seconds, k):
    """Cores' worth of run (k = 0) or run-queue wait (k = 1) time of tids between two
    thread_times (threads that ended before t1 are not counted)."""
    return sum(t1[t][k] - t0.get(t, (0, 0))[k] for t in tids if t in t1) / 1e9 / seconds


class KeptConnection:
    """GET requests over one kept-alive HTTP/1.1 connection, as a browser's fetch() makes
    them (opened again when the server closes it)."""

    def __init__(self, url):
        u = urllib.parse.urlsplit(url)
        self.host, self.port, self.conn = u.hostname, u.port, None

    def get(self, path):
        for attempt in range(2):
            try:
                if self.conn is None:
                    self.conn = http.client.HTTPConnection(self.host, self.port, timeout=10)
                self.conn.request("GET", path)
                r = self.conn.getresponse()
                body = r.read()
                if r.getheader("Connection", "").lower() == "close":
                    self.close()
                return r.status, dict(r.getheaders()), body
            except (http.client.HTTPException, OSError):
                self.close()
                if attempt:
                    raise

    def close(self):
        if self.conn is not None:
            self.conn.close()
        self.conn = None


def pulled_rate(url, seconds):
    """Frames/s taken, the engine's steps/s meanwhile and this client's own CPU ms a frame,
    for a client that only downloads the frames over one kept-alive connection (no
    decoding, no page): what a browser on another machine (ssh -L) costs this one."""
    token = None
    end = time.time() + 10
    while token is None and time.time() < end:
        token = json.loads(get(url + "hello")[2])["token"]
        if token is None:
            time.sleep(0.5)
    conn = KeptConnection(url)
    seq, frames = -1, 0
    u0, t0, c0 = ui(url), time.time(), time.process_time()
    while time.time() - t0 < seconds:
        status, headers, _ = conn.get("/frame.jpg?after=%d&token=%s" % (seq, token or ""))
        if status == 200:
            seq, frames = int(headers["X-Frame"]), frames + 1
    u1, t1, c1 = ui(url), time.time(), time.process_time()
    conn.close()
    if token:
        get(url + "bye?token=" + token)
    return (frames / (t1 - t0), (u1["engine"]["step"] - u0["engine"]["step"]) / (t1 - t0),
            1e3 * (c1 - c0) / max(frames, 1))


def latency(url, clicks):
    """Milliseconds from a click on Run/Pause to the first frame that shows its effect."""
    end = time.time() + 10  # the page just closed holds the seat until it is not seen for 5 s
    token = None
    while token is None and time.time() < end:
        token = json.loads(get(url + "hello")[2])["token"]
        if token is None:
            time.sleep(0.5)
    if token is None:
        raise SystemExit("the benchmark's client did not get control")
    seq = json.loads(get(url + "ui.json?token=" + token)[2])["frame"]
    out = []
    for _ in range(clicks):
        u = json.loads(get(url + "ui.json?token=" + token)[2])
        w = next(w for w in u["widgets"] if w["id"] == "run")
        paused = u["engine"]["paused"]
        x, y = 0.5 * (w["x0"] + w["x1"]), 0.5 * (w["y0"] + w["y1"])
        ev = lambda t: {"t": t, "b": 0, "x": x, "y": y}
        batch = [{"t": "move", "x": x, "y": y}, ev("down"), ev("up")]
        t0 = time.perf_counter()
        get(url + "input?token=" + token + "&e=" + urllib.parse.quote(json.dumps(batch)))
        while True:
            status, headers, _ = get("%sframe.jpg?after=%d&token=%s" % (url, seq, token))
            if status == 200:
                seq = int(headers["X-Frame"])
                if (headers["X-Paused"] == "1") != paused:
                    out.append(1e3 * (time.perf_counter() - t0))
                    break
            if time.perf_counter() - t0 > 10:
                raise SystemExit("no frame showed the click within 10 s")
        time.sleep(0.3)
    get(url + "bye?token=" + token)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("magchain", nargs="?", default="build/app/magchain")
    ap.add_argument("--seconds", type=float, default=10, help="measuring time of each frame rate")
    ap.add_argument("--rounds", type=int, default=3,
                    help="SPH: windows with the frames pulled, each between two with no client")
    ap.add_argument("--sph", nargs="+", default=["2:30", "2:16", "2:15", "10:4"],
                    help="SPH rows, each STEPS:FPS: the session's --frame-steps and --max-fps")
    a = ap.parse_args()
    magchain = os.path.abspath(a.magchain)
    work = tempfile.mkdtemp(prefix="magchain_bench_live_")
    rows, threads = [], []
    med = statistics.median
    try:
        # The stokes quick chain, one sample per frame.
        proc, url = start_live(magchain, work, ["quick", "--set", "time.rotations=1000"])
        fps, _ = page_rate(url, a.seconds)
        render = ui(url)["render_ms"]
        lat = latency(url, 10)
        stop(proc)
        rows.append("| stokes quick chain (N = 7), 1 sample/frame, --max-fps 30 | %.1f | %.0f / %.0f | %.0f | | | |"
                    % (fps, med(lat), max(lat), render))
        # The SPH chain, a frame every few base steps: its engine's rate in the same session
        # first with no client (no frames are made then; the recording goes on), then with
        # the page attached.
        for spec in a.sph:
            frame_steps, max_fps = int(spec.split(":")[0]), float(spec.split(":")[1])
            shutil.rmtree(os.path.join(work, "out"), ignore_errors=True)
            proc, url = start_live(magchain, work, SPH + ["--frame-steps", str(frame_steps),
                                                        "--max-fps", "%g" % max_fps])
            time.sleep(3.0)
            # Windows with no client and with the frames pulled, in turn: the engine's rate
            # drifts as the flow develops and varies by a few % from window to window, so
            # each pulled window is set against the mean of the windows either side of it.
            # alone: (steps/s, schedstat before, after, seconds); pulled: (steps/s, frames/s, ...)
            alone_windows, pulled_windows = [], []

            def alone_window():
                u0, t0, s0 = ui(url), time.time(), thread_times(proc)
                time.sleep(a.seconds)
                u1, t1, s1 = ui(url), time.time(), thread_times(proc)
                alone_windows.append(((u1["engine"]["step"] - u0["engine"]["step"]) / (t1 - t0), s0, s1, t1 - t0))

            alone_window()
            # The engine's threads: the two that ran most with no client.
            s0, s1 = alone_windows[0][1], alone_windows[0][2]
            engine = sorted(s1, key=lambda t: s1[t][0] - s0.get(t, (0, 0))[0])[-2:]
            for _ in range(a.rounds):
                s0, t0 = thread_times(proc), time.time()
                f, rate, client_ms = pulled_rate(url, a.seconds)
                s1, t1 = thread_times(proc), time.time()
                pulled_windows.append((rate, f, s0, s1, t1 - t0, client_ms))
                time.sleep(2.5)  # the benchmark's client's seat is given back
                alone_window()
            alone = statistics.mean(w[0] for w in alone_windows)
            per_round = [100 * (1 - p[0] / (0.5 * (alone_windows[k][0] + alone_windows[k + 1][0])))
                         for k, p in enumerate(pulled_windows)]
            light_rate = statistics.mean(p[0] for p in pulled_windows)
            light_fps = statistics.mean(p[1] for p in pulled_windows)
            alone_run = statistics.mean(cores(w[1], w[2], engine, w[3], 0) for w in alone_windows)
            pulled_run = statistics.mean(cores(p[2], p[3], engine, p[4], 0) for p in pulled_windows)
            pulled_wait = statistics.mean(cores(p[2], p[3], engine, p[4], 1) for p in pulled_windows)
            others_ms = statistics.mean(1e3 * cores(p[2], p[3], [t for t in p[3] if t not in engine], p[4], 0)
                                        / max(p[1], 1e-9) for p in pulled_windows)
            client_ms = statistics.mean(p[5] for p in pulled_windows)
            threads.append("| %d steps/frame, --max-fps %g | %.2f | %.2f / %.2f | %.1f | %.2f |"
                           % (frame_steps, max_fps, alone_run, pulled_run, pulled_wait, others_ms, client_ms))
            fps, live_rate = page_rate(url, a.seconds)
            render = ui(url)["render_ms"]
            lat = latency(url, 5)
            stop(proc)
            n = json.load(open(os.path.join(work, "out", "summary.json")))["fluid"]["particles"]
            rows.append("| SPH chain (N = 7, %d particles), %d steps/frame, --max-fps %g | %.1f | %.0f / %.0f | %.0f "
                        "| %.1f / %.1f | %.0f %% | %.1f frames/s, %.1f steps/s: %.1f %% (%s) |"
                        % (n, frame_steps, max_fps, fps, med(lat),
                           max(lat), render, live_rate, alone, 100 * (1 - live_rate / alone), light_fps,
                           light_rate, statistics.mean(per_round), ", ".join("%.1f" % x for x in per_round)))
    finally:
        for p in STARTED:  # none left running, whatever happened
            stop(p)
        shutil.rmtree(work, ignore_errors=True)
    print("| case (1280 x 720, one headless Chromium page) | frames/s delivered | latency median / max [ms] "
          "| render [ms/frame] | engine steps/s, page attached / no client | slowdown | frames only pulled "
          "(a browser elsewhere): slowdown, mean (each round) |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(r)
    print("\nSPH engine threads with no client and with frames only pulled (cores' worth of "
          "/proc/PID/task/TID/schedstat time), the other threads' CPU a frame pulled, and the "
          "benchmark's client's own CPU a frame (it runs on the same cores):\n")
    print("| SPH case | engine run, no client [cores] | engine run / run-queue wait, frames pulled "
          "[cores] | other threads [ms CPU/frame] | client [ms CPU/frame] |")
    print("|---|---|---|---|---|")
    for r in threads:
        print(r)


if __name__ == "__main__":
    main()
