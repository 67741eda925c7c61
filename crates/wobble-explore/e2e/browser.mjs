// End-to-end test of `wobble explore` in headless chromium (Debian's, driven by
// playwright-core): load the page, drag the V slider, see the chart and the verdict
// change, click a stable point of the chart, see the simulation; the delay plane with its
// crossing curves and axis titles; no horizontal overflow at 1280 and 400 px; screenshots
// in out/.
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
  problems.length = 0;

  // 6. the delay plane (τ_P, τ_D): the button, the crossing curves with their direction
  //    ticks overlaid (the library's plane_curves, as the CLI's figure), the axis titles the
  //    metadata's labels, not the raw keys
  await page.goto(url + "?case=E.1");
  await page.waitForFunction(() => document.body.dataset.chartVersion && !window.__explore.busy());
  await page.click("#delay-plane");
  await page.waitForFunction(() => {
    const c = window.__explore.state.chart;
    return c && c.x.key === "tau_P" && c.y.key === "tau_D" && !window.__explore.busy();
  });
  const plane = await page.evaluate(() => {
    const c = window.__explore.state.chart;
    return {
      kinds: c.overlays.map((o) => o.kind), points: c.overlays.map((o) => o.points.length),
      pieces: c.overlays.reduce((n, o) => n + o.points.reduce((m, p, i, a) => m + (p && (i === 0 || !a[i - 1]) ? 1 : 0), 0), 0),
      axes: window.__explore.chartAxes(), series: window.__explore.chartSeries(),
      title: document.querySelector("#chart-title").textContent,
      legend: document.querySelector("#chart-legend").textContent,
    };
  });
  log("delay plane:", JSON.stringify({ kinds: [...new Set(plane.kinds)], curves: plane.kinds.filter((k) => k === "crossing").length, axes: plane.axes, title: plane.title }));
  assert.ok(plane.kinds.filter((k) => k === "crossing").length >= 2, "crossing curves drawn");
  assert.equal(plane.kinds.filter((k) => k === "crossing_tick").length, 1, "one overlay of ticks");
  assert.deepEqual(plane.axes, ["τ_P (s)", "τ_D (s)"]);
  assert.match(plane.title, /τ_P–τ_D plane/);
  // one series per unbroken piece of an overlay (the ticks each their own: a null between
  // them does not break a line in uPlot's facet mode)
  assert.equal(plane.series.length, plane.pieces, "one series per piece of an overlay");
  assert.ok(plane.pieces >= plane.kinds.length + 4, `the ticks apart: ${plane.pieces} pieces`);
  assert.ok(plane.legend.includes("crossing curve (Gu–Niculescu–Chen)") && plane.legend.includes("tick: side where that root pair is unstable"));
  await page.locator("#chart-area .card").first().screenshot({ path: join(out, "6-delay-plane.png") });
  // the M_max slider's label shows its unit whole (it was clipped)
  const mmax = await page.evaluate(() => {
    const l = document.querySelector("#param-M_max label"), u = l.querySelector(".unit");
    const a = l.getBoundingClientRect(), b = u.getBoundingClientRect();
    return { text: l.textContent, clipped: l.scrollWidth > l.clientWidth, inside: b.left >= a.left - 0.5 && b.right <= a.right + 0.5 && b.bottom <= a.bottom + 0.5 };
  });
  assert.deepEqual(mmax, { text: "M_max [N m]", clipped: false, inside: true }, JSON.stringify(mmax));
  await page.locator("#params").screenshot({ path: join(out, "7-parameters.png") });

  // 7. no horizontal overflow at 1280 and 400 px, with a chart, the verdict and a
  //    simulation on the page
  await page.click("#simulate");
  await page.waitForFunction(() => document.body.dataset.simVersion && !window.__explore.busy());
  for (const w of [1280, 400]) {
    await page.setViewportSize({ width: w, height: 1000 });
    await page.goto(page.url());
    await page.waitForFunction(() => document.body.dataset.chartVersion && document.body.dataset.simVersion && !window.__explore.busy());
    const m = await page.evaluate(() => ({ sw: document.documentElement.scrollWidth, cw: document.documentElement.clientWidth }));
    log(`${w} px: page ${m.sw} px wide, viewport ${m.cw} px`);
    assert.ok(m.sw <= m.cw, `horizontal overflow at ${w} px: page ${m.sw} px wide, viewport ${m.cw} px`);
    await page.screenshot({ path: join(out, `8-width-${w}.png`), fullPage: true });
  }
  assert.deepEqual(problems, [], "no console errors in the delay plane and the narrow page");
  log("PASS");
} finally {
  if (ctx) await ctx.close();
  proc.kill("SIGINT");
  rmSync(profile, { recursive: true, force: true });
}
