// Compares the server's operation catalog (written as JSON by
// tests/server/catalog_test.cpp) with the OpenAPI document the server serves:
// the catalog is the only list of operations, so each side must hold exactly
// the other's operations, with the same method, path and security, and the
// request schemas must agree on property names, required lists and limits.
//
//   node catalog_check.mjs CATALOG_JSON OPENAPI_YAML
//
// Prints one line per check; exit status 1 on any failure, 2 on bad arguments.
import { readFileSync } from 'node:fs';
import YAML from 'yaml';
import { checker, sameSchema } from './schema_compare.mjs';

const [catalogFile, specFile] = process.argv.slice(2);
if (!catalogFile || !specFile) {
  console.error('usage: node catalog_check.mjs CATALOG_JSON OPENAPI_YAML');
  process.exit(2);
}
const catalog = JSON.parse(readFileSync(catalogFile, 'utf8'));
const spec = YAML.parse(readFileSync(specFile, 'utf8'));
const result = checker();
const { check } = result;

// A documented path template matches a catalog path when each segment is
// equal or a template parameter ("/inspector/{file}" documents every file).
const segments = (path) => path.split('/').filter((s) => s !== '');
const isParam = (s) => s.startsWith('{') && s.endsWith('}');
function documents(template, path) {
  const a = segments(template), b = segments(path);
  return a.length === b.length && a.every((s, i) => s === b[i] || (isParam(s) && !isParam(b[i])));
}

// Who may call a documented operation: `security: []` is open, an adminKey
// requirement is admin, the document's default (a key when keys are set) is api.
function accessOf(op) {
  const security = op.security ?? spec.security;
  if (security.length === 0) return 'open';
  if (security.some((s) => 'adminKey' in s)) return 'admin';
  return 'api';
}

// Every documented operation but the OPTIONS preflights, which the front
// door answers for every known path and no catalog entry runs.
const documented = [];
for (const [path, item] of Object.entries(spec.paths)) {
  for (const [method, op] of Object.entries(item)) {
    if (method === 'options' || !op?.operationId) continue;
    documented.push({ path, method: method.toUpperCase(), op });
  }
}

for (const entry of catalog.operations) {
  const doc = documented.find((d) => d.op.operationId === entry.operation_id);
  if (!doc) {
    check(false, `${entry.name}: operationId ${entry.operation_id} is not in the OpenAPI document`);
    continue;
  }
  check(doc.method === entry.method && documents(doc.path, entry.path),
        `${entry.name}: ${entry.method} ${entry.path} is documented as ${doc.method} ${doc.path}`);
  check(accessOf(doc.op) === entry.access, `${entry.name}: access ${entry.access}, documented ${accessOf(doc.op)}`);
}
for (const doc of documented) {
  const served = catalog.operations.some((e) => e.operation_id === doc.op.operationId);
  check(served, `${doc.method} ${doc.path} (${doc.op.operationId}) is an operation of the catalog`);
}

// ------------------------------------------------------- request schemas --
// An operation without a JSON body is documented without one (or with an
// object that takes nothing), and its catalog schema takes nothing.
const NOTHING = { type: 'object', properties: {}, required: [], additionalProperties: false };
for (const entry of catalog.operations) {
  if (entry.request_schema === null) continue;  // a body the catalog does not describe (uploads, JSON-RPC)
  const doc = documented.find((d) => d.op.operationId === entry.operation_id);
  if (!doc) continue;
  const body = doc.op.requestBody?.content?.['application/json']?.schema ?? NOTHING;
  check(sameSchema(spec, entry.request_schema, body, entry.name, ['catalog', 'OpenAPI']),
        `${entry.name}: request schema matches ${entry.operation_id}'s in the OpenAPI document`);
}

console.log(result.failures === 0 ? 'catalog check passed' : `catalog check: ${result.failures} failure(s)`);
process.exit(result.failures === 0 ? 0 : 1);
