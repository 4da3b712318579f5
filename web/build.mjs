// SPDX-License-Identifier: GPL-3.0-or-later
// Builds the report template: web/src/report.js with three.js and uPlot bundled by esbuild
// (minified, one IIFE) and its CSS, inlined into web/src/template.html together with the
// libraries' licence texts. Usage: node build.mjs OUT_TEMPLATE.html
// The C++ side (apps/report_html.cpp) replaces @SPECSIMP_REPORT_DATA@ with the report's JSON.
import * as esbuild from 'esbuild';
import {readFileSync, writeFileSync, renameSync} from 'node:fs';
import {dirname, join} from 'node:path';
import {fileURLToPath} from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = process.argv[2];
if (!out) throw new Error('usage: node build.mjs OUT_TEMPLATE.html');
const result = await esbuild.build({
  entryPoints: [join(here, 'src/report.js')],
  bundle: true, minify: true, format: 'iife', target: 'es2020', write: false,
  outdir: 'out', legalComments: 'none', logLevel: 'warning',
});
const file = (ext) => result.outputFiles.find((f) => f.path.endsWith(ext)).text;
const js = file('.js'), css = file('.css');
if (js.includes('</script') || css.includes('</style')) throw new Error('bundle holds a closing tag');
const licence = (pkg) => {
  const meta = JSON.parse(readFileSync(join(here, 'node_modules', pkg, 'package.json'), 'utf8'));
  const text = readFileSync(join(here, 'node_modules', pkg, 'LICENSE'), 'utf8').replaceAll('--', '- -');
  return `${pkg} ${meta.version}:\n${text}`;
};
const licences = `\nBundled libraries and their licences:\n\n${licence('three')}\n${licence('uplot')}\n`;
const html = readFileSync(join(here, 'src/template.html'), 'utf8')
    .replace('/*@SPECSIMP_CSS@*/', () => css)
    .replace('/*@SPECSIMP_JS@*/', () => js)
    .replace('<!--@SPECSIMP_LICENSES@-->', () => `<!--${licences}-->`);
writeFileSync(`${out}.tmp`, html);
renameSync(`${out}.tmp`, out);
