// The GraFT inspector: one page over the server's own REST API, no build
// step and nothing fetched from elsewhere. The API key, when the server asks
// for one, stays in this tab's sessionStorage and goes out as a bearer token.
'use strict';

const $ = (id) => document.getElementById(id);
const keyInput = $('api-key');
keyInput.value = sessionStorage.getItem('graft-api-key') || '';
keyInput.addEventListener('change', () => { sessionStorage.setItem('graft-api-key', keyInput.value); loadScenes(); });

function status(text, isError) {
  $('status').textContent = text;
  $('status').className = isError ? 'error' : '';
}

// fetch with the key; the error shape becomes an Error carrying its message.
async function api(path, body, accept) {
  const headers = { Accept: accept || 'application/json' };
  if (keyInput.value) headers.Authorization = `Bearer ${keyInput.value}`;
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  const reply = await fetch(path, { method: body === undefined ? 'GET' : 'POST', headers,
                                    body: body === undefined ? undefined : JSON.stringify(body) });
  if (!reply.ok) {
    let message = `${reply.status}`;
    try { message += ` ${(await reply.json()).error.message}`; } catch (_) { /* not the error shape */ }
    throw new Error(message);
  }
  return accept && accept !== 'application/json' ? reply.blob() : reply.json();
}

// Runs an action, reporting its failure in the status line instead of losing it.
function guarded(action) {
  return async (event) => {
    if (event) event.preventDefault();
    try {
      status('working...');
      await action();
      status('');
    } catch (e) {
      status(e.message, true);
    }
  };
}

const sceneId = () => $('scene').value;
const list = (text) => text.split(',').map((s) => s.trim()).filter(Boolean);
const cell = (row, value) => { const td = row.insertCell(); td.textContent = value; return td; };
const fixed = (x) => (typeof x === 'number' ? x.toFixed(3) : String(x));

async function loadScenes() {
  const { scenes } = await api('/v1/scenes');
  const select = $('scene');
  const previous = select.value;
  select.replaceChildren(...scenes.map((s) => new Option(s.id, s.id)));
  if (scenes.some((s) => s.id === previous)) select.value = previous;
  await loadScene();
}

async function loadScene() {
  if (!sceneId()) return;
  const scene = await api(`/v1/scenes/${encodeURIComponent(sceneId())}`);
  $('scene-summary').textContent =
    `${scene.id}: ${scene.objects} objects, ${scene.rooms.length} rooms, ${scene.frames} frames (${scene.format}, ${scene.dataset})`;
  $('rooms').replaceChildren(...scene.rooms.map((r) => {
    const li = document.createElement('li');
    li.textContent = `${r.id} ${r.label}${r.floor_area ? ` (${r.floor_area.toFixed(1)} m²)` : ''}`;
    return li;
  }));
  $('classes').replaceChildren(...scene.classes.map((c) => {
    const li = document.createElement('li');
    li.textContent = `${c.label} x${c.count}`;
    return li;
  }));
  $('class-names').replaceChildren(...scene.classes.map((c) => new Option(c.label)));
}

const bevMode = () => document.querySelector('input[name=bev-mode]:checked').value;
document.querySelectorAll('input[name=bev-mode]').forEach((radio) => radio.addEventListener('change', () => {
  $('bev-form').classList.toggle('route-mode', bevMode() === 'route');
}));

async function renderBev() {
  const route = bevMode() === 'route';
  const body = route
    ? { start: $('bev-from').value, facing: $('bev-facing').value, target: $('bev-target').value,
        waypoints: list($('bev-waypoints').value) }
    : { standing: $('bev-from').value, facing: $('bev-facing').value, target: $('bev-target').value };
  const reply = await api(`/v1/scenes/${encodeURIComponent(sceneId())}/bev/${bevMode()}`, body);
  $('bev-image').src = `data:${reply.image.media_type};base64,${reply.image.base64}`;
  $('bev-reading').textContent = route
    ? reply.steps.map((s) => s.text).join(' ')
    : `The target is ${reply.reading.hard} (${reply.reading.medium}; ${reply.reading.angle_deg.toFixed(1)}° from ahead).`;
  $('bev-key').replaceChildren(...(route ? reply.marks : reply.key).map((entry) => {
    const li = document.createElement('li');
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = entry.color;
    li.append(swatch, `${entry.mark} ${entry.name} (${entry.x.toFixed(2)}, ${entry.y.toFixed(2)})${entry.estimated ? ' estimated' : ''}`);
    return li;
  }));
}

async function rankFrames() {
  const body = { classes: list($('rank-classes').value), k: Number($('rank-k').value) || 2 };
  const ranking = await api(`/v1/scenes/${encodeURIComponent(sceneId())}/frames/rank`, body);
  const rows = $('rank-table').tBodies[0];
  rows.replaceChildren();
  const images = [];
  for (const frame of ranking.frames) {
    for (const target of frame.targets) {
      const row = rows.insertRow();
      [frame.rank, frame.index, target.object_id, target.visible, target.n, fixed(target.d), fixed(target.cos_angle),
       fixed(target.prox), fixed(target.ctr), fixed(target.cov)].forEach((v) => cell(row, v));
      cell(row, fixed(target.score)).className = 'score';
    }
    const blob = await api(`/v1/scenes/${encodeURIComponent(sceneId())}/frames/${frame.index}/image`, undefined, 'image/*');
    const img = document.createElement('img');
    img.alt = `frame ${frame.index}`;
    img.src = URL.createObjectURL(blob);
    images.push(img);
  }
  $('frame-images').replaceChildren(...images);
}

async function ask() {
  const body = { scene_id: sceneId(), question: $('ask-question').value, backbone: $('ask-backbone').value };
  const options = list($('ask-options').value);
  if (options.length) body.options = options;
  const result = await api('/v1/answer', body);
  const rows = [['answer', result.answer === null ? '(needs a model)' : result.answer_text || result.answer],
                ['family', result.family], ['module', result.module], ['backbone', result.backbone],
                ['needs model', result.needs_model ? result.needs_model_reason || 'yes' : 'no'],
                ['timings (ms)', Object.entries(result.timings_ms).map(([k, v]) => `${k} ${fixed(v)}`).join(', ')]];
  $('ask-result').replaceChildren(...rows.flatMap(([term, value]) => {
    const dt = document.createElement('dt');
    const dd = document.createElement('dd');
    dt.textContent = term;
    dd.textContent = value;
    return [dt, dd];
  }));
  $('ask-evidence').textContent = JSON.stringify(result.evidence, null, 2);
}

$('scene').addEventListener('change', guarded(loadScene));
$('bev-form').addEventListener('submit', guarded(renderBev));
$('rank-form').addEventListener('submit', guarded(rankFrames));
$('ask-form').addEventListener('submit', guarded(ask));
guarded(loadScenes)();
