
(function () {
  "use strict";
  var errors = window.__camimuErrors;
  var plots = [];
  var D;
  try { D = JSON.parse(document.getElementById("camimu-data").textContent); }
  catch (e) { errors.push("data: " + e); D = {}; }
  var C = {gyro: "#1f77b4", cam: "#ff7f0e", before: "#9467bd", beforeWide: "#c5b0d5", after: "#2ca02c", out: "#d62728",
           norm: "#8c564b", x: "#e6194b", y: "#3cb44b", z: "#4363d8", line2: "#17becf"};
  var groups = {time: []};

  function widthOf(el) { return Math.max(420, Math.floor(el.clientWidth || 1200)); }
  function fmt(v) { return v == null ? "" : (Math.abs(v) >= 0.01 && Math.abs(v) < 1000 ? (+v.toPrecision(3)).toString() : v.toExponential(1)); }
  function line(label, color, extra) {
    var s = {label: label, stroke: color, width: 1.25, points: {show: false}};
    for (var k in extra || {}) s[k] = extra[k];
    return s;
  }
  function zoomSync(u, key) {
    if (key !== "x" || u.__syncing || !u.__group) return;
    var g = groups[u.__group], mn = u.scales.x.min, mx = u.scales.x.max;
    for (var i = 0; i < g.length; i++) if (g[i] !== u) {
      g[i].__syncing = true;
      try { g[i].setScale("x", {min: mn, max: mx}); } finally { g[i].__syncing = false; }
    }
  }
  function vline(x, color, dash, text) {
    return function (u) {
      if (x == null) return;
      var ctx = u.ctx, b = u.bbox, px = u.valToPos(x, "x", true);
      if (!(px >= b.left && px <= b.left + b.width)) return;
      ctx.save(); ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = 1.5 * devicePixelRatio;
      ctx.setLineDash(dash.map(function (d) { return d * devicePixelRatio; }));
      ctx.beginPath(); ctx.moveTo(px, b.top); ctx.lineTo(px, b.top + b.height); ctx.stroke();
      if (text) { ctx.font = (11 * devicePixelRatio) + "px sans-serif"; ctx.fillText(text, px + 4 * devicePixelRatio, b.top + 12 * devicePixelRatio); }
      ctx.restore();
    };
  }
  function dots(xs, ys, color, r) {
    return function (u) {
      if (!xs || !xs.length) return;
      var ctx = u.ctx, b = u.bbox, rad = r * devicePixelRatio;
      ctx.save(); ctx.beginPath(); ctx.rect(b.left, b.top, b.width, b.height); ctx.clip();
      ctx.fillStyle = color;
      for (var i = 0; i < xs.length; i++) {
        if (ys[i] == null) continue;
        var px = u.valToPos(xs[i], "x", true), py = u.valToPos(ys[i], "y", true);
        ctx.beginPath(); ctx.arc(px, py, rad, 0, 2 * Math.PI); ctx.fill();
      }
      ctx.restore();
    };
  }
  // name: check label; id: container; data: [x, ys...]; series: uPlot series (without x).
  function mk(name, id, data, series, o) {
    var el = document.getElementById(id);
    if (!el) { errors.push(name + ": no container"); return; }
    try {
      var draw = o.draw || [];
      var opts = {
        width: widthOf(el), height: o.height || 250,
        cursor: {drag: {x: true, y: false}},
        scales: {x: {time: false}},
        axes: [{label: o.xlabel}, {label: o.ylabel, size: 64}],
        series: [o.xvalue ? {label: o.xshort, value: o.xvalue} : {label: o.xshort || "t [s]"}].concat(series),
        hooks: {draw: draw, setScale: [zoomSync]},
        legend: {live: true}
      };
      if (o.group) opts.cursor.sync = {key: o.group};
      if (o.scales) for (var k in o.scales) opts.scales[k] = o.scales[k];
      if (o.axes) opts.axes = o.axes;
      var u = new uPlot(opts, data, el);
      if (o.group) { u.__group = o.group; groups[o.group].push(u); }
      plots.push({name: name, u: u, colors: series.map(function (s) { return s.stroke || s.fill; }).concat(o.markColors || [])});
    } catch (e) { errors.push(name + ": " + (e && e.message || e)); }
  }

  var T = "time [s, IMU clock from first sample]";
  if (D.rates) {
    var R = D.rates;
    mk("rate_raw", "p-rate-raw", [R.t, R.gyro_raw, R.cam_raw],
       [line("|gyro| at raw camera stamps", C.gyro, {width: 2}), line("|camera rate| (raw stamps)", C.cam)],
       {xlabel: T, ylabel: "|rate| [rad/s]", group: "time"});
    mk("rate_aligned", "p-rate-aligned", [R.t, R.gyro, R.cam],
       [line("|gyro|", C.gyro, {width: 2}), line("|camera rate| (aligned)", C.cam)],
       {xlabel: T, ylabel: "|rate| [rad/s]", group: "time"});
    ["x", "y", "z"].forEach(function (a) {
      mk("axis_" + a, "p-axis-" + a, [R.t, R["g" + a], R["c" + a]],
         [line("gyro " + a, C.gyro, {width: 3}), line("camera " + a + " (R_imu_cam * camera rate)", C.cam)],
         {xlabel: T, ylabel: "rate " + a + " [rad/s]", group: "time", height: 200});
    });
  }
  if (D.corr) {
    var K = D.corr, best = 0;
    for (var i = 1; i < K.y.length; i++) if (K.y[i] != null && (K.y[best] == null || K.y[i] > K.y[best])) best = i;
    mk("correlation", "p-corr", [K.x, K.y], [line("correlation", C.gyro, {width: 1.5})],
       {xlabel: "candidate time offset [s]", xshort: "offset [s]", ylabel: "correlation",
        markColors: [C.out],
        draw: [vline(D.coarse_time_offset_s, C.out, [], "coarse peak " + (+D.coarse_time_offset_s).toFixed(4) + " s"),
               vline(D.time_offset_s, C.after, [6, 4], ""),
               dots([K.x[best]], [K.y[best]], C.out, 4)]});
  }
  if (D.rot) {
    var Q = D.rot;
    var pos = function (a) { return a.map(function (v) { return v != null && v > 0 ? v : null; }); };
    // "before" first, wide and pale, so "after" is drawn on top and "before" shows around it when close.
    mk("rot_residual", "p-rot", [Q.t, pos(Q.before), pos(Q.after), pos(Q.threshold || [])],
       [line("before (initial guess)", C.beforeWide, {width: 4}), line("after (solution)", C.after),
        line("robust-loss threshold", C.out, {dash: [6, 4], width: 1})],
       {xlabel: T, ylabel: "|rotation residual| [deg]", group: "time", markColors: [C.out],
        scales: {y: {distr: 3}},
        axes: [{label: T}, {label: "|rotation residual| [deg]", size: 64,
                values: function (u, sp) { return sp.map(function (v) { return fmt(v); }); }}],
        draw: [dots(Q.outliers.t, Q.outliers.v, C.out, 3)]});
  }
  if (D.hist) {
    var H = D.hist, n = H.i.length, ticks = [];
    for (var b = 0; b < n; b += 4) ticks.push(b);
    var bars = function (al) { return uPlot.paths.bars({size: [0.45, 40], align: al}); };
    mk("rot_histogram", "p-hist", [H.i, H.before, H.after, H.outliers],
       [{label: "before", fill: C.before, stroke: C.before, paths: bars(-1), points: {show: false}},
        {label: "after", fill: C.after, stroke: C.after, paths: bars(1), points: {show: false}},
        {label: "after, outliers", fill: C.out, stroke: C.out, paths: bars(1), points: {show: false}}],
       {xlabel: "|rotation residual| [deg] (log bins)", xshort: "bin centre [deg]", height: 230,
        xvalue: function (u, v) { return v == null ? "--" : fmt(H.centers[v]); },
        scales: {x: {time: false, range: function () { return [-0.5, n - 0.5]; }},
                 y: {range: function (u, mn, mx) { return [0, (mx || 1) * 1.05]; }}},
        axes: [{label: "|rotation residual| [deg] (log bins)", splits: function () { return ticks; },
                values: function (u, sp) { return sp.map(function (s) { return fmt(H.centers[s]); }); }},
               {label: "intervals", size: 64}]});
  }
  if (D.step2) {
    var S = D.step2;
    mk("position_residual", "p-pos", [S.t, S.p, S.px, S.py, S.pz],
       [line("|r_p|", C.norm, {width: 1.5}), line("x", C.x), line("y", C.y), line("z", C.z)],
       {xlabel: T, ylabel: "position residual [m]", group: "time"});
    mk("velocity_residual", "p-vel", [S.t, S.v, S.vx, S.vy, S.vz],
       [line("|r_v|", C.norm, {width: 1.5}), line("x", C.x), line("y", C.y), line("z", C.z)],
       {xlabel: T, ylabel: "velocity residual [m/s]", group: "time"});
  }
  if (D.sf) {
    var F = D.sf;
    ["x", "y", "z"].forEach(function (a) {
      mk("specific_force_" + a, "p-sf-" + a, [F.t, F["a" + a], F["t" + a]],
         [line("accelerometer " + a, C.gyro, {width: 3}), line("trajectory " + a + " (predicted specific force)", C.cam)],
         {xlabel: T, ylabel: "specific force " + a + " [m/s^2]", group: "time", height: 200});
    });
  }
  if (D.windows) {
    var W = D.windows, lo = [], hi = [];
    for (var w = 0; w < W.t.length; w++) {
      lo.push(W.offset_ms[w] == null || W.sigma_ms[w] == null ? null : W.offset_ms[w] - W.sigma_ms[w]);
      hi.push(W.offset_ms[w] == null || W.sigma_ms[w] == null ? null : W.offset_ms[w] + W.sigma_ms[w]);
    }
    var errorBars = function (u) {  // +-1 sigma error bars at each window
      var ctx = u.ctx, b = u.bbox;
      ctx.save(); ctx.beginPath(); ctx.rect(b.left, b.top, b.width, b.height); ctx.clip();
      ctx.strokeStyle = C.gyro; ctx.lineWidth = 1.5 * devicePixelRatio; ctx.setLineDash([]);
      for (var i = 0; i < W.t.length; i++) {
        if (lo[i] == null) continue;
        var px = u.valToPos(W.t[i], "x", true), y0 = u.valToPos(lo[i], "y", true), y1 = u.valToPos(hi[i], "y", true);
        var cap = 4 * devicePixelRatio;
        ctx.beginPath(); ctx.moveTo(px, y0); ctx.lineTo(px, y1);
        ctx.moveTo(px - cap, y0); ctx.lineTo(px + cap, y0); ctx.moveTo(px - cap, y1); ctx.lineTo(px + cap, y1);
        ctx.stroke();
      }
      ctx.restore();
    };
    var wseries = [{label: "window offset (+-1 sigma)", stroke: C.gyro, fill: C.gyro, paths: function () { return null; },
                    points: {show: true, size: 7, stroke: C.gyro, fill: C.gyro}},
                   line(W.drift_ppm ? "time model (drift " + fmt(W.drift_ppm) + " ppm)" : "time model (constant)", C.after, {width: 2})];
    var wdata = [W.t, W.offset_ms, W.model_ms];
    if (W.own_line_ms.some(function (v) { return v != null; })) {
      wseries.push(line("windows' line (not applied)", C.line2, {dash: [6, 4]}));
      wdata.push(W.own_line_ms);
    }
    var wdraw = [errorBars];
    if (W.step) wdraw.push(vline(W.step.t, C.out, [4, 3], "step " + fmt(W.step.ms) + " ms"));
    mk("offset_windows", "p-windows", wdata, wseries,
       {xlabel: "camera time [s after the first pose]", xshort: "t_cam [s]", ylabel: "time offset [ms]",
        markColors: W.step ? [C.out] : [], draw: wdraw,
        scales: {x: {time: false, range: function (u, mn, mx) {  // the end windows off the edges
          var pad = 0.04 * ((mx - mn) || 1); return [mn - pad, mx + pad]; }},
                 y: {range: function (u, mn, mx) {
          var fin = function (v) { return v != null && isFinite(v); };
          var a = Math.min.apply(null, lo.concat([mn]).filter(fin)),
              b = Math.max.apply(null, hi.concat([mx]).filter(fin));
          if (!isFinite(a) || !isFinite(b)) return [-1, 1];
          var pad = 0.1 * (b - a || 1); return [a - pad, b + pad]; }}}});
  }
  if (D.excitation) {
    var E = D.excitation;
    mk("excitation", "p-excitation", [[0, 1, 2], E.rotation_deg],
       [{label: "rotation excitation [deg]", fill: C.gyro, stroke: C.gyro, points: {show: false},
         paths: uPlot.paths.bars({size: [0.5, 120]})}],
       {xlabel: "IMU axis", xshort: "axis", height: 220,
        xvalue: function (u, v) { return v == null ? "--" : ["x", "y", "z"][v]; },
        scales: {x: {time: false, range: function () { return [-0.5, 2.5]; }},
                 y: {range: function (u, mn, mx) { return [0, (mx || 1) * 1.1]; }}},
        axes: [{label: "IMU axis", splits: function () { return [0, 1, 2]; },
                values: function () { return ["x", "y", "z"]; }},
               {label: "excitation [deg]", size: 64}]});
  }

  window.addEventListener("resize", function () {
    plots.forEach(function (p) { var el = p.u.root.parentNode; p.u.setSize({width: widthOf(el), height: p.u.height}); });
  });

  function rgb(h) { return [parseInt(h.substr(1, 2), 16), parseInt(h.substr(3, 2), 16), parseInt(h.substr(5, 2), 16)]; }
  function drew(p) {
    var c = p.u.ctx.canvas, d = p.u.ctx.getImageData(0, 0, c.width, c.height).data;
    var cols = p.colors.filter(Boolean).map(rgb);
    for (var i = 0; i < d.length; i += 4) {
      if (d[i + 3] < 160) continue;
      for (var k = 0; k < cols.length; k++)
        if (Math.abs(d[i] - cols[k][0]) < 40 && Math.abs(d[i + 1] - cols[k][1]) < 40 && Math.abs(d[i + 2] - cols[k][2]) < 40) return true;
    }
    return false;
  }
  setTimeout(function () {
    var ok = 0, blank = [], drawn = [];
    plots.forEach(function (p) {
      try { if (drew(p)) { ok++; drawn.push(p.name); } else blank.push(p.name); } catch (e) { errors.push(p.name + ": " + e); }
    });
    var el = document.getElementById("camimu-check");
    el.textContent = "plots=" + plots.length + " nonempty=" + ok + " errors=" + errors.length +
      " expected=" + D.expected_plots + " drawn=" + drawn.join(",") + (blank.length ? " blank=" + blank.join(",") : "") +
      (errors.length ? " error_text=" + errors.join(" | ") : "");
    el.setAttribute("data-done", "1");
  }, 200);
})();
