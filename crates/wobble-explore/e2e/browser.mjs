// End-to-end test of `wobble explore` in headless chromium (Debian's, driven by
// playwright-core): load the page, drag the V slider, see the chart and the verdict
// change, click a stable point of the chart, see the simulation; screenshots in out/.
//
//   node browser.mjs /path/to/wobble        (run.sh builds the binary and calls this)
import { chromium } from "playwright-core";
import { spawn } from "node:child_process";
import { mkdtempSync, mkdirSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import assert from "node:assert/strict";

const here = dirname(fileURLToPath(import.meta.url));
const out = join(here, "out");
mkdirSync(out, { recursive: true });
const bin = process.argv[2];
if (!bin) { console.error("usage: node browser.mjs WOBBLE_BINARY"); process.exit(2); }

// the server on a free loopback port; its first line names the address
function startServer() {
  return new Promise((resolve, reject) => {
    const p = spawn(bin, ["explore", "--port", "0"], { stdio: ["ignore", "pipe", "inherit"] });
    let buf = "";
    const timer = setTimeout(() => reject(new Error("server did not start in 30 s")), 30000);
    p.stdout.on("data", (d) => {
      buf += d;
      const m = buf.match(/serving on (http:\/\/127\.0\.0\.1:\d+\/)/);
      if (m) { clearTimeout(timer); resolve({ proc: p, url: m[1] }); }
    });
    p.on("exit", (c) => reject(new Error(`server exited with ${c}`)));
  });
}

const log = (...a) => console.log("e2e:", ...a);
const { proc, url } = await startServer();
log("server at", url);
const profile = mkdtempSync(join(tmpdir(), "wobble-e2e-"));
let ctx;
try {
  ctx = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
    headless: true,
    viewport: { width: 1500, height: 1250 },
    args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
      "--disable-component-update", "--disable-sync", "--no-first-run"],
  });
  const page = ctx.pages()[0] || (await ctx.newPage());
  const problems = [];
  page.on("console", (m) => { if (m.type() === "error") problems.push("console: " + m.text()); });
  page.on("pageerror", (e) => problems.push("page error: " + e.message));
  // nothing may leave this machine: the page is self-contained
  await page.route("**/*", (route) => {
    const u = new URL(route.request().url());
    if (u.hostname !== "127.0.0.1") { problems.push("external request: " + u.href); return route.abort(); }
    return route.continue();
  });

  // 1. load E.1 (stable at V = 2 m/s) with the P–D chart around its stable domain
  await page.goto(url + "?case=E.1&x=P:0:90:180&y=D:-10:35:180");
  await page.waitForFunction(() => document.body.dataset.chartVersion && document.body.dataset.verdict);
  const v0 = await page.evaluate(() => document.body.dataset.verdict);
  assert.equal(v0, "asymptotically-stable", "E.1 is stable");
  const chart0 = await page.evaluate(() => JSON.stringify(window.__explore.state.chart.verdict));
  await page.screenshot({ path: join(out, "1-loaded.png"), fullPage: true });
  log("loaded: verdict", v0);

  // 2. drag the V slider from 2 to 3 m/s in 40 steps, as fast as the browser sends them:
  //    the requests are coalesced, and the page ends at the last value
  const before = await page.evaluate(() => ({ ...window.__explore.requests }));
  const slider = page.locator('input[type=range][data-key="V"]');
  for (let k = 1; k <= 40; k++) await slider.fill(String(2 + k / 40));
  await page.waitForFunction(() => {
    const s = window.__explore.state;
    return s.chart && s.stability && !window.__explore.busy() && s.params.V === 3 &&
      new URL(location.href).searchParams.get("V") === "3";
  });
  const after = await page.evaluate(() => ({ ...window.__explore.requests }));
  const sent = after.chart - before.chart;
  log(`40 slider moves → ${sent} chart requests, ${after.stability - before.stability} stability requests`);
  assert.ok(sent >= 1 && sent < 40, `coalesced: ${sent} chart requests for 40 moves`);
  const v1 = await page.evaluate(() => document.body.dataset.verdict);
  const chart1 = await page.evaluate(() => JSON.stringify(window.__explore.state.chart.verdict));
  assert.notEqual(v1, v0, "the verdict changes with V");
  assert.notEqual(chart1, chart0, "the chart changes with V");
  // the chart on screen is the one of the last V
  const lastChartV = await page.evaluate(() => window.__explore.state.chartParams.V);
  assert.equal(lastChartV, 3);
  await page.screenshot({ path: join(out, "2-after-V-slider.png"), fullPage: true });
  log("V = 3: verdict", v1);

  // 3. click the middle of the stable domain of the chart → a simulation of that point
  const target = await page.evaluate(() => window.__explore.stableCentre());
  assert.ok(target, "the chart at V = 3 has a stable domain");
  log("clicking stable cell at", JSON.stringify(target.value));
  const simBefore = await page.evaluate(() => window.__explore.applied.simulate);
  await page.mouse.click(target.client[0], target.client[1]);
  await page.waitForFunction((n) => window.__explore.applied.simulate > n && !window.__explore.busy(), simBefore);
  await page.waitForFunction(() => document.body.dataset.verdict === "asymptotically-stable");
  const sim = await page.evaluate(() => {
    const s = window.__explore.state;
    const phi = s.sim.samples.phi;
    const peak = Math.max(...phi.map(Math.abs));
    const tail = Math.max(...phi.slice(Math.floor(phi.length * 0.9)).map(Math.abs));
    return { ending: s.sim.summary.ending, peak, tail, P: s.params.P, D: s.params.D };
  });
  log("simulation:", JSON.stringify(sim));
  assert.equal(sim.ending, "completed");
  assert.ok(sim.tail < 0.2 * sim.peak, `a stable point's perturbation decays (${sim.tail} vs ${sim.peak})`);
  assert.ok(Math.abs(sim.P - target.value[0]) < 1 && Math.abs(sim.D - target.value[1]) < 1, "the clicked point is simulated");
  // play the animation for a moment
  await page.click("#play");
  await page.waitForTimeout(1500);
  await page.click("#play");
  const animT = await page.evaluate(() => Number(document.querySelector("#anim-t").value));
  assert.ok(animT > 0, "the animation advanced");
  await page.screenshot({ path: join(out, "3-simulated.png"), fullPage: true });
  await page.locator("#sim-area").screenshot({ path: join(out, "4-simulation-panel.png") });

  // 4. the link reproduces the view
  const link = page.url();
  const page2 = await ctx.newPage();
  await page2.goto(link);
  await page2.waitForFunction(() => document.body.dataset.chartVersion && document.body.dataset.verdict && document.body.dataset.simVersion);
  const same = await page2.evaluate(() => ({ v: document.body.dataset.verdict, P: window.__explore.state.params.P, V: window.__explore.state.params.V }));
  assert.deepEqual(same, { v: "asymptotically-stable", P: sim.P, V: 3 });
  await page2.close();

  assert.deepEqual(problems, [], "no console errors, no external requests");
  // 5. a bad value shows the server's one-line message (and the browser logs the 400s)
  await page.fill('input[type=number][data-key="a"]', "0.9");
  await page.waitForFunction(() => !document.querySelector("#error").hidden);
  const err = await page.textContent("#error");
  assert.match(err, /\|a\| ≤ l/);
  assert.ok(await page.locator("#param-a.invalid").count(), "the field named in the message is marked");
  log("bad input message:", err);
  await page.screenshot({ path: join(out, "5-bad-input.png") });

  assert.ok(problems.every((p) => p.includes("status of 400")), problems.join("\n"));
  log("PASS");
} finally {
  if (ctx) await ctx.close();
  proc.kill("SIGINT");
  rmSync(profile, { recursive: true, force: true });
}
