// Drives GraFT's OpenAI-compatible routes with the official `openai` npm
// package, as a user's own code would (run by tests/server/chat_completions_test
// against the real binary, with the real mock model behind it):
//
//   node openai_check.mjs BASE_URL API_KEY
//
// BASE_URL is the server's root (http://127.0.0.1:PORT); the server must
// serve the sample apartment, accept API_KEY, and have one scripted mock reply
// ready for the model-backed answer ("(C) front-left."). Prints each exchange
// and "OpenAI SDK check passed"; exit status 1 on the first failure.
import assert from 'node:assert/strict';
import OpenAI from 'openai';

const [baseUrl, apiKey] = process.argv.slice(2);
if (!baseUrl || !apiKey) {
  console.error('usage: node openai_check.mjs BASE_URL API_KEY');
  process.exit(2);
}
const client = new OpenAI({ baseURL: `${baseUrl}/v1`, apiKey, maxRetries: 0, timeout: 30000 });
const model = 'graft/apartment';
const show = (what, value) => console.log(`${what}: ${JSON.stringify(value)}`);

// The models: one per scene.
const listed = [];
for await (const m of client.models.list()) listed.push(m);
show('models.list', listed.map((m) => ({ id: m.id, object: m.object, owned_by: m.owned_by })));
assert.deepEqual(listed.map((m) => m.id), [model]);
assert.equal(listed[0].object, 'model');
assert.equal(typeof listed[0].created, 'number');
const retrieved = await client.models.retrieve(model);
assert.equal(retrieved.id, model);

// A rules answer: the content is the answer text, the extension the reply of /v1/answer.
const { data: rules, response, request_id: requestId } = await client.chat.completions
  .create({
    model,
    messages: [
      { role: 'system', content: 'You are a helpful assistant.' },
      { role: 'user', content: 'How many chair(s) are in this room?' },
    ],
    temperature: 0.2,
  })
  .withResponse();
show('rules answer', { content: rules.choices[0].message.content, finish_reason: rules.choices[0].finish_reason,
  answer: rules.graft.answer, module: rules.graft.module, usage: rules.usage });
assert.equal(rules.object, 'chat.completion');
assert.equal(rules.model, model);
assert.equal(rules.id, `chatcmpl-${requestId}`);
assert.equal(rules.choices[0].message.role, 'assistant');
assert.equal(rules.choices[0].message.content, '5');
assert.equal(rules.choices[0].finish_reason, 'stop');
assert.equal(rules.graft.answer, 5);
assert.equal(rules.graft.module, 'tools');
assert.equal(rules.graft.evidence.call.name, 'count');
assert.match(response.headers.get('x-graft-scene-version'), /^\d+-[0-9a-f]{16}$/);
assert.equal(rules.graft.scene_version, response.headers.get('x-graft-scene-version'));

// A model-backed answer: the options and backbone through the `graft` extension.
const direction = await client.chat.completions.create({
  model,
  messages: [{ role: 'user', content: [{ type: 'text', text: 'If I am standing by the sofa and facing the tv, ' +
    'is the stove to my front-left, front-right, back-left, or back-right?' }] }],
  graft: { options: ['A. back-right', 'B. front-right', 'C. front-left', 'D. back-left'], backbone: 'mllm',
    include_evidence: false },
});
show('model answer', { content: direction.choices[0].message.content, answer: direction.graft.answer,
  module: direction.graft.module, model: direction.graft.model, usage: direction.usage });
assert.equal(direction.choices[0].message.content, '(C) front-left.');
assert.equal(direction.graft.answer, 'C');
assert.equal(direction.graft.module, 'bev');
assert.equal(direction.graft.backbone, 'mllm');
assert.equal(direction.graft.evidence, undefined);
assert.equal(direction.usage.total_tokens, direction.usage.prompt_tokens + direction.usage.completion_tokens);
assert.ok(direction.usage.total_tokens > 0);

// Streaming: the same answer as chunks, the usage last when asked for.
const stream = await client.chat.completions.create({
  model, stream: true, stream_options: { include_usage: true },
  messages: [{ role: 'user', content: 'How many chair(s) are in this room?' }],
});
const chunks = [];
for await (const chunk of stream) chunks.push(chunk);
const text = chunks.map((c) => c.choices[0]?.delta?.content ?? '').join('');
const finished = chunks.find((c) => c.choices[0]?.finish_reason);
show('stream', { chunks: chunks.length, text, finish_reason: finished.choices[0].finish_reason,
  answer: finished.graft.answer, usage: chunks.at(-1).usage });
assert.equal(text, '5');
assert.ok(chunks.every((c) => c.object === 'chat.completion.chunk' && c.id === chunks[0].id && c.model === model));
assert.equal(chunks[0].choices[0].delta.role, 'assistant');
assert.equal(finished.choices[0].finish_reason, 'stop');
assert.equal(finished.graft.answer, 5);
assert.deepEqual(chunks.at(-1).choices, []);
assert.equal(chunks.at(-1).usage.total_tokens, 0);
// The SDK's own accumulating helper reads the same stream.
const helper = client.chat.completions.stream({ model, messages: [{ role: 'user', content: 'How many chair(s) are in this room?' }] });
const final = await helper.finalChatCompletion();
assert.equal(final.choices[0].message.content, '5');

// Errors: the SDK's own classes, from the one error shape.
const refused = async (promise, type) => {
  try {
    await promise;
  } catch (error) {
    assert.ok(error instanceof type, `${error.constructor.name}: ${error.message}`);
    show(type.name, { status: error.status, type: error.type, message: error.error?.message ?? error.message });
    return error;
  }
  assert.fail(`expected ${type.name}`);
};
const outsider = new OpenAI({ baseURL: `${baseUrl}/v1`, apiKey: 'not-the-key', maxRetries: 0 });
const unauthorized = await refused(outsider.chat.completions.create({ model, messages: [{ role: 'user', content: 'hi' }] }),
  OpenAI.AuthenticationError);
assert.equal(unauthorized.status, 401);
assert.equal(unauthorized.type, 'authentication_error');
await refused(outsider.models.list(), OpenAI.AuthenticationError);
const unknown = await refused(client.chat.completions.create({ model: 'gpt-4o', messages: [{ role: 'user', content: 'hi' }] }),
  OpenAI.NotFoundError);
assert.match(unknown.error.message, /graft\/<scene_id>/);
const bad = await refused(client.chat.completions.create({ model, messages: [{ role: 'user', content: 'How many chair(s) are in this room?' }],
  graft: { k: 'many' } }), OpenAI.BadRequestError);
assert.equal(bad.error.details.field, '/graft/k');

console.log('OpenAI SDK check passed');
