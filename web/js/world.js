// The static map of a scenario (sim/scenarios/README.md): outer bounds, wall segments, obstacle
// polygons, the route and the goal, in metres, read from the scenario JSON that the HTTP API
// returns with a mission or a session.

function boxCorners([cx, cy, w, h]) {
  return [[cx - w / 2, cy - h / 2], [cx + w / 2, cy - h / 2], [cx + w / 2, cy + h / 2], [cx - w / 2, cy + h / 2]];
}

// Returns {bounds: [x0, y0, x1, y1], walls: [[x1, y1, x2, y2]...], obstacles: [[[x, y]...]...],
// route: [[x, y, zoneScale]...], goal: [x0, y0, x1, y1] | null, zones: {zor, zoo, zoa}}.
export function worldFromScenario(scenario) {
  const world = scenario?.world ?? {};
  const bounds = world.bounds ?? [0, 0, 1, 1];
  const obstacles = (world.obstacles ?? []).map((o) => (o.box ? boxCorners(o.box) : o.polygon ?? []));
  return {
    name: scenario?.name ?? '',
    bounds,
    walls: world.walls ?? [],
    obstacles,
    route: scenario?.route ?? [],
    goal: scenario?.goal?.box ?? null,
    zones: { zor: 0.6, zoo: 1.5, zoa: 4, ...(scenario?.swarm?.zones ?? {}) },
    robotRadius: scenario?.swarm?.robot_radius ?? 0.15,
  };
}
