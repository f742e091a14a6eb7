// The report's figure builders and shared helpers (src/report/report_script.h):
// reads the embedded JSON (<script id="report-data">) and draws every
// <div class="plot"> with plotly.js (2-D SVG traces only). Embedded into the
// binary at build time (cmake/embed_text.cmake).
"use strict";
const D = JSON.parse(document.getElementById("report-data").textContent);
const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
                "#7f7f7f", "#bcbd22", "#17becf"];
const CONFIG = {responsive: true, displaylogo: false};

function base(extra) {
  const l = {margin: {l: 75, r: 30, t: 40, b: 55}, hovermode: "closest",
             font: {family: "DejaVu Sans, Arial, sans-serif", size: 12},
             legend: {orientation: "h", y: -0.18}, plot_bgcolor: "#fff"};
  return Object.assign(l, extra || {});
}
function ax(title, extra) {
  return Object.assign({title: {text: title}, showline: true, mirror: true, linecolor: "#444",
                        gridcolor: "#e3e3e3", zeroline: false, automargin: true}, extra || {});
}
function rows(cols, pred) {
  const keys = Object.keys(cols);
  const n = keys.length ? cols[keys[0]].length : 0;
  const out = [];
  for (let i = 0; i < n; ++i) {
    const r = {};
    for (const k of keys) r[k] = cols[k][i];
    if (!pred || pred(r)) out.push(r);
  }
  return out;
}
function groupBy(list, keyf) {
  const m = new Map();
  for (const r of list) {
    const k = keyf(r);
    if (!m.has(k)) m.set(k, []);
    m.get(k).push(r);
  }
  return m;
}
function db(x) { return x > 0 ? 20 * Math.log10(x) : null; }
function maxOf(a) { let m = -Infinity; for (const x of a) if (x !== null && x > m) m = x; return m; }
function minOf(a) { let m = Infinity; for (const x of a) if (x !== null && x < m) m = x; return m; }
function fmt(x) { return x === null || x === undefined ? "–" : Number(x).toPrecision(5); }
function quantile(a, q) {
  const s = a.filter(x => x !== null && isFinite(x)).sort((p, r) => p - r);
  return s.length ? s[Math.min(s.length - 1, Math.floor(q * (s.length - 1)))] : 0;
}

