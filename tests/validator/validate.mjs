// Validates .glb files with the Khronos glTF validator (npm gltf-validator, installed by
// scripts/setup-debian.sh into tests/validator/node_modules).
// usage: node validate.mjs FILE.glb...   Prints each file's counts; exits 1 when any file has an
// error or a warning, 2 when the validator is not installed.
import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.error('gltf-validator is not installed (run scripts/setup-debian.sh): ' + e.message);
  process.exit(2);
}

let failed = false;
for (const file of process.argv.slice(2)) {
  const report = await validator.validateBytes(new Uint8Array(await readFile(file)), {
    maxIssues: 0,
    externalResourceFunction: () => Promise.reject(new Error('no external resources in a facexfer .glb')),
  });
  const i = report.issues;
  console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints`);
  for (const m of i.messages.filter(m => m.severity <= 1).slice(0, 20))
    console.log(`  ${m.severity === 0 ? 'error' : 'warning'} ${m.code} at ${m.pointer || '-'}: ${m.message}`);
  if (i.numErrors > 0 || i.numWarnings > 0) failed = true;
}
process.exit(failed ? 1 : 0);
