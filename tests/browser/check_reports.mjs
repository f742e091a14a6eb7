// Renders ambsynth HTML reports in headless Chromium (playwright-core driving
// the Debian /usr/bin/chromium) and checks that every figure is drawn:
// each <div class="plot"> must hold a plotly figure (.main-svg) with at least
// one trace holding data, and the page must log no console or page errors.
// Then what makes each figure readable: the stability map's colours against
// its own candidates, waterfall stems not flattened by one outlier, the
// closed-loop Campbell's crossing markers and hidden controller poles, the
// root locus zoomed past the sensor poles, the Nyquist critical point in
// view, and every table with a figure drawn.
//
//   node tests/browser/check_reports.mjs --artifacts DIR [--docs-shot PNG] REPORT.html...
//
// Saves a full-page screenshot of each report to DIR/<name>.png and a
// viewport-sized one (1280 x 900, scrolled to the Campbell section) of the
// first report to DIR/<name>-viewport.png (and to --docs-shot, e.g.
// docs/report.png, when given). Exit code 1 naming the figure on failure.
import { chromium } from "playwright-core";
import fs from "node:fs";
import path from "node:path";
import { pathToFileURL } from "node:url";

const args = process.argv.slice(2);
let artifacts = "test-artifacts", docsShot = null;
const files = [];
for (let i = 0; i < args.length; ++i) {
  if (args[i] === "--artifacts") artifacts = args[++i];
  else if (args[i] === "--docs-shot") docsShot = args[++i];
  else files.push(args[i]);
}
if (!files.length) {
  console.error("usage: check_reports.mjs --artifacts DIR [--docs-shot PNG] REPORT.html...");
  process.exit(2);
}
fs.mkdirSync(artifacts, { recursive: true });

