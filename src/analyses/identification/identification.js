// Figure of the identification analysis module
// (src/analyses/identification/identification.cc): the relative parameter
// error of the recursive estimate against the sample number (log scale).
var MODULE_BUILDERS = MODULE_BUILDERS || {};
MODULE_BUILDERS["plot-identification"] = function () {
  const r = rows(D.identification);
  return [[{type: "scatter", mode: "lines", name: "parameter error", x: r.map(p => p.sample),
            y: r.map(p => p.parameter_error), line: {color: COLORS[0]}}],
          base({xaxis: ax("sample"), yaxis: ax("relative parameter error", {type: "log"})})];
};
