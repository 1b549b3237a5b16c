// The page in headless Chromium, driven the way an operator would: see the traces move, arm
// (accepting the confirmation), change lambda in the gain panel, try an invalid lambda, disarm.
// Prints one JSON line with what the page showed, for run_e2e.sh to check against the
// recording. Exit 1 on the first failed expectation (with the reason on stderr).
//
//   node page_e2e.js URL NODE_MODULES_DIR [SCREENSHOT.png]
"use strict";
const path = require("path");

const [url, modules, screenshot] = process.argv.slice(2);
const { chromium } = require(path.join(modules, "playwright-core"));

function fail(why) {
  throw new Error(why);
}

(async () => {
  // Debian's chromium, never a downloaded one; --no-sandbox because tests may run as root.
  const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: ["--no-sandbox"] });
  const problems = [];
  try {
    const page = await browser.newPage({ viewport: { width: 1440, height: 900 } });
    page.on("pageerror", (e) => problems.push("page error: " + e.message));
    page.on("console", (m) => {
      // A CSP refusal or a script error is a bug of the page; a missing favicon is not.
      if (m.type() === "error" && !/favicon|Failed to load resource/.test(m.text())) problems.push("console: " + m.text());
    });
    const text = (sel) => page.locator(sel).textContent();
    const attr = (sel, name) => page.locator(sel).getAttribute(name);

    await page.goto(url);
    await page.waitForFunction(() => document.getElementById("link").textContent === "daemon connected", null, { timeout: 20000 })
      .catch(async () => fail("#link never said 'daemon connected' (it says " + JSON.stringify(await text("#link")) + ")"));

    // The traces move: every scope gets points and the last plotted time grows.
    await page.waitForFunction(() => Number(document.getElementById("trace-acc").dataset.points) > 20, null, { timeout: 10000 })
      .catch(() => fail("#trace-acc never got points"));
    const t0 = Number(await attr("#trace-acc", "data-last-t"));
    await page.waitForTimeout(1500);
    const t1 = Number(await attr("#trace-acc", "data-last-t"));
    if (!(t1 > t0 + 0.5)) fail(`#trace-acc did not move: last t ${t0} then ${t1} 1.5 s later`);
    for (const k of ["acc", "x1", "rsd", "rtf", "road", "valve"]) {
      const n = Number(await attr("#trace-" + k, "data-points"));
      if (!(n > 20)) fail(`#trace-${k} has ${n} points`);
    }
    const tick0 = Number((await text("#tick")).replace(/,/g, ""));
    if (!(tick0 > 0)) fail("#tick shows " + (await text("#tick")));

    // The gain panel is filled from the daemon's gains.
    const lambda = page.locator("#gains input[name=lambda]");
    await page.waitForFunction(() => {
      const el = document.querySelector("#gains input[name=lambda]");
      return el && el.value !== "";
    }, null, { timeout: 10000 }).catch(() => fail("the gain panel never showed lambda"));
    const lambdaBefore = Number(await lambda.inputValue());

    // Arm, through the confirmation dialog.
    let asked = "";
    page.once("dialog", (d) => { asked = d.message(); d.accept(); });
    await page.click("#btn-arm");
    await page.waitForFunction(() => document.getElementById("state").textContent === "ARMED", null, { timeout: 10000 })
      .catch(async () => fail("#state did not become ARMED (it says " + (await text("#state")) + "; " + (await text("#cmd-msg")) + ")"));
    if (!/Arm/.test(asked)) fail("arming asked no confirmation");
    if (!/state-armed/.test(await attr("#state", "class"))) fail("#state is not classed as armed");

    // Change lambda through the panel: only that key is sent, the page shows the tick.
    const lambdaNew = lambdaBefore === 12 ? 13 : 12;
    await lambda.fill(String(lambdaNew));
    await page.click("#gains-apply");
    await page.waitForFunction(() => /in force from tick \d+/.test(document.getElementById("gains-error").textContent), null, { timeout: 10000 })
      .catch(async () => fail("no 'in force from tick N' after a valid lambda (it says " + JSON.stringify(await text("#gains-error")) + ")"));
    const gainTick = Number(/in force from tick (\d+)/.exec(await text("#gains-error"))[1]);

    if (screenshot) {
      // A screenshot worth showing: a full window of traces.
      await page.waitForFunction(() => Number(document.getElementById("trace-acc").dataset.points) >= 1900, null, { timeout: 15000 }).catch(() => {});
      await page.screenshot({ path: screenshot, fullPage: true });
    }

    // An invalid lambda: the daemon's refusal appears inline, the old value stays in force.
    await lambda.fill("-1");
    await page.click("#gains-apply");
    await page.waitForFunction(() => {
      const el = document.getElementById("gains-error");
      return el.classList.contains("err") && el.textContent.length > 0;
    }, null, { timeout: 10000 }).catch(async () => fail("no error for lambda=-1 (it says " + JSON.stringify(await text("#gains-error")) + ")"));
    const gainError = await text("#gains-error");
    if (!/lambda/.test(gainError)) fail("the error for lambda=-1 does not name lambda: " + gainError);
    await page.click("#gains-revert");
    if (Number(await lambda.inputValue()) !== lambdaNew) fail("revert did not bring back lambda " + lambdaNew);

    // Disarm: the state goes back to IDLE.
    await page.click("#btn-disarm");
    await page.waitForFunction(() => document.getElementById("state").textContent === "IDLE", null, { timeout: 10000 })
      .catch(async () => fail("#state did not become IDLE after disarm (it says " + (await text("#state")) + ", fault: " +
                        (await text("#fault")) + ")"));

    if (problems.length) fail(problems.join("\n"));
    process.stdout.write(JSON.stringify({ gain_tick: gainTick, lambda_before: lambdaBefore, lambda: lambdaNew,
      gain_error: gainError, traces_t: [t0, t1] }) + "\n");
  } finally {
    await browser.close();
  }
})().catch((e) => {
  process.stderr.write("web_e2e: " + e.message + "\n");
  process.exit(1);
});
