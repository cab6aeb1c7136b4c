// The page around the sections of `rendeq report`: style, exposure slider, and the script that
// tone-maps the inlined linear images (report_page.hpp).
#include "cli/report_page.hpp"

namespace rendeq::cli::report {

namespace {

const char* kStyle = R"(
body { font: 14px/1.4 system-ui, sans-serif; margin: 0; background: #f4f4f4; color: #222; }
header { position: sticky; top: 0; z-index: 1; background: #222; color: #eee; padding: 8px 16px;
         display: flex; gap: 24px; align-items: center; }
header h1 { font-size: 18px; margin: 0; }
main { padding: 0 16px 32px; }
section { background: #fff; margin: 16px 0; padding: 8px 16px 16px; border-radius: 6px; }
.grid { display: flex; flex-wrap: wrap; gap: 12px; }
figure { margin: 0; width: 300px; }
figure.wide { width: 620px; }
canvas, img { width: 100%; image-rendering: pixelated; background: #000; display: block; }
figcaption { font-size: 12px; color: #555; overflow-wrap: anywhere; }
table { border-collapse: collapse; margin: 8px 0; font-size: 13px; }
td, th { border: 1px solid #ccc; padding: 2px 8px; text-align: left; }
.warn { color: #a40; }
)";

// Everything synchronous on load, so a headless browser's --dump-dom sees the painted page and,
// with #selftest, the self-test's record (<pre id="selftest">).
const char* kScript = R"(
"use strict";
let exposure = 0;
// IEEE 754 binary16 to number, for every 16-bit pattern.
const HALF = (() => {
  const t = new Float32Array(65536);
  for (let h = 0; h < 65536; ++h) {
    const e = (h >> 10) & 31, m = h & 1023;
    const v = e === 0 ? m * Math.pow(2, -24) : e === 31 ? (m ? NaN : Infinity) : (1 + m / 1024) * Math.pow(2, e - 15);
    t[h] = h & 32768 ? -v : v;
  }
  return t;
})();
function decode(img) {
  if (!img.px) {
    const bin = atob(img.data), px = new Float32Array(bin.length >> 1);
    for (let i = 0; i < px.length; ++i) px[i] = HALF[bin.charCodeAt(2 * i) | (bin.charCodeAt(2 * i + 1) << 8)];
    img.px = px;
  }
  return img.px;
}
// x 2^exposure, clamped, sRGB transfer function [IEC 61966-2-1:1999, sec. 5.2]: rendeq's PNG previews.
function srgb8(v) {
  v = isFinite(v) ? Math.min(Math.max(v, 0), 1) : 0;
  return Math.round(255 * (v <= 0.0031308 ? 12.92 * v : 1.055 * Math.pow(v, 1 / 2.4) - 0.055));
}
// Paints image a, or a left of column `split` and b from it (the swipe).
function paint(canvas, a, b, split) {
  const w = a.w, h = a.h, pa = decode(a), pb = b ? decode(b) : pa, scale = Math.pow(2, exposure);
  canvas.width = w; canvas.height = h;
  const ctx = canvas.getContext("2d"), out = ctx.createImageData(w, h);
  for (let y = 0; y < h; ++y)
    for (let x = 0; x < w; ++x) {
      const i = (y * w + x) * 3, o = (y * w + x) * 4, p = b && x >= split ? pb : pa;
      out.data[o] = srgb8(p[i] * scale); out.data[o + 1] = srgb8(p[i + 1] * scale);
      out.data[o + 2] = srgb8(p[i + 2] * scale); out.data[o + 3] = 255;
    }
  ctx.putImageData(out, 0, 0);
  // The split as a 1-pixel line, on images wide enough that it stays thin on the page.
  if (b && split > 0 && split < w && w >= 256) { ctx.fillStyle = "#fff"; ctx.fillRect(split, 0, 1, h); }
  canvas.dataset.drawn = "1";
}
function paintSwipe(fig) {
  const a = IMAGES[fig.dataset.a], b = IMAGES[fig.dataset.b], mode = fig.dataset.mode || "swipe";
  const split = Math.round(a.w * Number(fig.querySelector("input.split").value) / 100);
  const canvas = fig.querySelector("canvas");
  if (mode === "a") paint(canvas, a); else if (mode === "b") paint(canvas, b); else paint(canvas, a, b, split);
  fig.querySelector(".shown").textContent = mode === "a" ? a.name : mode === "b" ? b.name :
      "left: " + a.name + ", right: " + b.name;
}
function paintAll() {
  for (const c of document.querySelectorAll("canvas.hdr")) paint(c, IMAGES[c.dataset.image]);
  for (const f of document.querySelectorAll("figure.swipe")) paintSwipe(f);
}
function setExposure(v) {
  exposure = Number(v);
  document.getElementById("exposure-value").textContent = (exposure >= 0 ? "+" : "") + exposure.toFixed(1) + " EV";
  paintAll();
}
function selftest() {
  const c = document.querySelector("canvas.hdr"), img = IMAGES[c.dataset.image];
  const x = img.w >> 1, y = img.h >> 1;
  const read = () => Array.from(c.getContext("2d").getImageData(x, y, 1, 1).data);
  const before = read(), e0 = exposure, slider = document.getElementById("exposure");
  slider.value = "-1";
  slider.dispatchEvent(new Event("input"));
  const after = read(), imgs = Array.from(document.images);
  const res = {errors: window.rendeqErrors, images: imgs.length,
               decoded: imgs.filter(i => i.complete && i.naturalWidth > 0).length,
               canvases: document.querySelectorAll("canvas").length,
               drawn: document.querySelectorAll("canvas[data-drawn]").length,
               probe: {image: img.name, x: x, y: y, exposure_before: e0, before: before, exposure_after: exposure,
                       after: after, label: document.getElementById("exposure-value").textContent}};
  const pre = document.createElement("pre");
  pre.id = "selftest";
  pre.textContent = JSON.stringify(res);
  document.body.appendChild(pre);
}
window.addEventListener("load", () => {
  document.getElementById("exposure").addEventListener("input", e => setExposure(e.target.value));
  for (const f of document.querySelectorAll("figure.swipe")) {
    f.querySelector("input.split").addEventListener("input", () => { f.dataset.mode = "swipe"; paintSwipe(f); });
    for (const btn of f.querySelectorAll("button"))
      btn.addEventListener("click", () => { f.dataset.mode = btn.dataset.mode; paintSwipe(f); });
  }
  setExposure(document.getElementById("exposure").value);
  if (location.hash === "#selftest") selftest();
});
)";

}  // namespace

std::string page(const std::string& title, const std::string& body, const std::string& images_js) {
  std::string p = "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + escape(title) +
                  "</title>\n<script>window.rendeqErrors = []; window.addEventListener(\"error\", e => "
                  "window.rendeqErrors.push(String(e.message)));</script>\n<style>" + kStyle +
                  "</style></head>\n<body>\n<header><h1>" + escape(title) +
                  "</h1><label>exposure <input type=\"range\" id=\"exposure\" min=\"-8\" max=\"8\" step=\"0.5\" "
                  "value=\"0\"> <output id=\"exposure-value\">+0.0 EV</output></label></header>\n<main>\n" + body +
                  "</main>\n<script>\nconst IMAGES = " + images_js + ";\n" + kScript + "</script>\n</body></html>\n";
  return p;
}

}  // namespace rendeq::cli::report
