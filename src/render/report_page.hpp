// The fixed parts of report.html: its style sheet and the replay's script. Inlined into every report, so that
// the file is self-contained (no network, no external script).
#pragma once

namespace stigmergy {

inline constexpr const char* kReportCss = R"css(
:root { --ink: #282c34; --muted: #6b7280; --rule: #e5e7eb; --ok: #166534; --bad: #991b1b; --warn: #92400e; }
* { box-sizing: border-box; }
body { font: 15px/1.45 "DejaVu Sans", system-ui, sans-serif; color: var(--ink); margin: 0 auto; max-width: 1180px;
       padding: 24px 28px 48px; background: #fff; }
h1 { font-size: 22px; margin: 0 0 4px; }
h2 { font-size: 17px; margin: 32px 0 10px; padding-bottom: 4px; border-bottom: 1px solid var(--rule); }
h3 { font-size: 15px; margin: 20px 0 8px; }
p.lead { color: var(--muted); margin: 0 0 12px; }
.wide { overflow-x: auto; max-width: 100%; }
table { border-collapse: collapse; font-size: 13.5px; margin: 8px 0 12px; }
th, td { border-bottom: 1px solid var(--rule); padding: 4px 10px; text-align: left; vertical-align: top; }
th { background: #f7f7f8; font-weight: 600; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.verdict-holds { color: var(--ok); font-weight: 600; }
.verdict-fails { color: var(--bad); font-weight: 600; }
.verdict-open { color: var(--warn); font-weight: 600; }
figure { margin: 12px 0 20px; }
figure img { max-width: 100%; height: auto; border: 1px solid var(--rule); }
figcaption { color: var(--muted); font-size: 13px; margin-top: 4px; }
.snapshots { display: grid; grid-template-columns: repeat(auto-fill, minmax(260px, 1fr)); gap: 14px; }
.snapshots figure { margin: 0; }
#replay-box { display: flex; flex-wrap: wrap; gap: 20px; align-items: flex-start; }
#arena { border: 1px solid var(--rule); background: #fff; width: 640px; height: 640px; max-width: 100%; }
.controls { display: flex; gap: 10px; align-items: center; flex-wrap: wrap; margin: 8px 0; }
.controls button { font: inherit; padding: 4px 14px; min-width: 80px; }
#slider { width: 640px; max-width: 100%; }
#clock { font-variant-numeric: tabular-nums; font-size: 14px; }
#clock b { font-size: 16px; }
pre { background: #f7f7f8; padding: 10px; overflow: auto; font-size: 12px; max-height: 420px; }
#status { color: var(--muted); font-size: 11px; white-space: pre-wrap; background: none; padding: 0; }
code { background: #f3f4f6; padding: 0 3px; border-radius: 3px; }
)css";

// The replay: the per-minute puck states and the robots' trajectory, drawn on a canvas the way the Cairo
// snapshots are drawn (same colours, same cluster colouring: clusters by size, largest first). The page
// writes its state into #status as JSON (frame, minute, a pixel checksum, errors), so that a headless browser
// can check it; `?autoplay=1` starts playing on load, `&speed=S` sets simulated seconds per second, `&t=S` the
// starting time.
inline constexpr const char* kReportScript = R"js(
(function () {
  'use strict';
  var statusEl = document.getElementById('status');
  var status = { state: 'loading', errors: [], frame: 0, frames: 0, time_s: 0, minute: 0, checksum: 0,
                 robot_pixels: 0, puck_pixels: 0, minute_checks: 0, minute_mismatches: 0, draws: 0 };
  function report() { if (statusEl) statusEl.textContent = JSON.stringify(status); }
  window.addEventListener('error', function (e) { status.errors.push(String(e.message || e)); report(); });
  var dataEl = document.getElementById('replay-data');
  if (!dataEl) { status.state = 'no-replay'; report(); return; }
  var D = JSON.parse(dataEl.textContent);

  var FLOOR = [245, 244, 239], SINGLE = [176, 176, 176], SINGLE_EDGE = [107, 107, 107], ROBOT = [201, 211, 223];
  var ROBOT_EDGE = [43, 52, 64], GRIPPER = [61, 70, 80], WALL = [47, 47, 47];
  var PALETTE = [[31, 119, 180], [255, 127, 14], [44, 160, 44], [214, 39, 40], [148, 103, 189], [140, 86, 75],
                 [227, 119, 194], [188, 189, 34], [23, 190, 207]];
  function rgb(c, a) { return a === undefined ? 'rgb(' + c.join(',') + ')' : 'rgba(' + c.join(',') + ',' + a + ')'; }
  function darker(c, f) { return [Math.floor(c[0] * f), Math.floor(c[1] * f), Math.floor(c[2] * f)]; }

  var n = D.pucks, m = D.robots, frames = D.t.length;
  var px = new Float64Array(n), py = new Float64Array(n), holder = new Int32Array(n);
  var applied = -1, nextEvent = 0, events = D.events, E = 5;
  // The pucks' state at time tcs (centiseconds): every event up to it, in order; back in time: from the start.
  function applyUntil(tcs) {
    if (tcs < applied) { nextEvent = 0; holder.fill(-1); }
    while (nextEvent * E < events.length && events[nextEvent * E] <= tcs) {
      var k = nextEvent * E, p = events[k + 1];
      px[p] = events[k + 2]; py[p] = events[k + 3]; holder[p] = events[k + 4];
      ++nextEvent;
    }
    applied = tcs;
  }
  function pose(f, i) {
    var k = (f * m + i) * 4;
    return { x: D.pose[k] / D.scale, y: D.pose[k + 1] / D.scale, th: D.pose[k + 2] / D.angle_scale, held: D.pose[k + 3] };
  }

  // Single linkage on floor pucks (SPEC 6), as the C++ does it: the same doubles, the same comparison.
  function clusters() {
    var parent = new Int32Array(n), d2 = D.cluster_d * D.cluster_d;
    for (var p = 0; p < n; ++p) parent[p] = p;
    function find(x) { while (parent[x] !== x) { parent[x] = parent[parent[x]]; x = parent[x]; } return x; }
    for (var a = 0; a < n; ++a) {
      if (holder[a] !== -1) continue;
      for (var b = a + 1; b < n; ++b) {
        if (holder[b] !== -1) continue;
        var dx = px[b] - px[a], dy = py[b] - py[a];
        if (dx * dx + dy * dy <= d2) {
          var ra = find(a), rb = find(b);
          if (ra !== rb) parent[Math.max(ra, rb)] = Math.min(ra, rb);
        }
      }
    }
    var size = new Int32Array(n), count = 0, largest = 0;
    for (p = 0; p < n; ++p) { parent[p] = find(p); ++size[parent[p]]; }
    var roots = [];
    for (p = 0; p < n; ++p) if (size[p] > 0) { ++count; largest = Math.max(largest, size[p]); roots.push(p); }
    // Colours by size, largest first; ties in order of first puck (roots are first pucks, in order).
    roots.sort(function (u, v) { return size[v] - size[u] || u - v; });
    var rank = new Int32Array(n).fill(-1);
    for (var r = 0; r < roots.length && size[roots[r]] > 1; ++r) rank[roots[r]] = r;
    var colour = new Int32Array(n);
    for (p = 0; p < n; ++p) colour[p] = rank[parent[p]];
    return { count: count, largest: largest, colour: colour };
  }

  var minuteRow = {};
  D.minutes.forEach(function (row) { minuteRow[row[0]] = row; });
  // Every recorded minute of the replay against minutes.csv, once at load.
  (function checkMinutes() {
    for (var f = 0; f < frames; ++f) {
      if (D.t[f] % 6000 !== 0) continue;
      var row = minuteRow[D.t[f] / 6000];
      if (!row) continue;
      applyUntil(D.t[f]);
      var c = clusters();
      ++status.minute_checks;
      if (c.count !== row[1] || c.largest !== row[2]) {
        ++status.minute_mismatches;
        status.errors.push('minute ' + row[0] + ': replay ' + c.count + '/' + c.largest + ', minutes.csv ' + row[1] + '/' + row[2]);
      }
    }
  })();

  var canvas = document.getElementById('arena'), ctx = canvas.getContext('2d', { willReadFrequently: true });
  var size = 640, margin = 10, ppm = (size - 2 * margin) / Math.max(D.arena_w, D.arena_h);
  canvas.width = size; canvas.height = size;
  function X(x) { return margin + x * ppm; }
  function Y(y) { return margin + (D.arena_h - y) * ppm; }

  function disc(x, y, r, fill, edge, width) {
    ctx.beginPath(); ctx.arc(X(x), Y(y), r * ppm, 0, 2 * Math.PI);
    ctx.fillStyle = rgb(fill); ctx.fill();
    ctx.strokeStyle = rgb(edge); ctx.lineWidth = width; ctx.stroke();
  }
  function puckColour(c) { return c < 0 ? SINGLE : PALETTE[c % PALETTE.length]; }

  function draw(f) {
    var tcs = D.t[f];
    applyUntil(tcs);
    var c = clusters();
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = '#ffffff'; ctx.fillRect(0, 0, size, size);
    ctx.fillStyle = rgb(FLOOR); ctx.fillRect(X(0), Y(D.arena_h), D.arena_w * ppm, D.arena_h * ppm);
    // Cluster halos: half the cluster distance around each puck, one path per cluster.
    var colours = 0;
    for (var p = 0; p < n; ++p) colours = Math.max(colours, c.colour[p] + 1);
    for (var k = 0; k < colours; ++k) {
      ctx.beginPath();
      for (p = 0; p < n; ++p) {
        if (c.colour[p] !== k) continue;
        ctx.moveTo(X(px[p]) + 0.5 * D.cluster_d * ppm, Y(py[p]));
        ctx.arc(X(px[p]), Y(py[p]), 0.5 * D.cluster_d * ppm, 0, 2 * Math.PI);
      }
      ctx.fillStyle = rgb(puckColour(k), 0.16); ctx.fill('nonzero');
    }
    for (p = 0; p < n; ++p) {
      if (holder[p] !== -1) continue;
      var fill = puckColour(c.colour[p]);
      disc(px[p], py[p], D.puck_r, fill, fill === SINGLE ? SINGLE_EDGE : darker(fill, 0.62), 1);
    }
    ctx.strokeStyle = rgb(WALL); ctx.lineWidth = 4;
    ctx.strokeRect(X(0) - 2, Y(D.arena_h) - 2, D.arena_w * ppm + 4, D.arena_h * ppm + 4);
    for (var i = 0; i < m; ++i) {
      var r = pose(f, i), R = D.robot_r, cos = Math.cos(r.th), sin = Math.sin(r.th);
      disc(r.x, r.y, R, ROBOT, ROBOT_EDGE, 1.6);
      ctx.beginPath(); ctx.lineCap = 'round'; ctx.lineWidth = 2.2; ctx.strokeStyle = rgb(ROBOT_EDGE);
      ctx.moveTo(X(r.x + 0.3 * R * cos), Y(r.y + 0.3 * R * sin));
      ctx.lineTo(X(r.x + 0.92 * R * cos), Y(r.y + 0.92 * R * sin));
      ctx.stroke();
      var gx = r.x + D.scoop_reach * cos, gy = r.y + D.scoop_reach * sin;
      if (r.held >= 0) disc(gx, gy, D.puck_r, SINGLE, SINGLE_EDGE, 1);
      // The U-shaped gripper, open to the front (screen y is down: angles flip sign).
      var half = D.puck_r + 0.0025, arm = 0.8 * D.puck_r;
      function at(fx, fy) { return [X(r.x + fx * cos - fy * sin), Y(r.y + fx * sin + fy * cos)]; }
      var a = at(D.scoop_reach + arm, half), b = at(D.scoop_reach, half);
      var e = at(D.scoop_reach, -half), g = at(D.scoop_reach + arm, -half);
      ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]);
      ctx.arc(X(gx), Y(gy), half * ppm, -r.th - Math.PI / 2, -r.th + Math.PI / 2, true);
      ctx.lineTo(e[0], e[1]); ctx.lineTo(g[0], g[1]);
      ctx.strokeStyle = rgb(GRIPPER); ctx.lineWidth = 3; ctx.lineJoin = 'round'; ctx.stroke();
      ctx.fillStyle = rgb(ROBOT_EDGE); ctx.font = 'bold ' + Math.round(0.42 * R * ppm) + 'px sans-serif';
      ctx.textAlign = 'center'; ctx.textBaseline = 'middle';
      ctx.fillText(String(i + 1), X(r.x - 0.55 * R * cos), Y(r.y - 0.55 * R * sin));
    }
    // What the browser drew, for tests: a checksum and the pixels of exactly the robot and puck colours.
    var img = ctx.getImageData(0, 0, size, size).data, sum = 0, robots = 0, pucks = 0;
    for (var q = 0; q < img.length; q += 4) {
      var R0 = img[q], G0 = img[q + 1], B0 = img[q + 2];
      sum = (sum * 31 + R0 * 3 + G0 * 5 + B0 * 7) % 2147483647;
      if (R0 === ROBOT[0] && G0 === ROBOT[1] && B0 === ROBOT[2]) ++robots;
      else if (R0 === SINGLE[0] && G0 === SINGLE[1] && B0 === SINGLE[2]) ++pucks;
      else for (var z = 0; z < PALETTE.length; ++z)
        if (R0 === PALETTE[z][0] && G0 === PALETTE[z][1] && B0 === PALETTE[z][2]) { ++pucks; break; }
    }
    var minute = Math.floor(tcs / 6000), row = minuteRow[minute];
    status.frame = f; status.frames = frames; status.time_s = tcs / 100; status.minute = minute;
    status.checksum = sum; status.robot_pixels = robots; status.puck_pixels = pucks; ++status.draws;
    var s = Math.floor(tcs / 100);
    document.getElementById('clock').innerHTML =
        '<b>minute ' + minute + '</b> (' + Math.floor(s / 60) + ':' + String(s % 60).padStart(2, '0') + ') &nbsp; ' +
        (row ? 'minutes.csv: ' + row[1] + ' clusters, largest ' + row[2] : '') +
        ' &nbsp; now: ' + c.count + ' clusters, largest ' + c.largest;
    slider.value = f;
    report();
  }

  var playButton = document.getElementById('play'), speedSelect = document.getElementById('speed');
  var slider = document.getElementById('slider');
  slider.max = String(frames - 1);
  var playing = false, simTime = 0, last = 0, frame = 0, timer = null, endTime = D.t[frames - 1] / 100;
  function frameAt(t) {
    var lo = 0, hi = frames - 1, tcs = Math.round(t * 100);
    while (lo < hi) { var mid = (lo + hi + 1) >> 1; if (D.t[mid] <= tcs) lo = mid; else hi = mid - 1; }
    return lo;
  }
  function show(f) { if (f !== frame || status.draws === 0) { frame = f; draw(f); } }
  function tick() {
    if (!playing) return;
    var now = performance.now();
    simTime = Math.min(endTime, simTime + (now - last) / 1000 * Number(speedSelect.value));
    last = now;
    show(frameAt(simTime));
    if (simTime >= endTime) { pause(); return; }
    timer = setTimeout(tick, 33);
  }
  function play() {
    if (simTime >= endTime) simTime = 0;
    playing = true; last = performance.now(); playButton.textContent = 'Pause'; status.state = 'playing';
    report(); timer = setTimeout(tick, 33);
  }
  function pause() {
    playing = false; if (timer) clearTimeout(timer); timer = null;
    playButton.textContent = 'Play'; status.state = simTime >= endTime ? 'ended' : 'paused'; report();
  }
  playButton.addEventListener('click', function () { if (playing) pause(); else play(); });
  slider.addEventListener('input', function () {
    var f = Number(slider.value); simTime = D.t[f] / 100; show(f);
  });
  var params = new URLSearchParams(window.location.search);
  if (params.has('speed')) {
    var opt = document.createElement('option'); opt.value = opt.textContent = params.get('speed');
    speedSelect.appendChild(opt); speedSelect.value = opt.value;
  }
  // ?t=SECONDS opens the replay at that time (a link to a moment of the run).
  if (params.has('t')) simTime = Math.max(0, Math.min(endTime, Number(params.get('t')) || 0));
  frame = frameAt(simTime);
  draw(frame);
  status.state = 'ready';
  report();
  if (params.get('autoplay') === '1') play();
})();
)js";

}  // namespace stigmergy
