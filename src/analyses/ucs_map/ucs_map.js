// Figure of the ucs_map analysis module (src/analyses/ucs_map/ucs_map.cc):
// critical speed against the bearing stiffness, one line per order.
var MODULE_BUILDERS = MODULE_BUILDERS || {};
MODULE_BUILDERS["plot-ucs"] = function () {
  const traces = [];
  let i = 0;
  for (const [o, g] of groupBy(rows(D.ucs), r => r.order))
    traces.push({type: "scatter", mode: "lines", name: "order " + o, x: g.map(r => r.stiffness_N_per_m),
                 y: g.map(r => r.speed_rpm), line: {color: COLORS[i++ % COLORS.length]}});
  return [traces, base({xaxis: ax("bearing stiffness (N/m)", {type: "log"}), yaxis: ax("critical speed (rpm)")})];
};
