// The static map of a scenario (sim/scenarios/README.md): outer bounds, wall segments, obstacle
// polygons, the route and the goal, in metres, read from the scenario JSON that the HTTP API
// returns with a mission or a session.

function boxCorners([cx, cy, w, h]) {
  return [[cx - w / 2, cy - h / 2], [cx + w / 2, cy - h / 2], [cx + w / 2, cy + h / 2], [cx - w / 2, cy + h / 2]];
}

// A route waypoint as [x, y, zoneScale]: the scenario writes `[x, y, zone_scale]` or
// `{"at": [x, y], "zone_scale"?, "speed"?, "passage"?}`.
function waypoint(w) {
  return Array.isArray(w) ? w : [w.at[0], w.at[1], w.zone_scale ?? 1];
}

// Returns {bounds: [x0, y0, x1, y1], walls: [[x1, y1, x2, y2]...], obstacles: [[[x, y]...]...],
// route: [[x, y, zoneScale]...], goal: [x0, y0, x1, y1] | null, zones: {zor, zoo, zoa},
// link: null or {base: [x, y], rangeM: m | null, uplinkMs, downlinkMs, loss: mean, bursty}}.
export function worldFromScenario(scenario) {
  const world = scenario?.world ?? {};
  const bounds = world.bounds ?? [0, 0, 1, 1];
  const obstacles = (world.obstacles ?? []).map((o) => (o.box ? boxCorners(o.box) : o.polygon ?? []));
  return {
    name: scenario?.name ?? '',
    bounds,
    walls: world.walls ?? [],
    obstacles,
    route: (scenario?.route ?? []).map(waypoint),
    goal: scenario?.goal?.box ?? null,
    zones: { zor: 0.6, zoo: 1.5, zoa: 4, ...(scenario?.swarm?.zones ?? {}) },
    robotRadius: scenario?.swarm?.robot_radius ?? 0.15,
    link: linkFromScenario(scenario?.control?.link),
  };
}

// The long-run share of packets lost (a Gilbert-Elliott channel's stationary mix).
export function meanLoss(loss) {
  if (!loss) return 0;
  if (loss.model === 'bernoulli') return loss.p;
  const leave = loss.good_to_bad + loss.bad_to_good;
  const bad = leave > 0 ? loss.good_to_bad / leave : 0;
  return (1 - bad) * loss.loss_good + bad * loss.loss_bad;
}

// The conditions of a `link_conditions` event (or the scenario's) in the console's terms.
export function linkConditions(link, { loss, uplink, downlink }) {
  return {
    ...link,
    uplinkMs: uplink?.latency_ms ?? 0,
    downlinkMs: downlink?.latency_ms ?? 0,
    loss: meanLoss(loss),
    bursty: loss?.model === 'gilbert_elliott',
  };
}

function linkFromScenario(link) {
  if (!link) return null;
  return linkConditions({ base: link.base, rangeM: link.range_m ?? null, relay: link.relay ?? null }, link);
}
