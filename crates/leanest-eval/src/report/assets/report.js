// leanest report: the interactive plots (uPlot), the linked map and the
// jumps from the tables. Reads the JSON in #leanest-data; no network.
(function () {
  "use strict";
// One report of the page: its elements' ids end in `sfx` ("" for the
// first, "-2", "-3"... for the next ones of a multi-report page), its
// tables and map marks are inside `root`.
function setup(sfx, root) {
  var byId = function (id) { return document.getElementById(id + sfx); };
  var D = JSON.parse(byId("leanest-data").textContent);
  var host = byId("plots");
  var charts = [];
  var xmode = "t";
  var syncing = false;
  // Background of each fix by its `source`: 0 standing, 1 steady/fallback, 2 OCP.
  var SRC = { 0: "rgba(120,120,120,0.18)", 1: "rgba(230,150,0,0.16)" };

  function xs() { return xmode === "s" && D.s ? D.s : D.t; }
  function xlabel() { return xmode === "s" ? "distance [m]" : "t [s]"; }

  // Index of the last row at or before x on the axis a (sorted).
  function rowAt(a, x) {
    var lo = 0, hi = a.length - 1;
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (a[mid] <= x) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  // A time on the current axis.
  function onAxis(t) { return xmode === "s" && D.s ? D.s[rowAt(D.t, t)] : t; }

  function setX(a, b) {
    syncing = true;
    charts.forEach(function (c) { c.setScale("x", { min: a, max: b }); });
    syncing = false;
    thinMarks();
  }

  // Corner numbers on a ride with many: only those in the plots' window,
  // and none within MARK_GAP screen pixels of one already shown.
  var MANY_MARKS = 40, MARK_GAP = 16;
  function thinMarks() {
    var map = byId("map");
    if (!map) return;
    var marks = root.querySelectorAll(".corner-mark");
    if (marks.length <= MANY_MARKS) return;
    var lo = -Infinity, hi = Infinity;
    if (charts.length) { lo = charts[0].scales.x.min; hi = charts[0].scales.x.max; }
    var ctm = map.getScreenCTM(), gap = ctm && ctm.a > 0 ? MARK_GAP / ctm.a : 0;
    var kept = [];
    marks.forEach(function (m) {
      var c = m.querySelector("circle"), x = +c.getAttribute("cx"), y = +c.getAttribute("cy");
      var a = onAxis(+m.getAttribute("data-t0")), b = onAxis(+m.getAttribute("data-t1"));
      var show = b >= lo && a <= hi && kept.every(function (k) { return Math.hypot(k[0] - x, k[1] - y) >= gap; });
      m.style.display = show ? "" : "none";
      if (show) kept.push([x, y]);
    });
  }

  function sourceBands(u) {
    if (!D.source) return;
    var x = u.data[0], n = x.length, ctx = u.ctx, bb = u.bbox, i = 0;
    ctx.save();
    while (i < n) {
      var c = D.source[i], j = i;
      while (j + 1 < n && D.source[j + 1] === c) j++;
      if (SRC[c]) {
        var a = Math.max(u.valToPos(x[i], "x", true), bb.left);
        var b = Math.min(u.valToPos(x[j], "x", true), bb.left + bb.width);
        if (b > a) { ctx.fillStyle = SRC[c]; ctx.fillRect(a, bb.top, b - a, bb.height); }
      }
      i = j + 1;
    }
    ctx.restore();
  }

  function wheelAndPan(u) {
    u.over.addEventListener("wheel", function (e) {
      e.preventDefault();
      var rect = u.over.getBoundingClientRect();
      var xv = u.posToVal(e.clientX - rect.left, "x");
      var mn = u.scales.x.min, mx = u.scales.x.max;
      var f = e.deltaY < 0 ? 0.75 : 1 / 0.75;
      var d = u.data[0];
      setX(Math.max(xv - (xv - mn) * f, d[0]), Math.min(xv + (mx - xv) * f, d[d.length - 1]));
    }, { passive: false });
    // Shift-drag pans; a plain drag selects a range to zoom into (uPlot).
    u.over.addEventListener("mousedown", function (e) {
      if (!e.shiftKey) return;
      e.stopImmediatePropagation();
      var x0 = e.clientX, mn = u.scales.x.min, mx = u.scales.x.max;
      var w = u.over.getBoundingClientRect().width;
      function move(ev) { var dx = (ev.clientX - x0) / w * (mx - mn); setX(mn - dx, mx - dx); }
      function up() { document.removeEventListener("mousemove", move); document.removeEventListener("mouseup", up); }
      document.addEventListener("mousemove", move);
      document.addEventListener("mouseup", up);
    }, true);
  }

  var dot = byId("map-cursor");
  function showOnMap(i) {
    if (!dot || !D.mx || i == null || D.mx[i] == null) return;
    dot.setAttribute("cx", D.mx[i]);
    dot.setAttribute("cy", D.my[i]);
  }

  function make(p) {
    var el = document.createElement("div");
    el.className = "panel";
    el.id = "panel-" + p.id + sfx;
    var h = document.createElement("h3");
    h.textContent = p.title + " [" + p.unit + "]";
    el.appendChild(h);
    host.appendChild(el);
    var series = [{ label: xlabel() }], data = [xs()];
    p.lines.forEach(function (l, k) {
      var edge = p.band && (k === p.band[0] || k === p.band[1]);
      // spanGaps: a channel logged at the fixes only (altitude) draws as a line.
      series.push({ label: l.label, stroke: l.colour, width: edge ? 0.5 : 1.2, spanGaps: true, points: { show: false } });
      data.push(l.y);
    });
    var opts = {
      width: Math.max(host.clientWidth, 300),
      height: 190,
      series: series,
      scales: { x: { time: false } },
      axes: [{ label: xlabel() }, { label: p.unit }],
      cursor: { sync: { key: "leanest" + sfx }, drag: { x: true, y: false } },
      hooks: {
        drawClear: [sourceBands],
        ready: [wheelAndPan],
        setScale: [function (u, key) {
          if (key !== "x" || syncing) return;
          setX(u.scales.x.min, u.scales.x.max);
        }],
        setCursor: [function (u) { showOnMap(u.cursor.idx); }]
      }
    };
    if (p.band) opts.bands = [{ series: [p.band[1] + 1, p.band[0] + 1], fill: "rgba(31,95,191,0.15)" }];
    charts.push(new uPlot(opts, data, el));
  }

  function build() {
    charts.forEach(function (c) { c.destroy(); });
    charts = [];
    host.innerHTML = "";
    D.panels.forEach(make);
  }

  // The x-axis: time or distance.
  root.querySelectorAll("input[name=xaxis" + sfx + "]").forEach(function (r) {
    r.addEventListener("change", function () { xmode = r.value; build(); thinMarks(); });
  });
  var reset = byId("reset-zoom");
  if (reset) reset.addEventListener("click", function () { var a = xs(); setX(a[0], a[a.length - 1]); });

  // Rows of the lap and corner tables, and the numbers on the map, jump the plots.
  function jump(t0, t1) {
    var pad = Math.max(0.15 * (t1 - t0), 1.0);
    var a = onAxis(t0 - pad), b = onAxis(t1 + pad);
    setX(a, b);
    var i = rowAt(D.t, 0.5 * (t0 + t1));
    showOnMap(i);
    if (charts.length) {
      var c = charts[0];
      c.setCursor({ left: c.valToPos(xs()[i], "x"), top: 10 });
    }
    root.querySelectorAll(".selected").forEach(function (e) { e.classList.remove("selected"); });
  }
  root.querySelectorAll(".jump").forEach(function (el) {
    el.addEventListener("click", function () {
      jump(parseFloat(el.getAttribute("data-t0")), parseFloat(el.getAttribute("data-t1")));
      el.classList.add("selected");
      if (el.tagName === "g" && host.scrollIntoView) host.scrollIntoView({ block: "start" });
    });
  });

  // The map: wheel zooms, drag pans, hover moves the plots' cursor.
  var map = byId("map");
  if (map) {
    var vb = map.viewBox.baseVal, full = [vb.x, vb.y, vb.width, vb.height];
    var toSvg = function (e) {
      var pt = map.createSVGPoint();
      pt.x = e.clientX; pt.y = e.clientY;
      return pt.matrixTransform(map.getScreenCTM().inverse());
    };
    map.addEventListener("wheel", function (e) {
      e.preventDefault();
      var p = toSvg(e), f = e.deltaY < 0 ? 0.8 : 1.25;
      vb.x = p.x - (p.x - vb.x) * f; vb.y = p.y - (p.y - vb.y) * f;
      vb.width *= f; vb.height *= f;
      thinMarks();
    }, { passive: false });
    var drag = null;
    map.addEventListener("mousedown", function (e) { drag = toSvg(e); });
    document.addEventListener("mouseup", function () { drag = null; });
    map.addEventListener("dblclick", function () { vb.x = full[0]; vb.y = full[1]; vb.width = full[2]; vb.height = full[3]; thinMarks(); });
    map.addEventListener("mousemove", function (e) {
      var p = toSvg(e);
      if (drag) { vb.x -= p.x - drag.x; vb.y -= p.y - drag.y; return; }
      if (!D.mx || !charts.length) return;
      var best = -1, bd = Infinity;
      for (var i = 0; i < D.mx.length; i++) {
        if (D.mx[i] == null) continue;
        var dx = D.mx[i] - p.x, dy = D.my[i] - p.y, d = dx * dx + dy * dy;
        if (d < bd) { bd = d; best = i; }
      }
      if (best < 0) return;
      var c = charts[0], x = xs()[best];
      if (x < c.scales.x.min || x > c.scales.x.max) { showOnMap(best); return; }
      c.setCursor({ left: c.valToPos(x, "x"), top: 10 });
    });
  }

  window.addEventListener("resize", function () {
    charts.forEach(function (c) { c.setSize({ width: Math.max(host.clientWidth, 300), height: 190 }); });
  });

  build();
  thinMarks();
  return { charts: function () { return charts; }, setX: setX, jump: jump };
}

  // A single report has no sections; a multi-report page (the demo) has
  // one per report, each with its own linked plots.
  var parts = [];
  var secs = document.querySelectorAll("section.report[data-suffix]");
  if (!secs.length) {
    parts.push(setup("", document));
  } else {
    secs.forEach(function (sec) {
      var sfx = sec.getAttribute("data-suffix");
      if (document.getElementById("leanest-data" + sfx)) parts.push(setup(sfx, sec));
    });
  }
  // Milliseconds from navigation to the plots drawn (the browser test reads it).
  document.body.setAttribute("data-built-ms", performance.now().toFixed(0));
  // For the browser test and the curious: the first report's charts and
  // zoom, and every report's.
  window.leanest = parts[0];
  window.leanestAll = parts;
})();
