#include "app/live/live_page.hpp"

#include "app/serve/html_escape.hpp"

namespace magchain {

namespace {

const char* const kHead = R"HTML(<!doctype html>
<html><head><meta charset="utf-8"><title>magchain live: )HTML";

const char* const kBody = R"HTML(</title>
<style>
body { margin: 0; background: #16161a; color: #ddd; font: 14px sans-serif; }
#bar { padding: 4px 8px; height: 22px; white-space: nowrap; overflow: hidden; }
#role.view { color: #f0b040; }
#frame { display: block; max-width: 100vw; max-height: calc(100vh - 30px); touch-action: none;
         user-select: none; -webkit-user-drag: none; cursor: default; }
</style></head>
<body>
<div id="bar"><span id="role">connecting...</span> &nbsp; <span id="stat"></span></div>
<img id="frame" draggable="false" alt="the live frame">
<script>
"use strict";
const img = document.getElementById("frame"), role = document.getElementById("role"),
      stat = document.getElementById("stat");
const keys = ["Tab", "ArrowLeft", "ArrowRight", "ArrowUp", "ArrowDown", "Home", "End",
              "Delete", "Backspace", "Enter", "Escape", " ", "Shift"];
let token = null, seq = 0, shownUrl = null, captured = false, sending = false;
let frameW = 0, frameH = 0, lossless = false;
const queue = [];
window.live = { frames: 0, seq: 0, step: -1, control: false, refused: 0, lossless: false };

function sleep(ms) { return new Promise(r => setTimeout(r, ms)); }

async function hello() {
  const r = await fetch("/hello", { cache: "no-store" });
  const j = await r.json();
  token = j.control ? j.token : null;
  frameW = j.width;
  frameH = j.height;
  lossless = !!j.lossless;  // --lossless: PNG frames, the pixels as rendered
  window.live.lossless = lossless;
  window.live.control = !!token;
  role.textContent = token ? "You control this session (client " + j.client + ")."
                           : "Viewing only: another client controls this session.";
  role.className = token ? "control" : "view";
}

async function frames() {
  for (;;) {
    try {
      const r = await fetch((lossless ? "/frame.png?after=" : "/frame.jpg?after=") + seq +
                            (token ? "&token=" + token : ""),
                            { cache: "no-store" });
      if (r.status !== 200) { if (r.status !== 204) await sleep(200); continue; }
      const n = Number(r.headers.get("X-Frame")), step = Number(r.headers.get("X-Step"));
      const url = URL.createObjectURL(await r.blob());
      await new Promise(done => { img.onload = done; img.onerror = done; img.src = url; });
      if (shownUrl) URL.revokeObjectURL(shownUrl);
      shownUrl = url;
      seq = n;
      window.live.seq = n;
      window.live.step = step;
      window.live.frames += 1;
    } catch (e) {
      await sleep(500);
    }
  }
}

// Frame pixels of a pointer event; null outside the frame (unless the pointer is captured:
// then clamped to it, so a drag reaches a slider's ends).
function framePos(e) {
  // (The frame's size from the server: img.naturalWidth is 0 while the next frame loads.)
  const r = img.getBoundingClientRect(), w = frameW, h = frameH;
  if (!w || !h || !r.width || !r.height) return null;
  let x = (e.clientX - r.left) * w / r.width, y = (e.clientY - r.top) * h / r.height;
  if (captured) {
    x = Math.min(Math.max(x, 0), w - 0.01);
    y = Math.min(Math.max(y, 0), h - 0.01);
  } else if (x < 0 || y < 0 || x >= w || y >= h) {
    return null;
  }
  return [x, y];
}

function send(ev) {
  if (!token) return;
  const last = queue[queue.length - 1];
  if (ev.t === "move" && last && last.t === "move") queue[queue.length - 1] = ev;
  else queue.push(ev);
  flush();
}

async function flush() {
  if (sending || !queue.length || !token) return;
  sending = true;
  const batch = queue.splice(0, 64);
  try {
    const r = await fetch("/input?token=" + token + "&e=" + encodeURIComponent(JSON.stringify(batch)),
                          { cache: "no-store" });
    if (r.status === 403) {
      window.live.refused += 1;
      token = null;
      window.live.control = false;
      role.textContent = "Viewing only: another client controls this session.";
      role.className = "view";
    }
  } catch (e) {}
  sending = false;
  flush();
}

const buttonOf = b => (b === 1 ? 2 : b === 2 ? 1 : 0);  // DOM (left, middle, right) to ImGui's
img.addEventListener("pointerdown", e => {
  const p = framePos(e);
  if (!p) return;
  img.setPointerCapture(e.pointerId);
  captured = true;
  send({ t: "move", x: p[0], y: p[1] });
  send({ t: "down", b: buttonOf(e.button), x: p[0], y: p[1] });
  e.preventDefault();
});
img.addEventListener("pointermove", e => {
  const p = framePos(e);
  if (p) send({ t: "move", x: p[0], y: p[1] });
});
function up(e) {
  const p = framePos(e);
  captured = false;
  if (p) send({ t: "up", b: buttonOf(e.button), x: p[0], y: p[1] });
}
img.addEventListener("pointerup", up);
img.addEventListener("pointercancel", up);
img.addEventListener("lostpointercapture", () => { captured = false; });
img.addEventListener("contextmenu", e => e.preventDefault());
img.addEventListener("wheel", e => {
  const s = e.deltaMode === 0 ? 1 / 100 : e.deltaMode === 1 ? 1 : 10;
  const c = v => Math.max(-10, Math.min(10, v * s));
  send({ t: "wheel", dx: c(e.deltaX), dy: c(e.deltaY) });
  e.preventDefault();
}, { passive: false });
function key(e, down) {
  if (!token) return;
  if (keys.includes(e.key)) { send({ t: "key", k: e.key, down: down }); e.preventDefault(); }
  if (down && e.key.length === 1 && e.key !== " ") send({ t: "char", c: e.key.codePointAt(0) });
}
window.addEventListener("keydown", e => key(e, true));
window.addEventListener("keyup", e => key(e, false));
window.addEventListener("pagehide", () => {
  if (token) fetch("/bye?token=" + token, { cache: "no-store", keepalive: true });
});

async function status() {
  let last = window.live.frames, t0 = performance.now();
  for (;;) {
    await sleep(1000);
    try {
      const j = await (await fetch("/ui.json", { cache: "no-store" })).json();
      const now = performance.now(), fps = (window.live.frames - last) * 1000 / (now - t0);
      last = window.live.frames; t0 = now;
      if (j.mode === "playback") {
        stat.textContent = "frame " + j.frame + " of " + j.frames + ", t = " + j.t.toFixed(3) +
          ", step " + j.step + (j.playing ? ", playing" : ", paused") +
          (j.growing ? " (being written)" : "") + "; " + fps.toFixed(1) + " frames/s here";
        continue;
      }
      const e = j.engine;
      stat.textContent = "t = " + e.t.toFixed(3) + ", step " + e.step + ", omega/w_c = " +
        (e.omega_ratio === null ? "--" : e.omega_ratio.toFixed(3)) + ", breakups " + e.breakups +
        (e.paused ? ", paused" : "") + "; " + fps.toFixed(1) + " frames/s here";
    } catch (err) {}
  }
}

hello().then(() => { frames(); status(); }, () => { role.textContent = "the server does not answer"; });
</script>
</body></html>
)HTML";

}  // namespace

std::string live_page(const std::string& title) {
  return std::string(kHead) + html_escape(title) + kBody;
}

}  // namespace magchain
