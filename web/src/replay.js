// Reads a replay (gzip'd JSON lines, src/airhunt/replay/README.md) in the browser. Errors name
// the record (line) where reading stopped, as the C++ reader's do.

export const FORMAT_VERSION = 2;  // 2: the `world` record
const TYPES = new Set(['header', 'world', 'pose', 'tour', 'clusters', 'values', 'detection', 'object', 'vlm',
  'transition', 'frame', 'end']);

export class ReplayError extends Error {
  constructor(message, recordsRead) {
    super(message);
    this.name = 'ReplayError';
    this.recordsRead = recordsRead;
  }
}

function emptyLog() {
  return { header: null, poses: [], tours: [], clusters: [], values: [], detections: [], objects: [],
    vlm: [], transitions: [], frames: [], end: null, world: null, records: 0 };
}

function addRecord(log, rec, lineNo) {
  const where = `record ${lineNo}`;
  if (rec === null || typeof rec !== 'object' || Array.isArray(rec)) throw new ReplayError(`${where}: not a JSON object`, log.records);
  if (lineNo === 1 && rec.type !== 'header') throw new ReplayError(`${where}: the first record must be the header; is this a replay file?`, 0);
  if (!TYPES.has(rec.type)) throw new ReplayError(`${where}: unknown record type "${rec.type}"`, log.records);
  if (lineNo > 1 && rec.type === 'header') throw new ReplayError(`${where}: a second header`, log.records);
  if (log.end) throw new ReplayError(`${where}: a record after the end record`, log.records);
  const need = (field, kind) => {
    const v = rec[field];
    const ok = kind === 'array' ? Array.isArray(v) : typeof v === kind;
    if (!ok) throw new ReplayError(`${where} (${rec.type}): field '${field}' must be ${kind === 'array' ? 'an array' : 'a ' + kind}`, log.records);
  };
  switch (rec.type) {
    case 'header':
      need('format_version', 'number');
      if (rec.format_version > FORMAT_VERSION) throw new ReplayError(`${where}: format_version ${rec.format_version} is newer than this viewer's ${FORMAT_VERSION}`, 0);
      log.header = rec; break;
    case 'world': {
      if (log.world) throw new ReplayError(`${where}: a second world record`, log.records);
      need('ground', 'object'); need('prims', 'array'); need('palette', 'array');
      const g = rec.ground;
      if (!Array.isArray(g.rle) || g.rle.length % 2 !== 0) throw new ReplayError(`${where} (world): field 'ground.rle' must be pairs of integers`, log.records);
      let cells = 0;
      for (let i = 1; i < g.rle.length; i += 2) cells += g.rle[i];
      if (cells !== g.nx * g.ny) throw new ReplayError(`${where} (world): 'ground.rle' covers ${cells} cells, the raster has ${g.nx * g.ny}`, log.records);
      log.world = rec; break;
    }
    case 'pose': need('t', 'number'); need('p', 'array'); log.poses.push(rec); break;
    case 'tour': need('t', 'number'); need('wp', 'array'); log.tours.push(rec); break;
    case 'clusters': need('t', 'number'); need('c', 'array'); log.clusters.push(rec); break;
    case 'values':
      need('t', 'number'); need('vox', 'array');
      if (rec.vox.length % 5 !== 0) throw new ReplayError(`${where} (values): field 'vox' must hold 5 integers per voxel`, log.records);
      log.values.push(rec); break;
    case 'detection': need('t', 'number'); need('p', 'array'); log.detections.push(rec); break;
    case 'object': need('t', 'number'); need('p', 'array'); log.objects.push(rec); break;
    case 'vlm': need('send_t', 'number'); need('recv_t', 'number'); log.vlm.push(rec); break;
    case 'transition': need('t', 'number'); log.transitions.push(rec); break;
    case 'frame': need('t', 'number'); need('data', 'string'); log.frames.push(rec); break;
    case 'end': log.end = rec; break;
  }
  log.records += 1;
}

