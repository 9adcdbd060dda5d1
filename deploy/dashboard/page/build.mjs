// Builds the run's dashboard (src/main.js with uPlot, bundled into app.js, with index.html and
// its stylesheet after uPlot's) and writes a C++ source that embeds the three files
// (core/http/embed_assets.mjs) so the binary serves the page without this directory or the
// internet.
//
//   node build.mjs --out-dir DIR --cc FILE.cc
import { build } from 'esbuild';
import { readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

import { bundleOptions, pageBuildArgs, pageFiles, writeAssetsCc } from '../../../core/http/embed_assets.mjs';

const here = dirname(fileURLToPath(import.meta.url));
const { out, cc } = pageBuildArgs();

await build(bundleOptions(join(here, 'src/main.js'), join(out, 'app.js')));
writeFileSync(join(out, 'app.css'),
  readFileSync(join(here, 'node_modules/uplot/dist/uPlot.min.css'), 'utf8') + '\n' +
  readFileSync(join(here, 'src/style.css'), 'utf8'));
writeFileSync(join(out, 'index.html'), readFileSync(join(here, 'src/index.html')));
writeAssetsCc({
  cc,
  header: 'deploy/dashboard/dashboard_assets.h',
  fn: 'FindDashboardAsset',
  generatedBy: 'deploy/dashboard/page/build.mjs from deploy/dashboard/page/src',
  files: pageFiles(out),
});