// ---- Campbell --------------------------------------------------------------------
function campbell(loop) {
  const all = rows(D.campbell, r => r.loop === loop);
  const traces = [];
  const lx = [], ly = [];
  const isStructure = r => !r.label || r.label === "structure";
  for (const [, g] of groupBy(all.filter(isStructure), r => r.mode)) {
    for (const r of g) { lx.push(r.speed_rpm); ly.push(r.freq_hz); }
    lx.push(null); ly.push(null);
  }
  traces.push({type: "scatter", mode: "lines", x: lx, y: ly, name: "tracked modes",
               line: {color: "#9a9a9a", width: 1}, hoverinfo: "skip"});
  const z = all.map(r => r.damping_ratio);
  // Colour range: negative (unstable) to a 0.3 cap, so lightly damped modes stay distinct.
  const cmin = Math.min(0, quantile(z, 0.02)), cmax = Math.min(0.3, Math.max(quantile(z, 0.9), 1e-3));
  const symbols = {forward: "triangle-up", backward: "triangle-down", mixed: "circle"};
  // Closed loop: the controller, sensor and current-loop poles in a trace of
  // their own, off until asked for, so that the structural modes are not lost
  // under them.
  const other = all.filter(r => !isStructure(r));
  if (other.length)
    traces.push({type: "scatter", mode: "markers", name: "controller, sensor and coil poles",
      visible: "legendonly", x: other.map(r => r.speed_rpm), y: other.map(r => r.freq_hz),
      text: other.map(r => "mode " + r.mode + " (" + r.label + ")<br>ζ = " + fmt(r.damping_ratio)),
      hovertemplate: "%{x:.0f} rpm, %{y:.2f} Hz<br>%{text}<extra></extra>",
      marker: {symbol: "circle-open", size: 6, color: "#8c8c8c"}});
  let first = true;
  for (const w of ["forward", "backward", "mixed"]) {
    const g = all.filter(r => r.whirl === w && isStructure(r));
    if (!g.length) continue;
    traces.push({type: "scatter", mode: "markers", name: w + " whirl",
      x: g.map(r => r.speed_rpm), y: g.map(r => r.freq_hz),
      text: g.map(r => "mode " + r.mode + " (" + w + (r.label && r.label !== "structure" ? ", " + r.label : "") +
                       ")<br>ζ = " + fmt(r.damping_ratio)),
      hovertemplate: "%{x:.0f} rpm, %{y:.2f} Hz<br>%{text}<extra></extra>",
      marker: {symbol: symbols[w], size: 7, color: g.map(r => r.damping_ratio), cmin: cmin, cmax: cmax,
               colorscale: "Viridis", showscale: first,
               colorbar: {title: {text: "damping ratio (-)"}, thickness: 14},
               line: {width: g.map(r => r.damping_ratio < 0 ? 2 : 0), color: "#d00000"}}});
    first = false;
  }
  const xmax = maxOf(all.map(r => r.speed_rpm)), ymax = maxOf(all.map(r => r.freq_hz));
  const hs = new Set([1]);
  const crit = D.critical ? rows(D.critical) : [];
  for (const c of crit) hs.add(c.harmonic);
  for (const h of hs) {
    traces.push({type: "scatter", mode: "lines", name: h + "× running speed",
                 x: [0, xmax], y: [0, h * xmax / 60], hoverinfo: "skip",
                 line: {dash: "dash", color: "#333", width: 1.2}});
  }
  // Closed loop: where a tracked structural mode crosses h x running speed
  // (linear between the grid speeds): the closed-loop critical speeds.
  if (loop === "closed") {
    const cx = [], cy = [], ct = [];
    for (const [id, g0] of groupBy(all.filter(isStructure), r => r.mode)) {
      const g = g0.slice().sort((a, b) => a.speed_rpm - b.speed_rpm);
      for (const h of hs)
        for (let k = 1; k < g.length; ++k) {
          const d0 = g[k - 1].freq_hz - h * g[k - 1].speed_rpm / 60, d1 = g[k].freq_hz - h * g[k].speed_rpm / 60;
          if (d0 === 0 || d0 * d1 >= 0) continue;
          const t = d0 / (d0 - d1);
          const sp = g[k - 1].speed_rpm + t * (g[k].speed_rpm - g[k - 1].speed_rpm);
          cx.push(sp); cy.push(h * sp / 60); ct.push(h + "×, mode " + id + ", " + g[k].whirl);
        }
    }
    if (cx.length)
      traces.push({type: "scatter", mode: "markers", name: "crossings (closed loop)", x: cx, y: cy, text: ct,
        hovertemplate: "crossing %{x:.0f} rpm (%{y:.1f} Hz)<br>%{text}<extra></extra>",
        marker: {symbol: "x", size: 10, color: "#9467bd", line: {width: 1}}});
  }
  const showCrit = loop === "open" || !D.campbell.loop.includes("open");
  if (showCrit && crit.length) {
    traces.push({type: "scatter", mode: "markers", name: "critical speeds",
      x: crit.map(c => c.speed_rpm), y: crit.map(c => c.freq_hz),
      text: crit.map(c => c.harmonic + "×, mode " + c.mode + ", " + c.whirl),
      hovertemplate: "critical speed %{x:.0f} rpm (%{y:.1f} Hz)<br>%{text}<extra></extra>",
      marker: {symbol: "x", size: 11, color: "#d00000", line: {width: 1}}});
  }
  // The closed loop retains modes far above the controller's band: open on the
  // band (every controller pole and zero); a double click shows them all.
  const ytop = loop === "closed" && D.campbell_band_hz ? Math.min(ymax * 1.05, D.campbell_band_hz)
                                                       : ymax * 1.05;
  return [traces, base({xaxis: ax("spin speed (rpm)", {range: [0, xmax * 1.02]}),
                        yaxis: ax("damped natural frequency (Hz)", {range: [0, ytop]})})];
}

