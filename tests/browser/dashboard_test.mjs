// `lazo dashboard` in a real browser: Debian's headless Chromium, driven over the DevTools
// protocol by cdp.mjs (Node.js alone, nothing from npm). Run by ctest through run_browser_test.cmake:
//   node dashboard_test.mjs sim  --lazo BIN --out DIR [--screenshot PNG]
//   node dashboard_test.mjs port --lazo BIN --out DIR
// (--chromium PATH: another Chromium than /usr/bin/chromium)
// sim: the page loads, receives and draws samples, its per-edge metrics equal `lazo hil`'s for
//      the same run, a gain change typed into the page reaches the firmware (acknowledged, and
//      the telemetry after it is what `lazo hil` and the host-native `lazo sim` predict with the
//      same command sent in the same sample period), the end of the simulator is shown and the
//      simulator restarted, and the CSV holds both runs.
// port: the dashboard on a pty (`lazo hil --pty`): waits for it, records it, shows it lost when
//      it goes away and reconnects when it comes back, the CSV holding both.
import { spawn, execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import cdp from "./cdp.mjs";

const CHROMIUM = process.argv.includes("--chromium")
  ? process.argv[process.argv.indexOf("--chromium") + 1] : "/usr/bin/chromium";
const CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu",
  "--disable-background-networking", "--disable-component-update", "--disable-sync",
  "--no-first-run"];
const PACE = 5;

// ---- arguments and checks -------------------------------------------------------------------
const args = process.argv.slice(2);
const mode = args[0];
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const lazo = option("--lazo");
const out = option("--out");
const screenshotPath = option("--screenshot");
let passed = 0, failed = 0;
const figures = {};

function check(ok, what, detail) {
  if (ok) {
    ++passed;
    console.log(`ok    ${what}${detail ? ": " + detail : ""}`);
  } else {
    ++failed;
    console.log(`FAIL  ${what}${detail ? ": " + detail : ""}`);
  }
  return ok;
}

function fatal(message) {
  console.log(`FAIL  ${message}`);
  console.log(`0 passed, ${failed + 1} failed`);
  process.exit(1);
}

// ---- processes ------------------------------------------------------------------------------
const children = [];
function start(name, argv) {
  const child = spawn(lazo, argv, { stdio: ["ignore", "pipe", "pipe"] });
  const p = { name, child, stdout: "", stderr: "", exited: null };
  child.stdout.on("data", (d) => { p.stdout += d; });
  child.stderr.on("data", (d) => { p.stderr += d; });
  p.exit = new Promise((resolve) => child.on("exit", (code, signal) => {
    p.exited = { code, signal };
    resolve(p.exited);
  }));
  children.push(p);
  return p;
}

async function waitFor(what, predicate, timeoutMs) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    const v = predicate();
    if (v) return v;
    if (Date.now() > end) throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 50));
  }
}

async function dashboardUrl(p) {
  const m = await waitFor("the dashboard's URL on stderr", () =>
    /open (http:\/\/127\.0\.0\.1:\d+)/.exec(p.stderr) || (p.exited && "exited"), 20000);
  if (m === "exited") throw new Error(`lazo dashboard exited: ${p.stderr}`);
  return m[1];
}

async function stop(p) {
  if (!p.exited) p.child.kill("SIGINT");
  const timer = setTimeout(() => p.child.kill("SIGKILL"), 10000);
  const r = await p.exit;
  clearTimeout(timer);
  return r;
}

function run(argv) {
  return execFileSync(lazo, argv, { encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] });
}

// A CSV's "# ..." lines (a board's recording names the controller it ran there), header, rows.
function readCsv(file) {
  const all = fs.readFileSync(file, "utf8").trim().split("\n");
  const comments = all.filter((l) => l.startsWith("#"));
  const lines = all.filter((l) => !l.startsWith("#"));
  const header = lines.shift();
  return { comments, header, rows: lines.map((l) => l.split(",").map(Number)) };
}

