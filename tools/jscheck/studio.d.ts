// The types Studio's scripts share (hindsight/studio/static/*.js), for the checker only: the page loads
// the scripts as plain <script> files that meet on one namespace, `window.HS`, and this file says what
// it holds. The JSON the server sends is `any` where it enters (HS.call); the shapes drawn from it
// (a map, an automaton, a run's replay) are written out here as studio/*.py builds them.

type Point = [number, number];

interface Region {
  name: string;
  points: Point[];
}

// A region the run discovers: shut behind its doors until `opens_at` (scenario `hidden:`).
interface HiddenRegion extends Region {
  doors?: [Point, Point][];
  opens_at?: number | null;
}

interface Door {
  points: [Point, Point];
  between: string[];
}

// A map as studio/ sends it (compiler/maps.py's regions, obstacles and doors).
interface StudioMap {
  path?: string;
  regions: Region[];
  obstacles?: Region[];
  doors?: Door[];
}

// A group of regions by name: [group, its regions].
type Group = [string, string[]];

interface MapViewOptions {
  hidden?: HiddenRegion[];
  groups?: Group[];
  extent?: Point[];
}

interface AutomatonState {
  id: number;
  region: string | null;
  goal: number;
  values: boolean[];
  successors: number[];
}

interface Automaton {
  states: AutomatonState[];
  initial: number[];
  inputs: string[];
  outputs: string[];
  regions?: { bits: string[]; names: string[] } | null;
}

interface RunEvent {
  t: number;
  kind: string;
  x?: number;
  y?: number;
  detail: any;
}

interface TimelineRow {
  name: string;
  group: string;
  intervals: [number, number][];
}

interface Resynthesis {
  time: number;
  region: string;
  sensor: string;
  states?: number | null;
  failure?: string;
  explanation?: string;
  goals?: string[];
}

interface GoalCount {
  text: string;
  met: number;
  vacuous?: number;
}

// A run as studio/replay.py gives it to the replay.
interface ReplayData {
  name?: string;
  map: StudioMap;
  hidden?: HiddenRegion[];
  groups?: Group[];
  duration: number;
  end: string;
  actions?: string;
  trace: { dt?: number; poses: [number, number, number][]; events: RunEvent[] };
  timeline?: TimelineRow[];
  changes?: { t: number; x: number; y: number; set: boolean; text: string }[];
  goals?: string[];
  resyntheses?: Resynthesis[];
  summary?: { states: number; violations: number; vacuous_known: boolean; goals: GoalCount[] } | null;
}

interface Diagnostic {
  severity: string;
  code: string;
  message: string;
  hint?: string | null;
  rendered: string;
  start: number | null;
  end: number;
}

interface EditorNames {
  regions: string[];
  groups: string[];
  sensors: string[];
  actions: string[];
}

interface EditorHooks {
  change?: () => void;
  caret?: (offset: number) => void;
  save?: () => void;
}

type Attributes = Record<string, string | number | boolean | null | undefined>;

// The elements of index.html the scripts use for more than a plain element.
interface StudioElements {
  cancel: HTMLButtonElement;
  export: HTMLButtonElement;
  file: HTMLSelectElement;
  "make-duration": HTMLInputElement;
  "make-start": HTMLSelectElement;
  "map-image": HTMLInputElement;
  "map-image-scale": HTMLInputElement;
  "play-start": HTMLSelectElement;
  run: HTMLButtonElement;
  save: HTMLButtonElement;
  scenario: HTMLSelectElement;
  synthesize: HTMLButtonElement;
}

// An element of the page by its id; a missing one is an error (the page and the script disagree).
interface ById {
  <K extends keyof StudioElements>(id: K): StudioElements[K];
  (id: string): HTMLElement;
}

// A sentence the server names: its line (when it has one) and text.
interface Rule {
  line?: number | null;
  text: string;
  origin?: string;
  note?: string | null;
}

// POST /api/play's answer: the controller's move, or why there is none.
interface PlayAnswer {
  moved: boolean;
  reason?: string;
  because?: Rule[];
  allowed?: string[][];
  state?: number;
  region?: string | null;
  outputs?: string[];
  goal?: number;
  goal_text?: string;
  sensors?: string[];
}

interface PlayState {
  state: number | null;
  view: MapView | null;
  step: number;
  live: boolean;
  answer: HTMLElement | null;
  log: HTMLElement | null;
}

// POST /api/counterplay's position: where the robot is against the environment's counter-strategy.
interface CounterPosition {
  state: number;
  region: string | null;
  actions: string[];
  sensors: string[];
  next_sensors: string[];
  blocking: { goal: number; text: string };
  meeting: { text?: string | null };
  deadlock: boolean;
  moves: { state: number; region: string; actions: string[] }[];
}

interface CounterPlay {
  job: string | null;
  view: MapView | null;
  box: HTMLElement | null;
  step: number;
  panel: HTMLElement | null;
  log: HTMLElement | null;
  why: HTMLElement | null;
  position: CounterPosition | null;
}

