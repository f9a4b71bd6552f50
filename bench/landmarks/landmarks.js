#!/usr/bin/env node
// Independent mouth measurements from a 68-point face-landmark detector, for comparing
// with dvm-track (issue 5). Reads raw RGB24 frames on stdin, writes one CSV row per frame.
//
//   ffmpeg -v error -i CLIP -f rawvideo -pix_fmt rgb24 - |
//     node landmarks.js --size 360x288 -o clip.landmarks.csv
//
// Detector: @vladmandic/face-api (SSD MobileNet v1 face detector + the 68-point landmark
// net, weights shipped in the npm package's model/ folder) on TensorFlow.js with the WASM
// backend (the .wasm files ship inside @tensorflow/tfjs-backend-wasm); `--backend cpu`
// uses the pure-JS backend instead. Points are 0-based (iBUG 68): 48/54 mouth corners,
// 51/57 outer upper/lower lip midpoints, 61-63 / 65-67 inner upper / lower lip.
//
// Columns (px):
//   frame          0-based index in decode order
//   status         ok | lost (no face found in this frame)
//   score          face detector confidence
//   width          |p48 - p54|
//   opening        (p62 - p66) projected on the mouth's normal (perpendicular to the corner
//                  line), clamped at 0: the inner gap at the middle
//   opening3       the same, mean over the pairs 61/67, 62/66, 63/65
//   upper, lower   distance of p51 above / p57 below the corner line (signed)
//   face_x,face_y,face_w,face_h   detector box
//   p48_x,p48_y … p67_x,p67_y     the 20 mouth points, for drawing
'use strict';

const fs = require('fs');
const path = require('path');

function usage(msg) {
  if (msg) process.stderr.write(`landmarks.js: ${msg}\n`);
  process.stderr.write('usage: landmarks.js --size WxH [-o OUT.csv] [--backend wasm|cpu] '
    + '[--min-confidence 0.3] < rgb24 frames\n');
  process.exit(2);
}

function parseArgs(argv) {
  const a = { size: null, out: null, backend: 'wasm', minConfidence: 0.3 };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    const v = () => { if (i + 1 >= argv.length) usage(`${k} needs a value`); return argv[++i]; };
    if (k === '--size') a.size = v();
    else if (k === '-o' || k === '--output') a.out = v();
    else if (k === '--backend') a.backend = v();
    else if (k === '--min-confidence') a.minConfidence = Number(v());
    else if (k === '-h' || k === '--help') usage();
    else usage(`unknown argument '${k}'`);
  }
  const m = /^(\d+)x(\d+)$/.exec(a.size || '');
  if (!m) usage('--size WxH is required (e.g. from ffprobe)');
  a.w = Number(m[1]);
  a.h = Number(m[2]);
  if (!(a.w > 0 && a.h > 0)) usage(`bad --size '${a.size}'`);
  if (!['wasm', 'cpu'].includes(a.backend)) usage(`bad --backend '${a.backend}'`);
  if (!(a.minConfidence > 0 && a.minConfidence < 1)) usage('--min-confidence must be in (0,1)');
  return a;
}

async function setup(backend) {
  const tf = require('@tensorflow/tfjs');
  if (backend === 'wasm') {
    const wasm = require('@tensorflow/tfjs-backend-wasm');
    const dir = path.dirname(require.resolve('@tensorflow/tfjs-backend-wasm/dist/tfjs-backend-wasm.wasm'));
    wasm.setWasmPaths(dir + path.sep);
    if (typeof wasm.setThreadsCount === 'function') wasm.setThreadsCount(1);
  }
  await tf.setBackend(backend);
  await tf.ready();
  const faceapi = require('@vladmandic/face-api/dist/face-api.node-wasm.js');
  const modelDir = path.join(path.dirname(require.resolve('@vladmandic/face-api/package.json')), 'model');
  for (const f of ['ssd_mobilenetv1_model.bin', 'face_landmark_68_model.bin']) {
    if (!fs.existsSync(path.join(modelDir, f))) throw new Error(`model file missing: ${path.join(modelDir, f)}`);
  }
  await faceapi.nets.ssdMobilenetv1.loadFromDisk(modelDir);
  await faceapi.nets.faceLandmark68Net.loadFromDisk(modelDir);
  return { tf, faceapi };
}

