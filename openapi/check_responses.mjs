// Validates recorded HTTP exchanges of the real server against openapi.yaml.
//
//   node check_responses.mjs [--partial] [--catalog catalog.json] openapi.yaml exchanges.json
//
// exchanges.json is an array of {method, path, status, expected_status,
// content_type, headers, body, body_hex?}: `body` holds the text of a JSON
// reply, `body_hex` the bytes of any other reply, hex-encoded. Each exchange
// must answer exactly its expected_status (a documented status is not
// enough: a route answering 200 without its key must fail). Each exchange must hit a documented path; its
// method must be an operation of that path (or the reply is a 405 whose Allow
// header lists exactly the documented methods); its status must be documented
// (exactly, as NXX, or as `default`); its content type must be one the response
// lists; a JSON body must match the schema (OpenAPI 3.1 = JSON Schema 2020-12,
// checked with ajv's 2020 mode over the spec's components), a PNG or JPEG body
// must carry that format's signature, an event stream whose content names an
// `x-event-data` schema must hold events of it closed by `data: [DONE]`, and
// required headers must be present.
// With --catalog (the operation catalog as tests/server/catalog_json.h writes
// it), each 2xx reply must also be one of the success replies the catalog
// names for its operation (status and media type), and a JSON one must match
// the schema the catalog names; catalog_check.mjs holds the spec's documented
// success schemas to the same names.
// Every operation must have at least one validated 2xx reply (not with
// --partial, for a run that exercises only some operations), and every
// `example` in the spec must match its own schema. Exit status 1 on any
// failure, 2 on bad arguments.
import { readFileSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import Ajv2020 from 'ajv/dist/2020.js';
import YAML from 'yaml';

const METHODS = ['get', 'put', 'post', 'delete', 'options', 'head', 'patch', 'trace'];
const SPEC_ID = 'urn:graft:openapi';

const args = process.argv.slice(2);
const partial = args[0] === '--partial';
if (partial) args.shift();
let catalog = null;
if (args[0] === '--catalog') {
  catalog = JSON.parse(readFileSync(args[1], 'utf8'));
  args.splice(0, 2);
}
if (args.length !== 2) {
  console.error('usage: node check_responses.mjs [--partial] [--catalog CATALOG_JSON] OPENAPI_YAML EXCHANGES_JSON');
  process.exit(2);
}
const specFile = resolve(args[0]);
const spec = YAML.parse(readFileSync(specFile, 'utf8'));
const exchanges = JSON.parse(readFileSync(args[1], 'utf8'));

// Schema files the spec refers to by a relative path, keyed by that path.
const externalIds = new Map();
const ajv = new Ajv2020({ allErrors: true, strict: true, strictTypes: false, strictRequired: false });
ajv.addKeyword('example');  // an OpenAPI annotation inside schemas

function collectExternalRefs(node) {
  if (Array.isArray(node)) return node.forEach(collectExternalRefs);
  if (node === null || typeof node !== 'object') return;
  if (typeof node.$ref === 'string' && !node.$ref.startsWith('#') && !externalIds.has(node.$ref)) {
    const schema = JSON.parse(readFileSync(resolve(dirname(specFile), node.$ref), 'utf8'));
    if (!schema.$id) throw new Error(`${node.$ref} has no $id`);
    ajv.addSchema(schema);
    externalIds.set(node.$ref, schema.$id);
  }
  Object.values(node).forEach(collectExternalRefs);
}

// Component schemas become $defs of one schema document; refs are rewritten
// to point into it (or at the external file's $id).
function rewriteRefs(node) {
  if (Array.isArray(node)) return node.map(rewriteRefs);
  if (node === null || typeof node !== 'object') return node;
  const out = {};
  for (const [key, value] of Object.entries(node)) {
    if (key === '$ref' && typeof value === 'string') {
      if (value.startsWith('#/components/schemas/')) {
        out.$ref = `${SPEC_ID}#/$defs/${value.slice('#/components/schemas/'.length)}`;
      } else if (externalIds.has(value)) {
        out.$ref = externalIds.get(value);
      } else {
        throw new Error(`unsupported $ref in a schema: ${value}`);
      }
    } else {
      out[key] = rewriteRefs(value);
    }
  }
  return out;
}

collectExternalRefs(spec);
ajv.addSchema({ $id: SPEC_ID, $defs: rewriteRefs(spec.components?.schemas ?? {}) });

const validators = new Map();
function validatorFor(schema) {
  if (!validators.has(schema)) validators.set(schema, ajv.compile(rewriteRefs(schema)));
  return validators.get(schema);
}

// Follows a `#/components/...` reference of a response, parameter or body.
function deref(node) {
  while (node && typeof node.$ref === 'string') {
    if (!node.$ref.startsWith('#/')) throw new Error(`unsupported $ref: ${node.$ref}`);
    node = node.$ref.slice(2).split('/').reduce((at, key) => at?.[key], spec);
    if (!node) throw new Error('dangling $ref');
  }
  return node;
}

function describeErrors(errors) {
  return errors.map((e) => `${e.instancePath || '/'} ${e.message}`).join('; ');
}

const failures = [];
const fail = (where, problem) => failures.push(`${where}: ${problem}`);

// The most literal template matching the path, as the server's router picks.
function findPath(path) {
  const parts = path.split('/').filter(Boolean);
  let best = null;
  let bestLiterals = -1;
  for (const template of Object.keys(spec.paths)) {
    const segments = template.split('/').filter(Boolean);
    if (segments.length !== parts.length) continue;
    let literals = 0;
    const matches = segments.every((segment, i) => {
      if (/^\{.+\}$/.test(segment)) return true;
      literals += 1;
      return segment === parts[i];
    });
    if (matches && literals > bestLiterals) {
      best = template;
      bestLiterals = literals;
    }
  }
  return best;
}

const SIGNATURES = {
  'image/png': Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
  'image/jpeg': Buffer.from([0xff, 0xd8, 0xff]),
  'image/webp': Buffer.from('RIFF', 'latin1'),
};

// Why the reply's body does not fit the documented content, or null.
function bodyProblem(exchange, content) {
  const body = exchange.body_hex !== undefined ? Buffer.from(exchange.body_hex, 'hex') : Buffer.from(exchange.body ?? '', 'utf8');
  const mediaType = (exchange.content_type ?? '').split(';')[0].trim().toLowerCase();
  if (Object.keys(content).length === 0) {
    return body.length > 0 ? `a body of type '${mediaType}' where the spec documents none` : null;
  }
  if (!content[mediaType]) return `content type '${mediaType}' is not one of ${Object.keys(content).join(', ')}`;
  if (SIGNATURES[mediaType]) {
    const signature = SIGNATURES[mediaType];
    return body.subarray(0, signature.length).equals(signature) ? null : `the body does not start with the ${mediaType} signature`;
  }
  if (content[mediaType]['x-event-data']) return eventStreamProblem(body.toString('utf8'), content[mediaType]['x-event-data']);
  if (mediaType !== 'application/json' && !mediaType.endsWith('+json')) return null;
  let value;
  try {
    value = JSON.parse(body.toString('utf8'));
  } catch (e) {
    return `the body is not JSON: ${e.message}`;
  }
  const validate = validatorFor(content[mediaType].schema ?? {});
  return validate(value) ? null : `the body does not match the schema: ${describeErrors(validate.errors)}`;
}

// A server-sent event stream whose events are each one `data:` line of JSON
// matching `schema`, closed by `data: [DONE]` (the stream OpenAI's API sends).
function eventStreamProblem(text, schema) {
  if (!text.endsWith('\n\n')) return 'the event stream does not end with a blank line';
  const events = text.slice(0, -2).split('\n\n');
  if (events.pop() !== 'data: [DONE]') return 'the event stream does not close with data: [DONE]';
  if (events.length === 0) return 'the event stream has no event before [DONE]';
  const validate = validatorFor(schema);
  for (const [i, event] of events.entries()) {
    if (!event.startsWith('data: ') || event.includes('\n')) return `event ${i} is not one data: line`;
    let value;
    try {
      value = JSON.parse(event.slice('data: '.length));
    } catch (e) {
      return `event ${i} is not JSON: ${e.message}`;
    }
    if (!validate(value)) return `event ${i} does not match the schema: ${describeErrors(validate.errors)}`;
  }
  return null;
}

// Why a 2xx reply is not one the catalog names for `operationId`, or null.
const catalogSchemas = new Map();
function catalogSchema(name) {
  if (!catalogSchemas.has(name)) catalogSchemas.set(name, { $ref: name.endsWith('.json') ? name : `#/components/schemas/${name}` });
  return catalogSchemas.get(name);
}
function catalogProblem(exchange, operationId) {
  const entries = catalog.operations.filter((e) => e.operation_id === operationId);
  if (entries.length === 0) return `${operationId} is not an operation of the catalog`;
  const mediaType = (exchange.content_type ?? '').split(';')[0].trim().toLowerCase();
  const reply = entries.flatMap((e) => e.replies).find((r) => r.status === exchange.status && r.media_type === mediaType);
  if (!reply) return `${exchange.status} ${mediaType || '(no body)'} is not a success reply the catalog names for ${operationId}`;
  if (!reply.schema || exchange.method === 'HEAD') return null;
  let value;
  try {
    value = JSON.parse(exchange.body ?? '');
  } catch (e) {
    return `the body is not JSON: ${e.message}`;
  }
  const validate = validatorFor(catalogSchema(reply.schema));
  return validate(value) ? null : `the body does not match the catalog's ${reply.schema}: ${describeErrors(validate.errors)}`;
}

const operationsWith2xx = new Set();
const exercised = new Set();
let validated = 0;
let catalogValidated = 0;

for (const exchange of exchanges) {
  const where = `${exchange.method} ${exchange.path} -> ${exchange.status}`;
  if (!Number.isInteger(exchange.expected_status)) {
    fail(where, 'the exchange names no expected_status');
  } else if (exchange.status !== exchange.expected_status) {
    fail(where, `expected status ${exchange.expected_status}`);
  }
  const template = findPath(exchange.path.split('?')[0]);
  if (!template) {
    fail(where, 'the path is not in the spec');
    continue;
  }
  const pathItem = spec.paths[template];
  const documented = METHODS.filter((m) => pathItem[m]);
  let method = exchange.method.toLowerCase();
  if (method === 'head' && !pathItem.head) method = 'get';
  let operation = pathItem[method];
  if (!operation) {
    // Another method of a documented path: any operation's 405 response.
    if (exchange.status !== 405) {
      fail(where, `${exchange.method} is not documented on ${template}, so only 405 may answer`);
      continue;
    }
    const allowed = (exchange.headers?.allow ?? '').split(',').map((m) => m.trim().toLowerCase()).filter(Boolean);
    if (allowed.sort().join() !== [...documented].sort().join()) {
      fail(where, `Allow '${exchange.headers?.allow ?? ''}' is not the documented methods ${documented.join(', ')}`);
    }
    operation = pathItem[documented[0]];
  }
  const operationKey = `${method in pathItem ? method.toUpperCase() : documented[0].toUpperCase()} ${template}`;
  const status = String(exchange.status);
  const statusKey = [status, `${status[0]}XX`, 'default'].find((key) => operation.responses?.[key]);
  if (!statusKey) {
    fail(where, `status ${status} is not documented for ${operationKey} (and there is no default)`);
    continue;
  }
  exercised.add(`${operationKey} ${statusKey}`);
  const response = deref(operation.responses[statusKey]);

  for (const [name, header] of Object.entries(response.headers ?? {})) {
    if (deref(header).required && exchange.headers?.[name.toLowerCase()] === undefined) {
      fail(where, `required header ${name} is missing`);
    }
  }

  // A HEAD reply has the GET reply's headers and no body.
  const problem = exchange.method === 'HEAD' ? null : bodyProblem(exchange, response.content ?? {});
  if (problem) {
    fail(where, problem);
    continue;
  }
  // The preflights are the front door's, no catalog operation's (catalog_check.mjs).
  if (catalog && status.startsWith('2') && method !== 'options') {
    const catalogMismatch = catalogProblem(exchange, operation.operationId);
    if (catalogMismatch) {
      fail(where, catalogMismatch);
      continue;
    }
    catalogValidated += 1;
  }
  validated += 1;
  if (status.startsWith('2')) operationsWith2xx.add(operationKey);
}

// Every operation answered successfully at least once.
const operations = [];
for (const [template, pathItem] of Object.entries(spec.paths)) {
  for (const method of METHODS.filter((m) => pathItem[m])) {
    const key = `${method.toUpperCase()} ${template}`;
    operations.push(key);
    if (!partial && !operationsWith2xx.has(key)) fail(key, 'no validated 2xx reply was recorded');
  }
}

// Every example in the spec matches the schema beside it.
let examples = 0;
function checkExamples(node, where) {
  if (Array.isArray(node)) return node.forEach((item, i) => checkExamples(item, `${where}/${i}`));
  if (node === null || typeof node !== 'object') return;
  if (node.schema && 'example' in node) {
    examples += 1;
    const validate = validatorFor(node.schema);
    if (!validate(node.example)) fail(`example at ${where}`, describeErrors(validate.errors));
  }
  for (const [key, value] of Object.entries(node)) {
    if (key !== 'schema') checkExamples(value, `${where}/${key}`);
  }
}
checkExamples(spec.paths, '#/paths');
checkExamples(spec.components?.responses, '#/components/responses');

const unexercised = [];
for (const [template, pathItem] of Object.entries(spec.paths)) {
  for (const method of METHODS.filter((m) => pathItem[m])) {
    for (const statusKey of Object.keys(pathItem[method].responses ?? {})) {
      const key = `${method.toUpperCase()} ${template} ${statusKey}`;
      if (!exercised.has(key)) unexercised.push(key);
    }
  }
}

console.log(`validated ${validated} of ${exchanges.length} responses against ${specFile}`);
if (catalog) console.log(`  ${catalogValidated} success replies validated against the schemas the catalog names`);
console.log(`  ${operations.length} operations, ${exercised.size} (operation, status) pairs exercised, ${examples} examples checked`);
if (unexercised.length > 0 && !partial) console.log(`  documented but not exercised: ${unexercised.join(', ')}`);
for (const failure of failures) console.log(`FAILED ${failure}`);
process.exit(failures.length > 0 ? 1 : 0);