// ---- Stability against speed ---------------------------------------------------------
function stability() {
  const s = D.stability;
  const col = s.stable.map(v => v === "true" || v === true ? "#2ca02c" : "#d62728");
  const mk = (y, ya, name, unit) => ({type: "scatter", mode: "lines+markers", x: s.speed_rpm, y: y,
    xaxis: "x", yaxis: ya, name: name, line: {color: "#1f77b4"}, marker: {color: col, size: 7},
    hovertemplate: "%{x:.0f} rpm: %{y:.4g} " + unit + "<extra>" + name + "</extra>"});
  const traces = [mk(s.spectral_abscissa_per_s, "y", "spectral abscissa", "1/s"),
                  mk(s.min_damping_ratio, "y2", "minimum damping ratio", ""),
                  mk(s.max_stable_freq_hz, "y3", "highest stable modal frequency", "Hz")];
  const xmax = maxOf(s.speed_rpm);
  return [traces, base({grid: {rows: 3, columns: 1, pattern: "coupled"}, showlegend: false,
    xaxis: ax("spin speed (rpm)"),
    yaxis: ax("spectral abscissa (1/s)", {zeroline: true, zerolinecolor: "#d62728"}),
    yaxis2: ax("min damping ratio (-)", {zeroline: true, zerolinecolor: "#d62728"}),
    yaxis3: ax("max stable freq. (Hz)"),
    shapes: [{type: "line", xref: "x", yref: "y", x0: 0, x1: xmax, y0: 0, y1: 0,
              line: {color: "#d62728", dash: "dot", width: 1}}]})];
}

// ---- Root locus -----------------------------------------------------------------------
function rootLocus() {
  const r = D.root_locus;
  const param = r.param.length ? r.param[0] : "parameter";
  const traces = [{type: "scatter", mode: "markers", name: "eigenvalues", x: r.real_per_s,
    y: r.imag_rad_per_s,
    text: r.value.map((v, i) => param + " = " + fmt(v) + ", " + fmt(r.speed_rpm[i]) + " rpm, mode " + r.mode[i]),
    hovertemplate: "Re %{x:.4g} 1/s, Im %{y:.4g} rad/s<br>%{text}<extra></extra>",
    marker: {size: 6, color: r.value, colorscale: "Viridis", showscale: true,
             colorbar: {title: {text: param}, thickness: 14}}}];
  const ymax = maxOf(r.imag_rad_per_s);
  // Zoomed on the lightly damped poles, where stability is decided: sensor
  // and current-loop poles far left (-6e4 1/s) would crush the rest. A
  // double click shows every pole.
  const re = r.real_per_s.filter(v => v !== null);
  const xmin = Math.min(-1, 1.5 * quantile(re, 0.15)), xmax = Math.max(1, 1.2 * maxOf(re));
  return [traces, base({showlegend: false, xaxis: ax("real part (1/s); zoomed, double click for all", {range: [xmin, xmax]}),
    yaxis: ax("imaginary part (rad/s)"),
    shapes: [{type: "line", x0: 0, x1: 0, y0: 0, y1: ymax, line: {color: "#d62728", dash: "dash"}}]})];
}

