// Loads the dashboard page in headless Chromium (Debian's, driven by puppeteer-core), waits for
// a condition, prints what the page shows as one JSON line and saves screenshots.
// Usage: node page_check.mjs URL MODE [SCREENSHOT_PREFIX]
//   MODE live:  waits for an inclination and at least MIN_STATIONS (env, default 1) stations
//   MODE stale: waits for the "no attitude for N s" banner
// Env CHROMIUM: the browser (default /usr/bin/chromium).
import puppeteer from "puppeteer-core";

const [url, mode, shots] = process.argv.slice(2);
const minStations = Number(process.env.MIN_STATIONS ?? "1");
const fail = (message) => { console.error(`page_check: ${message}`); process.exit(1); };

const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
});
try {
  const page = await browser.newPage();
  page.on("pageerror", (e) => fail(`page error: ${e.message}`));
  await page.setViewport({ width: 1280, height: 800 });
  await page.goto(url, { waitUntil: "load", timeout: 20000 });
  if (mode === "live") {
    await page.waitForFunction(
      (n) => document.getElementById("inc-value").textContent !== "–" &&
             document.querySelectorAll("#stations tbody tr").length >= n,
      { timeout: 30000 }, minStations);
    await new Promise((r) => setTimeout(r, 1500));  // a few ticks: trail, trends, health
  } else if (mode === "stale") {
    await page.waitForFunction(
      () => /^no attitude for \d+ s$/.test(document.getElementById("stale").textContent) &&
            !document.getElementById("stale").hidden,
      { timeout: 30000 });
  } else {
    fail(`unknown mode ${mode}`);
  }
  const shown = await page.evaluate(() => {
    const text = (id) => document.getElementById(id).textContent;
    return {
      inc: text("inc-value"), azi: text("azi-value"), tf: text("tf-value"), tf_kind: text("tf-kind"),
      azi_north: text("azi-north"), field: text("field-value"), dip: text("dip-value"),
      depth: text("depth-value"), tools: [...document.querySelectorAll("#tool option")].map((o) => o.value),
      stale: document.getElementById("stale").hidden ? "" : text("stale"),
      stations: [...document.querySelectorAll("#stations tbody tr")].map((tr) => ({
        cells: [...tr.cells].map((td) => td.textContent),
        excluded: tr.classList.contains("excluded"),
        struck: getComputedStyle(tr.cells[0]).textDecorationLine.includes("line-through"),
      })),
      health: [...document.querySelectorAll("#health tbody tr")].map((tr) => [...tr.cells].map((td) => td.textContent)),
      trail_dots: document.querySelectorAll("#dial circle").length,
    };
  });
  console.log(JSON.stringify(shown));
  if (shots) {
    await page.screenshot({ path: `${shots}-1280x800.png` });
    await page.setViewport({ width: 390, height: 844, deviceScaleFactor: 2, isMobile: true });
    await new Promise((r) => setTimeout(r, 500));
    await page.screenshot({ path: `${shots}-phone.png`, fullPage: false });
  }
} finally {
  await browser.close();
}
