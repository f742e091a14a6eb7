// The comparison's extra figure builders (ambsynth compare), prepended to
// report.js. Embedded into the binary at build time (cmake/embed_text.cmake).
const EXTRA_BUILDERS = {
  "plot-cmp-campbell": () => {
    const traces = [];
    let xmax = 0;
    D.curves.forEach((c, i) => {
      if (!c.campbell) return;
      const k = c.campbell;
      xmax = Math.max(xmax, maxOf(k.speed_rpm));
      traces.push({type: "scatter", mode: "markers", name: c.label + " (" + k.loop + " loop)",
        x: k.speed_rpm, y: k.freq_hz, text: k.damping_ratio.map(z => "ζ = " + fmt(z)),
        marker: {size: 6, color: COLORS[i % COLORS.length], symbol: i % 2 ? "circle-open" : "circle"},
        hovertemplate: "%{x:.0f} rpm, %{y:.2f} Hz, %{text}<extra>" + c.label + "</extra>"});
    });
    traces.push({type: "scatter", mode: "lines", name: "1× running speed", x: [0, xmax], y: [0, xmax / 60],
                 line: {dash: "dash", color: "#333"}, hoverinfo: "skip"});
    return [traces, base({xaxis: ax("spin speed (rpm)"), yaxis: ax("damped natural frequency (Hz)", {rangemode: "tozero"})})];
  },
  "plot-cmp-voltage": () => {
    const traces = [];
    const lims = new Set();
    let x0 = Infinity, x1 = 0;
    D.curves.forEach((c, i) => {
      if (!c.voltage) return;
      x0 = Math.min(x0, minOf(c.voltage.speed_rpm)); x1 = Math.max(x1, maxOf(c.voltage.speed_rpm));
      traces.push({type: "scatter", mode: "lines", name: c.label, x: c.voltage.speed_rpm, y: c.voltage.peak_V,
                   line: {color: COLORS[i % COLORS.length], width: 2},
                   hovertemplate: "%{x:.0f} rpm: %{y:.4g} V<extra>" + c.label + "</extra>"});
      for (const l of c.voltage.limit_V) if (l !== null && l > 0) lims.add(l);
    });
    for (const l of lims) traces.push({type: "scatter", mode: "lines", name: "amplifier limit " + fmt(l) + " V",
      x: [x0, x1], y: [l, l], line: {color: "#d62728", dash: "dash"}, hoverinfo: "name"});
    return [traces, base({xaxis: ax("spin speed (rpm)"), yaxis: ax("peak coil voltage, worst axis (V)", {rangemode: "tozero"})})];
  },
  "plot-cmp-sensitivity": () => {
    const traces = [];
    D.curves.forEach((c, i) => {
      if (!c.sensitivity) return;
      traces.push({type: "scatter", mode: "lines", name: c.label, x: c.sensitivity.freq_hz,
                   y: c.sensitivity.magnitude.map(db), line: {color: COLORS[i % COLORS.length], width: 2},
                   hovertemplate: "%{x:.4g} Hz: %{y:.2f} dB<extra>" + c.label + "</extra>"});
    });
    let lo = 0, hi = 16;
    for (const t of traces) { lo = Math.min(lo, minOf(t.y) - 2); hi = Math.max(hi, maxOf(t.y) + 2); }
    const zones = [[lo, 20 * Math.log10(3), "#2ca02c"], [20 * Math.log10(3), 20 * Math.log10(4), "#bcbd22"],
                   [20 * Math.log10(4), 20 * Math.log10(5), "#ff7f0e"], [20 * Math.log10(5), hi, "#d62728"]];
    return [traces, base({shapes: zones.map(z => ({type: "rect", xref: "paper", x0: 0, x1: 1, yref: "y", y0: z[0], y1: z[1],
                                                   fillcolor: z[2], opacity: 0.12, line: {width: 0}, layer: "below"})),
                          xaxis: ax("frequency (Hz)", {type: "log"}),
                          yaxis: ax("sensitivity |S|, worst axis (dB)", {range: [lo, hi]})})];
  },
  "plot-cmp-waterfall": () => {
    const traces = [];
    const dashes = ["solid", "dash", "dot", "dashdot"];
    D.curves.forEach((c, i) => {
      if (!c.waterfall) return;
      c.waterfall.forEach((h, j) => traces.push({type: "scatter", mode: "lines",
        name: c.label + ", " + h.harmonic + "×", x: h.speed_rpm, y: h.voltage_V,
        line: {color: COLORS[i % COLORS.length], dash: dashes[j % dashes.length]},
        hovertemplate: "%{x:.0f} rpm: %{y:.4g} V<extra>" + c.label + ", " + h.harmonic + "×</extra>"}));
    });
    return [traces, base({xaxis: ax("spin speed (rpm)"), yaxis: ax("coil voltage amplitude, worst axis (V)", {rangemode: "tozero"})})];
  },
};