const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: ["--no-sandbox"] });
let failures = 0;
try {
  for (const [index, file] of files.entries()) {
    // report.html is named by its run directory, other pages by their file.
    const stem = path.basename(file, ".html");
    const name = stem === "report" ? path.basename(path.dirname(path.resolve(file))) + "-report" : stem;
    const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
    const errors = [];
    page.on("console", (m) => { if (m.type() === "error") errors.push("console: " + m.text()); });
    page.on("pageerror", (e) => errors.push("page error: " + e.message));
    page.on("requestfailed", (r) => errors.push("request failed: " + r.url()));
    await page.goto(pathToFileURL(path.resolve(file)).href, { waitUntil: "load" });
    const ids = await page.$$eval("div.plot", (divs) => divs.map((d) => d.id));
    const bad = [];
    for (const id of ids) {
      try {
        await page.waitForFunction((id) => {
          const d = document.getElementById(id);
          if (!d || !d.querySelector(".main-svg") || !d._fullData || d._fullData.length === 0) return false;
          return d._fullData.some((t) => (t.x && t.x.length > 0) || (t.z && t.z.length > 0));
        }, id, { timeout: 20000 });
      } catch (e) {
        bad.push(id);
      }
    }
    // The stability map's colours, against its own candidates: the colour
    // plotly draws for the most stable candidate is blue, for the least
    // stable red (a reversed scale once drew stable red under a caption that
    // said blue).
    const colours = await page.evaluate(() => {
      const d = document.getElementById("plot-stability-map");
      if (!d || !d._fullData) return null;
      const t = d._fullData.find((x) => x.type === "heatmap");
      if (!t) return null;
      let cs = t.colorscale.map(([p, c]) => [p, c]);
      if (t.reversescale) cs = cs.map(([p, c]) => [1 - p, c]).reverse();
      const rgb = (c) => {
        const m = /^#([0-9a-f]{2})([0-9a-f]{2})([0-9a-f]{2})$/i.exec(c);
        if (m) return [1, 2, 3].map((i) => parseInt(m[i], 16));
        return c.match(/[\d.]+/g).slice(0, 3).map(Number);
      };
      const at = (z) => {  // linear between the stops, as plotly draws it
        const u = Math.min(1, Math.max(0, (z - t.zmin) / (t.zmax - t.zmin)));
        for (let k = 1; k < cs.length; ++k)
          if (u <= cs[k][0]) {
            const w = (u - cs[k - 1][0]) / (cs[k][0] - cs[k - 1][0]);
            const a = rgb(cs[k - 1][1]), b = rgb(cs[k][1]);
            return a.map((v, i) => Math.round(v + w * (b[i] - v)));
          }
        return rgb(cs[cs.length - 1][1]);
      };
      const z = t.z.flat().filter((v) => v !== null);
      const lo = Math.min(...z), hi = Math.max(...z);
      return { lo, hi, stable: at(lo), unstable: at(hi) };
    });
    if (colours) {
      const blue = (c) => c[2] > c[0] + 40, red = (c) => c[0] > c[2] + 40;
      if (!(colours.lo < 0 && blue(colours.stable)))
        errors.push(`stability map: the most stable candidate (${colours.lo} 1/s) is drawn rgb(${colours.stable}), not blue`);
      if (!(colours.hi > 0 && red(colours.unstable)))
        errors.push(`stability map: the least stable candidate (${colours.hi} 1/s) is drawn rgb(${colours.unstable}), not red`);
    }
    // Figure by figure, what makes each readable (every check applies where
    // the figure is in the page):
    const readable = await page.evaluate(() => {
      const out = [];
      const fig = (id) => { const d = document.getElementById(id); return d && d._fullData ? d : null; };
      const trace = (d, name) => d._fullData.find((t) => t.name === name);
      const finite = (v) => (v || []).filter((x) => x !== null && Number.isFinite(x));
      // Waterfall: one resonance must not flatten the other stems. Stems are
      // (base, top, gap) triples of the "... spectra" trace; the median stem
      // of the axis shown is at least 5 % of its tallest (linear stems with
      // the largest line 20x the median are where the report switches to
      // logarithmic ones; the flywheel's log stems give about 11 %).
      const w = fig("plot-waterfall");
      if (w) {
        const t = w._fullData.find((x) => x.name && x.name.endsWith(" spectra") && x.visible === true);
        const h = [];
        for (let k = 0; t && k + 1 < t.y.length; k += 3) h.push(t.y[k + 1] - t.y[k]);
        const pos = h.filter((v) => v > 0).sort((a, b) => a - b);
        if (pos.length < 3) out.push("waterfall: fewer than 3 stems drawn");
        else {
          const med = pos[Math.floor(pos.length / 2)], max = pos[pos.length - 1];
          if (med < 0.05 * max) out.push(`waterfall: the median stem is ${(100 * med / max).toFixed(1)} % of the tallest (one outlier sets the scale)`);
        }
      }
      // Closed-loop Campbell: crossing markers drawn; controller, sensor and
      // coil poles off until asked for; the view on the controller's band.
      const c = fig("plot-campbell-closed");
      if (c) {
        // Crossings need a speed range (a loop analysed at one speed, a
        // non-spinning beam at rest, has none to show).
        const speeds = new Set(c._fullData.filter((t) => t.name && t.name.endsWith(" whirl")).flatMap((t) => finite(t.x)));
        const x = trace(c, "crossings (closed loop)");
        if (speeds.size > 1 && (!x || finite(x.x).length === 0)) out.push("closed-loop Campbell: no crossing markers");
        const p = trace(c, "controller, sensor and coil poles");
        if (p && p.visible !== "legendonly") out.push("closed-loop Campbell: controller poles shown by default");
        const ys = c._fullData.filter((t) => t.visible === true && t.name && t.name.endsWith(" whirl")).flatMap((t) => finite(t.y));
        const top = c._fullLayout.yaxis.range[1];
        if (ys.length && ys.filter((y) => y <= top).length === 0) out.push("closed-loop Campbell: no structural mode in view");
      }
      // Root locus: zoomed on the lightly damped poles (left edge right of the
      // far-left sensor and coil poles) and showing the rightmost pole.
      const r = fig("plot-root-locus");
      if (r) {
        const re = finite(r._fullData[0].x);
        const [x0, x1] = r._fullLayout.xaxis.range;
        const lo = Math.min(...re), hi = Math.max(...re);
        if (lo < -1e4 && !(x0 > lo)) out.push(`root locus: not zoomed (view from ${x0} 1/s, poles from ${lo} 1/s)`);
        if (!(x1 >= hi)) out.push(`root locus: the rightmost pole (${hi} 1/s) is out of view (to ${x1})`);
      }
      // Nyquist: the critical point -1 in view and marked.
      const n = fig("plot-nyquist");
      if (n) {
        const [x0, x1] = n._fullLayout.xaxis.range, [y0, y1] = n._fullLayout.yaxis.range;
        if (!trace(n, "-1") || !(x0 < -1 && x1 > -1 && y0 < 0 && y1 > 0)) out.push("Nyquist: the critical point -1 is not marked in view");
      }
      return out;
    });
    errors.push(...readable);
    // Every table a run writes that has a figure is drawn (loop_gain.csv and
    // compliance.csv were once written and never drawn), and the key results
    // say what they are.
    const dir = path.dirname(path.resolve(file));
    const drawn = {
      "loop_gain.csv": ["plot-loop-gain", "plot-nyquist"], "compliance.csv": ["plot-compliance"],
      "frequency_response.csv": ["plot-frequency-response"], "waterfall.csv": ["plot-waterfall"],
      "root_locus.csv": ["plot-root-locus"], "sensitivity.csv": ["plot-sensitivity"],
      "stability_map.csv": ["plot-stability-map"], "voltage_margin.csv": ["plot-voltage-margin"],
      "displacement_margin.csv": ["plot-displacement"], "bode_controller.csv": ["plot-bode-controller"],
    };
    if (stem === "report")
      for (const [csv, want] of Object.entries(drawn))
        if (fs.existsSync(path.join(dir, csv)))
          for (const id of want) if (!ids.includes(id)) errors.push(`${csv} is written but figure ${id} is not in the report`);
    const text = await page.evaluate(() => document.body.innerText);
    if (stem === "report" && fs.existsSync(path.join(dir, "critical_speeds.csv")) && !text.includes("critical speeds (open loop"))
      errors.push("key results: critical speeds not labelled open loop");
    if (stem === "report" && fs.existsSync(path.join(dir, "loop_gain.csv")) && !/phase margin/.test(text))
      errors.push("loop gain written but no phase margin in the page");
    // Requests outside file:// would mean the report is not self-contained.
    const external = await page.evaluate(() =>
      performance.getEntriesByType("resource").map((r) => r.name).filter((u) => !u.startsWith("file:") && !u.startsWith("data:")));
    for (const u of external) errors.push("network request: " + u);
    await page.screenshot({ path: path.join(artifacts, name + ".png"), fullPage: true });
    if (index === 0) {
      await page.evaluate(() => {
        const s = document.getElementById("sec-campbell") || document.body;
        window.scrollTo(0, s.getBoundingClientRect().top + window.scrollY - 8);
      });
      const shot = path.join(artifacts, name + "-viewport.png");
      await page.screenshot({ path: shot });
      if (docsShot) fs.copyFileSync(shot, docsShot);
    }
    if (ids.length === 0) bad.push("(no div.plot at all)");
    for (const id of bad) console.error(`FAIL ${file}: figure ${id} did not render a plotly figure with data`);
    for (const e of errors) console.error(`FAIL ${file}: ${e}`);
    if (!bad.length && !errors.length) console.log(`ok ${file}: ${ids.length} figures (${ids.join(", ")})`);
    failures += bad.length + errors.length;
    await page.close();
  }
} finally {
  await browser.close();
}
process.exit(failures ? 1 : 0);
