// cofre viewer: plays a plan in time. Self-contained: no network access.
// The data is the JSON in #cofre-data (see src/output/viewer/mod.rs).
"use strict";
(function () {
  const errors = [];
  window.addEventListener("error", (e) => {
    errors.push(String(e.message || e));
  });

  const D = JSON.parse(document.getElementById("cofre-data").textContent);
  const U = D.uavs;
  const P = D.positions;
  const n = U.ids.length;
  const big = n > 2000;
  const sep = D.separation;
  const V = D.verification;
  const safety = D.safety_distance;
  const r = D.sensing_range;
  // Each UAV's own range (a mixed fleet's differ), and the ones in use.
  const ranges = [...new Set(D.uavs.range)].sort((a, b) => b - a);
  const rangeText = ranges.length > 1 ? ranges.join(", ") : String(ranges.length ? ranges[0] : r);
  const rMax = ranges.length ? ranges[0] : r;

  // ---------------------------------------------------------------- state
  const params = new URLSearchParams(location.hash.replace(/^#/, ""));
  const flag = (k, dflt) => (params.has(k) ? params.get(k) !== "0" : dflt);
  let t = clampTime(Number(params.get("t")) || 0);
  let playing = flag("play", false);
  let speed = Number(params.get("speed")) || 10;
  const full = flag("full", false);
  const show = {
    disks: flag("disks", n <= 1000),
    zones: flag("zones", true),
    paths: flag("paths", true),
    witness: flag("witness", true),
  };

  function clampTime(x) {
    if (!Number.isFinite(x)) return 0;
    return Math.min(Math.max(x, 0), D.end);
  }

  // ------------------------------------------------------------ positions
  // Where UAV i is at time t: waits at its start until depart, flies
  // straight at constant speed, hovers at its end from arrive on.
  // A move on a transit layer climbs over its start for `climb` seconds,
  // flies its leg at `layer` metres above the formation, and descends over
  // its position (src/flight/motion.rs).
  const X = new Float64Array(n);
  const Y = new Float64Array(n);
  const Z = new Float64Array(n);
  function place(time) {
    for (let i = 0; i < n; i++) {
      const c = U.climb[i], h = U.layer[i];
      const d = U.depart[i], a = U.arrive[i];
      const s0 = d + c, s1 = a - c;
      const fx = U.from[2 * i], fy = U.from[2 * i + 1];
      const tx = U.to[2 * i], ty = U.to[2 * i + 1];
      if (time <= s0) { X[i] = fx; Y[i] = fy; }
      else if (time >= s1) { X[i] = tx; Y[i] = ty; }
      else {
        const s = (time - s0) / (s1 - s0);
        X[i] = fx + (tx - fx) * s;
        Y[i] = fy + (ty - fy) * s;
      }
      if (h === 0 || time <= d || time >= a) Z[i] = 0;
      else if (time < s0) Z[i] = (h * (time - d)) / c;
      else if (time > s1) Z[i] = (h * (a - time)) / c;
      else Z[i] = h;
    }
  }
  function doing(i, time) {
    if (U.position[i] < 0) return "idle";
    if (time < U.depart[i]) return "waiting";
    if (time < U.arrive[i]) return "flying";
    return "arrived";
  }

  // Closest pair at the current instant: a hash grid whose cell doubles
  // until some pair lies within one cell (then no closer pair can hide in
  // a farther cell).
  function closestNow() {
    if (n < 2) return null;
    let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
    for (let i = 0; i < n; i++) {
      minX = Math.min(minX, X[i]); maxX = Math.max(maxX, X[i]);
      minY = Math.min(minY, Y[i]); maxY = Math.max(maxY, Y[i]);
    }
    let cell = Math.max(Math.sqrt(((maxX - minX) * (maxY - minY)) / n), safety, 1e-6);
    for (let round = 0; round < 64; round++) {
      const grid = new Map();
      const key = (cx, cy) => cx * 4194304 + cy;
      for (let i = 0; i < n; i++) {
        const k = key(Math.floor((X[i] - minX) / cell), Math.floor((Y[i] - minY) / cell));
        let b = grid.get(k);
        if (!b) { b = []; grid.set(k, b); }
        b.push(i);
      }
      let best = null;
      for (let i = 0; i < n; i++) {
        const cx = Math.floor((X[i] - minX) / cell), cy = Math.floor((Y[i] - minY) / cell);
        for (let dx = -1; dx <= 1; dx++) {
          for (let dy = -1; dy <= 1; dy++) {
            const b = grid.get(key(cx + dx, cy + dy));
            if (!b) continue;
            for (const j of b) {
              if (j <= i) continue;
              const d = Math.hypot(X[i] - X[j], Y[i] - Y[j], Z[i] - Z[j]);
              if (best === null || d < best.distance) best = { i: i, j: j, distance: d };
            }
          }
        }
      }
      if (best !== null && best.distance <= cell) return best;
      cell *= 4;
    }
    return null;
  }

  // ------------------------------------------------------------- geometry
  const world = { minX: Infinity, minY: Infinity, maxX: -Infinity, maxY: -Infinity };
  function grow(x, y) {
    world.minX = Math.min(world.minX, x); world.maxX = Math.max(world.maxX, x);
    world.minY = Math.min(world.minY, y); world.maxY = Math.max(world.maxY, y);
  }
  for (const reg of D.regions) for (const c of reg.outline) grow(c[0], c[1]);
  for (let i = 0; i < n; i++) { grow(U.from[2 * i], U.from[2 * i + 1]); grow(U.to[2 * i], U.to[2 * i + 1]); }
  // Room for the sensing disks around the positions, unless they would
  // shrink the regions to a corner of the view.
  {
    const span = Math.max(world.maxX - world.minX, world.maxY - world.minY);
    const margin = rMax <= span * 0.25 ? rMax : 0;
    for (let k = 0; k < P.ids.length; k++) {
      grow(P.xy[2 * k] - margin, P.xy[2 * k + 1] - margin);
      grow(P.xy[2 * k] + margin, P.xy[2 * k + 1] + margin);
    }
  }
  if (D.area) for (const c of D.area) grow(c[0], c[1]);
  if (!Number.isFinite(world.minX)) { world.minX = 0; world.minY = 0; world.maxX = 1; world.maxY = 1; }

  const map = document.getElementById("map");
  const mctx = map.getContext("2d");
  const chart = document.getElementById("chart");
  const cctx = chart.getContext("2d");
  const dpr = window.devicePixelRatio || 1;
  let view = { scale: 1, ox: 0, oy: 0 };
  let W = 0, H = 0;

  function fit() {
    const pad = 24;
    const w = Math.max(world.maxX - world.minX, 1e-9), h = Math.max(world.maxY - world.minY, 1e-9);
    const scale = Math.min((W - 2 * pad) / w, (H - 2 * pad) / h);
    view = {
      scale: scale,
      ox: (W - w * scale) / 2 - world.minX * scale,
      oy: (H + h * scale) / 2 + world.minY * scale,
    };
  }
  const sx = (x) => view.ox + x * view.scale;
  const sy = (y) => view.oy - y * view.scale;

  function resize() {
    const rect = map.getBoundingClientRect();
    W = Math.max(rect.width, 100); H = Math.max(rect.height, 100);
    map.width = Math.round(W * dpr); map.height = Math.round(H * dpr);
    const crect = chart.getBoundingClientRect();
    chart.width = Math.round(Math.max(crect.width, 100) * dpr);
    chart.height = Math.round(Math.max(crect.height, 60) * dpr);
  }

  // --------------------------------------------------------------- colours
  const C = {
    region: "#e9f3e9", regionLine: "#3f6b3f", area: "#f3efe6",
    zones: ["rgba(120,170,230,0.13)", "rgba(230,170,110,0.13)", "rgba(150,200,140,0.13)", "rgba(200,150,210,0.13)"],
    edge: "#2a7a2a", disk: "rgba(60,120,220,0.09)", diskLine: "rgba(60,120,220,0.35)",
    filled: "#17663a", unfilled: "#c0392b", path: big ? "rgba(60,70,90,0.10)" : "rgba(60,70,90,0.45)",
    waiting: "#e08a00", flying: "#1f5fbf", aloft: "#7b2fbf", arrived: "#1b7f3b", idle: "#8a94a3",
    closest: "#d62728", witness: "#b0179b", conflict: "#d62728",
  };

  // ------------------------------------------------------------ the scene
  // The static layer (regions, zones, layout, disks, positions, paths) is
  // drawn once per view into an offscreen canvas; each frame copies it and
  // adds the UAVs.
  const layer = document.createElement("canvas");
  const lctx = layer.getContext("2d");
  let layerValid = false;

  function polygon(ctx, pts) {
    ctx.beginPath();
    pts.forEach((c, k) => (k ? ctx.lineTo(sx(c[0]), sy(c[1])) : ctx.moveTo(sx(c[0]), sy(c[1]))));
    ctx.closePath();
  }

  function drawLayer() {
    layer.width = map.width; layer.height = map.height;
    const ctx = lctx;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, W, H);
    if (D.area) { polygon(ctx, D.area); ctx.fillStyle = C.area; ctx.fill(); ctx.strokeStyle = "#b9ad8f"; ctx.setLineDash([5, 4]); ctx.stroke(); ctx.setLineDash([]); }
    for (const reg of D.regions) {
      polygon(ctx, reg.outline); ctx.fillStyle = C.region; ctx.fill();
      if (show.zones) {
        reg.zones.forEach((z, k) => { if (z.length > 2) { polygon(ctx, z); ctx.fillStyle = C.zones[k % C.zones.length]; ctx.fill(); } });
      }
      polygon(ctx, reg.outline); ctx.strokeStyle = C.regionLine; ctx.lineWidth = 1.5; ctx.stroke();
      ctx.beginPath();
      for (const e of reg.edges) { ctx.moveTo(sx(e[0][0]), sy(e[0][1])); ctx.lineTo(sx(e[1][0]), sy(e[1][1])); }
      ctx.strokeStyle = C.edge; ctx.lineWidth = 1.2; ctx.setLineDash([6, 4]); ctx.stroke(); ctx.setLineDash([]);
    }
    if (show.disks) {
      ctx.beginPath();
      for (let i = 0; i < n; i++) {
        if (U.position[i] < 0) continue;
        const x = sx(U.to[2 * i]), y = sy(U.to[2 * i + 1]);
        const rpx = U.range[i] * view.scale;
        ctx.moveTo(x + rpx, y); ctx.arc(x, y, rpx, 0, 2 * Math.PI);
      }
      ctx.fillStyle = C.disk; ctx.fill();
      if (!big) { ctx.strokeStyle = C.diskLine; ctx.lineWidth = 0.8; ctx.stroke(); }
    }
    if (show.paths) {
      ctx.beginPath();
      for (let i = 0; i < n; i++) {
        if (U.position[i] < 0 || U.distance[i] === 0) continue;
        ctx.moveTo(sx(U.from[2 * i]), sy(U.from[2 * i + 1]));
        ctx.lineTo(sx(U.to[2 * i]), sy(U.to[2 * i + 1]));
      }
      ctx.strokeStyle = C.path; ctx.lineWidth = 1; ctx.stroke();
    }
    const m = P.ids.length;
    const half = big ? 1.5 : 3.5;
    for (const filled of [true, false]) {
      ctx.beginPath();
      for (let k = 0; k < m; k++) {
        if ((P.uav[k] >= 0) !== filled) continue;
        ctx.rect(sx(P.xy[2 * k]) - half, sy(P.xy[2 * k + 1]) - half, 2 * half, 2 * half);
      }
      if (filled) { ctx.fillStyle = C.filled; ctx.fill(); }
      else { ctx.strokeStyle = C.unfilled; ctx.lineWidth = 1.5; ctx.stroke(); }
    }
    if (show.witness) {
      for (const c of V.certificates || []) {
        if (!c.witness) continue;
        const path = c.witness.path;
        ctx.beginPath();
        path.forEach((p, k) => (k ? ctx.lineTo(sx(p[0]), sy(p[1])) : ctx.moveTo(sx(p[0]), sy(p[1]))));
        ctx.strokeStyle = C.witness; ctx.lineWidth = 2.5; ctx.setLineDash([7, 4]); ctx.stroke(); ctx.setLineDash([]);
      }
    }
    layerValid = true;
  }

  let closest = null;
  let hover = null;

  function drawMap() {
    if (!layerValid) drawLayer();
    const ctx = mctx;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, map.width, map.height);
    ctx.drawImage(layer, 0, 0);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const radius = big ? 1.6 : Math.max(3, Math.min(6, (safety / 2) * view.scale));
    for (const state of ["idle", "waiting", "arrived", "flying", "aloft"]) {
      ctx.beginPath();
      for (let i = 0; i < n; i++) {
        const now = doing(i, t) === "flying" && Z[i] > 0 ? "aloft" : doing(i, t);
        if (now !== state) continue;
        const x = sx(X[i]), y = sy(Y[i]);
        if (big) ctx.rect(x - radius, y - radius, 2 * radius, 2 * radius);
        else { ctx.moveTo(x + radius, y); ctx.arc(x, y, radius, 0, 2 * Math.PI); }
      }
      ctx.fillStyle = C[state]; ctx.fill();
    }
    // Pairs closer than the safety distance now.
    if (closest && closest.distance < safety) {
      unsafeNow().forEach(([i, j]) => ring(ctx, i, j, C.conflict, 1.5));
    }
    if (closest) ring(ctx, closest.i, closest.j, C.closest, 2.5);
    if (hover && hover.kind === "uav") {
      ctx.beginPath(); ctx.arc(sx(X[hover.i]), sy(Y[hover.i]), radius + 4, 0, 2 * Math.PI);
      ctx.strokeStyle = "#111"; ctx.lineWidth = 1.5; ctx.stroke();
    }
  }

  function ring(ctx, i, j, colour, width) {
    const ax = sx(X[i]), ay = sy(Y[i]), bx = sx(X[j]), by = sy(Y[j]);
    const rr = Math.max(7, Math.hypot(ax - bx, ay - by) / 2 + 5);
    ctx.beginPath(); ctx.arc((ax + bx) / 2, (ay + by) / 2, rr, 0, 2 * Math.PI);
    ctx.strokeStyle = colour; ctx.lineWidth = width; ctx.stroke();
    ctx.beginPath(); ctx.moveTo(ax, ay); ctx.lineTo(bx, by); ctx.stroke();
  }

  function unsafeNow() {
    const pairs = [];
    const grid = new Map();
    const cell = Math.max(safety, 1e-6);
    const key = (a, b) => a * 4194304 + b;
    for (let i = 0; i < n && pairs.length < 200; i++) {
      const cx = Math.floor(X[i] / cell), cy = Math.floor(Y[i] / cell);
      for (let dx = -1; dx <= 1; dx++) for (let dy = -1; dy <= 1; dy++) {
        for (const j of grid.get(key(cx + dx, cy + dy)) || []) {
          if (Math.hypot(X[i] - X[j], Y[i] - Y[j], Z[i] - Z[j]) < safety) pairs.push([j, i]);
        }
      }
      const k = key(cx, cy);
      if (!grid.has(k)) grid.set(k, []);
      grid.get(k).push(i);
    }
    return pairs;
  }

  // ---------------------------------------------------------------- chart
  const chartPad = { l: 48, r: 12, t: 8, b: 20 };
  let ymax = safety * 2;
  if (sep.d.length) {
    const sorted = sep.d.slice().sort((a, b) => a - b);
    const high = sorted[Math.floor(sorted.length * 0.98)];
    ymax = Math.max(safety * 1.6, Math.min(high * 1.1, safety * 8 + 1e-9));
  }
  if (!(ymax > 0)) ymax = 1;
  const cx2 = (time) => chartPad.l + (time / D.end) * (chart.width / dpr - chartPad.l - chartPad.r);
  const cy2 = (d) => chartPad.t + (1 - Math.min(d, ymax) / ymax) * (chart.height / dpr - chartPad.t - chartPad.b);

  function drawChart() {
    const ctx = cctx;
    const w = chart.width / dpr, h = chart.height / dpr;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, w, h);
    ctx.font = "11px system-ui, sans-serif";
    // Below the safety line: unsafe.
    ctx.fillStyle = "rgba(214,39,40,0.07)";
    ctx.fillRect(chartPad.l, cy2(safety), w - chartPad.l - chartPad.r, cy2(0) - cy2(safety));
    ctx.strokeStyle = "#c8ccd4"; ctx.lineWidth = 1;
    ctx.strokeRect(chartPad.l, chartPad.t, w - chartPad.l - chartPad.r, h - chartPad.t - chartPad.b);
    ctx.fillStyle = "#5a6475";
    ctx.textAlign = "right";
    // Axis labels: the safety distance and the top always, 0 when it has room.
    for (const v of [safety, ymax]) ctx.fillText(v.toFixed(v < 10 ? 1 : 0) + " m", chartPad.l - 4, cy2(v) + 4);
    if (cy2(0) - cy2(safety) >= 18) ctx.fillText("0 m", chartPad.l - 4, cy2(0) + 4);
    ctx.textAlign = "center";
    for (let k = 0; k <= 5; k++) ctx.fillText((D.end * k / 5).toFixed(0) + " s", cx2(D.end * k / 5), h - 5);
    ctx.setLineDash([5, 3]); ctx.strokeStyle = "#d62728";
    ctx.beginPath(); ctx.moveTo(chartPad.l, cy2(safety)); ctx.lineTo(w - chartPad.r, cy2(safety)); ctx.stroke();
    ctx.setLineDash([]);
    ctx.textAlign = "left"; ctx.fillStyle = "#d62728";
    ctx.fillText("safety " + safety + " m", chartPad.l + 4, cy2(safety) - 3);
    // The least separation, red where unsafe.
    ctx.lineWidth = 1.5;
    for (let k = 1; k < sep.t.length; k++) {
      ctx.beginPath();
      ctx.moveTo(cx2(sep.t[k - 1]), cy2(sep.d[k - 1]));
      ctx.lineTo(cx2(sep.t[k]), cy2(sep.d[k]));
      ctx.strokeStyle = Math.min(sep.d[k - 1], sep.d[k]) < safety ? "#d62728" : "#1f5fbf";
      ctx.stroke();
    }
    // Verified conflicts and the closest approach.
    ctx.fillStyle = "#d62728";
    for (const c of V.conflicts || []) ctx.fillRect(cx2(c.time) - 1, h - chartPad.b - 6, 2, 6);
    if (V.closest) {
      ctx.beginPath(); ctx.arc(cx2(V.closest.time), cy2(V.closest.distance), 3.5, 0, 2 * Math.PI);
      ctx.fillStyle = V.closest.distance < safety ? "#d62728" : "#1b7f3b"; ctx.fill();
    }
    // Now.
    ctx.strokeStyle = "#111"; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(cx2(t), chartPad.t); ctx.lineTo(cx2(t), h - chartPad.b); ctx.stroke();
    ctx.fillStyle = "#111"; ctx.textAlign = "left";
    ctx.fillText("least separation", chartPad.l + 4, chartPad.t + 11);
  }

  // -------------------------------------------------------------- panels
  const $ = (id) => document.getElementById(id);
  const fmt = (x, d) => (Number.isFinite(x) ? x.toFixed(d) : "–");
  function text(el, s) { el.textContent = s; return el; }
  function item(parent, tag, cls, s) { const e = document.createElement(tag); if (cls) e.className = cls; if (s !== undefined) e.textContent = s; parent.appendChild(e); return e; }

  function panels() {
    text($("title"), D.title);
    const S = D.summary;
    const head = $("headline");
    head.textContent = "";
    item(head, "span", "", "total " + fmt(S.total_distance, 1) + " m · longest " + fmt(S.max_distance, 1) + " m · makespan " + fmt(S.makespan, 1) + " s · ");
    item(head, "b", V.passed ? "good" : "bad", V.passed ? "verified" : "NOT verified");
    const legend = $("legend");
    const entries = [
      ["waiting UAV", (c) => dot(c, C.waiting)], ["flying UAV", (c) => dot(c, C.flying)],
      ["UAV on a transit layer", (c) => dot(c, C.aloft)],
      ["arrived UAV", (c) => dot(c, C.arrived)], ["idle UAV", (c) => dot(c, C.idle)],
      ["filled position", (c) => square(c, C.filled, true)], ["empty position", (c) => square(c, C.unfilled, false)],
      ["layout edge", (c) => line(c, C.edge, [6, 4])], ["trajectory", (c) => line(c, "rgba(60,70,90,0.6)", [])],
      ["sensing disk (r = " + rangeText + " m)", (c) => disk(c)], ["closest pair now", (c) => circle(c, C.closest)],
      ["witness path (certificate fails)", (c) => line(c, C.witness, [7, 4])],
    ];
    for (const [label, draw] of entries) {
      const li = item(legend, "li");
      const c = document.createElement("canvas"); c.width = 22; c.height = 14; li.appendChild(c);
      draw(c.getContext("2d")); item(li, "span", "", label);
    }
    const checks = $("checks");
    for (const ch of V.checks) {
      const li = item(checks, "li");
      item(li, "span", "tag " + ch.status, ch.status);
      item(li, "span", "", ch.name + " ");
      item(li, "div", "detail", ch.detail);
    }
    for (const c of V.certificates || []) {
      const li = item(checks, "li");
      item(li, "span", "tag " + (c.certified ? "PASS" : "FAIL"), c.certified ? "PASS" : "FAIL");
      item(li, "span", "", "certificate " + c.region + (c.witness ? ": a path gets through (drawn)" : c.certified ? ": no path avoids the disks" : ""));
    }
    text($("foot"), "cofre view · " + D.solver + " · " + D.timing + " timing · " + n + " UAVs · " + P.ids.length +
      " positions · r = " + rangeText + " m · safety " + safety + " m · " + D.speed + " m/s · hover for details, wheel to zoom, drag to pan, double-click to reset; #t=SECONDS opens at a time");
  }
  function dot(c, col) { c.beginPath(); c.arc(11, 7, 4, 0, 7); c.fillStyle = col; c.fill(); }
  function square(c, col, fill) { if (fill) { c.fillStyle = col; c.fillRect(7, 3, 8, 8); } else { c.strokeStyle = col; c.lineWidth = 1.5; c.strokeRect(7, 3, 8, 8); } }
  function line(c, col, dash) { c.setLineDash(dash); c.strokeStyle = col; c.lineWidth = 2; c.beginPath(); c.moveTo(1, 7); c.lineTo(21, 7); c.stroke(); }
  function disk(c) { c.beginPath(); c.arc(11, 7, 6, 0, 7); c.fillStyle = "rgba(60,120,220,0.18)"; c.fill(); c.strokeStyle = C.diskLine; c.stroke(); }
  function circle(c, col) { c.beginPath(); c.arc(11, 7, 5, 0, 7); c.strokeStyle = col; c.lineWidth = 2; c.stroke(); }

  function nowPanel() {
    const el = $("now");
    el.textContent = "";
    const counts = { waiting: 0, flying: 0, arrived: 0, idle: 0 };
    for (let i = 0; i < n; i++) counts[doing(i, t)]++;
    item(el, "div", "", counts.waiting + " waiting · " + counts.flying + " flying · " + counts.arrived + " arrived · " + counts.idle + " idle");
    if (closest) {
      item(el, "div", closest.distance < safety ? "warn" : "",
        "closest: " + U.ids[closest.i] + " and " + U.ids[closest.j] + " at " + fmt(closest.distance, 3) + " m" + (closest.distance < safety ? " (below the safety distance)" : ""));
    }
    if (V.closest) item(el, "div", "", "verified least: " + fmt(V.closest.distance, 3) + " m at t = " + fmt(V.closest.time, 2) + " s (" + V.closest.first + ", " + V.closest.second + ")");
    $("clock").textContent = "t = " + fmt(t, 1) + " s / " + fmt(D.end, 1) + " s";
    $("slider").value = String(Math.round((t / D.end) * 1000));
    $("play").textContent = playing ? "❚❚" : "▶";
  }

  // ---------------------------------------------------------------- state
  let loadMs = null;
  function state() {
    const s = {
      t: t,
      closest: closest ? { a: U.ids[closest.i], b: U.ids[closest.j], distance: closest.distance } : null,
      errors: errors.slice(),
      load_ms: loadMs,
      uav_count: n,
    };
    if (!big || full) {
      s.uavs = [];
      for (let i = 0; i < n; i++) s.uavs.push([U.ids[i], X[i], Y[i], Z[i]]);
    }
    return s;
  }
  function writeState() {
    $("cofre-state").textContent = JSON.stringify(state());
  }

  function render(writing) {
    place(t);
    closest = closestNow();
    drawMap();
    drawChart();
    nowPanel();
    if (writing) writeState();
  }

  // -------------------------------------------------------------- events
  let last = null;
  function tick(now) {
    if (!playing) { last = null; return; }
    if (last !== null) {
      t = clampTime(t + ((now - last) / 1000) * speed);
      if (t >= D.end) playing = false;
    }
    last = now;
    render(!playing);
    if (playing) requestAnimationFrame(tick);
  }
  function setPlaying(p) {
    playing = p;
    if (playing) { if (t >= D.end) t = 0; requestAnimationFrame(tick); } else render(true);
  }
  function setTime(x) { t = clampTime(x); render(!playing); }

  $("play").addEventListener("click", () => setPlaying(!playing));
  document.addEventListener("keydown", (e) => { if (e.code === "Space" && e.target.tagName !== "SELECT") { e.preventDefault(); setPlaying(!playing); } });
  $("slider").addEventListener("input", (e) => setTime((Number(e.target.value) / 1000) * D.end));
  const speedSel = $("speed");
  if (![...speedSel.options].some((o) => Number(o.value) === speed)) {
    const o = document.createElement("option"); o.value = String(speed); o.textContent = speed + "×"; speedSel.appendChild(o);
  }
  speedSel.value = String(speed);
  speedSel.addEventListener("change", (e) => { speed = Number(e.target.value) || 10; });
  for (const k of Object.keys(show)) {
    const box = $("show-" + k);
    box.checked = show[k];
    box.addEventListener("change", () => { show[k] = box.checked; layerValid = false; render(!playing); });
  }
  let chartDrag = false;
  const chartTime = (e) => {
    const rect = chart.getBoundingClientRect();
    const frac = (e.clientX - rect.left - chartPad.l) / (rect.width - chartPad.l - chartPad.r);
    setTime(frac * D.end);
  };
  chart.addEventListener("mousedown", (e) => { chartDrag = true; chartTime(e); });
  window.addEventListener("mouseup", () => { chartDrag = false; });
  chart.addEventListener("mousemove", (e) => { if (chartDrag) chartTime(e); });

  // Zoom and pan.
  let drag = null;
  map.addEventListener("wheel", (e) => {
    e.preventDefault();
    const rect = map.getBoundingClientRect();
    const mx = e.clientX - rect.left, my = e.clientY - rect.top;
    const k = Math.exp(-e.deltaY * 0.0015);
    view.ox = mx - (mx - view.ox) * k; view.oy = my - (my - view.oy) * k; view.scale *= k;
    layerValid = false; render(false);
  }, { passive: false });
  map.addEventListener("mousedown", (e) => { drag = { x: e.clientX, y: e.clientY }; map.classList.add("dragging"); });
  window.addEventListener("mouseup", () => { if (drag) { drag = null; map.classList.remove("dragging"); render(!playing); } });
  map.addEventListener("dblclick", () => { fit(); layerValid = false; render(!playing); });
  map.addEventListener("mousemove", (e) => {
    const rect = map.getBoundingClientRect();
    const mx = e.clientX - rect.left, my = e.clientY - rect.top;
    if (drag) {
      view.ox += e.clientX - drag.x; view.oy += e.clientY - drag.y; drag = { x: e.clientX, y: e.clientY };
      layerValid = false; render(false); return;
    }
    hover = pick(mx, my);
    const tip = $("tip");
    if (!hover) { tip.hidden = true; drawMap(); return; }
    tip.hidden = false;
    tip.textContent = describe(hover);
    tip.style.left = Math.min(mx + 14, W - 260) + "px";
    tip.style.top = Math.min(my + 14, H - 120) + "px";
    drawMap();
  });
  map.addEventListener("mouseleave", () => { hover = null; $("tip").hidden = true; drawMap(); });

  function pick(mx, my) {
    let best = null, bd = 10;
    for (let i = 0; i < n; i++) {
      const d = Math.hypot(sx(X[i]) - mx, sy(Y[i]) - my);
      if (d < bd) { bd = d; best = { kind: "uav", i: i }; }
    }
    if (best) return best;
    for (let k = 0; k < P.ids.length; k++) {
      const d = Math.hypot(sx(P.xy[2 * k]) - mx, sy(P.xy[2 * k + 1]) - my);
      if (d < bd) { bd = d; best = { kind: "position", k: k }; }
    }
    return best;
  }
  function describe(h) {
    if (h.kind === "uav") {
      const i = h.i;
      const p = U.position[i];
      const lines = ["UAV " + U.ids[i] + " (" + doing(i, t) + ")", "at (" + fmt(X[i], 1) + ", " + fmt(Y[i], 1) + ") m" + (Z[i] > 0 ? ", " + fmt(Z[i], 1) + " m above the formation" : "")];
      if (U.layer[i] !== 0) lines.push("on a transit layer " + fmt(U.layer[i], 1) + " m up");
      if (p >= 0) {
        lines.push("to position " + P.ids[p] + ", " + fmt(U.distance[i], 1) + " m");
        lines.push("departs " + fmt(U.depart[i], 2) + " s" + (U.delay[i] > 0 ? " (delayed " + fmt(U.delay[i], 2) + " s)" : "") + ", arrives " + fmt(U.arrive[i], 2) + " s");
      } else lines.push("idle: stays at its start");
      return lines.join("\n");
    }
    const k = h.k;
    const u = P.uav[k];
    return ["position " + P.ids[k] + (P.region[k] ? " in " + P.region[k] : "") + (P.edge[k] ? ", edge " + P.edge[k] : ""),
      "at (" + fmt(P.xy[2 * k], 1) + ", " + fmt(P.xy[2 * k + 1], 1) + ") m",
      u >= 0 ? "filled by " + U.ids[u] + ", arrives " + fmt(U.arrive[u], 2) + " s" : "empty"].join("\n");
  }

  window.addEventListener("resize", () => { resize(); fit(); layerValid = false; render(!playing); });
  window.addEventListener("hashchange", () => {
    const p = new URLSearchParams(location.hash.replace(/^#/, ""));
    if (p.has("t")) { playing = false; setTime(Number(p.get("t"))); }
  });

  // ---------------------------------------------------------------- start
  window.cofreViewer = Object.freeze({
    state: () => state(),
    setTime: (x) => setTime(Number(x)),
    get time() { return t; },
  });
  resize();
  fit();
  panels();
  render(false);
  loadMs = performance.now();
  writeState();
  if (playing) setPlaying(true);
})();
