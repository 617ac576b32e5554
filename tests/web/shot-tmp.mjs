import { chromium } from 'playwright-core';
import { readFileSync } from 'node:fs';
const BASE = process.env.LV5150_WEB_URL;
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true,
  args: ['--headless', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
for (const [w, h, name, zip] of [[390, 844, 'phone-xacro', '/tmp/gen-xacro.zip'], [1280, 800, 'desk-mjcf', '/tmp/gen-mjcf.zip'], [1280, 800, 'desk-xacro', '/tmp/gen-xacro.zip']]) {
  const page = await browser.newPage({ viewport: { width: w, height: h } });
  await page.goto(new URL('index.html?backend=webgl', BASE).href);
  await page.waitForFunction(() => window.lv5150 && window.lv5150.firstFrame, null, { timeout: 90_000 });
  await page.setInputFiles('#urdf-file', zip);
  await page.waitForFunction(() => !window.lv5150.state().is_lab_volt, null, { timeout: 60_000 });
  await page.evaluate(() => window.lv5150.setJoints([30, 20, -40, 10, 50]));
  const s = await page.evaluate(() => window.lv5150.nextFrame());
  console.log(name, s.robot, s.model, '|', s.status);
  await page.screenshot({ path: `/tmp/${name}.png` });
  await page.close();
}
await browser.close();
