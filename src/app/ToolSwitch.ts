// The tool in hand: Diffuse brush (B), Specular brush (S), Select stroke (V), Rotate lighting (R),
// or none (Esc). Exactly one tool listens to the left button at a time; the toolbar's buttons show
// which (aria-pressed) and the viewport's classes set its cursor. Putting Select stroke down
// deselects the stroke.

import type { DesignEngine } from './DesignEngine.ts';
import type { Painting } from './Painting.ts';
import type { StrokeSelection } from './StrokeSelection.ts';
import type { RotateLightingTool } from './tools/RotateLightingTool.ts';
import type { SelectStrokeTool } from './tools/SelectStrokeTool.ts';
import type { StatusBar } from './ui/StatusBar.ts';

export type Tool = 'diffuse' | 'specular' | 'select' | 'rotate' | null;

export interface ToolButtons {
  toolDiffuse: HTMLButtonElement;
  toolSpecular: HTMLButtonElement;
  toolSelect: HTMLButtonElement;
  toolRotate: HTMLButtonElement;
  viewportWrap: HTMLElement;
}

export interface ToolSet {
  readonly painting: Painting;
  readonly select: SelectStrokeTool;
  readonly rotate: RotateLightingTool;
}

/** What the status bar says as each tool is taken up (the last tool's words would be stale). */
const HINTS: Record<NonNullable<Tool> | 'none', string> = {
  diffuse: 'Diffuse brush: paint the colour a place should have; the light is solved to make it so.',
  specular: 'Specular brush: paint a highlight where you want to see one from here; the light is placed so that it shows there from this view.',
  select: 'Select stroke: click a stroke to select it, drag it to move it over the surface.',
  rotate: 'Rotate lighting: press on a highlight or a shadow on the model and drag it where you want it. Esc during the drag puts the light back.',
  none: 'No tool: a left-drag orbits the camera. B, S, V or R takes a tool up.',
};

export class ToolSwitch {
  private current: Tool = 'diffuse';
  private readonly buttons: ToolButtons;
  private readonly tools: ToolSet;
  private readonly engine: DesignEngine;
  private readonly selection: StrokeSelection;
  private readonly status: StatusBar;

  constructor(buttons: ToolButtons, tools: ToolSet, engine: DesignEngine, selection: StrokeSelection, status: StatusBar) {
    this.buttons = buttons;
    this.tools = tools;
    this.engine = engine;
    this.selection = selection;
    this.status = status;
    buttons.toolDiffuse.addEventListener('click', () => this.set('diffuse'));
    buttons.toolSpecular.addEventListener('click', () => this.set('specular'));
    buttons.toolSelect.addEventListener('click', () => this.set('select'));
    buttons.toolRotate.addEventListener('click', () => this.set('rotate'));
    // The brushes' cursor only once they can paint.
    engine.on('ready', () => this.showPainting());
  }

  get tool(): Tool {
    return this.current;
  }

  set(tool: Tool): void {
    if (tool !== 'select' && this.selection.selected) this.selection.select(null);
    const previous = this.current;
    this.current = tool;
    const { painting, select, rotate } = this.tools;
    painting.diffuse.active = tool === 'diffuse';
    painting.specular.active = tool === 'specular';
    select.active = tool === 'select';
    rotate.active = tool === 'rotate';
    const { viewportWrap } = this.buttons;
    this.buttons.toolDiffuse.setAttribute('aria-pressed', String(tool === 'diffuse'));
    this.buttons.toolSpecular.setAttribute('aria-pressed', String(tool === 'specular'));
    this.buttons.toolSelect.setAttribute('aria-pressed', String(tool === 'select'));
    this.buttons.toolRotate.setAttribute('aria-pressed', String(tool === 'rotate'));
    viewportWrap.classList.toggle('rotate-tool', tool === 'rotate');
    viewportWrap.classList.toggle('selecting', tool === 'select');
    if (tool !== 'select') viewportWrap.classList.remove('over-stroke');
    this.showPainting();
    if (tool !== previous) this.status.show(HINTS[tool ?? 'none']);
    if (!painting.active) painting.showOutline(null);
  }

  private showPainting(): void {
    this.buttons.viewportWrap.classList.toggle('painting', this.tools.painting.active && this.engine.ready);
  }
}
