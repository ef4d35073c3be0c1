//! The site's own style and scripts, written beside its pages: nothing is
//! fetched from the internet, and every script is a classic one, so the
//! site works opened from the file system (where Chromium refuses module
//! scripts and `fetch`) as well as from any static host.

/// `assets/site.css`.
pub const SITE_CSS: &str = r#"body { font: 15px/1.45 system-ui, sans-serif; margin: 0; color: #1d2329; background: #fbfbfa; }
nav { background: #1d2329; padding: 0.6em 1.2em; }
nav a { color: #f3f3f0; margin-right: 1.4em; text-decoration: none; font-weight: 600; }
main { padding: 0.5em 1.5em 3em; max-width: 1500px; }
h1 { font-size: 1.5em; margin: 0.6em 0 0.3em; }
h2 { font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #d9d9d4; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.92em; }
th, td { border: 1px solid #d9d9d4; padding: 0.25em 0.55em; text-align: left; vertical-align: top; }
th { background: #eeeeea; cursor: pointer; user-select: none; }
th.sorted-asc::after { content: " ▲"; } th.sorted-desc::after { content: " ▼"; }
td.ok { background: #d6f0d2; } td.part { background: #fbeec2; } td.bad { background: #f6d0cb; } td.none { background: #f0f0ee; color: #777; }
.pass { color: #1c7a2a; font-weight: 600; } .fail { color: #b3261e; font-weight: 600; }
a.num { color: inherit; text-decoration: none; border-bottom: 1px dotted #7a8793; font-variant-numeric: tabular-nums; }
.muted { color: #66707a; } .empty { color: #66707a; font-style: italic; }
figure { display: inline-block; vertical-align: top; width: 48%; margin: 0.6em 1% 0.6em 0; } figure img, figure svg { max-width: 100%; height: auto; background: white; border: 1px solid #d9d9d4; }
.legend span { padding: 0.1em 0.5em; margin-right: 0.6em; }
.replay-view { width: 100%; height: 640px; border: 1px solid #d9d9d4; }
pre { background: #f1f1ed; padding: 0.8em; overflow-x: auto; font-size: 0.88em; }
pre .hit { background: #fbeec2; font-weight: 700; }
"#;

/// `assets/site.js`: tables sort by the clicked column (numerically where
/// every cell reads as a number or has `data-sort`).
pub const SITE_JS: &str = r#""use strict";
(function () {
  function key(cell) {
    const s = cell.dataset.sort !== undefined ? cell.dataset.sort : cell.textContent.trim();
    const n = parseFloat(s.replace(/[^0-9eE+\-.]/g, ""));
    return { s: s, n: /^[-+]?[0-9]/.test(s.replace(/^[^0-9+\-]*/, "")) && isFinite(n) ? n : null };
  }
  document.querySelectorAll("table.sortable").forEach(function (table) {
    const heads = table.querySelectorAll("thead th");
    heads.forEach(function (th, col) {
      th.addEventListener("click", function () {
        const body = table.tBodies[0];
        const rows = Array.from(body.rows);
        const asc = !th.classList.contains("sorted-asc");
        heads.forEach(function (h) { h.classList.remove("sorted-asc", "sorted-desc"); });
        th.classList.add(asc ? "sorted-asc" : "sorted-desc");
        const keys = rows.map(function (r) { return key(r.cells[col] || r.cells[0]); });
        const numeric = keys.every(function (k) { return k.n !== null || k.s === "—"; });
        const order = rows.map(function (r, i) { return i; });
        order.sort(function (a, b) {
          const x = keys[a], y = keys[b];
          let c = numeric ? (x.n === null ? Infinity : x.n) - (y.n === null ? Infinity : y.n) : x.s.localeCompare(y.s);
          if (!isFinite(c)) c = 0;
          return asc ? c || a - b : -c || a - b;
        });
        order.forEach(function (i) { body.appendChild(rows[i]); });
      });
    });
  });
})();
"#;

/// `assets/field.js`: the field page shows the scene run a pointer
/// (`field.html#/scenes/17/sim/impulse_n_s`) points into, loaded from
/// `data/runs-<k>.js`, with the field marked and its value on top.
pub const FIELD_JS: &str = r#""use strict";
(function () {
  const ptr = decodeURIComponent(location.hash.slice(1));
  const m = ptr.match(/^\/scenes\/(\d+)(\/.*)?$/);
  const out = document.getElementById("field");
  const value = document.getElementById("value");
  if (!m) { value.textContent = "no field: the address should end in #/scenes/<index>/<field>"; return; }
  const index = parseInt(m[1], 10);
  const chunk = Math.floor(index / __CHUNK__);
  const script = document.createElement("script");
  script.src = "data/runs-" + chunk + ".js";
  script.onload = function () {
    const run = (window.CASTER_RUNS || {})[index];
    if (!run) { value.textContent = "scene run " + index + " is not in this report"; return; }
    let v = run;
    const parts = (m[2] || "").split("/").slice(1);
    for (const p of parts) { v = v === undefined || v === null ? undefined : v[p]; }
    document.getElementById("where").textContent = "report.json " + ptr + " (" + run.scene + " on " + run.subject + ")";
    value.textContent = v === undefined ? "(absent)" : JSON.stringify(v);
    const leaf = parts.length ? parts[parts.length - 1] : null;
    const text = JSON.stringify(run, null, 1);
    const esc = function (s) { return s.replace(/&/g, "&amp;").replace(/</g, "&lt;"); };
    out.innerHTML = leaf === null ? esc(text) : esc(text).split("\n").map(function (line) {
      return line.trim().startsWith('"' + leaf + '"') ? '<span class="hit">' + line + "</span>" : line;
    }).join("\n");
  };
  document.body.appendChild(script);
})();
"#;

/// `assets/replay.js`: Rerun's own web viewer (the `rerun-notebook`
/// wheel's, at the SDK's version, loaded from `viewer/rerun-viewer.js`)
/// in the element `#replay`, fed the recording chosen in `#recording`
/// (`replays/<name>.js`, the `.rrd` as base64), as the notebook widget is
/// fed. `body[data-replay]` says where it got to, for the browser test.
pub const REPLAY_JS: &str = r#""use strict";
(function () {
  const el = document.getElementById("replay");
  const choice = document.getElementById("recording");
  if (!el || !choice || !window.CasterRerunWidget) { document.body.dataset.replay = "no-viewer"; return; }
  window.CASTER_RRD = window.CASTER_RRD || {};
  let stop = null;
  function bytes(b64) {
    const s = atob(b64); const out = new Uint8Array(s.length);
    for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
    return out;
  }
  function show(name) {
    if (stop) { stop(); stop = null; el.innerHTML = ""; }
    document.body.dataset.replay = "loading";
    const handlers = {};
    const values = { _url: null, _panel_states: { top: "hidden", blueprint: "hidden", selection: "hidden", time: "collapsed" },
      _width: "auto", _height: 640, _fallback_token: null, _theme: "light" };
    const model = {
      get: function (k) { return values[k]; },
      on: function (e, f) { handlers[e] = f; },
      send: function (m) {
        if (m === "ready") {
          handlers["msg:custom"]({ type: "rrd" }, [new DataView(bytes(window.CASTER_RRD[name]).buffer)]);
          document.body.dataset.replay = "shown";
        }
      },
    };
    stop = window.CasterRerunWidget.render({ model: model, el: el });
  }
  function load(name) {
    if (window.CASTER_RRD[name]) { show(name); return; }
    const s = document.createElement("script");
    s.src = "../replays/" + encodeURIComponent(name) + ".js";
    s.onload = function () { show(name); };
    document.body.appendChild(s);
  }
  choice.addEventListener("change", function () { load(choice.value); });
  load(choice.value);
})();
"#;
