// Compares the server's operation catalog (written as JSON by
// tests/server/catalog_test.cpp) with the OpenAPI document the server serves:
// the catalog is the only list of operations, so each side must hold exactly
// the other's operations, with the same method, path and security; the same
// request bodies (presence, media types, and schemas agreeing on property
// names, required lists, types, enums and limits, $refs followed); and the
// same success replies (statuses, media types, named schemas).
//
//   node catalog_check.mjs CATALOG_JSON OPENAPI_YAML
//
// Prints one line per check; exit status 1 on any failure, 2 on bad arguments.
import { readFileSync } from 'node:fs';
import YAML from 'yaml';
import { checker, resolveRef, sameSchema } from './schema_compare.mjs';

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

// -------------------------------------------------------- request bodies --
// The catalog says whether a body is read (none, optional: an empty body
// reads as {}, or required) and in which media types; a JSON body's schema
// must agree on every keyword a request is refused by, a tar archive is
// documented as binary. An MCP tool without a body takes no arguments.
const NOTHING = { type: 'object', properties: {}, required: [], additionalProperties: false };
const BINARY = { type: 'string', format: 'binary' };
for (const entry of catalog.operations) {
  const doc = documented.find((d) => d.op.operationId === entry.operation_id);
  if (!doc) continue;
  const body = resolveRef(spec, doc.op.requestBody);
  if (entry.body === 'none') {
    check(body === undefined, `${entry.name}: no request body, and none is documented`);
    if (entry.request_schema !== null) {
      check(sameSchema(spec, entry.request_schema, NOTHING, entry.name, ['catalog', 'no arguments']),
            `${entry.name}: without a body, its MCP arguments are none`);
    }
    continue;
  }
  if (!check(body !== undefined, `${entry.name}: its ${entry.body} body is documented`)) continue;
  check((body.required === true) === (entry.body === 'required'),
        `${entry.name}: the body is ${entry.body}, documented required: ${body.required === true}`);
  const media = Object.keys(body.content ?? {});
  check(JSON.stringify([...media].sort()) === JSON.stringify([...entry.body_media_types].sort()),
        `${entry.name}: body media types ${entry.body_media_types.join(', ')}, documented ${media.join(', ')}`);
  for (const type of entry.body_media_types) {
    const schema = body.content?.[type]?.schema;
    if (!schema) continue;
    if (type === 'application/json') {
      check(sameSchema(spec, entry.request_schema, schema, entry.name, ['catalog', 'OpenAPI']),
            `${entry.name}: request schema matches ${entry.operation_id}'s in the OpenAPI document`);
    } else {
      check(sameSchema(spec, BINARY, schema, `${entry.name} ${type}`, ['catalog', 'OpenAPI']),
            `${entry.name}: a ${type} body is documented as binary`);
    }
  }
}

// ------------------------------------------------------- success replies --
// The documented 2xx responses of an operation are exactly the catalog's
// replies (an operation id several entries share, the embedded files',
// documents all of theirs): the statuses, each one's media types (none for a
// reply without a body), a JSON reply's schema the one the catalog names,
// and any other reply's a string.
const refOf = (name) => (name.endsWith('.json') ? name : `#/components/schemas/${name}`);
const replyKey = (status, type) => `${status} ${type || '(no body)'}`;
const byOperation = new Map();
for (const entry of catalog.operations) {
  if (!byOperation.has(entry.operation_id)) byOperation.set(entry.operation_id, new Map());
  for (const reply of entry.replies) byOperation.get(entry.operation_id).set(replyKey(reply.status, reply.media_type), reply);
}
for (const [operationId, replies] of byOperation) {
  const doc = documented.find((d) => d.op.operationId === operationId);
  if (!doc) continue;
  const documentedReplies = new Map();
  for (const [status, response] of Object.entries(doc.op.responses ?? {})) {
    if (!/^2/.test(status)) continue;
    const content = resolveRef(spec, response).content ?? {};
    const types = Object.keys(content);
    if (types.length === 0) documentedReplies.set(replyKey(status, ''), undefined);
    for (const type of types) documentedReplies.set(replyKey(status, type), content[type].schema);
  }
  const ours = [...replies.keys()].sort(), theirs = [...documentedReplies.keys()].sort();
  check(JSON.stringify(ours) === JSON.stringify(theirs),
        `${operationId}: success replies ${ours.join(', ')}, documented ${theirs.join(', ')}`);
  for (const [key, reply] of replies) {
    if (!documentedReplies.has(key)) continue;
    const schema = documentedReplies.get(key);
    if (reply.schema) {
      check(schema?.$ref === refOf(reply.schema),
            `${operationId} ${key}: the schema is ${refOf(reply.schema)}, documented ${schema?.$ref ?? JSON.stringify(schema)}`);
    } else if (reply.media_type) {
      check(schema?.type === 'string' && schema.$ref === undefined,
            `${operationId} ${key}: documented as a string, not a schema`);
    }
  }
}

console.log(result.failures === 0 ? 'catalog check passed' : `catalog check: ${result.failures} failure(s)`);
process.exit(result.failures === 0 ? 0 : 1);
