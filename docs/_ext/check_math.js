// Parse every $$ block of a generated Markdown page with the MathJax the site ships (sphinx-mathjax-offline),
// with the site's maxBuffer: a block MathJax cannot typeset is printed. An occasional check, not part of make docs:
//   node docs/_ext/check_math.js "$(.venv/bin/python -c 'import importlib, os; print(os.path.dirname(importlib.import_module("sphinx-mathjax-offline").__file__))')/static/mathjax" docs/generated/derivations.md
const fs = require('fs');
const MJDIR = process.argv[2];
const file = process.argv[3];
const text = fs.readFileSync(file, 'utf8');
const blocks = [];
const re = /\$\$\n([\s\S]*?)\n\s*\$\$/g;
let m;
while ((m = re.exec(text)) !== null) blocks.push(m[1]);
global.MathJax = {loader: {paths: {mathjax: MJDIR}, require: require, load: ['input/tex', 'adaptors/liteDOM', '[tex]/ams', '[tex]/boldsymbol', '[tex]/newcommand']},
                  tex: {maxBuffer: 200 * 1024, packages: {'[+]': ['ams', 'boldsymbol', 'newcommand']}, formatError: (jax, err) => { throw err; }}};
require(MJDIR + '/startup.js');
MathJax.startup.promise.then(() => {
  let bad = 0;
  blocks.forEach((b, i) => {
    try { MathJax.tex2mml(b, {display: true}); }
    catch (e) { bad++; console.log('BLOCK', i, String(e.message || e).slice(0, 200), '|', b.slice(0, 150)); }
  });
  console.log('blocks', blocks.length, 'errors', bad);
  process.exitCode = bad ? 1 : 0;
}).catch(e => { console.log('startup failed', e); process.exitCode = 2; });