// ---- Stability map ----------------------------------------------------------------------
function logLike(v) {
  const p = v.filter(x => x !== null);
  return p.length > 2 && minOf(p) > 0 && maxOf(p) / minOf(p) > 20;
}
function stabilityMap() {
  const m = D.stability_map;
  const vx = m.variables[0], vy = m.variables.length > 1 ? m.variables[1] : null;
  const note = m.reduced_over.length ? " (worst also over " + m.reduced_over.join(", ") + ")" : "";
  // Counted verdicts have no eigenvalues: -1 stable at every speed, +1 not.
  const what = m.counted ? "verdict (-1 stable, +1 unstable)" : "worst spectral abscissa (1/s)";
  if (!vy) {
    const z = m.abscissa[0];
    return [[{type: "scatter", mode: "lines+markers", x: m.x, y: z, name: "worst spectral abscissa",
              marker: {color: z.map(v => v < 0 ? "#1f77b4" : "#d62728")}}],
            base({showlegend: false, title: {text: "worst over speeds" + note},
                  xaxis: ax(vx, {type: logLike(m.x) ? "log" : "linear"}),
                  yaxis: ax(what, {zeroline: true, zerolinecolor: "#000"})})];
  }
  const flat = [].concat(...m.abscissa).filter(v => v !== null);
  const lim = Math.max(Math.abs(minOf(flat)), Math.abs(maxOf(flat)), 1e-6);
  const traces = [
    {type: "heatmap", x: m.x, y: m.y, z: m.abscissa, zmid: 0, zmin: -lim, zmax: lim,
     // Blue stable (abscissa < 0), red unstable: explicit stops, since
     // plotly's own "RdBu" runs blue to red and a reversescale flips it.
     colorscale: [[0, "#2166ac"], [0.5, "#f7f7f7"], [1, "#b2182b"]],
     colorbar: {title: {text: what, side: "right"}, thickness: 14},
     hovertemplate: vx + " = %{x:.4g}<br>" + vy + " = %{y:.4g}<br>" +
                    (m.counted ? "verdict %{z:.0f}" : "abscissa %{z:.4g} 1/s") + "<extra></extra>"},
    {type: "contour", x: m.x, y: m.y, z: m.abscissa, showscale: false, hoverinfo: "skip",
     contours: {coloring: "none", start: 0, end: 0, size: 1, showlabels: false},
     line: {color: "#000", width: 2.5}, name: "stability boundary (abscissa = 0)"}];
  return [traces, base({showlegend: false, title: {text: "stable region: inside the black contour, blue" + note},
    xaxis: ax(vx, {type: logLike(m.x) ? "log" : "linear"}),
    yaxis: ax(vy, {type: logLike(m.y) ? "log" : "linear"})})];
}

// ---- Frequency responses per axis --------------------------------------------------------
function perAxis(cols) { return groupBy(rows(cols), r => r.bearing + "." + r.axis); }
// Magnitude and phase, one curve per group: bearing axes by default, or the
// groups of `keyf` (a module's input -> output pairs).
function bode(cols, magTitle, keyf) {
  const traces = [];
  let i = 0;
  for (const [k, g] of keyf ? groupBy(rows(cols), keyf) : perAxis(cols)) {
    const c = COLORS[i++ % COLORS.length];
    traces.push({type: "scatter", mode: "lines", name: k, legendgroup: k, x: g.map(r => r.freq_hz),
                 y: g.map(r => db(r.magnitude)), line: {color: c}, xaxis: "x", yaxis: "y",
                 hovertemplate: "%{x:.4g} Hz: %{y:.2f} dB<extra>" + k + "</extra>"});
    traces.push({type: "scatter", mode: "lines", name: k, legendgroup: k, showlegend: false,
                 x: g.map(r => r.freq_hz), y: g.map(r => r.phase_deg), line: {color: c},
                 xaxis: "x", yaxis: "y2", hovertemplate: "%{x:.4g} Hz: %{y:.1f}°<extra>" + k + "</extra>"});
  }
  return [traces, base({grid: {rows: 2, columns: 1, pattern: "coupled"},
    xaxis: ax("frequency (Hz)", {type: "log"}), yaxis: ax(magTitle),
    yaxis2: ax("phase (deg)", {dtick: 90})})];
}
function sensitivity() {
  const traces = [];
  let i = 0, ymax = 16, ymin = 0;
  for (const [k, g] of perAxis(D.sensitivity)) {
    const y = g.map(r => db(r.magnitude));
    ymax = Math.max(ymax, maxOf(y) + 2); ymin = Math.min(ymin, minOf(y) - 2);
    traces.push({type: "scatter", mode: "lines", name: k, x: g.map(r => r.freq_hz), y: y,
                 line: {color: COLORS[i++ % COLORS.length]},
                 hovertemplate: "%{x:.4g} Hz: %{y:.2f} dB<extra>" + k + "</extra>"});
  }
  const zones = [["A", ymin, 20 * Math.log10(3), "#2ca02c"], ["B", 20 * Math.log10(3), 20 * Math.log10(4), "#bcbd22"],
                 ["C", 20 * Math.log10(4), 20 * Math.log10(5), "#ff7f0e"], ["D", 20 * Math.log10(5), ymax, "#d62728"]];
  const shapes = zones.map(z => ({type: "rect", xref: "paper", x0: 0, x1: 1, yref: "y", y0: z[1], y1: z[2],
                                  fillcolor: z[3], opacity: 0.12, line: {width: 0}, layer: "below"}));
  const ann = zones.map(z => ({xref: "paper", x: 1.0, xanchor: "right", yref: "y", y: (z[1] + z[2]) / 2,
                               text: "zone " + z[0], showarrow: false, font: {color: z[3], size: 13}}));
  return [traces, base({shapes: shapes, annotations: ann, xaxis: ax("frequency (Hz)", {type: "log"}),
                        yaxis: ax("sensitivity |S| (dB)", {range: [ymin, ymax]})})];
}