function mouth(pts) {
  const c0 = pts[48], c1 = pts[54];
  const dx = c1.x - c0.x, dy = c1.y - c0.y;
  const width = Math.hypot(dx, dy);
  // unit normal pointing up in the image (towards the nose)
  let nx = dy / width, ny = -dx / width;
  if (ny > 0) { nx = -nx; ny = -ny; }
  const along = (p, q) => (p.x - q.x) * nx + (p.y - q.y) * ny;
  const gap = (a, b) => Math.max(0, along(pts[a], pts[b]));
  return {
    width,
    opening: gap(62, 66),
    opening3: (gap(61, 67) + gap(62, 66) + gap(63, 65)) / 3,
    upper: along(pts[51], c0),
    lower: -along(pts[57], c0),
  };
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const { tf, faceapi } = await setup(args.backend);
  const opts = new faceapi.SsdMobilenetv1Options({ minConfidence: args.minConfidence, maxResults: 1 });
  const frameBytes = args.w * args.h * 3;

  const header = ['frame', 'status', 'score', 'width', 'opening', 'opening3', 'upper', 'lower',
    'face_x', 'face_y', 'face_w', 'face_h'];
  for (let i = 48; i < 68; i++) header.push(`p${i}_x`, `p${i}_y`);
  const rows = [header.join(',')];
  const f3 = (x) => x.toFixed(3);

  let frame = 0, lost = 0;
  const t0 = Date.now();
  async function process1(buf) {
    const t = tf.tensor3d(new Uint8Array(buf.buffer, buf.byteOffset, frameBytes), [args.h, args.w, 3], 'int32');
    let r;
    try {
      r = await faceapi.detectSingleFace(t, opts).withFaceLandmarks();
    } finally {
      tf.dispose(t);
    }
    if (!r) {
      lost++;
      rows.push([frame, 'lost', ...Array(header.length - 2).fill('')].join(','));
    } else {
      const pts = r.landmarks.positions;
      const m = mouth(pts);
      const b = r.detection.box;
      const row = [frame, 'ok', f3(r.detection.score), f3(m.width), f3(m.opening), f3(m.opening3),
        f3(m.upper), f3(m.lower), f3(b.x), f3(b.y), f3(b.width), f3(b.height)];
      for (let i = 48; i < 68; i++) row.push(f3(pts[i].x), f3(pts[i].y));
      rows.push(row.join(','));
    }
    frame++;
  }

  let pending = Buffer.alloc(0);
  for await (const chunk of process.stdin) {
    pending = pending.length ? Buffer.concat([pending, chunk]) : chunk;
    while (pending.length >= frameBytes) {
      const buf = Buffer.from(pending.subarray(0, frameBytes));
      pending = pending.subarray(frameBytes);
      await process1(buf);
    }
  }
  if (pending.length) {
    throw new Error(`stdin ended inside a frame (${pending.length} of ${frameBytes} bytes): wrong --size?`);
  }
  if (frame === 0) throw new Error('no frames on stdin');
  const text = rows.join('\n') + '\n';
  if (args.out) {
    const tmp = `${args.out}.tmp-${process.pid}`;
    fs.writeFileSync(tmp, text);
    fs.renameSync(tmp, args.out);
  } else {
    process.stdout.write(text);
  }
  const s = (Date.now() - t0) / 1000;
  process.stderr.write(`landmarks.js: ${frame} frames, ${lost} lost, ${(frame / s).toFixed(1)} frames/s `
    + `(backend ${tf.getBackend()})\n`);
}

main().catch((e) => {
  process.stderr.write(`landmarks.js: ${e && e.message ? e.message : e}\n`);
  process.exit(1);
});