// ---- the browser ----------------------------------------------------------------------------
// Chromium first (its first start with a fresh profile takes seconds), then the dashboard.
async function launchBrowser() {
  const profile = fs.mkdtempSync(path.join(out, "chromium-profile-"));
  profiles.push(profile);
  const browser = await cdp.launch({
    executablePath: CHROMIUM, headless: true, userDataDir: profile, args: CHROMIUM_FLAGS,
    defaultViewport: { width: 1440, height: 960 }
  });
  const page = await browser.newPage();
  currentPage = page;
  const pageErrors = [];
  page.on("pageerror", (e) => pageErrors.push(String(e)));
  page.on("console", (m) => {
    if (m.type() === "error" && !/favicon/.test(m.location().url || "")) pageErrors.push(m.text());
  });
  return { browser, page, pageErrors };
}

const lazoState = (page, fn, arg) => page.evaluate(fn, arg);
let currentPage = null;  // for the diagnostics of a failure
const profiles = [];     // fresh Chromium profiles, removed at the end

async function pageDiagnostics() {
  if (!currentPage) return;
  try {
    const d = await currentPage.evaluate(() => JSON.stringify({
      status: window.lazo.status, statusHistory: window.lazo.statusHistory,
      commands: window.lazo.commands, errors: window.lazo.errors,
      lastReply: document.getElementById("last-reply").textContent,
      samplesReceived: window.lazo.samplesReceived, samplesDrawn: window.lazo.samplesDrawn,
      last: window.lazo.last }));
    console.log(`      page state: ${d}`);
  } catch (e) {
    console.log(`      page state unavailable: ${e}`);
  }
}

