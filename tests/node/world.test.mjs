// web/js/world.js: the console's map read from a scenario as the server sends it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { worldFromScenario } from '../../web/js/world.js';

test('a route of [x, y, zone_scale] and {"at", ...} waypoints becomes [x, y, zoneScale] points', () => {
  const zigzag = JSON.parse(readFileSync(new URL('../../sim/scenarios/zigzag.json', import.meta.url), 'utf8'));
  assert.ok(zigzag.route.some((w) => !Array.isArray(w)), 'the shipped zigzag marks its passages');
  const world = worldFromScenario(zigzag);
  assert.equal(world.route.length, zigzag.route.length);
  assert.deepEqual(world.route[0], [20, 10, 1.5]);
  assert.deepEqual(world.route[2], [20, 26, 0.4]);
  const plain = worldFromScenario({ route: [{ at: [3, 4] }] });
  assert.deepEqual(plain.route, [[3, 4, 1]]);
});
