// The load benchmarks' scenario: open_field with N robots spawned at 0.3 robots per square metre,
// no route and no goal. Usage: node make_field.mjs N OUT.json
import { readFileSync, writeFileSync } from 'node:fs';

const [robots, out] = process.argv.slice(2);
const n = Number(robots);
if (!Number.isInteger(n) || n < 1 || !out) {
  console.error('usage: node make_field.mjs ROBOTS OUT.json');
  process.exit(2);
}
const s = JSON.parse(readFileSync(new URL('../../sim/scenarios/open_field.json', import.meta.url), 'utf8'));
const side = Math.sqrt(n / 0.3) + 2;
s.name = `open_field_${n}`;
s.world.bounds = [0, 0, side, side];
s.swarm.count = n;
s.swarm.spawn.box = [1, 1, side - 1, side - 1];
delete s.route;
delete s.goal;
writeFileSync(out, JSON.stringify(s));