function nyquist() {
  const traces = [];
  let i = 0;
  for (const [k, g] of perAxis(D.loop_gain)) {
    const re = g.map(r => r.magnitude * Math.cos(r.phase_deg * Math.PI / 180));
    const im = g.map(r => r.magnitude * Math.sin(r.phase_deg * Math.PI / 180));
    const c = COLORS[i++ % COLORS.length];
    traces.push({type: "scatter", mode: "lines", name: k, x: re, y: im, line: {color: c},
                 text: g.map(r => fmt(r.freq_hz) + " Hz"),
                 hovertemplate: "%{text}: %{x:.3g} %{y:+.3g}j<extra>" + k + "</extra>"});
  }
  const circle = {type: "scatter", mode: "lines", name: "|L| = 1", hoverinfo: "skip",
                  x: [...Array(181).keys()].map(t => Math.cos(t * Math.PI / 90)),
                  y: [...Array(181).keys()].map(t => Math.sin(t * Math.PI / 90)),
                  line: {color: "#999", dash: "dot", width: 1}};
  const crit = {type: "scatter", mode: "markers", name: "-1", x: [-1], y: [0],
                marker: {symbol: "x", size: 11, color: "#d62728"}, hoverinfo: "skip"};
  // Zoomed on the critical point: the curve's far loops (|L| >> 1 at low
  // frequency) would otherwise hide what decides stability.
  return [[...traces, circle, crit],
          base({xaxis: ax("Re L", {range: [-4, 2], zeroline: true}),
                yaxis: ax("Im L", {range: [-3, 3], zeroline: true, scaleanchor: "x"})})];
}

// ---- Waterfall: stacked spectra ------------------------------------------------------------
function waterfall() {
  const all = rows(D.waterfall);
  const groups = [...groupBy(all, r => r.bearing + "." + r.axis)];
  const vmax = Math.max(maxOf(all.map(r => r.coil_voltage_V)), 1e-12);
  const speeds = [...new Set(all.map(r => r.speed_rpm))].sort((a, b) => a - b);
  const step = Math.max(1, Math.ceil(speeds.length / 30));
  const shown = new Set(speeds.filter((s, i) => i % step === 0 || i === speeds.length - 1));
  const dS = speeds.length > 1 ? (speeds[speeds.length - 1] - speeds[0]) / Math.max(1, shown.size - 1) : 1;
  // One outlier sets linear stems (a resonance of 100 V hides the 1 V
  // harmonics): with a spread beyond 20x between the largest and the median
  // amplitude the stems are logarithmic over 60 dB below the largest.
  const amps = all.map(r => r.coil_voltage_V).filter(v => v > 0);
  const logStems = amps.length > 2 && vmax / Math.max(quantile(amps, 0.5), 1e-300) > 20;
  const floor = vmax * 1e-3;
  const height = v => logStems ? Math.max(0, Math.log10(Math.max(v, floor) / floor)) / 3 * vmax : v;
  const k = 2.5 * dS / vmax;  // rpm of stem height per volt (linear) or per vmax / 60 dB (log)
  const traces = [], buttons = [];
  groups.forEach(([key, g], gi) => {
    const sx = [], sy = [], tx = [], ty = [], tt = [];
    for (const r of g) {
      if (!shown.has(r.speed_rpm)) continue;
      const top = r.speed_rpm + k * height(r.coil_voltage_V);
      sx.push(r.freq_hz, r.freq_hz, null); sy.push(r.speed_rpm, top, null);
      tx.push(r.freq_hz); ty.push(top);
      tt.push(fmt(r.speed_rpm) + " rpm, " + r.harmonic + "×: " + fmt(r.coil_voltage_V) + " V");
    }
    const bx = [], by = [];
    const fmax = maxOf(g.map(r => r.freq_hz));
    for (const s of shown) { bx.push(0, fmax, null); by.push(s, s, null); }
    const vis = gi === 0;
    traces.push({type: "scatter", mode: "lines", x: bx, y: by, line: {color: "#cccccc", width: 1},
                 hoverinfo: "skip", showlegend: false, visible: vis});
    traces.push({type: "scatter", mode: "lines", x: sx, y: sy, line: {color: COLORS[gi % COLORS.length], width: 2},
                 hoverinfo: "skip", name: key + " spectra", visible: vis});
    traces.push({type: "scatter", mode: "markers", x: tx, y: ty, text: tt, marker: {size: 4, color: COLORS[gi % COLORS.length]},
                 hovertemplate: "%{text}<br>%{x:.1f} Hz<extra>" + key + "</extra>", showlegend: false, visible: vis});
    const v = [];
    groups.forEach((_, j) => v.push(j === gi, j === gi, j === gi));
    buttons.push({label: key, method: "restyle", args: ["visible", v]});
  });
  const scale = 1000 / k;
  return [traces, base({showlegend: false,
    title: {text: logStems
              ? "stem height: logarithmic, 60 dB from " + fmt(floor) + " V (no stem) to the largest " + fmt(vmax) + " V (" + fmt(2.5 * dS) + " rpm of the speed axis)"
              : "stem height: " + fmt(scale) + " V per 1000 rpm of the speed axis (largest " + fmt(vmax) + " V)",
            font: {size: 12}},
    updatemenus: [{type: "buttons", direction: "right", x: 0, y: 1.13, xanchor: "left", buttons: buttons}],
    margin: {l: 75, r: 30, t: 70, b: 55},
    xaxis: ax("frequency (Hz)"), yaxis: ax("spin speed (rpm); stems: coil voltage amplitude")})];
}

