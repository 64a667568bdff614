// The viewer page. Everything inline (no network): it must open from a file:// URL on a machine
// without internet, and stay one file to mail or attach. The page reads the scene from the
// <script type="application/json"> element, draws frame by frame on a canvas, honours
// "#frame=N" (dataset frame number) on load and keeps it up to date, so a link or a headless
// browser can open a given frame.
#include "nova/viz/scene_viewer_page.hpp"

namespace nova {

const char* scene_viewer_page() {
  return R"NOVA(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>@TITLE@</title>
<style>
*{box-sizing:border-box}
html,body{margin:0;height:100%;font:13px/1.35 Helvetica,Arial,sans-serif;color:#222;background:#e9e9e4;overflow:hidden}
#bar{position:absolute;top:0;left:0;right:0;height:44px;display:flex;align-items:center;gap:6px;padding:0 8px;background:#d9d9d2;border-bottom:1px solid #bbb}
#bar button{font:inherit;padding:3px 8px}
#slider{flex:1;min-width:80px}
#flabel{min-width:190px;font-weight:bold}
.hint{color:#555;font-size:11px}
#main{position:absolute;top:44px;left:0;right:0;bottom:0;display:flex}
#view{flex:1;position:relative;min-width:0}
#bev{position:absolute;left:0;top:0;width:100%;height:calc(100% - 44px);cursor:grab}
#strip{position:absolute;left:0;bottom:0;width:100%;height:44px;cursor:pointer;border-top:1px solid #bbb}
#side{width:360px;display:flex;flex-direction:column;overflow:hidden;padding:6px 10px;background:#fafaf7;border-left:1px solid #bbb}
#timeline{position:relative;flex:1;min-height:80px;overflow-y:auto;border:1px solid #ddd;background:#fff}
#here{max-height:130px;overflow-y:auto}
h1{font-size:15px;margin:4px 0}
h2{font-size:13px;margin:10px 0 4px}
table{border-collapse:collapse;font-size:11px;white-space:nowrap}
td,th{padding:1px 4px;text-align:right}
td:first-child,th:first-child{text-align:left}
.sw{display:inline-block;width:14px;height:10px;vertical-align:middle;margin-right:5px}
ul{list-style:none;margin:0;padding:0}
li{padding:2px 4px;border-bottom:1px solid #eee;font-size:12px}
#timeline li{cursor:pointer}
#timeline li:hover{background:#eef}
#timeline li.cur{background:#ffe9b0}
.kind{display:inline-block;width:10px;height:10px;margin-right:5px;vertical-align:middle}
.fno{display:inline-block;min-width:34px;color:#555}
.note{color:#666;font-size:11px}
label{margin-right:8px;font-size:12px;white-space:nowrap}
</style></head><body>
<div id="bar">
<button id="first" title="first frame (Home)">|&lt;</button>
<button id="prevev" title="previous event (PageUp, p)">&lt;&lt; event</button>
<button id="prev" title="previous frame (Left)">&lt;</button>
<button id="play" title="play / pause (space)">play</button>
<button id="next" title="next frame (Right)">&gt;</button>
<button id="nextev" title="next event (PageDown, n)">event &gt;&gt;</button>
<button id="last" title="last frame (End)">&gt;|</button>
<input type="range" id="slider" min="0" value="0">
<span id="flabel"></span>
<button id="fit" title="fit the view (double click)">fit</button>
<span class="hint">wheel: zoom, drag: pan</span>
</div>
<div id="main"><div id="view"><canvas id="bev"></canvas><canvas id="strip"></canvas></div>
<div id="side"><h1 id="title"></h1><div class="note" id="fnote"></div>
<h2>best-MOTA pass per class</h2><table id="summary"></table>
<div class="note">counts: shown frames of this sequence / all evaluated sequences</div>
<h2>legend</h2><div id="legend"></div>
<h2>this frame</h2><div id="counts" class="note"></div><ul id="here"></ul>
<h2>timeline</h2><div id="filters"></div><ul id="timeline"></ul></div></div>
<script type="application/json" id="nova-data">@DATA@</script>
<script>
(function () {
"use strict";
var D = JSON.parse(document.getElementById("nova-data").textContent);
var N = D.frames.length, cur = 0, timer = null;
var KINDS = ["ids", "frag", "fp", "miss", "class"];
var KNAME = {ids: "ID switch", frag: "fragmentation", fp: "false positive", miss: "miss", "class": "class switch"};
var show = {ids: true, frag: true, fp: true, miss: true, "class": true};
var byFrame = {}, evAt = {};
D.frames.forEach(function (fr, i) { byFrame[fr.f] = i; });
D.events.forEach(function (e, i) { (evAt[e.f] = evAt[e.f] || []).push(i); });
function $(id) { return document.getElementById(id); }
function col(id) { var p = D.colours.palette, n = p.length; return p[((id % n) + n) % n]; }
function faint(b) { return b[7] === "dropped" || b[7] === "not-evaluated"; }

// View: metres to CSS pixels, v (forward) up.
var cv = $("bev"), cx = cv.getContext("2d"), st = $("strip"), sx = st.getContext("2d");
var view = {s: 1, ox: 0, oy: 0};
// E: the point the view is anchored to, the current frame's ego in a world-frame scene (the view
// follows the ego), else the origin.
var E = [0, 0, Math.PI / 2];
function X(u) { return view.ox + (u - E[0]) * view.s; }
function Y(v) { return view.oy - (v - E[1]) * view.s; }
function fit() {
  var w = cv.clientWidth, h = cv.clientHeight, e = D.extent;
  var s = Math.min(w / (e[1] - e[0]), h / (e[3] - e[2]));
  view.s = s; view.ox = w / 2 - s * (e[0] + e[1]) / 2; view.oy = h / 2 + s * (e[2] + e[3]) / 2;
}
function resize() {
  var r = window.devicePixelRatio || 1;
  [cv, st].forEach(function (c) {
    c.width = Math.round(c.clientWidth * r); c.height = Math.round(c.clientHeight * r);
    c.getContext("2d").setTransform(r, 0, 0, r, 0, 0);
  });
}
// A box: [id, type, u, v, length, width, heading, verdict, partner(, score)].
function outline(b) {
  var c = Math.cos(b[6]), s = Math.sin(b[6]), hl = b[4] / 2, hw = b[5] / 2;
  var du = [hl, hl, -hl, -hl], dw = [hw, -hw, -hw, hw];
  cx.beginPath();
  for (var k = 0; k < 4; k++) {
    var x = X(b[2] + c * du[k] - s * dw[k]), y = Y(b[3] + s * du[k] + c * dw[k]);
    if (k) cx.lineTo(x, y); else cx.moveTo(x, y);
  }
  cx.closePath();
}
function heading(b) {
  cx.beginPath(); cx.moveTo(X(b[2]), Y(b[3]));
  cx.lineTo(X(b[2] + Math.cos(b[6]) * b[4] / 2), Y(b[3] + Math.sin(b[6]) * b[4] / 2)); cx.stroke();
}
// A callout's label: short, so that labels do not hide the boxes (the side panel has the full text).
function shortLabel(e) {
  if (e.k === "ids") return "IDS gt " + e.gt + ": " + e.prev + " -> " + e.tr;
  if (e.k === "frag") return "FRAG gt " + e.gt;
  if (e.k === "fp") return "FP " + e.tr;
  if (e.k === "miss") return "miss gt " + e.gt;
  return "class " + e.tr + " -> " + e.c;
}
function font(px, bold) { cx.font = (bold ? "bold " : "") + px + "px Helvetica, Arial, sans-serif"; }

function draw() {
  var w = cv.clientWidth, h = cv.clientHeight, fr = D.frames[cur];
  if (D.world) E = fr.ego;
  cx.setLineDash([]); cx.globalAlpha = 1;
  cx.fillStyle = "#f4f4f0"; cx.fillRect(0, 0, w, h);
  // 10 m grid.
  cx.strokeStyle = "#dcdcd6"; cx.lineWidth = 1; cx.fillStyle = "#8a8a84"; font(11);
  var u, v;
  for (u = Math.floor((E[0] - view.ox / view.s) / 10) * 10; X(u) <= w; u += 10) {
    cx.beginPath(); cx.moveTo(X(u), 0); cx.lineTo(X(u), h); cx.stroke(); cx.fillText(u + " m", X(u) + 2, h - 4);
  }
  for (v = Math.ceil((E[1] + view.oy / view.s) / 10) * 10; Y(v) <= h; v -= 10) {
    cx.beginPath(); cx.moveTo(0, Y(v)); cx.lineTo(w, Y(v)); cx.stroke(); cx.fillText(v + " m", 2, Y(v) - 2);
  }
  // The ego vehicle: at the origin facing forward, or at its pose in a world-frame scene.
  var ego = [0, 0, E[0], E[1], 4.5, 1.9, E[2]];
  outline(ego); cx.fillStyle = "#4a6fa5"; cx.fill(); cx.strokeStyle = "#2b4a75"; cx.stroke();
  cx.fillStyle = "#2b4a75"; cx.fillText("ego", X(E[0] + 1.5), Y(E[1] - 2.5));
  // Tails: each track's centres over the previous frames.
  if (D.tail > 0) fr.tr.forEach(function (b) {
    var pts = [];
    for (var k = Math.max(0, cur - D.tail); k <= cur; k++) {
      var t = D.frames[k].tr;
      for (var j = 0; j < t.length; j++) if (t[j][0] === b[0]) { pts.push([X(t[j][2]), Y(t[j][3])]); break; }
    }
    if (pts.length < 2) return;
    cx.strokeStyle = col(b[0]); cx.fillStyle = col(b[0]); cx.globalAlpha = 0.7; cx.lineWidth = 1.5;
    cx.beginPath(); cx.moveTo(pts[0][0], pts[0][1]);
    pts.forEach(function (p) { cx.lineTo(p[0], p[1]); }); cx.stroke();
    pts.forEach(function (p) { cx.fillRect(p[0] - 1.5, p[1] - 1.5, 3, 3); });
    cx.globalAlpha = 1;
  });
  // Track fills first, so that GT outlines stay visible through them.
  fr.tr.forEach(function (b) {
    outline(b); cx.globalAlpha = faint(b) ? 0.08 : 0.25; cx.fillStyle = col(b[0]); cx.fill(); cx.globalAlpha = 1;
  });
  cx.lineWidth = 2; cx.strokeStyle = D.colours.gt;
  fr.gt.forEach(function (b) {
    cx.setLineDash(b[7] === "ignored" || b[7] === "not-evaluated" ? [5, 3] : []);
    outline(b); cx.stroke(); cx.setLineDash([]); heading(b);
  });
  fr.tr.forEach(function (b) {
    var f = faint(b);
    cx.strokeStyle = col(b[0]); cx.lineWidth = 2; cx.globalAlpha = f ? 0.6 : 1; cx.setLineDash(f ? [4, 3] : []);
    outline(b); cx.stroke(); cx.setLineDash([]); heading(b);
    cx.fillStyle = col(b[0]); font(11, true); cx.fillText(String(b[0]), X(b[2]) + 7, Y(b[3]) - 7);
    cx.globalAlpha = 1;
  });
  font(10); cx.fillStyle = "#555";
  fr.gt.forEach(function (b) { cx.fillText("gt " + b[0], X(b[2]) + 7, Y(b[3]) + 14); });
  // Callouts: a ring at the box, a leader and a label, stacked so that labels do not overlap.
  var taken = [], rings = {};
  (evAt[fr.f] || []).forEach(function (i) {
    var e = D.events[i];
    if (!show[e.k]) return;
    var at = e.u + "," + e.v, nth = rings[at] = (rings[at] || 0) + 1;  // rings at one box nest
    var c = D.colours.events[e.k], x = X(e.u), y = Y(e.v), r = Math.max(13, 3 * view.s) + 5 * (nth - 1);
    cx.strokeStyle = c; cx.lineWidth = 3; cx.beginPath(); cx.arc(x, y, r, 0, 2 * Math.PI); cx.stroke();
    font(11, true);
    var text = shortLabel(e), tw = Math.ceil(cx.measureText(text).width) + 10, lx = Math.round(x + r + 8), ly = Math.round(y - r - 10);
    if (lx + tw > w) lx = Math.max(2, Math.round(x - r - 8 - tw));
    for (var k = 0; k < taken.length; k++) {
      var t = taken[k];
      if (lx < t[0] + t[2] && lx + tw > t[0] && ly < t[1] + 18 && ly + 18 > t[1]) { ly = t[1] + 20; k = -1; }
    }
    taken.push([lx, ly, tw]);
    cx.lineWidth = 2; cx.beginPath(); cx.moveTo(x + (lx > x ? r : -r) * 0.7, y - r * 0.7);
    cx.lineTo(lx > x ? lx : lx + tw, ly + 9); cx.stroke();
    cx.fillStyle = "#ffffff"; cx.fillRect(lx, ly, tw, 18); cx.strokeRect(lx, ly, tw, 18);
    cx.fillStyle = "#222"; cx.fillText(text, lx + 5, ly + 13);
  });
  drawStrip();
  panel();
}

// The event strip: one row per kind, a tick per event at its frame, the current frame marked.
function drawStrip() {
  var w = st.clientWidth, h = st.clientHeight, rh = (h - 4) / KINDS.length;
  sx.fillStyle = "#ffffff"; sx.fillRect(0, 0, w, h);
  D.events.forEach(function (e) {
    var i = byFrame[e.f];
    if (!show[e.k] || i === undefined) return;
    sx.fillStyle = D.colours.events[e.k];
    sx.fillRect(Math.floor((i + 0.5) / N * w) - 1, 2 + KINDS.indexOf(e.k) * rh, 2, rh - 1);
  });
  sx.fillStyle = "rgba(0,0,0,0.55)"; sx.fillRect(Math.floor((cur + 0.5) / N * w) - 1, 0, 2, h);
}
st.addEventListener("click", function (ev) {
  var r = st.getBoundingClientRect(), x = ev.clientX - r.left, best = -1, bd = 1e9;
  D.events.forEach(function (e) {
    var j = byFrame[e.f];
    if (!show[e.k] || j === undefined) return;
    var d = Math.abs((j + 0.5) / N * r.width - x);
    if (d < bd) { bd = d; best = j; }
  });
  go(bd <= 4 ? best : Math.floor(x / r.width * N));  // snap to an event tick within 4 px
});

function panel() {
  var fr = D.frames[cur];
  $("flabel").textContent = "frame " + fr.f + "  (" + (cur + 1) + " / " + N + ")";
  $("slider").value = cur;
  var miss = 0, fp = 0, dropped = 0;
  fr.gt.forEach(function (b) { if (b[7] === "missed") miss++; });
  fr.tr.forEach(function (b) { if (b[7] === "fp") fp++; if (b[7] === "dropped") dropped++; });
  $("counts").textContent = fr.gt.length + " GT boxes (" + miss + " missed), " + fr.tr.length + " tracked boxes (" +
    fp + " false positives, " + dropped + " below the threshold)";
  var here = $("here"); here.innerHTML = "";
  (evAt[fr.f] || []).forEach(function (i) { here.appendChild(eventItem(D.events[i], false)); });
  if (!here.firstChild) { var li = document.createElement("li"); li.textContent = "no events"; here.appendChild(li); }
  var items = $("timeline").children;
  for (var k = 0; k < items.length; k++) {
    var on = +items[k].dataset.frame === fr.f;
    items[k].className = on ? "cur" : "";
  }
  // Scroll the timeline alone (scrollIntoView would scroll the side panel's summary away too).
  var ul = $("timeline"), c = ul.querySelector("li.cur");
  if (c && (c.offsetTop < ul.scrollTop || c.offsetTop + c.offsetHeight > ul.scrollTop + ul.clientHeight))
    ul.scrollTop = Math.max(0, c.offsetTop - ul.clientHeight / 3);
}
function eventItem(e, withFrame) {
  var li = document.createElement("li"), k = document.createElement("span");
  k.className = "kind"; k.style.background = D.colours.events[e.k]; li.appendChild(k);
  if (withFrame) { var f = document.createElement("span"); f.className = "fno"; f.textContent = e.f; li.appendChild(f); }
  li.appendChild(document.createTextNode(e.t));
  li.dataset.frame = e.f;
  return li;
}
function buildTimeline() {
  var ul = $("timeline"); ul.innerHTML = "";
  D.events.forEach(function (e) { if (show[e.k] && byFrame[e.f] !== undefined) ul.appendChild(eventItem(e, true)); });
}
$("timeline").addEventListener("click", function (ev) {
  var li = ev.target.closest ? ev.target.closest("li") : null;
  if (li && li.dataset.frame !== undefined) go(byFrame[+li.dataset.frame]);
});

function buildSide() {
  $("title").textContent = D.protocol + " sequence " + D.sequence;
  $("fnote").textContent = D.frame_note + (D.world ? "; the view follows the ego of each frame (tails in the world frame)"
    : "; each frame in its own ego frame (tails are not ego-motion compensated)");
  var t = "<tr><th>class</th><th>threshold</th><th>IDS</th><th>FRAG</th><th>FP</th><th>FN</th><th>MOTA</th></tr>";
  D.classes.forEach(function (c) {
    t += "<tr><td>" + esc(c.cls) + "</td><td>" + (c.threshold === null ? "-" : +c.threshold.toPrecision(4)) + "</td>";
    ["ids", "frag", "fp", "fn"].forEach(function (k) { t += "<td>" + c.shown[k] + "/" + (c.all[k] === null ? "-" : c.all[k]) + "</td>"; });
    t += "<td>" + (c.all.mota === null ? "-" : (100 * c.all.mota).toFixed(2)) + "</td></tr>";
  });
  $("summary").innerHTML = t;
  var l = '<div><span class="sw" style="border:2px solid ' + D.colours.gt + '"></span>ground truth (dashed: ignored or not evaluated)</div>' +
    '<div><span class="sw" style="background:' + D.colours.palette[0] + '"></span><span class="sw" style="background:' +
    D.colours.palette[1] + '"></span>tracks, one colour per id (dashed, faint: below the class threshold); line: heading; dots: tail</div>' +
    '<div><span class="sw" style="background:#4a6fa5"></span>ego vehicle</div>';
  KINDS.forEach(function (k) {
    l += '<div><span class="sw" style="background:' + D.colours.events[k] + '"></span>' + KNAME[k] + "</div>";
  });
  $("legend").innerHTML = l;
  var f = "";
  KINDS.forEach(function (k) {
    var n = 0;
    D.events.forEach(function (e) { if (e.k === k) n++; });
    f += '<label><input type="checkbox" data-k="' + k + '" checked> ' + KNAME[k] + " (" + n + ")</label> ";
  });
  $("filters").innerHTML = f;
  $("filters").addEventListener("change", function (ev) {
    show[ev.target.dataset.k] = ev.target.checked; buildTimeline(); draw();
  });
  $("slider").max = N - 1;
}
function esc(s) { return String(s).replace(/[&<>"]/g, function (c) { return "&#" + c.charCodeAt(0) + ";"; }); }

function go(i) {
  if (!(i >= 0)) i = 0;
  cur = Math.min(N - 1, Math.max(0, Math.round(i)));
  try { history.replaceState(null, "", "#frame=" + D.frames[cur].f); } catch (err) { /* some file:// setups refuse */ }
  draw();
}
function frameFromHash() {
  var m = /frame=(-?\d+)/.exec(location.hash);
  if (!m) return null;
  var f = +m[1], best = 0;
  for (var i = 0; i < N; i++) if (Math.abs(D.frames[i].f - f) < Math.abs(D.frames[best].f - f)) best = i;
  return best;
}
function nextEvent(dir) {
  for (var i = cur + dir; i >= 0 && i < N; i += dir) {
    var list = evAt[D.frames[i].f] || [];
    for (var k = 0; k < list.length; k++) if (show[D.events[list[k]].k]) return go(i);
  }
}
function play() {
  if (timer) { clearInterval(timer); timer = null; $("play").textContent = "play"; return; }
  $("play").textContent = "pause";
  timer = setInterval(function () { if (cur >= N - 1) play(); else go(cur + 1); }, 100);
}
$("first").onclick = function () { go(0); };
$("last").onclick = function () { go(N - 1); };
$("prev").onclick = function () { go(cur - 1); };
$("next").onclick = function () { go(cur + 1); };
$("prevev").onclick = function () { nextEvent(-1); };
$("nextev").onclick = function () { nextEvent(1); };
$("play").onclick = play;
$("fit").onclick = function () { fit(); draw(); };
$("slider").addEventListener("input", function () { go(+this.value); });
document.addEventListener("keydown", function (ev) {
  if (ev.target === $("slider") && (ev.key === "ArrowLeft" || ev.key === "ArrowRight")) return;
  var step = ev.shiftKey ? 10 : 1, k = ev.key;
  if (k === "ArrowRight") go(cur + step);
  else if (k === "ArrowLeft") go(cur - step);
  else if (k === "PageDown" || k === "n") nextEvent(1);
  else if (k === "PageUp" || k === "p") nextEvent(-1);
  else if (k === "Home") go(0);
  else if (k === "End") go(N - 1);
  else if (k === " ") play();
  else return;
  ev.preventDefault();
});
window.addEventListener("hashchange", function () { var i = frameFromHash(); if (i !== null && i !== cur) go(i); });
window.addEventListener("resize", function () { resize(); fit(); draw(); });
cv.addEventListener("wheel", function (ev) {
  ev.preventDefault();
  var r = cv.getBoundingClientRect(), mx = ev.clientX - r.left, my = ev.clientY - r.top, f = Math.exp(-ev.deltaY * 0.0015);
  view.ox = mx - (mx - view.ox) * f; view.oy = my - (my - view.oy) * f; view.s *= f; draw();
}, {passive: false});
var drag = null;
cv.addEventListener("mousedown", function (ev) { drag = [ev.clientX, ev.clientY]; });
window.addEventListener("mouseup", function () { drag = null; });
window.addEventListener("mousemove", function (ev) {
  if (!drag) return;
  view.ox += ev.clientX - drag[0]; view.oy += ev.clientY - drag[1]; drag = [ev.clientX, ev.clientY]; draw();
});
cv.addEventListener("dblclick", function () { fit(); draw(); });

buildSide();
buildTimeline();
resize();
fit();
var start = frameFromHash();
go(start === null ? 0 : start);
})();
</script>
</body></html>
)NOVA";
}

}  // namespace nova
