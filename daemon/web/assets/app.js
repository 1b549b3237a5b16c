// The bench page: six scopes fed by the daemon's telemetry frames (server-sent events), the
// loop's state and health, the current segment's metrics, a gain panel and the commands.
// Plain script, no build step: the web process serves this file as it is. Every field of
// every event may be missing or null (an older daemon, a NaN sensor, a reconnect), so all
// reads go through the guards below and a bad event is skipped, never fatal.
"use strict";
(() => {
  const TOKEN = new URLSearchParams(location.search).get("token") || "";
  const $ = (id) => document.getElementById(id);
  const num = (v) => (typeof v === "number" && Number.isFinite(v) ? v : null);
  const str = (v) => (typeof v === "string" ? v : null);
  const obj = (v) => (v !== null && typeof v === "object" && !Array.isArray(v) ? v : null);
  const arr = (v) => (Array.isArray(v) ? v : []);

  function fmt(v, digits = 3) {
    v = num(v);
    return v === null ? "—" : v.toFixed(digits);
  }
  function fmtInt(v) {
    v = num(v);
    return v === null ? "—" : Math.round(v).toLocaleString("en-US");
  }

  // ---------------------------------------------------------------- HTTP
  function headers(extra) {
    const h = Object.assign({}, extra);
    if (TOKEN) h.Authorization = "Bearer " + TOKEN;
    return h;
  }
  async function getJson(path) {
    const r = await fetch(path, { headers: headers(), cache: "no-store" });
    let body = null;
    try { body = await r.json(); } catch (_) { /* not JSON: keep null */ }
    return { status: r.status, body };
  }
  // A control command through the web process. Always resolves to {ok, data, error}: the
  // daemon's own refusal text when it answered, else what went wrong on the way.
  async function command(req) {
    let r;
    try {
      r = await fetch("/api/command", {
        method: "POST",
        headers: headers({ "Content-Type": "application/json", "X-Suspd-Request": "1" }),
        body: JSON.stringify(req),
        cache: "no-store",
      });
    } catch (e) {
      return { ok: false, error: "the web server is unreachable (" + e.message + ")" };
    }
    let body = null;
    try { body = await r.json(); } catch (_) { /* handled below */ }
    const b = obj(body) || {};
    if (b.ok === true) return { ok: true, data: b.data };
    if (typeof b.error === "string" && b.error) return { ok: false, error: b.error };
    if (r.status === 401) return { ok: false, error: "the web server refused the token (open the page as /?token=…)" };
    if (r.status === 403) return { ok: false, error: "the web server refused the request (403)" };
    if (r.status === 502) return { ok: false, error: "the daemon is unreachable" };
    return { ok: false, error: "unexpected answer from the web server (HTTP " + r.status + ")" };
  }

  // ---------------------------------------------------------------- scopes
  // scale: display unit per SI unit (x1 and the road in mm read better at bench scale).
  const SIGNALS = [
    { key: "acc", color: "#1f5fbf", scale: 1, digits: 3 },
    { key: "x1", color: "#7a3db8", scale: 1000, digits: 2 },
    { key: "rsd", color: "#0f7d6c", scale: 1, digits: 3 },
    { key: "rtf", color: "#b35900", scale: 1, digits: 3 },
    { key: "road", color: "#4a5560", scale: 1000, digits: 2, cmd: "road_cmd" },
    { key: "valve", color: "#c0261b", scale: 1, digits: 2 },
  ];
  const KEEP_S = 30;  // history kept (the largest window), so widening the window shows it at once
  const buf = { t: [], sig: {} };
  for (const s of SIGNALS) {
    buf.sig[s.key] = { lo: [], hi: [] };
    if (s.cmd) buf.sig[s.cmd] = { lo: [], hi: [] };
  }
  const bufKeys = Object.keys(buf.sig);
  let windowS = 10;
  let paused = false;
  let dirty = false;
  let bucketS = 0.005;

  function clearBuffers() {
    buf.t.length = 0;
    for (const k of bufKeys) { buf.sig[k].lo.length = 0; buf.sig[k].hi.length = 0; }
  }
  function pushRow(t, frame, i) {
    buf.t.push(t);
    for (const k of bufKeys) {
      const s = frame ? obj(frame[k]) : null;
      const lo = s ? num(arr(s.min)[i]) : null;
      const hi = s ? num(arr(s.max)[i]) : null;
      // One missing end of the band: draw the other, so a half-null bucket still shows.
      buf.sig[k].lo.push(lo === null ? hi : lo);
      buf.sig[k].hi.push(hi === null ? lo : hi);
    }
  }
  function addFrame(f) {
    const ts = arr(f.t);
    const ph = num(f.points_hz);
    if (ph && ph > 0) bucketS = 1 / ph;
    for (let i = 0; i < ts.length; i++) {
      const t = num(ts[i]);
      if (t === null) continue;
      const last = buf.t.length ? buf.t[buf.t.length - 1] : null;
      if (last !== null && t <= last - 1e-9) clearBuffers();  // time went back: a new daemon or a replay restarted
      else if (last !== null && t - last > 4 * bucketS) pushRow(last + bucketS, null, 0);  // lost frames: break the line
      pushRow(t, f, i);
    }
    const tEnd = buf.t.length ? buf.t[buf.t.length - 1] : 0;
    let cut = 0;
    while (cut < buf.t.length && buf.t[cut] < tEnd - KEEP_S) cut++;
    if (cut > 0) {
      buf.t.splice(0, cut);
      for (const k of bufKeys) { buf.sig[k].lo.splice(0, cut); buf.sig[k].hi.splice(0, cut); }
    }
    dirty = true;
  }

  const plots = [];
  function yRange(u, lo, hi) {
    if (lo === null || hi === null || !Number.isFinite(lo) || !Number.isFinite(hi)) return [-1, 1];
    let span = hi - lo;
    const mag = Math.max(Math.abs(lo), Math.abs(hi));
    const least = Math.max(mag * 0.02, 1e-6);  // a flat trace still gets a readable axis
    if (span < least) { const mid = (lo + hi) / 2; lo = mid - least / 2; hi = mid + least / 2; span = least; }
    return [lo - span * 0.08, hi + span * 0.08];
  }
  function makePlot(s, index) {
    const el = $("trace-" + s.key);
    const last = index === SIGNALS.length - 1;
    const axisFont = "11px system-ui, sans-serif";
    const series = [
      {},
      { label: "min", stroke: s.color, width: 1 },
      { label: "max", stroke: s.color, width: 1 },
    ];
    if (s.cmd) {
      series.push({ label: "cmd min", stroke: "#e07b00", width: 1, dash: [5, 4] });
      series.push({ label: "cmd max", stroke: "#e07b00", width: 1, dash: [5, 4] });
    }
    const opts = {
      width: Math.max(200, el.clientWidth),
      height: el.clientHeight || 118,
      legend: { show: false },
      padding: [6, 10, last ? 0 : 2, 0],
      cursor: { sync: { key: "scopes" }, drag: { x: false, y: false }, points: { show: false } },
      scales: {
        x: { time: false, range: () => xRange() },
        y: { range: yRange },
      },
      axes: [
        {
          stroke: "#5d6670", font: axisFont, size: last ? 26 : 6, gap: 2,
          grid: { stroke: "#e9ecef", width: 1 }, ticks: { show: false },
          values: last ? (u, v) => v.map((x) => x.toFixed(windowS <= 2 ? 1 : 0) + " s") : (u, v) => v.map(() => ""),
        },
        { stroke: "#5d6670", font: axisFont, size: 54, gap: 3, space: 18, grid: { stroke: "#e9ecef", width: 1 }, ticks: { show: false } },
      ],
      series,
      bands: [{ series: [2, 1], fill: s.color + "55" }],
    };
    const u = new uPlot(opts, emptyData(s), el);
    el.classList.add("nodata");
    el.dataset.points = "0";
    el.dataset.lastT = "";
    plots.push({ s, el, u });
  }
  function emptyData(s) {
    return s.cmd ? [[], [], [], [], []] : [[], [], []];
  }
  function xRange() {
    const end = buf.t.length ? buf.t[buf.t.length - 1] : windowS;
    return [end - windowS, end];
  }
  function scaled(a, k) {
    if (k === 1) return a;
    return a.map((v) => (v === null ? null : v * k));
  }
  function redraw() {
    requestAnimationFrame(redraw);
    if (!dirty || paused) return;
    dirty = false;
    // Only the visible window goes to uPlot: with 30 s kept, plotting 10 s is a third of the work.
    const [x0] = xRange();
    let from = 0;
    while (from < buf.t.length && buf.t[from] < x0) from++;
    const t = buf.t.slice(from);
    const lastT = t.length ? t[t.length - 1] : null;
    for (const p of plots) {
      const b = buf.sig[p.s.key];
      const lo = scaled(b.lo.slice(from), p.s.scale);
      const hi = scaled(b.hi.slice(from), p.s.scale);
      const data = [t, lo, hi];
      if (p.s.cmd) {
        const c = buf.sig[p.s.cmd];
        data.push(scaled(c.lo.slice(from), p.s.scale), scaled(c.hi.slice(from), p.s.scale));
      }
      p.u.setData(data);
      p.el.classList.toggle("nodata", t.length === 0);
      // For the browser test and for anyone debugging: what is plotted right now.
      p.el.dataset.points = String(t.length);
      p.el.dataset.lastT = lastT === null ? "" : String(lastT);
      readout(p.s, lo, hi);
    }
  }
  function readout(s, lo, hi) {
    const el = document.querySelector('.readout[data-for="' + s.key + '"]');
    if (!el) return;
    let mn = Infinity, mx = -Infinity, now = null;
    for (let i = 0; i < lo.length; i++) {
      if (lo[i] !== null && lo[i] < mn) mn = lo[i];
      if (hi[i] !== null && hi[i] > mx) mx = hi[i];
    }
    for (let i = lo.length - 1; i >= 0; i--) {
      if (lo[i] !== null && hi[i] !== null) { now = (lo[i] + hi[i]) / 2; break; }
    }
    el.textContent = "";
    const part = (label, v) => {
      el.append(label + " ");
      const b = document.createElement("b");
      b.textContent = fmt(Number.isFinite(v) ? v : null, s.digits);
      el.append(b, "  ");
    };
    part("now", now);
    part("min", mn);
    part("max", mx);
  }

  // ---------------------------------------------------------------- live state
  const live = {
    webUp: false,          // the event stream is open
    webError: "",          // why the web server refused the stream, when it said so
    daemon: null,          // link event: true | false | null (not told yet)
    linkError: "",
    socket: "",
    lastFrameAt: 0,
    lastStatusAt: 0,
    frames: 0,
    gapLines: 0,
    tick: null, tickRate: null, state: null, fault: null, controller: null,
    status: null, stats: null, segment: null, frameDropped: null, pointsHz: null,
  };

  // The state shown is the one from the newest tick, whether a frame or a status said it.
  function takeState(tick, state, fault, controller, rate) {
    tick = num(tick);
    if (tick !== null && live.tick !== null && tick < live.tick && tick > live.tick - 5000) return;
    if (tick !== null) live.tick = tick;
    if (num(rate)) live.tickRate = rate;
    if (str(state)) live.state = state;
    live.fault = str(fault);
    if (str(controller)) live.controller = controller;
  }

  function onFrame(f) {
    live.frames++;
    live.lastFrameAt = Date.now();
    live.pointsHz = num(f.points_hz);
    takeState(f.tick, f.state, f.fault, f.controller, f.rate_hz);
    live.segment = obj(f.segment);
    live.frameDropped = num(f.dropped);
    addFrame(f);
    document.body.dataset.frames = String(live.frames);
    showState();  // at once, not at the next half-second: a FAULT must not wait
  }
  function onStatus(s) {
    live.status = s;
    live.lastStatusAt = Date.now();
    const lf = obj(s.last_fault);
    takeState(s.tick, s.state, s.state === "FAULT" && lf ? lf.cause : null, s.controller, s.rate_hz);
    showGainsInForce(obj(s.gains));
    showRecording();
    showCounters();
    showState();
  }
  function onStats(s) {
    live.stats = s;
    showCounters();
    showHistogram(obj(s.latency_hist));
  }
  function onLink(l) {
    live.daemon = l.connected === true;
    live.linkError = str(l.error) || "";
    live.socket = str(l.socket) || "";
    showLink();
  }

  function showState() {
    const el = $("state");
    const st = live.state || "—";
    if (el.textContent !== st) el.textContent = st;
    const cls = { IDLE: "state-idle", ARMED: "state-armed", FAULT: "state-fault" }[st] || "state-unknown";
    const stale = !live.webUp || live.daemon === false || Date.now() - Math.max(live.lastFrameAt, live.lastStatusAt) > 3000;
    el.className = "state " + cls + (stale ? " stale" : "");
    el.title = stale ? "last known state: the page is not hearing from the daemon" : "loop state";
    const fault = live.state === "FAULT" ? live.fault || "" : "";
    if ($("fault").textContent !== fault) $("fault").textContent = fault;
    $("tick").textContent = fmtInt(live.tick);
    $("loop-time").textContent = live.tick !== null && live.tickRate ? fmt(live.tick / live.tickRate, 1) + " s" : "—";
    $("btn-arm").disabled = live.state === "ARMED";
    const sel = $("controller");
    if (live.controller && document.activeElement !== sel && !controllerPending && sel.value !== live.controller) {
      sel.value = live.controller;
    }
    const ph = live.pointsHz;
    $("stream-info").textContent = live.frames ? (ph ? ph + " points/s · " : "") + fmtInt(live.frames) + " frames" +
      (live.gapLines ? " · " + fmtInt(live.gapLines) + " lines lost" : "") : "";
  }
  function showLink() {
    const el = $("link");
    let text, cls;
    const quiet = (Date.now() - live.lastFrameAt) / 1000;
    if (!live.webUp) { text = live.webError || "web server unreachable — retrying"; cls = "link-down"; }
    else if (live.daemon === false) { text = "daemon unreachable" + (live.linkError ? ": " + live.linkError : ""); cls = "link-down"; }
    else if (live.daemon === null) { text = "connecting to the daemon…"; cls = "link-stale"; }
    else if (quiet > 2) { text = "daemon connected, no telemetry" + (live.lastFrameAt ? " for " + quiet.toFixed(0) + " s" : " yet"); cls = "link-stale"; }
    else { text = "daemon connected"; cls = "link-up"; }
    if (el.textContent !== text) el.textContent = text;
    el.className = "link " + cls;
    el.title = text + (live.socket ? " (control socket " + live.socket + ")" : "");
  }
  setInterval(() => { showLink(); showState(); }, 500);

  function dl(el, rows) {
    el.textContent = "";
    for (const [k, v, bad] of rows) {
      const dt = document.createElement("dt");
      dt.textContent = k;
      const dd = document.createElement("dd");
      dd.textContent = v;
      if (bad) dd.className = "bad";
      el.append(dt, dd);
    }
  }
  function showMetrics() {
    const g = live.segment || {};
    dl($("metrics"), [
      ["segment", g.index === undefined || g.index === null ? "—" : "#" + fmtInt(g.index) + " " + (str(g.state) || "") + " " + (str(g.controller) || "")],
      ["duration", num(g.seconds) === null ? "—" : fmt(g.seconds, 1) + " s"],
      ["RMS acc", fmt(g.rms_acc, 4) + " m/s²"],
      ["weighted RMS acc", fmt(g.wrms_acc, 4) + " m/s²"],
      ["peak acc", fmt(g.peak_acc, 3) + " m/s²"],
      ["peak x1", (num(g.peak_x1) === null ? "—" : fmt(g.peak_x1 * 1000, 2)) + " mm"],
      ["peak RSD", fmt(g.peak_rsd, 3)],
      ["peak RTF", fmt(g.peak_rtf, 3)],
    ]);
  }
  setInterval(showMetrics, 500);

  function showCounters() {
    const st = live.stats || {};
    const s = live.status || {};
    const pick = (a, b) => (num(a) !== null ? a : b);
    const overruns = pick(st.overruns, s.overruns);
    const missed = pick(st.missed_ticks, s.missed_ticks);
    const tdrop = pick(st.dropped, live.frameDropped);
    const lat = obj(st.latency_us) || {};
    const slat = obj(s.latency_us) || {};
    const health = obj(s.recording_health) || {};
    const us = (v) => (num(v) === null ? "—" : fmt(v, 1) + " µs");
    dl($("counters"), [
      ["overruns", fmtInt(overruns), num(overruns) > 0],
      ["missed ticks", fmtInt(missed), num(missed) > 0],
      ["recorder drops", fmtInt(s.drops), num(s.drops) > 0],
      ["telemetry drops", fmtInt(tdrop), num(tdrop) > 0],
      ["page: lines lost", fmtInt(live.gapLines), live.gapLines > 0],
      ["latency p50 / p99", us(pick(lat.p50, null)) + " / " + us(pick(lat.p99, slat.p99_us))],
      ["latency max", us(pick(lat.max, slat.max_us))],
      ["recorder", health.failing === true ? "FAILING: " + (str(health.last_error) || "write errors") : health.failing === false ? "ok" : "—", health.failing === true],
    ]);
  }

  const HIST_BINS_LABEL = (e) => (e >= 1000 ? e / 1000 + "k" : String(e));
  function showHistogram(h) {
    const el = $("latency-hist");
    let axis = el.nextElementSibling;
    if (!axis || !axis.classList.contains("hist-axis")) {
      axis = document.createElement("div");
      axis.className = "hist-axis";
      el.after(axis);
    }
    el.textContent = "";
    axis.textContent = "";
    if (!h) return;
    const edges = arr(h.edges_us).map(num);
    const counts = arr(h.counts).map((c) => num(c) || 0);
    const max = Math.max(1, ...counts);
    const period = live.tickRate ? 1e6 / live.tickRate : 1000;
    for (let i = 0; i < counts.length; i++) {
      const lo = edges[i];
      const hi = i + 1 < edges.length ? edges[i + 1] : null;
      const bin = document.createElement("div");
      bin.className = "bin" + (lo !== null && lo !== undefined && lo >= period ? " late" : "");
      bin.title = (lo === null || lo === undefined ? "?" : lo) + (hi === null ? "+ µs" : "–" + hi + " µs") + ": " + counts[i].toLocaleString("en-US");
      const bar = document.createElement("div");
      bar.className = "bar";
      // Log height: the tail (a few late wake-ups among millions) must stay visible.
      bar.style.height = counts[i] > 0 ? Math.max(2, (100 * Math.log10(1 + counts[i])) / Math.log10(1 + max)) + "%" : "0";
      bin.append(bar);
      el.append(bin);
      const lab = document.createElement("span");
      lab.textContent = lo === null || lo === undefined ? "" : HIST_BINS_LABEL(lo);
      axis.append(lab);
    }
  }

  // ---------------------------------------------------------------- commands
  function say(text, ok) {
    const el = $("cmd-msg");
    el.textContent = text;
    el.title = text ? text + " (click to dismiss)" : "";
    el.className = "cmd-msg " + (ok ? "ok" : "err");
    clearTimeout(say.timer);
    if (ok) say.timer = setTimeout(() => { el.textContent = ""; }, 6000);
  }
  $("cmd-msg").addEventListener("click", () => { $("cmd-msg").textContent = ""; });
  const tickOf = (r) => (r.data && num(r.data.tick) !== null ? " at tick " + r.data.tick : "");

  $("btn-arm").addEventListener("click", async () => {
    const ctl = live.controller || $("controller").value || "?";
    if (!confirm("Arm the loop with controller " + ctl + "?\nThe valve will be driven.")) return;
    const r = await command({ cmd: "arm" });
    say(r.ok ? "armed" + tickOf(r) : "arm refused: " + r.error, r.ok);
  });
  $("btn-disarm").addEventListener("click", async () => {
    const r = await command({ cmd: "disarm" });
    say(r.ok ? "disarmed" + tickOf(r) : "disarm failed: " + r.error, r.ok);
  });
  $("btn-reset").addEventListener("click", async () => {
    const r = await command({ cmd: "reset" });
    say(r.ok ? "reset" + tickOf(r) : "reset refused: " + r.error, r.ok);
  });
  let controllerPending = false;
  $("controller").addEventListener("change", async (e) => {
    const name = e.target.value;
    controllerPending = true;
    const r = await command({ cmd: "controller", name });
    controllerPending = false;
    if (r.ok) live.controller = name;
    else if (live.controller) e.target.value = live.controller;
    say(r.ok ? "controller " + name + tickOf(r) : "controller refused: " + r.error, r.ok);
  });

  // Recording.
  let recNote = { text: "", cls: "" };
  function showRecording() {
    const el = $("rec-status");
    const s = live.status;
    const path = s ? str(s.recording) : null;
    let text = !s ? "—" : path ? "recording to " + path : "not recording";
    if (recNote.text) text += " — " + recNote.text;
    el.textContent = text;
    el.className = "rec-status" + (path ? " on" : "") + (recNote.cls === "err" ? " err" : "");
  }
  $("btn-rec-start").addEventListener("click", async () => {
    const file = $("rec-file").value.trim();
    if (!file) { recNote = { text: "enter a file name first", cls: "err" }; showRecording(); return; }
    const r = await command({ cmd: "record_start", file });
    recNote = r.ok ? { text: "started" + tickOf(r), cls: "" } : { text: r.error, cls: "err" };
    if (r.ok && live.status && r.data && str(r.data.file)) live.status.recording = r.data.file;
    showRecording();
  });
  $("btn-rec-stop").addEventListener("click", async () => {
    const r = await command({ cmd: "record_stop" });
    const d = (r.data && obj(r.data)) || {};
    recNote = r.ok ? { text: "stopped: " + fmtInt(d.ticks) + " ticks, " + fmtInt(d.events) + " events in " + (str(d.file) || "?"), cls: "" }
      : { text: r.error, cls: "err" };
    if (r.ok && live.status) live.status.recording = null;
    showRecording();
  });
  $("rec-file").addEventListener("keydown", (e) => { if (e.key === "Enter") $("btn-rec-start").click(); });

  // ---------------------------------------------------------------- gains
  let gainTable = null;            // from /api/gain_table
  const inForce = {};              // key -> text of the value in force (as the page shows it)
  const inputs = {};               // key -> element

  function flatGet(g, key) {
    let v = g;
    for (const part of key.split(".")) { v = obj(v) ? v[part] : undefined; }
    return v;
  }
  function valueText(field, v) {
    if (field.type === "flag") return v === true ? "true" : v === false ? "false" : null;
    if (field.type === "choice") return str(v);
    return num(v) === null ? null : String(v);
  }
  function inputText(key) {
    const el = inputs[key];
    if (el.type === "checkbox") return el.checked ? "true" : "false";
    return el.value.trim();
  }
  function setInput(key, text) {
    const el = inputs[key];
    if (el.type === "checkbox") el.checked = text === "true";
    else el.value = text;
  }
  function markDirty(key) {
    const el = inputs[key];
    el.classList.toggle("dirty", inForce[key] !== undefined && inputText(key) !== inForce[key]);
  }
  function showGainsInForce(g) {
    if (!g || !gainTable) return;
    for (const f of gainTable) {
      const t = valueText(f, flatGet(g, f.key));
      if (t === null) continue;
      inForce[f.key] = t;
      const el = inputs[f.key];
      if (!el) continue;
      // An edit in progress is the operator's: only untouched fields follow the daemon.
      if (!el.classList.contains("dirty") && document.activeElement !== el) setInput(f.key, t);
      markDirty(f.key);
    }
  }
  function boundsText(f) {
    const lo = num(f.lo), hi = num(f.hi);
    if (f.type !== "number" || lo === null || hi === null) return "";
    return "; range " + (f.lo_open ? "(" : "[") + lo + ", " + hi + (f.hi_open ? ")" : "]");
  }
  function buildGains(table) {
    const form = $("gains");
    form.textContent = "";
    gainTable = [];
    for (const f of table) {
      if (!obj(f) || !str(f.key)) continue;
      gainTable.push(f);
      const id = "gain-" + f.key.replace(/[^a-zA-Z0-9_-]/g, "-");
      const label = document.createElement("label");
      label.htmlFor = id;
      label.textContent = f.key;
      const tip = f.key + (str(f.unit) ? " [" + f.unit + "]" : "") + ": " + (str(f.help) || "") + boundsText(f);
      label.title = tip;
      let el;
      if (f.type === "flag") {
        el = document.createElement("input");
        el.type = "checkbox";
      } else if (f.type === "choice") {
        el = document.createElement("select");
        for (const c of arr(f.choices)) {
          const o = document.createElement("option");
          o.value = o.textContent = String(c);
          el.append(o);
        }
      } else {
        el = document.createElement("input");
        el.type = "text";
        el.inputMode = "decimal";
        el.spellcheck = false;
      }
      el.id = id;
      el.name = f.key;
      el.title = tip;
      el.addEventListener("input", () => markDirty(f.key));
      el.addEventListener("change", () => markDirty(f.key));
      el.addEventListener("keydown", (e) => { if (e.key === "Enter") { e.preventDefault(); applyGains(); } });
      inputs[f.key] = el;
      const unit = document.createElement("span");
      unit.className = "g-unit";
      unit.textContent = str(f.unit) || "";
      form.append(label, el, unit);
    }
    if (live.status) showGainsInForce(obj(live.status.gains));
  }
  async function loadGainTable() {
    try {
      const r = await getJson("/api/gain_table");
      if (r.status === 200 && Array.isArray(r.body)) { buildGains(r.body); return; }
    } catch (_) { /* retried below */ }
    setTimeout(loadGainTable, 3000);  // the web server may be starting: try again
  }
  function gainsMsg(text, ok) {
    const el = $("gains-error");
    el.textContent = text;
    el.className = "gains-msg " + (ok ? "ok" : "err");
    el.dataset.tick = "";
  }
  let applying = false;
  async function applyGains() {
    if (applying || !gainTable) return;
    const values = {};
    for (const f of gainTable) {
      if (!inputs[f.key]) continue;
      const t = inputText(f.key);
      if (inForce[f.key] === undefined || t !== inForce[f.key]) values[f.key] = t;
    }
    if (Object.keys(values).length === 0) { gainsMsg("nothing changed", true); return; }
    applying = true;
    $("gains-apply").disabled = true;
    const r = await command({ cmd: "gains_set", values });
    applying = false;
    $("gains-apply").disabled = false;
    if (!r.ok) { gainsMsg(r.error, false); return; }
    const tick = r.data ? num(r.data.tick) : null;
    for (const k of Object.keys(values)) { inForce[k] = values[k]; inputs[k].classList.remove("dirty"); }
    showGainsInForce(r.data ? obj(r.data.gains) : null);
    gainsMsg(tick === null ? "in force" : "in force from tick " + tick, true);
    $("gains-error").dataset.tick = tick === null ? "" : String(tick);
  }
  $("gains-apply").addEventListener("click", applyGains);
  $("gains-revert").addEventListener("click", () => {
    for (const k of Object.keys(inputs)) {
      if (inForce[k] !== undefined) setInput(k, inForce[k]);
      inputs[k].classList.remove("dirty");
    }
    gainsMsg("", true);
  });

  // ---------------------------------------------------------------- the stream
  function parse(e) {
    try { const v = JSON.parse(e.data); return obj(v); } catch (_) { return null; }
  }
  let es = null;
  let retry = null;
  function connect() {
    clearTimeout(retry);
    if (es) es.close();
    es = new EventSource("/api/events" + (TOKEN ? "?token=" + encodeURIComponent(TOKEN) : ""));
    const on = (name, fn) => es.addEventListener(name, (e) => {
      const v = parse(e);
      if (!v) return;
      try { fn(v); } catch (err) { console.error("suspd: bad " + name + " event", err); }
    });
    on("frame", onFrame);
    on("stats", onStats);
    on("status", onStatus);
    on("link", onLink);
    on("gap", (g) => { live.gapLines += num(g.lines) || 0; });
    es.onopen = () => { live.webUp = true; live.webError = ""; showLink(); };
    es.onerror = () => {
      live.webUp = false;
      showLink();
      // EventSource retries by itself after a dropped connection, but gives up for good on
      // an HTTP error (a restarting server's 503, a 401): then start over every 2 s.
      if (es.readyState !== EventSource.CLOSED) return;
      retry = setTimeout(connect, 2000);
      // Say why, when the server answered: EventSource itself never tells the status.
      getJson("/api/status").then((r) => {
        live.webError = r.status === 401 ? "the web server wants the page's token: open it as /?token=…"
          : r.status === 403 ? "the web server refused this page (403: open it by the address it listens on)"
          : r.status === 200 ? "the web server refused the event stream (too many pages open?) — retrying"
          : "";
        showLink();
      }).catch(() => { live.webError = ""; showLink(); });
    };
  }

  // ---------------------------------------------------------------- start
  $("window").addEventListener("change", (e) => { windowS = Number(e.target.value) || 10; dirty = true; });
  $("btn-pause").addEventListener("click", (e) => {
    paused = !paused;
    e.target.textContent = paused ? "Resume" : "Pause";
    e.target.classList.toggle("active", paused);
    dirty = true;
  });
  SIGNALS.forEach(makePlot);
  const ro = new ResizeObserver(() => {
    for (const p of plots) p.u.setSize({ width: Math.max(200, p.el.clientWidth), height: p.el.clientHeight || 118 });
  });
  ro.observe(document.querySelector(".scopes"));
  requestAnimationFrame(redraw);
  showMetrics();
  showCounters();
  showHistogram(null);
  loadGainTable();
  getJson("/api/status").then((r) => { if (r.status === 200 && obj(r.body)) onStatus(r.body); }).catch(() => {});
  connect();
})();
