// Drives graft-server's MCP endpoint with the official MCP TypeScript SDK
// (@modelcontextprotocol/sdk, pinned in package-lock.json) over Streamable
// HTTP, as an agent would: connect (initialize + initialized), list the
// tools, compare each tool's inputSchema with the request schema of the REST
// operation it runs (openapi.yaml), call every tool, and call two wrongly.
//
//   node mcp_check.mjs BASE_URL openapi.yaml
//
// Prints one line per check; exit status 1 on any failure, 2 on bad arguments.
import { readFileSync } from 'node:fs';
import { Client } from '@modelcontextprotocol/sdk/client/index.js';
import { StreamableHTTPClientTransport } from '@modelcontextprotocol/sdk/client/streamableHttp.js';
import YAML from 'yaml';
import { checker, resolveRef as resolveIn, sameSchema } from './schema_compare.mjs';

const [base, specFile] = process.argv.slice(2);
if (!base || !specFile) {
  console.error('usage: node mcp_check.mjs BASE_URL OPENAPI_YAML');
  process.exit(2);
}
const spec = YAML.parse(readFileSync(specFile, 'utf8'));
const result = checker();
const { check } = result;

// ------------------------------------------------ schemas against the spec --
const resolveRef = (node) => resolveIn(spec, node);
const operations = new Map();
for (const [path, item] of Object.entries(spec.paths)) {
  for (const [method, op] of Object.entries(item)) {
    if (op && op.operationId) operations.set(op.operationId, { path, method, op });
  }
}
// The REST operation's arguments as one object schema: its body, plus a
// scene_id path parameter (which the MCP tool takes as an argument).
function restArguments(operationId) {
  const { path, op } = operations.get(operationId);
  const body = resolveRef(op.requestBody?.content?.['application/json']?.schema) ?? {
    type: 'object', properties: {}, required: [], additionalProperties: false };
  const schema = structuredClone(body);
  schema.properties ??= {};
  schema.required ??= [];
  if (path.includes('{scene_id}')) {
    schema.properties = { scene_id: { type: 'string', minLength: 1 }, ...schema.properties };
    schema.required = ['scene_id', ...schema.required];
  }
  return schema;
}

// ------------------------------------------------------------- the client --
const client = new Client({ name: 'graft-mcp-check', version: '1.0.0' });
const transport = new StreamableHTTPClientTransport(new URL(`${base}/mcp`));
await client.connect(transport);
check(client.getServerVersion()?.name === 'graft-server', `initialize: server ${JSON.stringify(client.getServerVersion())}`);
check(client.getServerCapabilities()?.tools !== undefined, 'initialize: tools capability');

const { tools } = await client.listTools();
const names = tools.map((t) => t.name);
const expected = ['list_scenes', 'describe_scene', 'count', 'size', 'distance', 'proximity', 'room',
                  'bev_relative_direction', 'bev_route', 'rank_frames', 'appearance_order', 'answer'];
check(JSON.stringify(names) === JSON.stringify(expected), `tools/list: ${names.join(', ')}`);

const toOperation = {
  list_scenes: 'listScenes', describe_scene: 'getScene', count: 'runCount', size: 'runSize',
  distance: 'runDistance', proximity: 'runProximity', room: 'runRoom',
  bev_relative_direction: 'renderRelativeDirectionBev', bev_route: 'renderRouteBev',
  rank_frames: 'rankFrames', appearance_order: 'appearanceOrder', answer: 'answerQuestion',
};
for (const tool of tools) {
  check(sameSchema(spec, tool.inputSchema, restArguments(toOperation[tool.name]), tool.name, ['MCP', 'REST']),
        `${tool.name}: inputSchema matches ${toOperation[tool.name]} in openapi.yaml`);
}

const calls = {
  list_scenes: {},
  describe_scene: { scene_id: 'apartment' },
  count: { scene_id: 'apartment', class: 'chair' },
  size: { scene_id: 'apartment', class: 'sofa' },
  distance: { scene_id: 'apartment', class_a: 'sofa', class_b: 'tv' },
  proximity: { scene_id: 'apartment', anchor: 'sofa', candidates: ['tv', 'bed'] },
  room: { scene_id: 'apartment' },
  bev_relative_direction: { scene_id: 'apartment', standing: 'sofa', facing: 'tv', target: 'stove' },
  bev_route: { scene_id: 'apartment', start: 'sofa', facing: 'tv', target: 'refrigerator', waypoints: ['bookshelf'] },
  rank_frames: { scene_id: 'apartment', classes: ['sofa'], k: 2 },
  appearance_order: { scene_id: 'apartment', classes: ['sofa', 'bed'] },
  answer: { scene_id: 'apartment', question: 'How many chair(s) are in this room?' },
};
for (const [name, args] of Object.entries(calls)) {
  const result = await client.callTool({ name, arguments: args });
  const text = result.content.find((c) => c.type === 'text');
  let ok = result.isError === false && text !== undefined;
  if (name.startsWith('bev_')) {
    const image = result.content.find((c) => c.type === 'image');
    ok = ok && image?.mimeType === 'image/png' && Buffer.from(image.data, 'base64').subarray(1, 4).toString() === 'PNG';
  }
  if (name === 'count') ok = ok && result.structuredContent?.result?.classes?.[0]?.count > 1;
  if (name === 'answer') ok = ok && result.structuredContent?.module === 'tools';
  check(ok, `tools/call ${name}: ${ok ? 'answered' : JSON.stringify(result).slice(0, 300)}`);
}

const missing = await client.callTool({ name: 'count', arguments: { scene_id: 'no-such-scene', class: 'chair' } });
check(missing.isError === true && /404/.test(missing.content[0].text), `unknown scene is a tool error: ${missing.content[0].text}`);
let unknownTool = null;
try {
  await client.callTool({ name: 'no_such_tool', arguments: {} });
} catch (e) {
  unknownTool = e;
}
check(unknownTool?.code === -32602, `unknown tool is JSON-RPC error -32602: ${unknownTool?.message}`);
check((await client.ping()) !== undefined, 'ping');

await client.close();
console.log(result.failures === 0 ? 'MCP check passed' : `MCP check: ${result.failures} failure(s)`);
process.exit(result.failures === 0 ? 0 : 1);