// ---- Margins against speed -----------------------------------------------------------------
function margin(cols, ykey, limkey, ytitle, limname) {
  const traces = [];
  let i = 0;
  const lims = new Set();
  for (const [k, g] of perAxis(cols)) {
    traces.push({type: "scatter", mode: "lines", name: k, x: g.map(r => r.speed_rpm), y: g.map(r => r[ykey]),
                 line: {color: COLORS[i++ % COLORS.length]},
                 hovertemplate: "%{x:.0f} rpm: %{y:.4g}<extra>" + k + "</extra>"});
    for (const r of g) if (r[limkey] !== null && r[limkey] > 0) lims.add(r[limkey]);
  }
  const xmax = maxOf(cols.speed_rpm), xmin = minOf(cols.speed_rpm);
  for (const l of lims)
    traces.push({type: "scatter", mode: "lines", name: limname + " " + fmt(l), x: [xmin, xmax], y: [l, l],
                 line: {color: "#d62728", dash: "dash", width: 2}, hoverinfo: "name"});
  return [traces, base({xaxis: ax("spin speed (rpm)"), yaxis: ax(ytitle, {rangemode: "tozero"})})];
}
function displacement() {
  const d = D.displacement;
  const traces = [];
  let i = 0, ymax = 0.55;
  for (const [k, g] of groupBy(rows(d), r => r.location)) {
    ymax = Math.max(ymax, maxOf(g.map(r => r.ratio)) * 1.1);
    traces.push({type: "scatter", mode: "lines", name: k, x: g.map(r => r.speed_rpm), y: g.map(r => r.ratio),
                 text: g.map(r => fmt(r.peak_um) + " µm of " + fmt(r.clearance_um) + " µm, zone " + r.zone),
                 line: {color: COLORS[i++ % COLORS.length]},
                 hovertemplate: "%{x:.0f} rpm: %{y:.3f}<br>%{text}<extra>" + k + "</extra>"});
  }
  const zones = [["A", 0, 0.3, "#2ca02c"], ["B", 0.3, 0.4, "#bcbd22"], ["C", 0.4, 0.5, "#ff7f0e"], ["D", 0.5, ymax, "#d62728"]];
  return [traces, base({
    shapes: zones.map(z => ({type: "rect", xref: "paper", x0: 0, x1: 1, yref: "y", y0: z[1], y1: z[2],
                             fillcolor: z[3], opacity: 0.12, line: {width: 0}, layer: "below"})),
    annotations: zones.map(z => ({xref: "paper", x: 1, xanchor: "right", yref: "y", y: (z[1] + z[2]) / 2,
                                  text: "zone " + z[0], showarrow: false, font: {color: z[3]}})),
    xaxis: ax("spin speed (rpm)"), yaxis: ax("peak displacement / catcher clearance (-)", {range: [0, ymax]})})];
}

