// Pointer gestures on an element: a drag pans, the wheel zooms at the pointer, two fingers pinch,
// and a press released without moving is a click. Positions are CSS px from the element's corner.

const DRAG_THRESHOLD_PX = 2; // smaller moves still count as a click
const WHEEL_ZOOM_PER_DELTA = 0.0015;

// handlers: { pan(dx, dy), zoom(px, py, factor), click(px, py) }.
export function bindGestures(element, handlers) {
  const pointers = new Map();
  let moved = false;
  let pinch = null;
  const local = (e) => {
    const r = element.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  };
  element.addEventListener('pointerdown', (e) => {
    element.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, local(e));
    moved = false;
    pinch = null;
  });
  element.addEventListener('pointermove', (e) => {
    const last = pointers.get(e.pointerId);
    if (!last) return;
    const now = local(e);
    pointers.set(e.pointerId, now);
    if (pointers.size === 2) {
      const [a, b] = [...pointers.values()];
      const span = Math.hypot(a[0] - b[0], a[1] - b[1]);
      if (pinch) handlers.zoom((a[0] + b[0]) / 2, (a[1] + b[1]) / 2, span / pinch);
      pinch = span;
      moved = true;
      return;
    }
    const dx = now[0] - last[0];
    const dy = now[1] - last[1];
    if (dx === 0 && dy === 0) return;
    if (!moved && Math.hypot(dx, dy) < DRAG_THRESHOLD_PX) return;
    moved = true;
    handlers.pan(dx, dy);
  });
  const end = (e) => {
    const at = pointers.get(e.pointerId);
    pointers.delete(e.pointerId);
    if (e.type === 'pointerup' && at && !moved && pointers.size === 0) handlers.click(at[0], at[1]);
  };
  element.addEventListener('pointerup', end);
  element.addEventListener('pointercancel', end);
  element.addEventListener('wheel', (e) => {
    e.preventDefault();
    const [px, py] = local(e);
    handlers.zoom(px, py, Math.exp(-e.deltaY * WHEEL_ZOOM_PER_DELTA));
  }, { passive: false });
}
