// What the checks that hold a served surface against openapi.yaml share:
// the pass/fail printer and the comparison of two request schemas on the
// keywords a caller's request is refused by.
export function checker() {
  const state = { failures: 0 };
  state.check = (ok, what) => {
    console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
    if (!ok) state.failures += 1;
    return ok;
  };
  return state;
}

// `node` with its $refs into `spec` followed.
export function resolveRef(spec, node) {
  while (node && node.$ref) node = node.$ref.replace('#/', '').split('/').reduce((n, k) => n[k], spec);
  return node;
}

// Types, enums and constants, bounds, patterns and formats, closedness; the
// items, properties, required lists and oneOf alternatives alike, nested.
// `ours` and `theirs` name the two sides in the messages.
const LIMITS = ['type', 'enum', 'const', 'minimum', 'maximum', 'minLength', 'maxLength', 'minItems', 'maxItems',
                'pattern', 'format', 'additionalProperties'];
export function sameSchema(spec, a, b, where, [ours, theirs]) {
  b = resolveRef(spec, b) ?? {};
  let ok = true;
  for (const key of LIMITS) {
    if (JSON.stringify(a[key]) !== JSON.stringify(b[key])) {
      console.log(`     ${where}.${key}: ${ours} ${JSON.stringify(a[key])}, ${theirs} ${JSON.stringify(b[key])}`);
      ok = false;
    }
  }
  if (a.oneOf || b.oneOf) {
    const x = a.oneOf ?? [], y = b.oneOf ?? [];
    if (x.length !== y.length) {
      console.log(`     ${where}.oneOf: ${ours} ${x.length} alternatives, ${theirs} ${y.length}`);
      ok = false;
    }
    for (let i = 0; i < Math.min(x.length, y.length); i += 1) {
      ok = sameSchema(spec, x[i], y[i], `${where}.oneOf[${i}]`, [ours, theirs]) && ok;
    }
  }
  if (a.items || b.items) ok = sameSchema(spec, a.items ?? {}, b.items ?? {}, `${where}.items`, [ours, theirs]) && ok;
  if (a.properties || b.properties) {
    const names = [...new Set([...Object.keys(a.properties ?? {}), ...Object.keys(b.properties ?? {})])];
    for (const name of names) {
      const x = (a.properties ?? {})[name], y = (b.properties ?? {})[name];
      if (!x || !y) {
        console.log(`     ${where}.${name}: only in ${x ? ours : theirs}`);
        ok = false;
      } else {
        ok = sameSchema(spec, x, y, `${where}.${name}`, [ours, theirs]) && ok;
      }
    }
    const required = (s) => JSON.stringify([...(s.required ?? [])].sort());
    if (required(a) !== required(b)) {
      console.log(`     ${where}.required: ${ours} ${required(a)}, ${theirs} ${required(b)}`);
      ok = false;
    }
  }
  return ok;
}