// ---- Modes -------------------------------------------------------------------------------------
function modeShapes() {
  const traces = [];
  let i = 0;
  for (const [m, g] of groupBy(rows(D.shapes), r => r.mode)) {
    const x = [], y = [];
    let body = null;
    for (const r of g) {
      if (body !== null && r.body !== body) { x.push(null); y.push(null); }
      body = r.body; x.push(r.z_m);
      y.push(Math.abs(r.x_re) >= Math.abs(r.y_re) ? r.x_re : r.y_re);
    }
    const f = D.shape_freqs && D.shape_freqs[String(m)];
    traces.push({type: "scatter", mode: "lines+markers", name: "mode " + m + (f ? " (" + fmt(f) + " Hz)" : ""),
                 x: x, y: y, marker: {size: 3}, line: {color: COLORS[i++ % COLORS.length]}});
  }
  return [traces, base({xaxis: ax("axial position z (m)"), yaxis: ax("translation (normalised, -)")})];
}
// ---- Sweeps and optimisations -------------------------------------------------------------------
const CLASS_COLORS = {"feasible": "#2ca02c", "ok, stable": "#2ca02c", "ok": "#1f77b4",
                      "infeasible": "#ff7f0e", "ok, unstable": "#ff7f0e", "failed": "#d62728"};
function history() {
  const s = D.sweep;
  const traces = [];
  const finite = s.objective.filter(v => v !== null);
  const floor = finite.length ? minOf(finite) : 0;
  for (const c of [...new Set(s.class)]) {
    const idx = s.class.map((v, i) => v === c ? i : -1).filter(i => i >= 0);
    traces.push({type: "scatter", mode: "markers", name: c + " (" + idx.length + ")",
      x: idx.map(i => s.eval_id[i]), y: idx.map(i => s.objective[i] === null ? floor : s.objective[i]),
      text: idx.map(i => c === "failed" ? s.message[i] : ""),
      marker: {color: CLASS_COLORS[c] || "#7f7f7f", size: 7, symbol: c === "failed" ? "x" : "circle"},
      hovertemplate: "evaluation %{x}: %{y:.6g}<br>%{text}<extra>" + c + "</extra>"});
  }
  if (s.optimize) {
    const bx = [], by = [];
    let best = null;
    s.eval_id.forEach((id, i) => {
      const v = s.objective[i];
      if (s.class[i] === "failed" || s.class[i] === "infeasible" || v === null) return;
      if (best === null || (s.maximize ? v > best : v < best)) best = v;
      bx.push(id); by.push(best);
    });
    if (bx.length) traces.push({type: "scatter", mode: "lines", line: {shape: "hv", color: "#2ca02c"},
                                name: "best feasible so far", x: bx, y: by});
  }
  return [traces, base({xaxis: ax("evaluation id"), yaxis: ax(s.objective_name)})];
}
function candidates() {
  const s = D.sweep, v = s.variables;
  const traces = [];
  if (v.length === 1) {
    for (const c of [...new Set(s.class)]) {
      const idx = s.class.map((q, i) => q === c ? i : -1).filter(i => i >= 0);
      traces.push({type: "scatter", mode: "markers", name: c, x: idx.map(i => s.params[v[0]][i]),
        y: idx.map(i => s.objective[i]), text: idx.map(i => "evaluation " + s.eval_id[i]),
        marker: {color: CLASS_COLORS[c] || "#7f7f7f", size: 7},
        hovertemplate: "%{text}<br>" + v[0] + " = %{x:.5g}<br>%{y:.5g}<extra>" + c + "</extra>"});
    }
    return [traces, base({xaxis: ax(v[0], {type: logLike(s.params[v[0]]) ? "log" : "linear"}),
                          yaxis: ax(s.objective_name)})];
  }
  const symbols = {"failed": "x", "infeasible": "circle-open", "ok, unstable": "circle-open"};
  let first = true;
  for (const c of [...new Set(s.class)]) {
    const idx = s.class.map((q, i) => q === c ? i : -1).filter(i => i >= 0);
    traces.push({type: "scatter", mode: "markers", name: c, x: idx.map(i => s.params[v[0]][i]),
      y: idx.map(i => s.params[v[1]][i]),
      text: idx.map(i => "evaluation " + s.eval_id[i] + "<br>" + s.objective_name + " = " + fmt(s.objective[i])),
      marker: {size: 9, symbol: symbols[c] || "circle", color: idx.map(i => s.objective[i]),
               colorscale: "Viridis", showscale: first, line: {width: 1.5},
               colorbar: {title: {text: s.objective_name}, thickness: 14},
               cmin: minOf(s.objective), cmax: maxOf(s.objective)},
      hovertemplate: "%{text}<br>" + v[0] + " = %{x:.5g}, " + v[1] + " = %{y:.5g}<extra>" + c + "</extra>"});
    first = false;
  }
  return [traces, base({title: {text: "colour: " + s.objective_name + "; marker: status", font: {size: 12}},
                        xaxis: ax(v[0], {type: logLike(s.params[v[0]]) ? "log" : "linear"}),
                        yaxis: ax(v[1], {type: logLike(s.params[v[1]]) ? "log" : "linear"})})];
}
function pareto() {
  const p = D.sweep.pareto, m = p.metric;
  const pts = rows(p).filter(r => r.objective !== null && r[m] !== null);
  const dom = pts.filter(r => r.dominated === "true" || r.dominated === true);
  const nd = pts.filter(r => !(r.dominated === "true" || r.dominated === true));
  const tr = (g, name, sym) => ({type: "scatter", mode: "markers+lines", name: name, x: g.map(r => r[m]),
    y: g.map(r => r.objective), text: g.map(r => "ε = " + fmt(r.epsilon) + ", evaluation " + r.eval_id),
    marker: {size: 9, symbol: sym}, line: {dash: "dot"},
    hovertemplate: "%{text}<br>" + m + " = %{x:.5g}<br>objective %{y:.5g}<extra></extra>"});
  return [[tr(nd, "non-dominated", "circle"), tr(dom, "dominated", "circle-open")],
          base({xaxis: ax(m), yaxis: ax(D.sweep.objective_name)})];
}

