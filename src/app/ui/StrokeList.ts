// The stroke list in the side panel: one row per stroke in session order (a later stroke wins
// where two are equally near a vertex): kind, the picked colour as a swatch, the intensity, an
// editable name, and buttons to hide, move up or down and delete. Clicking a row (or focusing its
// name) selects the stroke; the selected row is marked aria-current. Rows are kept per stroke id
// and updated in place, so focus and scroll survive every refresh; the list has a fixed height
// and scrolls (style.css), so nothing below it moves as strokes come and go.

import type { Stroke } from '../../core/formats/Session.ts';
import { relativeIntensity, strokeUi } from '../strokeUi.ts';

export interface StrokeListHandlers {
  select(id: string): void;
  rename(id: string, name: string): void;
  setHidden(id: string, hidden: boolean): void;
  move(id: string, to: number): void;
  remove(id: string): void;
}

interface Row {
  item: HTMLLIElement;
  kind: HTMLSpanElement;
  swatch: HTMLSpanElement;
  name: HTMLInputElement;
  intensity: HTMLSpanElement;
  hide: HTMLButtonElement;
  up: HTMLButtonElement;
  down: HTMLButtonElement;
  remove: HTMLButtonElement;
}

function button(text: string, className: string): HTMLButtonElement {
  const b = document.createElement('button');
  b.type = 'button';
  b.className = `icon ${className}`;
  b.textContent = text;
  return b;
}

export class StrokeList {
  private readonly rows = new Map<string, Row>();
  private strokes: readonly Stroke[] = [];
  private selected: string | null = null;

  constructor(
    private readonly list: HTMLOListElement,
    private readonly empty: HTMLElement,
    private readonly handlers: StrokeListHandlers,
  ) {}

  /** Shows `strokes` (a new array whenever they change; the same array is a no-op). */
  show(strokes: readonly Stroke[]): void {
    if (strokes === this.strokes) return;
    this.strokes = strokes;
    const ids = new Set(strokes.map((s) => s.id));
    for (const [id, row] of this.rows) {
      if (!ids.has(id)) {
        row.item.remove();
        this.rows.delete(id);
      }
    }
    const focused = this.list.contains(document.activeElement) ? (document.activeElement as HTMLElement) : null;
    strokes.forEach((stroke, index) => {
      const row = this.rows.get(stroke.id) ?? this.createRow(stroke.id);
      this.fill(row, stroke, index, strokes.length);
      // Move only rows out of place; a moved row loses the focus, which is given back below.
      const at = this.list.children[index];
      if (at !== row.item) this.list.insertBefore(row.item, at ?? null);
    });
    if (focused?.isConnected && document.activeElement !== focused && !(focused as HTMLButtonElement).disabled) focused.focus({ preventScroll: true });
    this.empty.hidden = strokes.length > 0;
    this.showSelection(this.selected);
  }

  showSelection(id: string | null): void {
    const changed = id !== this.selected;
    this.selected = id;
    for (const [rowId, row] of this.rows) {
      const selected = rowId === id;
      row.item.classList.toggle('selected', selected);
      if (selected) row.item.setAttribute('aria-current', 'true');
      else row.item.removeAttribute('aria-current');
    }
    const row = id && changed ? this.rows.get(id) : undefined;
    row?.item.scrollIntoView({ block: 'nearest' });
  }

  private createRow(id: string): Row {
    const item = document.createElement('li');
    item.dataset.id = id;
    const kind = document.createElement('span');
    kind.className = 'kind';
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    const name = document.createElement('input');
    name.type = 'text';
    name.className = 'name';
    name.spellcheck = false;
    const intensity = document.createElement('span');
    intensity.className = 'intensity';
    const hide = button('◐', 'hide');
    const up = button('▲', 'up');
    const down = button('▼', 'down');
    const remove = button('✕', 'delete');
    item.append(kind, swatch, name, intensity, hide, up, down, remove);
    const row: Row = { item, kind, swatch, name, intensity, hide, up, down, remove };
    this.rows.set(id, row);

    const { handlers } = this;
    const index = () => this.strokes.findIndex((s) => s.id === id);
    item.addEventListener('click', (e) => {
      if (!(e.target instanceof HTMLButtonElement)) handlers.select(id);
    });
    name.addEventListener('change', () => handlers.rename(id, name.value));
    name.addEventListener('keydown', (e) => {
      if (e.key === 'Enter') name.blur();
      else if (e.key === 'Escape') {
        const stroke = this.strokes[index()];
        if (stroke) name.value = strokeUi(stroke).name;
        name.blur();
        e.stopPropagation(); // Esc here only leaves the field
      }
    });
    hide.addEventListener('click', () => handlers.setHidden(id, hide.getAttribute('aria-pressed') !== 'true'));
    up.addEventListener('click', () => handlers.move(id, index() - 1));
    down.addEventListener('click', () => handlers.move(id, index() + 1));
    remove.addEventListener('click', () => handlers.remove(id));
    return row;
  }

  private fill(row: Row, stroke: Stroke, index: number, count: number): void {
    const ui = strokeUi(stroke);
    const kindName = stroke.kind === 'diffuse' ? 'Diffuse' : 'Specular';
    row.kind.textContent = stroke.kind === 'diffuse' ? 'D' : 'S';
    row.kind.title = `${kindName} stroke`;
    row.swatch.style.background = ui.hex;
    const intensity = relativeIntensity(stroke);
    row.swatch.title = `Picked colour ${ui.hex}, intensity ${intensity.toFixed(2)}`;
    row.intensity.textContent = `×${Number(intensity.toFixed(intensity < 10 ? 2 : 1))}`; // ×1, ×1.5, ×0.25
    row.intensity.title = 'Intensity: the brightest channel of the painted radiance relative to the picked colour';
    if (document.activeElement !== row.name) row.name.value = ui.name;
    row.name.setAttribute('aria-label', `Name of ${kindName.toLowerCase()} stroke ${index + 1}`);
    row.name.title = `${kindName} stroke "${ui.name}" (id ${stroke.id}): type to rename`;
    row.item.classList.toggle('hidden-stroke', ui.hidden);
    row.hide.setAttribute('aria-pressed', String(ui.hidden));
    row.hide.setAttribute('aria-label', `Hide ${ui.name}`);
    row.hide.title = ui.hidden ? 'Hidden: takes no part in the solve (click to show)' : 'Hide: leave this stroke out of the solve';
    row.up.disabled = index === 0;
    row.up.setAttribute('aria-label', `Move ${ui.name} up`);
    row.up.title = 'Move up (earlier; a later stroke wins where two are equally near)';
    row.down.disabled = index === count - 1;
    row.down.setAttribute('aria-label', `Move ${ui.name} down`);
    row.down.title = 'Move down (later: wins ties)';
    row.remove.setAttribute('aria-label', `Delete ${ui.name}`);
    row.remove.title = 'Delete this stroke (Delete)';
  }
}
