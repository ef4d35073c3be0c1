// The report site in a real browser: Debian's Chromium, headless, driven
// by playwright-core (no browser download). Usage:
//
//   node tests/browser/site.test.mjs SITE_DIR REPORT_JSON [--shots DIR]
//
// Every page of SITE_DIR (`caster report`'s output) is loaded from the
// file system, as a person opens it, and fails the test on:
//   - a console error or an uncaught exception;
//   - a broken link (an <a href>, <img src>, <script src> or stylesheet to
//     a local file that does not exist) or a resource from the internet;
//   - an empty table (a table without rows, or a row of empty cells);
//   - a number (`data-ptr`, the JSON pointer of its report.json field)
//     whose text is not the field's value to the digits shown;
// and, on the pages with a 3D replay, when Rerun's web viewer does not
// draw: the replay's screenshot must not be blank. The field page must
// show the field a number links to, and a table must sort when its
// heading is clicked. Exit 0 only if all hold; every failure is listed.
import { chromium } from "playwright-core";
import fs from "node:fs";
import path from "node:path";
import { pathToFileURL, fileURLToPath } from "node:url";

const args = process.argv.slice(2);
const shotsAt = args.indexOf("--shots");
const shots = shotsAt >= 0 ? args.splice(shotsAt, 2)[1] : null;
const [siteDir, reportPath] = args;
if (!siteDir || !reportPath) {
  console.error("usage: node site.test.mjs SITE_DIR REPORT_JSON [--shots DIR]");
  process.exit(2);
}
const site = path.resolve(siteDir);
const report = JSON.parse(fs.readFileSync(reportPath, "utf8"));
const executablePath = process.env.CASTER_CHROMIUM || "/usr/bin/chromium";

// How long the replay may take to draw (s): the viewer's 50 MB of Wasm is
// compiled and its scene drawn by SwiftShader on two cores (about 20 s
// measured); the bar is generous so a busy machine does not fail it.
const REPLAY_DRAW_TIMEOUT_S = 150;
// A blank canvas is one colour; the viewer's 3D view of the robot, the
// walls and the ground grid has thousands. Far below what it draws, far
// above a blank or a one-colour error panel.
const REPLAY_MIN_COLOURS = 200;

// The pages `--shots` photographs for docs/report.md (where they exist).
const SHOT_PAGES = ["index.html", "scenes.html", "figures.html", "subjects/dart.html",
  "scenes/freeroot-mu150-repeat-fig10-headon-harness.html"];

const failures = [];
const fail = (page, what) => failures.push(`${path.relative(site, page)}: ${what}`);

function htmlFiles(dir) {
  return fs.readdirSync(dir, { withFileTypes: true }).flatMap((e) => {
    const p = path.join(dir, e.name);
    if (e.isDirectory()) return htmlFiles(p);
    return e.name.endsWith(".html") ? [p] : [];
  }).sort();
}

function resolvePointer(ptr) {
  let v = report;
  for (const part of ptr.split("/").slice(1)) {
    if (v === null || v === undefined) return undefined;
    v = v[part.replace(/~1/g, "/").replace(/~0/g, "~")];
  }
  return v;
}

// Half a unit of the last digit the text shows (`11.2642` → 5e-5,
// `1.23e-4` → 5e-7).
function halfUnit(text) {
  const m = text.match(/^-?\d+(?:\.(\d+))?(?:e([-+]?\d+))?$/);
  if (!m) return null;
  const decimals = m[1] ? m[1].length : 0;
  const exponent = m[2] ? parseInt(m[2], 10) : 0;
  return 0.5 * 10 ** (exponent - decimals);
}

async function checkNumbers(page, file) {
  const numbers = await page.$$eval("[data-ptr]", (els) => els.map((e) => ({
    text: e.textContent.trim(), ptr: e.dataset.ptr, ref: e.dataset.refPtr || null,
    scale: parseFloat(e.dataset.scale || "1"),
  })));
  for (const n of numbers) {
    const a = resolvePointer(n.ptr);
    const b = n.ref ? resolvePointer(n.ref) : null;
    if (typeof a !== "number" || (n.ref && typeof b !== "number")) {
      fail(file, `${n.text} links to ${n.ptr}${n.ref ? " / " + n.ref : ""}, which is not a number in the report`);
      continue;
    }
    const expected = (n.ref ? (a - b) / b : a) * n.scale;
    const shown = parseFloat(n.text);
    const unit = halfUnit(n.text);
    if (unit === null || Math.abs(shown - expected) > unit * (1 + 1e-9) + 1e-12 * Math.abs(expected)) {
      fail(file, `shows ${n.text} for ${n.ptr}${n.ref ? " relative to " + n.ref : ""}, the report has ${expected}`);
    }
  }
  return numbers.length;
}

async function checkLinks(page, file) {
  const refs = await page.$$eval("a[href], img[src], script[src], link[href]", (els) =>
    els.map((e) => ({ tag: e.tagName, url: e.href || e.src })));
  for (const r of refs) {
    const u = new URL(r.url);
    if (u.protocol === "file:") {
      if (!fs.existsSync(fileURLToPath(u))) fail(file, `broken link: ${r.tag} ${r.url}`);
    } else if (r.tag !== "A") {
      fail(file, `a resource from outside the site: ${r.tag} ${r.url}`);
    }
  }
}

