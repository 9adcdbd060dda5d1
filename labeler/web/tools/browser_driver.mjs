// What the drivers of the pages in Debian's Chromium share (tools/human_time_driver.mjs,
// test/page_driver.mjs; the dashboard's deploy/dashboard/page/test/dashboard_driver.mjs and
// two_pages_driver.mjs): their command line, each required option checked, and the browser
// launched headless.
import { parseArgs } from 'node:util';

import { chromium } from 'playwright-core';

// The values of `options` (parseArgs' form) and --chromium PATH (default Debian's); a missing
// one of `required` ends the process with 2, naming it as `name` says.
export function driverArgs(name, options, required) {
  const { values } = parseArgs({
    options: { ...options, chromium: { type: 'string', default: '/usr/bin/chromium' } },
  });
  for (const k of required) {
    if (!values[k]) {
      console.error(`${name}: --${k} is required`);
      process.exit(2);
    }
  }
  return values;
}

// Chromium at `executablePath`, headless; with `webgl`, WebGL without a GPU (SwiftShader), as
// the labeling page's map needs.
export function launchChromium(executablePath, { webgl = false } = {}) {
  const gpu = webgl
    ? ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist']
    : [];
  return chromium.launch({
    executablePath,
    args: ['--no-sandbox', ...gpu, '--disable-background-networking'],
  });
}
