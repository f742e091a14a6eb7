// Renders ambsynth HTML reports in headless Chromium (playwright-core driving
// the Debian /usr/bin/chromium) and checks that every figure is drawn:
// each <div class="plot"> must hold a plotly figure (.main-svg) with at least
// one trace holding data, and the page must log no console or page errors.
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