const BUILDERS = {
  "plot-campbell-open": () => campbell("open"),
  "plot-campbell-closed": () => campbell("closed"),
  "plot-stability": stability,
  "plot-root-locus": rootLocus,
  "plot-stability-map": stabilityMap,
  "plot-bode-controller": () => bode(D.bode, "controller magnitude (dB, V/V)"),
  "plot-sensitivity": sensitivity,
  "plot-waterfall": waterfall,
  "plot-loop-gain": () => bode(D.loop_gain, "loop gain |L| (dB)"),
  "plot-nyquist": nyquist,
  "plot-compliance": () => bode(D.compliance, "compliance (dB re 1 m/N)"),
  "plot-voltage-margin": () => margin(D.voltage, "peak_voltage_V", "limit_V", "peak coil voltage (V)", "amplifier limit (V)"),
  "plot-current-margin": () => margin(D.current, "peak_current_A", "limit_A", "peak coil current (A)", "current limit (A)"),
  "plot-displacement": displacement,
  "plot-mode-shapes": modeShapes,
  "plot-history": history,
  "plot-candidates": candidates,
  "plot-pareto": pareto,
};
// The analysis modules' figures (src/analyses/*/*.js, placed before this file).
if (typeof MODULE_BUILDERS !== "undefined") Object.assign(BUILDERS, MODULE_BUILDERS);
if (typeof EXTRA_BUILDERS !== "undefined") Object.assign(BUILDERS, EXTRA_BUILDERS);
for (const div of document.querySelectorAll("div.plot")) {
  const b = BUILDERS[div.id];
  if (!b) { console.error("no figure builder for " + div.id); continue; }
  try {
    const [traces, layout] = b();
    Plotly.newPlot(div, traces, layout, CONFIG);
  } catch (e) {
    console.error("figure " + div.id + ": " + e);
  }
}