async function checkTables(page, file) {
  const tables = await page.$$eval("table", (ts) => ts.map((t) => ({
    rows: t.tBodies.length ? t.tBodies[0].rows.length : 0,
    emptyRows: Array.from(t.tBodies[0] ? t.tBodies[0].rows : []).filter((r) => r.textContent.trim() === "").length,
  })));
  tables.forEach((t, i) => {
    if (t.rows === 0) fail(file, `table ${i + 1} has no rows`);
    if (t.emptyRows > 0) fail(file, `table ${i + 1} has ${t.emptyRows} empty rows`);
  });
}

// Distinct colours of a PNG, decoded by the browser itself.
async function colours(page, png) {
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = "data:image/png;base64," + b64;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width; c.height = img.height;
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const seen = new Set();
    for (let i = 0; i < d.length; i += 4) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    return seen.size;
  }, png.toString("base64"));
}

async function checkReplay(page, file) {
  try {
    await page.waitForFunction(() => document.body.dataset.replay === "shown", null, { timeout: REPLAY_DRAW_TIMEOUT_S * 1000 });
  } catch {
    const state = await page.evaluate(() => document.body.dataset.replay);
    fail(file, `the replay never reached Rerun's viewer (state: ${state})`);
    return;
  }
  const view = await page.$("#replay");
  const deadline = Date.now() + REPLAY_DRAW_TIMEOUT_S * 1000;
  let n = 0;
  let png = null;
  while (Date.now() < deadline) {
    await page.waitForTimeout(5000);
    png = await view.screenshot();
    // The 3D view is the left part of the viewer's default layout.
    n = await colours(page, png);
    if (n >= REPLAY_MIN_COLOURS) break;
  }
  if (shots && png) fs.writeFileSync(path.join(shots, path.basename(file, ".html") + "-replay.png"), png);
  if (n < REPLAY_MIN_COLOURS) fail(file, `the replay looks blank: ${n} colours (at least ${REPLAY_MIN_COLOURS} expected)`);
  return n;
}

const browser = await chromium.launch({
  executablePath,
  args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
    "--disable-sync", "--no-first-run", "--enable-unsafe-swiftshader"],
});
const context = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
const page = await context.newPage();
let errors = [];
page.on("console", (m) => { if (m.type() === "error") errors.push(`console error: ${m.text().slice(0, 300)}`); });
page.on("pageerror", (e) => errors.push(`uncaught: ${e.message.slice(0, 300)}`));
page.on("requestfailed", (r) => errors.push(`request failed: ${r.url().slice(0, 200)} ${r.failure()?.errorText}`));

const files = htmlFiles(site);
let numbers = 0;
let replays = 0;
let firstPointer = null;
for (const file of files) {
  errors = [];
  await page.goto(pathToFileURL(file).href, { waitUntil: "load" });
  await checkLinks(page, file);
  await checkTables(page, file);
  numbers += await checkNumbers(page, file);
  if (!firstPointer) firstPointer = await page.$eval("[data-ptr]", (e) => e.dataset.ptr).catch(() => null);
  if (shots && SHOT_PAGES.includes(path.relative(site, file))) {
    await page.screenshot({ path: path.join(shots, path.relative(site, file).replace(/[\/]/g, "-").replace(/\.html$/, ".png")) });
  }
  if (await page.$("#replay")) {
    const n = await checkReplay(page, file);
    if (n) replays += 1;
  }
  for (const e of errors) fail(file, e);
}

// The field page shows the field a number links to.
if (firstPointer) {
  errors = [];
  const field = path.join(site, "field.html");
  await page.goto(pathToFileURL(field).href + "#" + firstPointer, { waitUntil: "load" });
  await page.waitForFunction(() => document.getElementById("value").textContent !== "…", null, { timeout: 10000 }).catch(() => {});
  const shown = await page.$eval("#value", (e) => e.textContent);
  if (shown !== JSON.stringify(resolvePointer(firstPointer))) {
    fail(field, `#${firstPointer} shows ${shown}, the report has ${JSON.stringify(resolvePointer(firstPointer))}`);
  }
  for (const e of errors) fail(field, e);
} else {
  failures.push("no page has a number linked to report.json");
}

// A table sorts when its heading is clicked.
{
  const scenes = path.join(site, "scenes.html");
  await page.goto(pathToFileURL(scenes).href, { waitUntil: "load" });
  await page.click("table.sortable thead th:nth-child(3)");
  const keys = await page.$$eval("table.sortable tbody tr td:nth-child(3)", (tds) => tds.map((t) => parseFloat(t.dataset.sort)));
  if (keys.length < 2 || keys.some((k, i) => i > 0 && keys[i - 1] > k)) fail(scenes, "the third column did not sort ascending on a click");
}

await browser.close();
console.log(`browser test: ${files.length} pages, ${numbers} numbers checked against ${reportPath}, ${replays} replays drawn`);
if (failures.length) {
  console.error(`${failures.length} failures:`);
  for (const f of failures.slice(0, 60)) console.error("  " + f);
  process.exit(1);
}
console.log("browser test: every page passed");
