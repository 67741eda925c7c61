// Browser test of the `wobble reproduce` report (issue 20), in headless chromium
// (Debian's, driven by playwright-core, like browser.mjs): the page loads from file://
// with no request leaving the folder and none failing (every image, lazy ones made eager,
// decodes); each link of the disagreement table reaches its section; no horizontal
// overflow at 1280 and 400 px. Screenshots in out/report-*.png.
//
//   node report.mjs REPORT_DIR          (report.sh builds the binary, writes the report
//                                        and calls this)
import { chromium } from "playwright-core";
import { mkdtempSync, mkdirSync, rmSync, existsSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, dirname, resolve } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const out = join(here, "out");
mkdirSync(out, { recursive: true });
const dir = process.argv[2];
if (!dir || !existsSync(join(dir, "index.html"))) {
  console.error("usage: node report.mjs REPORT_DIR (a folder with index.html)");
  process.exit(2);
}
const base = pathToFileURL(resolve(dir)).href + "/";
const log = (...a) => console.log("report-e2e:", ...a);
const profile = mkdtempSync(join(tmpdir(), "wobble-report-e2e-"));
const problems = [];
let ctx;
try {
  ctx = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    viewport: { width: 1280, height: 900 },
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
      "--disable-component-update", "--disable-sync", "--no-first-run"],
  });
  const page = ctx.pages()[0] || (await ctx.newPage());
  page.on("console", (m) => { if (m.type() === "error") problems.push("console: " + m.text()); });
  page.on("pageerror", (e) => problems.push("page error: " + e.message));
  // net::ERR_ABORTED is a request the page itself cancelled (a lazy image still loading when
  // the next page.goto of the link checks navigates away: seen once in CI-like runs), not a
  // missing or unreadable file (net::ERR_FILE_NOT_FOUND, …), which stays a failure; every
  // image is checked to load above anyway
  page.on("requestfailed", (r) => {
    const why = r.failure()?.errorText;
    if (why !== "net::ERR_ABORTED") problems.push(`failed request: ${r.url()} (${why})`);
  });
  // offline: only files of the report folder may be read
  await page.route("**/*", (route) => {
    const u = route.request().url();
    if (!u.startsWith(base)) { problems.push("request outside the report: " + u); return route.abort(); }
    return route.continue();
  });
  await page.goto(base + "index.html", { waitUntil: "load" });
  // every image, the lazy ones too, must load and decode
  const images = await page.evaluate(async () => {
    const imgs = [...document.images];
    imgs.forEach((i) => { i.loading = "eager"; });
    await Promise.all(imgs.map((i) => i.decode().catch(() => {})));
    return { n: imgs.length, broken: imgs.filter((i) => !i.complete || i.naturalWidth === 0).map((i) => i.getAttribute("src")) };
  });
  images.broken.forEach((s) => problems.push("image does not load: " + s));
  log(`${images.n} images load`);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: join(out, "report-1280-top.png") });

  // the disagreement table's links reach their sections
  const links = await page.locator("#verdict a[href^='#']").evaluateAll((as) => as.map((a) => a.getAttribute("href")));
  if (links.length === 0) problems.push("no links in the verdict box");
  for (const [k, href] of links.entries()) {
    await page.goto(base + "index.html", { waitUntil: "load" });
    await page.locator(`#verdict a[href='${href}']`).first().click();
    const r = await page.evaluate((h) => {
      const el = document.getElementById(decodeURIComponent(h.slice(1)));
      return { hash: location.hash, tag: el ? el.tagName : null, top: el ? el.getBoundingClientRect().top : null };
    }, href);
    if (r.hash !== href) problems.push(`link ${href}: location is ${r.hash}`);
    if (r.tag !== "SECTION") problems.push(`link ${href}: target is ${r.tag}, not a section`);
    else if (Math.abs(r.top) > 2) problems.push(`link ${href}: section not scrolled into view (top ${r.top} px)`);
    if (k === 0) {
      // lazy images in view: wait until they are in before the screenshot
      await page.waitForFunction(() => [...document.images]
        .filter((i) => { const b = i.getBoundingClientRect(); return b.bottom > 0 && b.top < innerHeight; })
        .every((i) => i.complete && i.naturalWidth > 0), null, { timeout: 20000 });
      await page.screenshot({ path: join(out, "report-1280-first-disagreement.png") });
    }
  }
  log(`${links.length} disagreement links reach their sections`);

  // no horizontal overflow
  for (const w of [1280, 400]) {
    await page.setViewportSize({ width: w, height: 900 });
    await page.goto(base + "index.html", { waitUntil: "load" });
    const m = await page.evaluate(() => ({ sw: document.documentElement.scrollWidth, cw: document.documentElement.clientWidth }));
    if (m.sw > m.cw) problems.push(`horizontal overflow at ${w} px: page ${m.sw} px wide, viewport ${m.cw} px`);
    log(`${w} px: page ${m.sw} px wide, viewport ${m.cw} px`);
    if (w === 400) await page.screenshot({ path: join(out, "report-400-top.png") });
  }
} finally {
  if (ctx) await ctx.close();
  rmSync(profile, { recursive: true, force: true });
}
if (problems.length) {
  console.error(problems.join("\n"));
  process.exit(1);
}
log("ok; screenshots in", out);