/** Parses decompressed JSON-lines text. `streamError` (a string) says the byte stream broke. */
export function parseReplayText(text, source, streamError = null) {
  const log = emptyLog();
  let pos = 0;
  let lineNo = 0;
  while (pos < text.length) {
    const nl = text.indexOf('\n', pos);
    lineNo += 1;
    if (nl < 0) {
      throw new ReplayError(`replay '${source}' record ${lineNo}: the file ends inside this record: truncated ` +
        `(${log.records} records before it are readable)`, log.records);
    }
    const line = text.slice(pos, nl);
    let rec;
    try {
      rec = JSON.parse(line);
    } catch {
      throw new ReplayError(`replay '${source}' record ${lineNo}: not a JSON object: "${line.slice(0, 40)}"`, log.records);
    }
    try {
      addRecord(log, rec, lineNo);
    } catch (e) {
      e.message = `replay '${source}' ${e.message}`;
      throw e;
    }
    pos = nl + 1;
  }
  if (log.records === 0) throw new ReplayError(`replay '${source}' is empty (no header record)`, 0);
  if (streamError) {
    throw new ReplayError(`replay '${source}' after record ${log.records}: the gzip stream is broken or truncated ` +
      `(${streamError}); was the run killed?`, log.records);
  }
  if (!log.end) {
    throw new ReplayError(`replay '${source}' stops after record ${log.records} without its end record: truncated ` +
      '(was the run killed?)', log.records);
  }
  return log;
}

/** Reads replay bytes (ArrayBuffer): gzip is inflated with DecompressionStream, plain text is read as is. */
export async function readReplayBytes(buffer, source) {
  const bytes = new Uint8Array(buffer);
  if (bytes.length === 0) throw new ReplayError(`replay '${source}' is empty`, 0);
  if (!(bytes[0] === 0x1f && bytes[1] === 0x8b)) {
    return parseReplayText(new TextDecoder().decode(bytes), source);
  }
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('gzip'));
  const reader = stream.getReader();
  const decoder = new TextDecoder();
  let text = '';
  let streamError = null;
  try {
    for (;;) {
      const { value, done } = await reader.read();
      if (done) break;
      text += decoder.decode(value, { stream: true });
    }
  } catch (e) {
    streamError = String(e && e.message ? e.message : e);
  }
  text += decoder.decode();
  return parseReplayText(text, source, streamError);
}

function upperBound(records, time, key) {
  let lo = 0, hi = records.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (records[mid][key] <= time) lo = mid + 1; else hi = mid;
  }
  return lo;
}

/** Latest element with t <= time in an array sorted by t (null when none). */
export function latestAt(records, time, key = 't') {
  const i = upperBound(records, time, key);
  return i > 0 ? records[i - 1] : null;
}

/** Number of elements with t <= time. */
export function countAt(records, time, key = 't') { return upperBound(records, time, key); }

/** Value voxels live at `time`: Map from "x,y,z" to [x, y, z, value_q, confidence_q]. */
export function valuesAt(log, time) {
  const live = new Map();
  for (const s of log.values) {
    if (s.t > time) break;
    if (s.full) live.clear();
    let x = 0, y = 0, z = 0;
    const v = s.vox;
    for (let i = 0; i < v.length; i += 5) {
      x += v[i]; y += v[i + 1]; z += v[i + 2];
      const key = `${x},${y},${z}`;
      if (v[i + 4] === 0) live.delete(key); else live.set(key, [x, y, z, v[i + 3], v[i + 4]]);
    }
  }
  return live;
}

export function duration(log) {
  let t = 0;
  const upd = (x) => { if (typeof x === 'number' && x > t) t = x; };
  if (log.poses.length) upd(log.poses[log.poses.length - 1].t);
  for (const q of log.vlm) upd(q.recv_t);
  for (const k of ['tours', 'clusters', 'values', 'detections', 'objects', 'transitions', 'frames']) {
    const a = log[k];
    if (a.length) upd(a[a.length - 1].t);
  }
  if (log.end) upd(log.end.t);
  return t;
}