// ---- sim: the simulated UNO -----------------------------------------------------------------
async function simTest() {
  // s simulated per run (12 s of wall time at pace 5): edges every 6 s. Long enough for a page on
  // a busy machine to load, take the gain change and see its effect within the first run.
  const duration = 60;
  const changeAt = 8.0;  // s: the gain change, after two edges
  const gain = "2.4", zero = "0.9594";
  const csv = path.join(out, "dashboard-sim.csv");
  const { browser, page, pageErrors } = await launchBrowser();
  const dash = start("dashboard", ["dashboard", "--sim", "--pace", String(PACE), "--listen",
    "127.0.0.1:0", "--duration", String(duration), "--csv", csv]);
  try {
    const url = await dashboardUrl(dash);
    check(/open http:\/\/127\.0\.0\.1:\d+/.test(dash.stderr), "the URL is printed on stderr", url);
    await page.goto(url, { waitUntil: "load" });
    await page.waitForFunction(() => window.lazo.hellos >= 1 && window.lazo.samplesDrawn >= 10,
                               { timeout: 20000 });
    const first = await lazoState(page, () => window.lazo.status);
    if (first.connections !== 1) throw new Error(`the page came too late: ${JSON.stringify(first)}`);
    check(true, "the page loads and draws its first samples");
    await page.waitForFunction(() => document.getElementById("pi-k").textContent !== "–",
                               { timeout: 10000 });
    const shownK = await page.$eval("#pi-k", (e) => e.textContent);
    check(/^\d\.\d{4}$/.test(shownK), "the controller from the board's reply lines (\"?\" at connect)",
          `K ${shownK}, z0 ${await page.$eval("#pi-z", (e) => e.textContent)}, aw ${await page.$eval("#pi-aw", (e) => e.textContent)}`);

    // A gain change, typed into the form and clicked.
    await page.waitForFunction((t) => window.lazo.last && window.lazo.last.t >= t,
                               { timeout: 30000 }, changeAt);
    for (const [id, text] of [["#gain-k", gain], ["#gain-z", zero]]) {
      await page.click(id, { clickCount: 3 });
      await page.keyboard.press("Backspace");
      await page.type(id, text);
    }
    await page.click("#gain-send");
    const command = await (await page.waitForFunction(() => Object.values(window.lazo.commands)
      .find((c) => c.text.startsWith("k ") && !["sent", "queued"].includes(c.state)),
      { timeout: 15000 })).jsonValue();
    check(command.text === `k ${gain} ${zero}`, "the page sends what was typed", command.text);
    if (!(command.t_reply < duration - 6)) {
      throw new Error(`the page took the gain change too late in the run: ${JSON.stringify(command)}`);
    }
    // The firmware holds K z0 in Q15 (firmware/core/signal_format.hpp): z0 comes back to 1e-4.
    const z = /^#ok pi k=2\.4000 z=(\d\.\d{5}) aw=none$/.exec(command.reply);
    check(command.state === "ok" && z && Math.abs(Number(z[1]) - Number(zero)) < 1e-4,
          "the board acknowledges the gain change", `${command.reply} at t = ${command.t_reply.toFixed(3)} s`);
    const lastReply = await page.$eval("#last-reply", (e) => e.textContent);
    check(lastReply.includes(command.reply), "the page shows the acknowledgement", lastReply);
    // The next sample after the acknowledgement is drawn, and it is at most one sample later.
    await page.waitForFunction((id) => window.lazo.samplesDrawn > window.lazo.replySamples[id],
                               { timeout: 5000 }, command.id);
    const after = await lazoState(page, (id) => window.lazo.times[window.lazo.replySamples[id]],
                                  command.id);
    check(after > command.t_reply && after - command.t_reply <= 0.1 + 1e-9,
          "the plot draws the sample after the acknowledgement within one sample",
          `sample at ${after.toFixed(3)} s, ${((after - command.t_reply) * 1000).toFixed(0)} ms after it`);
    await page.waitForFunction(() => document.getElementById("pi-k").textContent === "2.4000",
                               { timeout: 5000 });
    check(true, "the controller panel shows the new gain", "K 2.4000");

    if (screenshotPath) {
      await page.waitForFunction((t) => window.lazo.last.t >= t, { timeout: 30000 }, duration - 1.5);
      await page.screenshot({ path: screenshotPath, fullPage: true });
      console.log(`      screenshot ${screenshotPath}`);
    }

    // The simulator's end is shown, and it comes back: the recording goes on.
    await page.waitForFunction(() => window.lazo.statusHistory.some((s) => s.state === "lost") &&
      window.lazo.status.state === "connected" && window.lazo.status.connections >= 2,
    { timeout: 30000 });
    const history = await lazoState(page, () => window.lazo.statusHistory);
    const lost = history.find((s) => s.state === "lost");
    check(!!lost && /ended/.test(lost.text), "the page shows the simulator's end", lost && lost.text);
    check(true, "and the restarted simulator (connection 2)");
    const received1 = await lazoState(page, () => window.lazo.samplesReceived);
    await page.waitForFunction((n) => window.lazo.samplesReceived >= n + 20, { timeout: 15000 },
                               received1);
    const shot = path.join(out, "dashboard-sim.png");
    await page.screenshot({ path: shot, fullPage: true });
    const drawn = await lazoState(page, () => window.lazo.samplesDrawn);
    figures.samplesDrawn = drawn;
    check(drawn >= 600, "the page received and drew at least 600 samples", `${drawn} drawn`);

    // The edges the page shows, as text.
    const shown = (await page.$$eval("#edges tr", (rows) => rows.map((r) => {
      const cell = (f) => r.querySelector(`[data-field="${f}"]`).textContent;
      return { connection: Number(r.dataset.connection), t: cell("t"), edge: cell("edge"),
               final: cell("final"), settling: cell("settling"), overshoot: cell("overshoot"),
               bound: cell("bound"), ratio: cell("ratio"), cut: r.classList.contains("cut"),
               title: r.title };
    }))).sort((a, b) => a.connection - b.connection || Number(a.t) - Number(b.t));  // newest first
    check(pageErrors.length === 0, "no errors in the page's console", pageErrors.join("; "));
    await browser.close();
    const exit = await stop(dash);
    check(exit.code === 0, "Ctrl-C ends the dashboard cleanly", `exit ${exit.code} ${exit.signal || ""}`);
    check(/wrote .*dashboard-sim\.csv: \d+ samples, \d+ connection/.test(dash.stderr),
          "it says where the recording is", dash.stderr.trim().split("\n").pop());

    // The same run in `lazo hil`, with the same command sent in the sample period in which the
    // board took it. Replies leave right after a sample's telemetry line, so the acknowledgement
    // began in the period the command ran in (it came while that period's line was going out)
    // or in the next one (it came later in the period); simavr's UART sends a byte in 96/84 ms.
    // Both candidates are run, and the one whose telemetry is the dashboard's is the prediction.
    const ackStart = command.t_reply - (command.reply.length + 2) * (0.096 / 84);
    const ackPeriod = Math.floor(ackStart / 0.1 + 1e-9);
    const dashRun = readCsv(csv).rows.filter((r) => r[0] < duration);
    let period = ackPeriod, send = "", hilJson = null, best = Infinity;
    for (const p of [ackPeriod, ackPeriod - 1]) {
      const at = (p * 0.1 + 0.03).toFixed(3);  // after that period's telemetry line
      const candidate = `${at}:k ${gain} ${zero}\\n`;
      const json = JSON.parse(run(["hil", "--duration", String(duration), "--send", candidate,
        "--no-compare", "--no-plot", "--json", "--csv", path.join(out, `hil-${p}.csv`),
        "--lines", path.join(out, `hil-${p}.txt`)]));
      const rows = readCsv(path.join(out, `hil-${p}.csv`)).rows;
      let misses = 0;
      for (let i = 0; i < Math.min(rows.length, dashRun.length); ++i) {
        if (Math.abs(rows[i][3] - dashRun[i][3]) > 0.0201) ++misses;
      }
      if (misses < best) {
        best = misses;
        period = p;
        send = candidate;
        hilJson = json;
      }
    }
    fs.copyFileSync(path.join(out, `hil-${period}.csv`), path.join(out, "hil.csv"));
    fs.copyFileSync(path.join(out, `hil-${period}.txt`), path.join(out, "hil.txt"));
    console.log(`      acknowledged at ${command.t_reply.toFixed(4)} s (sample period ${ackPeriod}): ` +
                `the command ran in period ${period}, the prediction sends it at ${send.split(":")[0]} s`);
    run(["sim", "--duration", String(duration), "--send", send, "--no-plot", "--json", "--csv",
      path.join(out, "host.csv"), "--lines", path.join(out, "host.txt")]);
    run(["sim", "--duration", String(duration), "--no-plot", "--json", "--csv",
      path.join(out, "host-unchanged.csv"), "--lines", path.join(out, "host-unchanged.txt")]);

    // Edges: the page's (first run) against `lazo hil`'s.
    const page1 = shown.filter((e) => e.connection === 1);
    // The engine on hil's telemetry lines: the page's basis (hil's own table is on the plant's
    // samples).
    const hilEdges = hilJson.telemetry_edges;
    check(page1.length === hilEdges.length && page1.length >= 5,
          "the page shows as many edges as lazo hil finds", `${page1.length} and ${hilEdges.length}`);
    let worst = { t: 0, final: 0, settling: 0, overshoot: 0, bound: 0 };
    let agree = true;
    const bounds = {};
    for (let i = 0; i < Math.min(page1.length, hilEdges.length); ++i) {
      const p = page1[i], h = hilEdges[i];
      const key = `${h.from.toFixed(2)}:${h.to.toFixed(2)}`;
      if (!(key in bounds)) {
        bounds[key] = JSON.parse(run(["model", "--time-optimal", "--edge", key, "--json"]))
          .edges[0].bound_s;
      }
      const dt = Math.abs(Number(p.t) - h.t);
      const dFinal = Math.abs(parseFloat(p.final) - h.final_value);
      const bothUnsettled = p.settling === "never" && h.settling_time === null;
      // The edge the gain change fell into is the commands', not the controller's: not scored.
      const next = i + 1 < hilEdges.length ? hilEdges[i + 1].t : Infinity;
      // A reply within a sample of an edge's first sample started it; within a sample of the
      // next edge's, it ended this one, which then counts only if it held the band for 1 s.
      const t2 = next === Infinity ? h.t + 6 : next;
      const during = command.t_reply > h.t + 0.1 && command.t_reply <= t2 - 0.1;
      const endedBy = command.t_reply > t2 - 0.1 && command.t_reply <= t2 + 0.1;
      const heldBand = h.settling_time !== null && t2 - h.t - h.settling_time >= 1.0;
      const commanded = during || (endedBy && !heldBand);
      // Nor one that starts away from rest (the bound's assumption), by more than 10 % of its
      // step: the output before the edge is the previous edge's final value.
      const notAtRest = i > 0 &&
        Math.abs(hilEdges[i - 1].final_value - h.from) > 0.1 * Math.abs(h.to - h.from);
      const disturbed = commanded || notAtRest;
      const dSettling = bothUnsettled ? 0 : Math.abs(parseFloat(p.settling) - h.settling_time);
      const overshoot = Number(p.overshoot.split(" ")[1]);
      const dOvershoot = Math.abs(overshoot - h.overshoot_percent);
      const dBound = Math.abs(Number(p.bound) - bounds[key]);
      const ratio = h.settling_time === null ? null : h.settling_time / bounds[key];
      const ratioOk = ratio === null || disturbed || !h.measured
          ? p.ratio === "–" : Math.abs(Number(p.ratio.replace("×", "")) - ratio) <= 0.006;
      // Resolution: the 0.01 V of the telemetry and one 0.1-s sample; the page prints two decimals.
      // t: the page prints two decimals; an edge's first line may also arrive up to 40 ms late
      // behind an acknowledgement (see the telemetry check below).
      const ok = dt <= 0.045 && dFinal <= 0.0101 && (bothUnsettled ||
        (h.settling_time !== null && dSettling <= 0.1 + 1e-9)) &&
        dOvershoot <= 100 * 0.0101 / Math.abs(h.to - h.from) && dBound <= 0.006 && ratioOk &&
        p.edge.includes(`${h.from.toFixed(2)} → ${h.to.toFixed(2)}`) &&
        p.overshoot.startsWith(h.direction === "falling" ? "undershoot" : "overshoot") &&
        p.cut === (!h.measured || disturbed) &&
        commanded === p.title.includes(`'k ${gain} ${zero}'`) &&
        notAtRest === (!commanded && p.title.includes("not from rest"));
      agree = agree && ok;
      worst = { t: Math.max(worst.t, dt), final: Math.max(worst.final, dFinal),
                settling: Math.max(worst.settling, dSettling),
                overshoot: Math.max(worst.overshoot, dOvershoot), bound: Math.max(worst.bound, dBound) };
      console.log(`      edge ${p.edge} V at ${p.t} s: final ${p.final} (hil ${h.final_value.toFixed(4)}), ` +
                  `settling ${p.settling} (hil ${h.settling_time === null ? "none" : h.settling_time.toFixed(4)}), ` +
                  `${p.overshoot} % (hil ${h.overshoot_percent.toFixed(4)}), bound ${p.bound} s ` +
                  `(model ${bounds[key].toFixed(2)}), ${p.ratio}` + (ok ? "" : "   <- differs"));
    }
    figures.edges = page1.length;
    figures.worstEdge = worst;
    check(agree, "the per-edge metrics and bounds shown equal lazo hil's and lazo model's",
          `worst differences: t ${worst.t.toFixed(4)} s, final ${worst.final.toFixed(4)} V, ` +
          `settling ${worst.settling.toFixed(4)} s, overshoot ${worst.overshoot.toFixed(4)} %, ` +
          `bound ${worst.bound.toFixed(4)} s`);

    // Telemetry: the dashboard's record of the first run against the predictions.
    const dashCsv = readCsv(csv);
    check(dashCsv.header === "t,r,y,u", "the CSV is t,r,y,u", dashCsv.header);
    check(dashCsv.comments.length > 0 &&
            /^# controller t=[0-9.]+ ctl=pi k=1\.5995 z=0\.95943 aw=none sf_crc=\d+$/.test(
              dashCsv.comments[0]),
          "the CSV names the controller the board ran", dashCsv.comments.join(" | "));
    const times = dashCsv.rows.map((r) => r[0]);
    check(times.every((t, i) => i === 0 || t > times[i - 1]), "its time increases over both runs");
    // The second run starts one sample after the first one's last byte (links.cpp).
    const run1 = dashCsv.rows.filter((r) => r[0] < duration);
    const hilCsv = readCsv(path.join(out, "hil.csv")).rows;
    const host = readCsv(path.join(out, "host.csv")).rows;
    const unchanged = readCsv(path.join(out, "host-unchanged.csv")).rows;
    check(dashCsv.rows.length > run1.length + 10, "the CSV holds the restarted run too",
          `${run1.length} + ${dashCsv.rows.length - run1.length} rows`);
    check(run1.length === hilCsv.length && run1.length === host.length,
          "one row per sample in the first run", `${run1.length}, lazo hil ${hilCsv.length}, host-native ${host.length}`);
    const n = Math.min(run1.length, hilCsv.length, host.length);
    // r equal; y within one printed step (0.01 V) and u within one PWM count (0.02 V): the
    // command's bytes reach the UART at another instant of the period than `lazo hil --send`'s,
    // and the receive interrupt may delay a PWM write by microseconds, which moves the plant by
    // microvolts and, once in a while, a reading across an ADC code. A line's arrival may differ
    // by the acknowledgement's bytes only if a reply was sent late in a period, which the firmware
    // no longer does.
    let lineShift = 0, lineY = 0, lineU = 0;
    const same = run1.slice(0, n).every((r, i) => {
      lineShift = Math.max(lineShift, Math.abs(r[0] - hilCsv[i][0]));
      lineY = Math.max(lineY, Math.abs(r[2] - hilCsv[i][2]));
      lineU = Math.max(lineU, Math.abs(r[3] - hilCsv[i][3]));
      return r[1] === hilCsv[i][1] && Math.abs(r[2] - hilCsv[i][2]) <= 0.0101 &&
        Math.abs(r[3] - hilCsv[i][3]) <= 0.0201;
    });
    check(same && lineShift <= 0.045, "the dashboard's telemetry is lazo hil's with the same command, line by line",
          `${n} lines: r equal, y within ${lineY.toFixed(3)} V, u within ${lineU.toFixed(3)} V; ` +
          `arrival times within ${(lineShift * 1000).toFixed(1)} ms`);
    const firstAfter = run1.findIndex((r) => r[0] > command.t_reply);
    let worstY = 0, worstU = 0, rSame = true, worstUnchanged = 0;
    for (let i = 0; i < n; ++i) {
      rSame = rSame && run1[i][1] === host[i][1];
      worstY = Math.max(worstY, Math.abs(run1[i][2] - host[i][2]));
      worstU = Math.max(worstU, Math.abs(run1[i][3] - host[i][3]));
      if (i >= firstAfter) worstUnchanged = Math.max(worstUnchanged, Math.abs(run1[i][2] - unchanged[i][2]));
    }
    figures.worstY = worstY;
    figures.worstU = worstU;
    figures.afterChange = n - firstAfter;
    check(rSame && worstY <= 0.0101 && worstU <= 0.0201,
          "the telemetry is what the host-native run with that command predicts",
          `${n} samples (${n - firstAfter} after the acknowledgement): r equal, y within ` +
          `${worstY.toFixed(3)} V (one ADC count: 0.01 V), u within ${worstU.toFixed(3)} V (one PWM count: 0.02 V)`);
    check(worstUnchanged >= 0.03, "without the command the host-native run differs (the change did reach the firmware)",
          `y up to ${worstUnchanged.toFixed(2)} V apart after the acknowledgement`);
  } catch (e) {
    await pageDiagnostics();
    throw e;
  } finally {
    await browser.close().catch(() => {});
  }
}

