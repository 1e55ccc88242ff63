// Validates .glb files with the Khronos glTF validator: one summary line per file, then each
// error; exits 1 when any file has an error (warnings and infos are printed, not failed).
'use strict';
const fs = require('fs');
const validator = require('gltf-validator');

async function main(paths) {
  let failed = false;
  for (const path of paths) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(path)), { maxIssues: 100 });
    const issues = report.issues;
    console.log(`${path}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ${issues.numInfos} infos, ${issues.numHints} hints` +
                ` (glTF validator ${report.validatorVersion})`);
    for (const m of issues.messages) if (m.severity <= 1) console.log(`  ${m.code} at ${m.pointer}: ${m.message}`);
    if (issues.numErrors > 0) failed = true;
  }
  return failed ? 1 : 0;
}

if (process.argv.length < 3) {
  console.error('usage: node validate.js FILE.glb...');
  process.exit(2);
}
main(process.argv.slice(2)).then(code => process.exit(code), error => { console.error(String(error)); process.exit(2); });