// The map editor's state (mapedit.js): `map` and `view` are set while it is open.
interface MapEditorState {
  active: boolean;
  map: StudioMap | null;
  path: string | null;
  view: MapView | null;
  selected: string | null;
  timer: number | undefined;
  drawing: Point[] | null;  // the corners so far, while a region is drawn
  image: string | null;  // the floor plan's object URL
  imageSize: [number, number] | null;
  extent: Point[];
  ok: boolean;
}

type FileKind = "spec" | "map" | "scenario";

interface StudioFiles {
  spec: string[];
  map: string[];
  scenario: string[];
}

// A sentence's place in the text and the regions it names (POST /api/check).
interface Place {
  index: number;
  start: number;
  end: number;
  regions: string[];
}

// POST /api/check's answer for the text in the editor.
interface CheckResult {
  ok?: boolean;
  diagnostics: Diagnostic[];
  names?: EditorNames;
  keywords?: string[];
  map?: StudioMap | null;
  sentences?: Place[];
  explain?: Explanation | null;
  groups?: Group[];
}

// POST /api/check's explanation of the mission (backends/explain.py): each sentence's GR(1) parts.
interface Explanation {
  sentences: {
    index: number;
    number: number;
    line: number;
    text: string;
    memory: string[];
    parts: { part: string; conjuncts: { formula: string; origin: string; note?: string | null }[] }[];
  }[];
  goals: { goal: number; sentence: number; note?: string | null }[];
}

// A synthesis job's result (studio/work.py): the verdict and what explains it.
interface SynthesisResult {
  kind: string;  // realizable, unrealizable, error or limit
  message?: string;
  seconds: number;
  // realizable
  automaton: Automaton;
  warnings: string[];
  pictures?: { regions?: string; automaton?: string; note?: string };
  by_goal: { goal: number; text: string; states: { id: number; region: string | null; actions: string[] }[] }[];
  // unrealizable
  reason?: string;
  text?: string;
  counter?: unknown;
  diagnosis?: {
    category: { message: string };
    core?: { sentences: { line: number; text: string }[]; alternatives: unknown[] } | null;
    playout?: {
      steps: { index: number; sensors: string[]; region: string | null; actions: string[]; note: string; stuck?: boolean }[];
      summary: string;
    } | null;
  } | null;
}

// The last synthesis, for Play and for marking results stale.
interface Synthesis {
  job: string;
  result: SynthesisResult;
  path: string;
  text: string;
}

// The page's state (app.js).
interface App {
  path: string | null;
  kind: FileKind | null;
  check: CheckResult | null;
  synth: Synthesis | null;
  saved: string;
  seq: number;
  files: StudioFiles | null;
  runs: Record<string, string>;  // a scenario: the mission it runs
  listed: string;
  session: string;
  exported: { name: string; text: string } | null;
}

interface HSNamespace {
  // map.js
  svg<K extends keyof SVGElementTagNameMap>(name: K, attributes?: Attributes, parent?: Node | null): SVGElementTagNameMap[K];
  el<K extends keyof HTMLElementTagNameMap>(
    name: K,
    attributes?: Attributes,
    parent?: Node | null,
    text?: string | number | null,
  ): HTMLElementTagNameMap[K];
  byId: ById;
  clear<T extends Node>(node: T): T;
  GROUP_COLOURS: string[];
  setLines(text: SVGTextElement, lines: string[]): void;
  centroid(points: Point[]): Point;
  MapView: typeof MapView;
  inside(point: Point, polygon: Point[]): boolean;
  edgeDistance(point: Point, polygon: Point[]): number;
  labelPoint(points: Point[]): Point;
  timeColour(f: number): string;
  drawStrategy(view: MapView, automaton: Automaton): number;
  drawAutomaton(container: Element, automaton: Automaton): SVGSVGElement;
  // replay.js
  MEMORY_STYLES: [string, string][];
  seconds(t: number): string;
  ticks(duration: number): number[];
  describeEvent(event: RunEvent): string;
  explanationOf(event: RunEvent): string | null;
  Replay: typeof Replay;
  beside(points: Point[], offset: number): Point[];
  track(poses: [number, number, number][], events: RunEvent[]): [number, number, number][];
  TIMELINE_MARKS: Record<string, string>;
  // editor.js
  Editor: typeof Editor;
  // app.js
  app: App;
  call(method: string, url: string, body?: unknown): Promise<any>;
  showTab(name: string): void;
  editor: Editor;
  loadFiles(): Promise<any>;
  dirty(): boolean;
  open(path: string): Promise<unknown>;
  markStale(): void;
  check(): Promise<void>;
  currentMap(): StudioMap | null;
  mentions(region: string): void;
  synthesize(): void;
  simulate(body: { path: string; text?: string }): void;
  replay: Replay;
  // mapedit.js
  mapEditor: MapEditorState;
  mapYaml(map: StudioMap): string;
  // play.js
  play: PlayState;
  setupPlay(): void;
  mopsy: CounterPlay;
  setupCounterPlay(box: HTMLElement, synth: Synthesis): void;
}

interface Window {
  HS: HSNamespace;
}
