// Bounded load test of `wobble explore` on loopback: C concurrent clients (default 50)
// for T seconds (default 20), each sending requests one after another as the page does
// (stability, 200 × 200 P–D charts, 20 s simulations at varied parameters). Reports
// errors, p50/p99 latency per endpoint and the server's resident memory over the run.
//
//   node load.mjs WOBBLE_BINARY [CLIENTS] [SECONDS]
import { spawn } from "node:child_process";
import { readFileSync } from "node:fs";

const [bin, clients = "50", seconds = "20"] = process.argv.slice(2);
if (!bin) { console.error("usage: node load.mjs WOBBLE_BINARY [CLIENTS] [SECONDS]"); process.exit(2); }
const C = Number(clients), T = Number(seconds);

const server = await new Promise((resolve, reject) => {
  const p = spawn(bin, ["explore", "--port", "0"], { stdio: ["ignore", "pipe", "inherit"] });
  let buf = "";
  p.stdout.on("data", (d) => { buf += d; const m = buf.match(/serving on (http:\/\/127\.0\.0\.1:\d+\/)/); if (m) resolve({ p, url: m[1] }); });
  p.on("exit", (c) => reject(new Error(`server exited with ${c}`)));
});
const rss = () => { const m = readFileSync(`/proc/${server.p.pid}/status`, "utf8").match(/VmRSS:\s+(\d+) kB/); return m ? Number(m[1]) / 1024 : NaN; };

const kinds = [
  ["stability", 4, (i) => `api/stability?case=E.1&V=${(1 + (i % 50) * 0.06).toFixed(2)}`],
  ["simulate", 4, (i) => `api/simulate?case=E.1&t_end=20&samples=1001&P=${40 + (i % 40)}`],
  ["chart", 2, (i) => `api/chart?case=E.1&V=${(1.5 + (i % 30) * 0.05).toFixed(2)}&x=P:0:150:200&y=D:-20:60:200`],
];
const deck = kinds.flatMap(([k, w, f]) => Array(w).fill([k, f]));
const lat = Object.fromEntries(kinds.map(([k]) => [k, []]));
const errors = [];
const mem = [rss()];
const memTimer = setInterval(() => mem.push(rss()), 1000);
const t0 = performance.now(), end = t0 + T * 1000;
let n = 0;
async function client(id) {
  let i = id;
  while (performance.now() < end) {
    const [kind, f] = deck[i % deck.length];
    const url = server.url + f(i * 7 + id);
    i++;
    const s = performance.now();
    try {
      const r = await fetch(url);
      const body = await r.arrayBuffer();
      if (!r.ok) errors.push(`${r.status} ${kind}: ${Buffer.from(body).toString().slice(0, 200)}`);
      else lat[kind].push(performance.now() - s);
    } catch (e) { errors.push(`${kind}: ${e}`); }
    n++;
  }
}
await Promise.all(Array.from({ length: C }, (_, k) => client(k)));
clearInterval(memTimer);
mem.push(rss());
const wall = (performance.now() - t0) / 1000;
const q = (a, p) => { const s = [...a].sort((x, y) => x - y); return s.length ? s[Math.min(s.length - 1, Math.floor(p * s.length))] : NaN; };
console.log(`load: ${C} clients, ${wall.toFixed(1)} s, ${n} requests (${(n / wall).toFixed(1)}/s), ${errors.length} errors`);
for (const [k, a] of Object.entries(lat)) console.log(`load: ${k.padEnd(9)} n = ${String(a.length).padStart(5)}  p50 = ${q(a, 0.5).toFixed(1)} ms  p99 = ${q(a, 0.99).toFixed(1)} ms  max = ${Math.max(...a).toFixed(1)} ms`);
const all = Object.values(lat).flat();
console.log(`load: all       p50 = ${q(all, 0.5).toFixed(1)} ms  p99 = ${q(all, 0.99).toFixed(1)} ms`);
console.log(`load: server RSS MiB each second: ${mem.map((m) => m.toFixed(0)).join(" ")}`);
console.log(`load: server RSS MiB: start ${mem[0].toFixed(1)}, after 2 s ${mem[Math.min(2, mem.length - 1)].toFixed(1)}, end ${mem[mem.length - 1].toFixed(1)}, max ${Math.max(...mem).toFixed(1)}`);
server.p.kill("SIGINT");
if (errors.length) { console.log(errors.slice(0, 10).join("\n")); process.exit(1); }
