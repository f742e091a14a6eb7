// Figure of the model_reduction analysis module
// (src/analyses/model_reduction/model_reduction.cc): the largest singular
// value of the full closed loop and of each reduced model, and of their
// difference, against frequency (dB).
var MODULE_BUILDERS = MODULE_BUILDERS || {};
MODULE_BUILDERS["plot-model-reduction"] = function () {
  const r = rows(D.model_reduction);
  const db = v => (v === null || v === "" ? null : 20 * Math.log10(v));
  const traces = [];
  const cols = [["sigma_full", "full"], ["sigma_modal", "modal truncation"],
                ["sigma_balanced", "balanced truncation"], ["error_modal", "error, modal"],
                ["error_balanced", "error, balanced"]];
  let i = 0;
  for (const [c, name] of cols) {
    if (!(c in D.model_reduction)) continue;
    traces.push({type: "scatter", mode: "lines", name: name, x: r.map(p => p.freq_hz),
                 y: r.map(p => db(p[c])),
                 line: {color: COLORS[i++ % COLORS.length], dash: c.startsWith("error") ? "dot" : "solid"}});
  }
  return [traces, base({xaxis: ax("frequency (Hz)", {type: "log"}), yaxis: ax("largest singular value (dB)")})];
};