// ---- port: a pty that goes away and comes back ----------------------------------------------
async function portTest() {
  const link = path.join(out, "uno-pty");
  const csv = path.join(out, "dashboard-port.csv");
  fs.rmSync(link, { force: true });
  const { browser, page, pageErrors } = await launchBrowser();
  const dash = start("dashboard", ["dashboard", "--port", link, "--listen", "127.0.0.1:0",
    "--csv", csv]);
  const hilArgs = (k) => ["hil", "--pty", "--pty-link", link, "--pace", String(PACE), "--duration",
    "8", "--no-compare", "--no-plot", "--csv", path.join(out, `pty${k}.csv`), "--lines",
    path.join(out, `pty${k}.txt`)];
  try {
    await page.goto(await dashboardUrl(dash), { waitUntil: "load" });
    await page.waitForFunction(() => window.lazo.status.state === "waiting", { timeout: 10000 });
    check(true, "with no board yet, the page says it waits",
          await page.$eval("#status-text", (e) => e.textContent));
    const hil1 = start("hil 1", hilArgs(1));
    await page.waitForFunction(() => window.lazo.status.state === "connected" &&
      window.lazo.samplesDrawn >= 20, { timeout: 20000 });
    check(true, "the board appears: connected, samples drawn");
    await hil1.exit;
    await page.waitForFunction(() => window.lazo.status.state === "lost", { timeout: 10000 });
    const lostText = await page.$eval("#status", (e) => e.textContent);
    check(lostText === "board lost", "the page shows the board lost",
          await page.$eval("#status-text", (e) => e.textContent));
    const before = await lazoState(page, () => window.lazo.samplesReceived);
    const hil2 = start("hil 2", hilArgs(2));
    await page.waitForFunction((n) => window.lazo.status.state === "connected" &&
      window.lazo.status.connections === 2 && window.lazo.samplesReceived >= n + 20,
    { timeout: 20000 }, before);
    check(true, "it comes back: reconnected, the plot goes on", `${before} samples before`);
    await hil2.exit;
    check(pageErrors.length === 0, "no errors in the page's console", pageErrors.join("; "));
  } catch (e) {
    await pageDiagnostics();
    throw e;
  } finally {
    await browser.close().catch(() => {});
  }
  const exit = await stop(dash);
  check(exit.code === 0, "Ctrl-C ends the dashboard cleanly", `exit ${exit.code}`);
  // Both runs in the recording: the dashboard's rows split where host time jumps most (the gap
  // while the port was away; a loaded machine may pause a run for a moment too), each the tail of
  // what that run of the board sent.
  const rows = readCsv(csv).rows;
  let split = -1;
  for (let i = 1, gap = 0.3; i < rows.length; ++i) {
    if (rows[i][0] - rows[i - 1][0] > gap) [split, gap] = [i, rows[i][0] - rows[i - 1][0]];
  }
  const parts = [rows.slice(0, split), rows.slice(split)];
  let ok = split > 0;
  for (const [k, part] of parts.entries()) {
    const sent = readCsv(path.join(out, `pty${k + 1}.csv`)).rows;
    const tail = sent.slice(sent.length - part.length);
    ok = ok && part.length >= 0.8 * sent.length &&
      part.every((r, i) => r[1] === tail[i][1] && r[2] === tail[i][2] && r[3] === tail[i][3]);
    console.log(`      run ${k + 1}: ${part.length} of the ${sent.length} lines it sent recorded`);
  }
  check(ok, "the CSV holds both runs of the board, line for line", `${rows.length} rows`);
}

// ---- main -----------------------------------------------------------------------------------
if (!["sim", "port"].includes(mode) || !lazo || !out) {
  fatal("usage: node dashboard_test.mjs sim|port --lazo BIN --out DIR [--screenshot PNG]");
}
if (!fs.existsSync(CHROMIUM)) {
  fatal(`${CHROMIUM} not found: install Chromium with \`sudo apt-get install chromium\` (or run tools/setup.sh)`);
}
fs.mkdirSync(out, { recursive: true });
try {
  await (mode === "sim" ? simTest() : portTest());
} catch (e) {
  check(false, "the test ran to its end", e.stack || String(e));
  for (const p of children) if (p.stderr) console.log(`      ${p.name} stderr:\n${p.stderr.replace(/^/gm, "        ")}`);
}
for (const p of children) if (!p.exited) p.child.kill("SIGKILL");
for (const p of profiles) fs.rmSync(p, { recursive: true, force: true });
if (Object.keys(figures).length) console.log(`figures: ${JSON.stringify(figures)}`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
