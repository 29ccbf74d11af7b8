// keyfit's HTML report: reads the data embedded in #keyfit-data (src/io/report_data.h) and
// draws the summary, the stick-figure player, the error over time and the channel plots.
// Plain canvas 2D, no library: the page must work offline and load nothing.
'use strict';

(function () {
  const DEG = '\u00b0';

  // ---- decoding -----------------------------------------------------------------------
  function bytesOf(text) {
    const binary = atob(text);
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
    return new DataView(bytes.buffer);
  }
  function float32s(text) {
    const view = bytesOf(text);
    const out = new Float32Array(view.byteLength / 4);
    for (let i = 0; i < out.length; ++i) out[i] = view.getFloat32(4 * i, true);
    return out;
  }
  function float64s(text) {
    const view = bytesOf(text);
    const out = new Float64Array(view.byteLength / 8);
    for (let i = 0; i < out.length; ++i) out[i] = view.getFloat64(8 * i, true);
    return out;
  }

  // ---- curves, as keyfit's curve.h and vector_key.h evaluate them -----------------------
  // keys: Float64Array of [frame, value, in.frame, in.value, out.frame, out.value] per key.
  function solveParameter(p0, p1, t0, t1, frame) {
    const c0 = p0, c1 = t0, c2 = -3 * p0 + 3 * p1 - 2 * t0 - t1, c3 = 2 * p0 - 2 * p1 + t0 + t1;
    if (frame <= p0) return 0;
    if (frame >= p1) return 1;
    let lo = 0, hi = 1, u = (frame - p0) / (p1 - p0);
    for (let iteration = 0; iteration < 100; ++iteration) {
      const f = c0 + u * (c1 + u * (c2 + u * c3)) - frame;
      if (f < 0) lo = u; else hi = u;
      if (Math.abs(f) < 1e-13 * Math.max(1, Math.abs(frame)) || hi - lo < 1e-15) break;
      const slope = c1 + u * (2 * c2 + u * 3 * c3);
      let next = slope > 0 ? u - f / slope : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      u = next;
    }
    return u;
  }
  function keyIndexBefore(frames, count, frame) {
    let lo = 0, hi = count - 1;  // frames[lo] <= frame < frames[hi]
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (frames(mid) <= frame) lo = mid; else hi = mid;
    }
    return lo;
  }
  function evaluateCurve(keys, frame) {
    const n = keys.length / 6;
    if (n === 0) return 0;
    if (frame <= keys[0]) return keys[1];
    if (frame >= keys[6 * (n - 1)]) return keys[6 * (n - 1) + 1];
    const k = keyIndexBefore((i) => keys[6 * i], n, frame);
    const a = 6 * k, b = 6 * (k + 1);
    const u = solveParameter(keys[a], keys[b], keys[a + 4], keys[b + 2], frame);
    const u2 = u * u, u3 = u2 * u;
    const h01 = -2 * u3 + 3 * u2, h10 = u3 - 2 * u2 + u, h11 = u3 - u2;
    return keys[a + 1] + h01 * (keys[b + 1] - keys[a + 1]) + h10 * keys[a + 5] + h11 * keys[b + 3];
  }
  // A marker span's keys: [frame, x, y, z, in x, in y, in z, out x, out y, out z] per key,
  // slopes per frame; the value of `axis` at `frame` inside the span.
  function evaluateSpan(keys, axis, frame) {
    const n = keys.length / 10;
    if (frame <= keys[0]) return keys[1 + axis];
    if (frame >= keys[10 * (n - 1)]) return keys[10 * (n - 1) + 1 + axis];
    const k = keyIndexBefore((i) => keys[10 * i], n, frame);
    const a = 10 * k, b = 10 * (k + 1);
    const d = keys[b] - keys[a], s = (frame - keys[a]) / d, s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * keys[a + 1 + axis] + (s3 - 2 * s2 + s) * d * keys[a + 7 + axis] +
           (-2 * s3 + 3 * s2) * keys[b + 1 + axis] + (s3 - s2) * d * keys[b + 4 + axis];
  }
  function evaluateMarker(spans, axis, frame) {
    for (const span of spans) {
      if (frame >= span.first && frame <= span.last) return evaluateSpan(span.keys, axis, frame);
    }
    return NaN;  // a gap: no curve here
  }

  // ---- formatting ---------------------------------------------------------------------
  function fmt(value, digits) {
    if (value === null || value === undefined || !isFinite(value)) return '-';
    return Number(value).toPrecision(digits || 4).replace(/(\.\d*?)0+(e|$)/, '$1$2').replace(/\.(e|$)/, '$1');
  }
  function percent(part, whole) { return whole > 0 ? (100 * part / whole).toFixed(2) + '%' : '-'; }
  function element(tag, attributes, children) {
    const node = document.createElement(tag);
    for (const [name, value] of Object.entries(attributes || {})) node.setAttribute(name, value);
    for (const child of children || []) {
      node.append(child instanceof Node ? child : document.createTextNode(String(child)));
    }
    return node;
  }
  function table(head, rows, numeric) {
    const tr = (cells, tag) => element('tr', {}, cells.map((cell, i) =>
      element(tag, numeric && numeric[i] ? { class: 'num' } : {}, [cell])));
    return element('table', {}, [element('thead', {}, head ? [tr(head, 'th')] : []),
      element('tbody', {}, rows.map((row) => tr(row, 'td')))]);
  }
  // Ticks at 1, 2 or 5 times a power of ten.
  function ticks(lo, hi, count) {
    const span = hi - lo;
    if (!(span > 0)) return [lo];
    const raw = span / count, power = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw);
    const out = [];
    for (let t = Math.ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) out.push(Math.abs(t) < 1e-12 * step ? 0 : t);
    return out;
  }
  // Green (no error) to yellow to red (the scale's top): the error colour of joints and markers.
  function errorColour(share) {
    const s = Math.max(0, Math.min(1, share));
    const hue = 120 * (1 - s);
    return 'hsl(' + hue.toFixed(0) + ', 85%, ' + (s > 0.5 ? 50 : 45) + '%)';
  }

  // ---- the model: data, curves and errors -----------------------------------------------
  const data = JSON.parse(document.getElementById('keyfit-data').textContent);
  const frames = data.frames;
  const unit = data.unit;
  const summary = data.summary;

  // Forward kinematics as keyfit's kinematics.h does it: local = translate(offset with each
  // position channel's axis replaced) * R_first * R_second * R_third (the listed order).
  function axisRotation(axis, degrees) {
    const r = degrees * Math.PI / 180, c = Math.cos(r), s = Math.sin(r);
    if (axis === 0) return [1, 0, 0, 0, c, -s, 0, s, c];
    if (axis === 1) return [c, 0, s, 0, 1, 0, -s, 0, c];
    return [c, -s, 0, s, c, 0, 0, 0, 1];
  }
  function multiply(a, b) {
    const out = new Array(9);
    for (let i = 0; i < 3; ++i) {
      for (let j = 0; j < 3; ++j) out[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    }
    return out;
  }
  const AXIS = { X: 0, Y: 1, Z: 2 };
  function posesAt(valueOf, frame, out, base) {
    const rotations = [];
    data.joints.forEach((joint, j) => {
      const t = joint.offset.slice();
      const degrees = [0, 0, 0];
      let rotates = false;
      joint.channels.forEach((name, n) => {
        const value = valueOf(joint.channel_offset + n)[frame];
        if (name.endsWith('position')) t[AXIS[name[0]]] = value;
        else { degrees[AXIS[name[0]]] = value; rotates = true; }
      });
      const order = joint.rotation_order;
      let local = [1, 0, 0, 0, 1, 0, 0, 0, 1];
      if (rotates) {
        local = multiply(multiply(axisRotation(order[0], degrees[order[0]]), axisRotation(order[1], degrees[order[1]])),
          axisRotation(order[2], degrees[order[2]]));
      }
      const i = base + 3 * j;
      if (joint.parent < 0) {
        rotations.push(local);
        out[i] = t[0]; out[i + 1] = t[1]; out[i + 2] = t[2];
      } else {
        const r = rotations[joint.parent], p = base + 3 * joint.parent;
        out[i] = out[p] + r[0] * t[0] + r[1] * t[1] + r[2] * t[2];
        out[i + 1] = out[p + 1] + r[3] * t[0] + r[4] * t[1] + r[5] * t[2];
        out[i + 2] = out[p + 2] + r[6] * t[0] + r[7] * t[1] + r[8] * t[2];
        rotations.push(multiply(r, local));
      }
    });
  }
  function worldPositions(valueOf) {
    const count = data.joints.length, out = new Float64Array(frames * count * 3);
    for (let f = 0; f < frames; ++f) posesAt(valueOf, f, out, 3 * f * count);
    return out;
  }

  function buildFigure(series) {
    const figure = { names: [], parents: [], data: null, fitted: null, error: null, skeleton: false };
    if (data.joints.length > 0) {
      figure.skeleton = true;
      figure.names = data.joints.map((j) => j.name);
      figure.parents = data.joints.map((j) => j.parent);
      figure.data = worldPositions((c) => series.channelData[c]);
      figure.fitted = worldPositions((c) => series.channelCurve[c]);
    } else {
      const m = data.markers.length;
      figure.names = data.markers.map((marker) => marker.name);
      figure.parents = figure.names.map(() => -1);
      figure.data = float32s(data.marker_data);
      figure.fitted = new Float64Array(frames * m * 3);
      data.markers.forEach((marker, i) => {
        for (let f = 0; f < frames; ++f) {
          for (let axis = 0; axis < 3; ++axis) {
            figure.fitted[3 * (f * m + i) + axis] = evaluateMarker(marker.spansDecoded, axis, f);
          }
        }
      });
    }
    const count = figure.names.length;
    figure.count = count;
    figure.error = new Float32Array(frames * count);
    figure.worst = new Float32Array(frames);
    let largest = 0;
    for (let f = 0; f < frames; ++f) {
      let worst = 0;
      for (let p = 0; p < count; ++p) {
        const i = 3 * (f * count + p);
        const dx = figure.data[i] - figure.fitted[i], dy = figure.data[i + 1] - figure.fitted[i + 1],
          dz = figure.data[i + 2] - figure.fitted[i + 2];
        const e = Math.sqrt(dx * dx + dy * dy + dz * dz);
        figure.error[f * count + p] = e;  // NaN where a marker is a gap
        if (e > worst) worst = e;
      }
      figure.worst[f] = worst;
      if (worst > largest) largest = worst;
    }
    const jointTolerance = summary.settings && summary.settings.joint_tolerance;
    figure.tolerance = figure.skeleton ? (jointTolerance || null)
      : Math.max(0, ...data.markers.map((marker) => marker.tolerance));
    figure.scale = figure.tolerance || largest || 1;
    figure.scaleName = figure.tolerance ? (figure.skeleton ? 'joint tolerance' : 'largest marker tolerance')
      : 'largest error';
    return figure;
  }

  // Every plotted series: a joint's channel, or one axis of a marker.
  function buildSeries() {
    const series = [];
    series.channelData = [];
    series.channelCurve = [];
    data.channels.forEach((channel) => {
      const values = float32s(channel.data);
      const keys = float64s(channel.key_data);
      const curveAtFrames = new Float64Array(frames);
      for (let f = 0; f < frames; ++f) curveAtFrames[f] = evaluateCurve(keys, f);
      series.channelData.push(values);
      series.channelCurve.push(curveAtFrames);
      const rotation = channel.kind === 'rotation';
      series.push({
        label: channel.label, owner: channel.joint, unit: channel.unit, rotation: rotation,
        tolerance: channel.tolerance, jitter: channel.jitter, keys: channel.keys, rms: channel.rms,
        max: channel.max, maxFrame: channel.max_frame, data: values, seen: null,
        curve: (frame) => evaluateCurve(keys, frame),
        keyPoints: () => {
          const out = [];
          for (let k = 0; k < keys.length; k += 6) {
            out.push({ frame: keys[k], value: keys[k + 1],
              before: [keys[k] - keys[k + 2] / 3, keys[k + 1] - keys[k + 3] / 3],
              after: [keys[k] + keys[k + 4] / 3, keys[k + 1] + keys[k + 5] / 3],
              first: k === 0, last: k + 6 === keys.length });
          }
          return out;
        },
        toleranceName: 'tolerance',
      });
    });
    const markerData = data.markers.length ? float32s(data.marker_data) : null;
    const m = data.markers.length;
    data.markers.forEach((marker, i) => {
      for (let axis = 0; axis < 3; ++axis) {
        const values = new Float32Array(frames);
        for (let f = 0; f < frames; ++f) values[f] = markerData[3 * (f * m + i) + axis];
        series.push({
          label: marker.name + '.' + 'xyz'[axis], owner: i, unit: unit, rotation: false,
          tolerance: marker.tolerance, jitter: marker.jitter, keys: marker.keys, rms: marker.rms,
          max: marker.max, maxFrame: marker.max_frame, data: values,
          curve: (frame) => evaluateMarker(marker.spansDecoded, axis, frame),
          keyPoints: () => markerKeyPoints(marker.spansDecoded, axis),
          toleranceName: '3D tolerance', markerFigures: true,
        });
      }
    });
    // Worst first: the largest error as a share of the tolerance (of the jitter without one).
    // Ties (a tolerance fit takes many channels to 100%) go by the RMS error's share.
    for (const s of series) {
      const scale = s.tolerance > 0 ? s.tolerance : (s.jitter > 0 ? s.jitter : 1);
      s.score = Math.round(200 * s.max / scale) / 200;
      s.rmsScore = s.rms / scale;
    }
    const ranked = series.slice().sort((a, b) => b.score - a.score || b.rmsScore - a.rmsScore);
    ranked.channelData = series.channelData;
    ranked.channelCurve = series.channelCurve;
    return ranked;
  }
  function markerKeyPoints(spans, axis) {
    const out = [];
    for (const span of spans) {
      const k = span.keys, n = k.length / 10;
      for (let i = 0; i < n; ++i) {
        const frame = k[10 * i], value = k[10 * i + 1 + axis];
        const back = i > 0 ? (frame - k[10 * (i - 1)]) / 3 : 0;
        const ahead = i + 1 < n ? (k[10 * (i + 1)] - frame) / 3 : 0;
        out.push({ frame: frame, value: value,
          before: [frame - back, value - back * k[10 * i + 4 + axis]],
          after: [frame + ahead, value + ahead * k[10 * i + 7 + axis]],
          first: i === 0, last: i + 1 === n });
      }
    }
    return out;
  }

  for (const marker of data.markers) {
    marker.spansDecoded = marker.spans.map((span) => ({ first: span.first, last: span.last,
      keys: float64s(span.key_data) }));
  }
  const series = buildSeries();
  const figure = buildFigure(series);
  const state = { frame: 0, playing: false, speed: 1, selected: -1, seriesIndex: 0,
    view: [0, Math.max(1, frames - 1)] };

  // ---- the summary ----------------------------------------------------------------------
  function toleranceText(value, unitName, automatic) {
    return value === null || value === undefined ? automatic : fmt(value) + ' ' + unitName;
  }
  function renderSummary() {
    document.getElementById('input-name').textContent = data.input;
    const s = summary, st = s.settings || {};
    const seconds = frames * data.frame_time;
    const run = [
      ['Input', data.input],
      ['Frames', frames + ' at ' + fmt(1 / data.frame_time) + ' fps (' + seconds.toFixed(2) + ' s)'],
      ['Length unit', unit],
      ['Method', s.method === 'paper' ? 'paper (\u00d6nder et al. 2006)' : 'default (a tolerance at every frame, fewest keys)'],
    ];
    if (s.method !== 'paper') {
      const auto = 'automatic (per channel, from its jitter)';
      if (data.channels.length) {
        run.push(['Rotation tolerance', toleranceText(st.rotation_tolerance, 'deg', auto)]);
        run.push(['Translation tolerance', toleranceText(st.translation_tolerance, unit, auto)]);
        run.push(['Joint tolerance', toleranceText(st.joint_tolerance, unit + ' (world space)', 'not used')]);
        run.push(['Keys', 'times per ' + st.keys + '; curve ' + (st.curve === 'weighted'
          ? 'weighted (free time handles)' : 'hermite (time handles at a third of the key interval)')]);
      }
      if (data.markers.length) {
        run.push(['Marker tolerance', toleranceText(st.marker_tolerance, unit + ' (3D)', 'automatic (per marker, from its jitter)')]);
        run.push(['Gaps bridged up to', s.markers.max_gap + ' frames']);
      }
      const filters = [];
      if (st.lowpass_hz) filters.push('low-pass ' + fmt(st.lowpass_hz) + ' Hz, order ' + st.lowpass_order);
      if (st.despike) filters.push('despiked (' + s.method_figures.despiked + ' samples)');
      run.push(['Before fitting', filters.length ? filters.join('; ')
        : 'nothing: the data as read' + (data.channels.length ? ', rotations unwrapped' : '')]);
    }
    if (s.method === 'paper') {
      const m = s.method_figures;
      run.push(['Initial keys', String(m.initial_keys)]);
      run.push(['Iterations', fmt(m.iterations_mean, 3) + ' per channel on average, ' + m.iterations_max + ' at most']);
    }
    run.push(['Fitting time', fmt(s.seconds) + ' s']);
    for (const output of s.outputs || []) run.push(['Output', output.file + ' (' + output.format + ', ' + output.keys + ')']);

    const rows = [];
    const t = s.totals;
    if (t && t.rotation.channels + t.translation.channels > 0) {
      rows.push(['all channels', t.rotation.channels + t.translation.channels, t.samples, t.keys, percent(t.keys, t.samples), '', '']);
      for (const [name, kind, u] of [['rotation', t.rotation, 'deg'], ['translation', t.translation, unit]]) {
        if (kind.channels > 0) {
          rows.push([name, kind.channels, kind.samples, kind.keys, percent(kind.keys, kind.samples),
            fmt(kind.rms) + ' ' + u, fmt(kind.max) + ' ' + u]);
        }
      }
      if (s.joints && s.joints.length) {
        let sum = 0, worst = s.joints[0];
        for (const j of s.joints) { sum += j.rms * j.rms; if (j.max > worst.max) worst = j; }
        rows.push(['world space (joints)', s.joints.length, '', '', '', fmt(Math.sqrt(sum / s.joints.length)) + ' ' + unit,
          fmt(worst.max) + ' ' + unit + ' (' + worst.joint + ', frame ' + worst.max_frame + ')']);
      }
    }
    if (s.markers) {
      const mt = s.markers.totals;
      rows.push(['markers (3D distance)', mt.channels, mt.samples + ' seen', mt.keys, percent(mt.keys, mt.samples),
        fmt(mt.rms) + ' ' + unit, fmt(mt.max) + ' ' + unit]);
    }
    if (s.quaternion) {
      const q = s.quaternion.totals;
      rows.push(['glTF quaternion keys', '', q.samples, q.keys, percent(q.keys, q.samples),
        fmt(q.rotation.rms) + ' deg', fmt(q.rotation.max) + ' deg (angle)']);
    }
    const box = document.getElementById('summary');
    box.replaceChildren(element('div', { class: 'summary-grid' }, [
      table(null, run.map(([a, b]) => [element('b', {}, [a]), b])),
      table(['', 'channels', 'samples (keys before)', 'keys after', 'share', 'RMS error', 'max error'], rows,
        [false, true, true, true, true, true, true]),
    ]));
    const filtered = st.lowpass_hz || st.despike ? ', filtered as listed below' : '';
    document.getElementById('data-note').textContent = data.channels.length
      ? 'Errors are against the data as fitted (rotations unwrapped' + filtered + '), at every frame; rotations in degrees, lengths in ' + unit + '.'
      : 'Errors are 3D distances against the markers as seen' + (filtered ? ' (' + filtered.slice(2) + ')' : '') + ', at every frame a marker was seen; lengths in ' + unit + '.';
  }

  // ---- the player -----------------------------------------------------------------------
  const player = document.getElementById('player');
  const camera = { yaw: 0.6, pitch: 0.25, zoom: 1 };
  let upAxis = data.up;

  function toView(x, y, z) { return upAxis === 'z' ? [x, z, -y] : [x, y, z]; }
  // Height of the figure and its centre at a frame, in view coordinates (y up).
  function framing(frame) {
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (let p = 0; p < figure.count; ++p) {
      const i = 3 * (frame * figure.count + p);
      const v = toView(figure.data[i], figure.data[i + 1], figure.data[i + 2]);
      for (let a = 0; a < 3; ++a) {
        if (isFinite(v[a])) { lo[a] = Math.min(lo[a], v[a]); hi[a] = Math.max(hi[a], v[a]); }
      }
    }
    if (!isFinite(lo[0])) return { centre: [0, 0, 0], size: 1, floor: 0 };
    return { centre: [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2],
      size: Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-6), floor: lo[1] };
  }
  // The figure's size over the whole clip, so that the camera distance does not pump.
  let clipSize = 1, clipFloor = 0;
  function measureClip() {
    clipSize = 0; clipFloor = Infinity;
    const step = Math.max(1, Math.floor(frames / 200));
    for (let f = 0; f < frames; f += step) {
      const fr = framing(f);
      clipSize = Math.max(clipSize, fr.size);
      clipFloor = Math.min(clipFloor, fr.floor);
    }
    if (!(clipSize > 0)) clipSize = 1;
    if (!isFinite(clipFloor)) clipFloor = 0;
  }
  function projector(width, height, centre) {
    const cy = Math.cos(camera.yaw), sy = Math.sin(camera.yaw), cp = Math.cos(camera.pitch), sp = Math.sin(camera.pitch);
    const distance = 1.9 * clipSize / camera.zoom, focal = 1.1 * Math.min(width, height);
    return (v) => {
      const x = v[0] - centre[0], y = v[1] - centre[1], z = v[2] - centre[2];
      const x1 = cy * x - sy * z, z1 = sy * x + cy * z;
      const y2 = cp * y - sp * z1, z2 = sp * y + cp * z1;
      const depth = distance - z2;
      if (depth <= 1e-6 * distance) return null;
      return [width / 2 + focal * x1 / depth, height / 2 - focal * y2 / depth, depth];
    };
  }
  function drawGrid(ctx, project, centre) {
    const step = Math.pow(10, Math.round(Math.log10(clipSize / 4)));
    const reach = 3 * clipSize;
    ctx.strokeStyle = 'rgba(255,255,255,0.09)';
    ctx.lineWidth = 1;
    const x0 = Math.floor((centre[0] - reach) / step) * step, z0 = Math.floor((centre[2] - reach) / step) * step;
    for (let a = 0; a <= 2 * reach / step + 1; ++a) {
      for (const [p, q] of [[[x0 + a * step, clipFloor, z0], [x0 + a * step, clipFloor, z0 + 2 * reach]],
        [[x0, clipFloor, z0 + a * step], [x0 + 2 * reach, clipFloor, z0 + a * step]]]) {
        const s = project(p), e = project(q);
        if (!s || !e) continue;
        ctx.beginPath(); ctx.moveTo(s[0], s[1]); ctx.lineTo(e[0], e[1]); ctx.stroke();
      }
    }
  }
  function drawPose(ctx, project, positions, frame, colourOf, dataStyle) {
    const count = figure.count, base = 3 * frame * count;
    const points = [];
    for (let p = 0; p < count; ++p) {
      const i = base + 3 * p;
      points.push(isFinite(positions[i]) ? project(toView(positions[i], positions[i + 1], positions[i + 2])) : null);
    }
    ctx.lineCap = 'round';
    for (let p = 0; p < count; ++p) {
      const parent = figure.parents[p];
      if (parent < 0 || !points[p] || !points[parent]) continue;
      ctx.strokeStyle = dataStyle ? 'rgba(200,205,215,0.55)' : colourOf(p);
      ctx.lineWidth = dataStyle ? 7 : 3;
      ctx.beginPath(); ctx.moveTo(points[parent][0], points[parent][1]); ctx.lineTo(points[p][0], points[p][1]); ctx.stroke();
    }
    for (let p = 0; p < count; ++p) {
      if (!points[p]) continue;
      const radius = figure.skeleton ? (dataStyle ? 3 : 4.5) : (dataStyle ? 5 : 3.5);
      ctx.fillStyle = dataStyle ? 'rgba(200,205,215,0.75)' : colourOf(p);
      ctx.beginPath(); ctx.arc(points[p][0], points[p][1], radius, 0, 2 * Math.PI); ctx.fill();
      if (p === state.selected) {
        ctx.strokeStyle = '#ffffff'; ctx.lineWidth = 2;
        ctx.beginPath(); ctx.arc(points[p][0], points[p][1], radius + 5, 0, 2 * Math.PI); ctx.stroke();
      }
    }
    return points;
  }
  let lastPoints = [];
  function drawPlayer() {
    const ctx = player.getContext('2d');
    const width = player.width, height = player.height;
    ctx.fillStyle = '#1f2430';
    ctx.fillRect(0, 0, width, height);
    const frame = state.frame;
    const fr = framing(frame);
    const centre = [fr.centre[0], clipFloor + clipSize * 0.45, fr.centre[2]];
    const colourOf = (p) => {
      const e = figure.error[frame * figure.count + p];
      return isFinite(e) ? errorColour(e / figure.scale) : '#8892a0';
    };
    const side = document.getElementById('layout').value === 'side';
    const panes = side ? [[0, width / 2, 'data', true], [width / 2, width / 2, 'fitted', false]]
      : [[0, width, 'data (grey) and fitted (coloured)', null]];
    for (const [x, w, title, dataOnly] of panes) {
      ctx.save();
      ctx.beginPath(); ctx.rect(x, 0, w, height); ctx.clip();
      ctx.translate(x, 0);
      const project = projector(w, height, centre);
      drawGrid(ctx, project, centre);
      if (dataOnly !== false) drawPose(ctx, project, figure.data, frame, colourOf, true);
      if (dataOnly !== true) lastPoints = drawPose(ctx, project, figure.fitted, frame, colourOf, false);
      ctx.fillStyle = '#e2e8f0';
      ctx.font = '14px system-ui, sans-serif';
      ctx.fillText(title, 12, 22);
      ctx.restore();
    }
    if (side) {
      ctx.strokeStyle = '#4a5568'; ctx.beginPath(); ctx.moveTo(width / 2, 0); ctx.lineTo(width / 2, height); ctx.stroke();
    }
    const selected = state.selected;
    ctx.fillStyle = '#e2e8f0';
    ctx.font = '14px system-ui, sans-serif';
    const kind = figure.skeleton ? 'joint' : 'marker';
    if (selected >= 0) {
      const e = figure.error[frame * figure.count + selected];
      ctx.fillText(kind + ' ' + figure.names[selected] + ': error ' + (isFinite(e) ? fmt(e, 3) + ' ' + unit : 'not seen'), 12, height - 14);
    } else {
      ctx.fillText('worst ' + kind + ' error at this frame: ' + fmt(figure.worst[frame], 3) + ' ' + unit + ' (click a ' + kind + ' to follow it)', 12, height - 14);
    }
    const time = frame * data.frame_time;
    document.getElementById('frame-label').textContent =
      'frame ' + frame + ' / ' + (frames - 1) + ', ' + time.toFixed(3) + ' s';
    document.getElementById('scrubber').value = String(frame);
  }
  function renderPlayerLegend() {
    const top = figure.scale;
    const bar = element('div', { class: 'colour-bar' });
    bar.style.background = 'linear-gradient(to top, ' + [0, 0.25, 0.5, 0.75, 1].map(errorColour).join(', ') + ')';
    const labels = element('div', { class: 'bar-labels' }, [
      element('span', {}, [fmt(top, 3) + ' ' + unit]),
      element('span', {}, [fmt(top / 2, 3)]), element('span', {}, ['0'])]);
    document.getElementById('player-legend').replaceChildren(
      element('div', {}, [element('b', {}, ['World-space error'])]),
      element('div', {}, ['colour scale: 0 to the ' + figure.scaleName]),
      element('div', { class: 'bar-row' }, [bar, labels]),
      element('div', {}, [element('span', { class: 'swatch', style: 'background:#c8cdd7' }), 'data']),
      element('div', {}, [element('span', { class: 'swatch', style: 'background:' + errorColour(0.1) }), 'fitted']));
  }
  function setFrame(frame) {
    state.frame = Math.max(0, Math.min(frames - 1, Math.round(frame)));
    drawPlayer();
    drawErrorPlot();
    drawChannelPlot();
  }
  function startPlayer() {
    if (!figure.skeleton) {
      document.getElementById('player-hint').textContent = 'Drag to orbit, wheel to zoom, click a ' +
        'marker to follow it. Grey: the data; coloured: the fitted curves, each marker by its 3D ' +
        'error at this frame (grey where the marker is not seen). Markers only: no skeleton.';
    }
    const scrubber = document.getElementById('scrubber');
    scrubber.max = String(frames - 1);
    scrubber.addEventListener('input', () => setFrame(Number(scrubber.value)));
    const play = document.getElementById('play');
    let clock = 0, startFrame = 0;
    function tick(now) {
      if (!state.playing) return;
      const frame = startFrame + (now - clock) / 1000 / data.frame_time * state.speed;
      setFrame(frame % frames);
      requestAnimationFrame(tick);
    }
    play.addEventListener('click', () => {
      state.playing = !state.playing;
      play.textContent = state.playing ? 'Pause' : 'Play';
      if (state.playing) {
        clock = performance.now(); startFrame = state.frame;
        requestAnimationFrame(tick);
      }
    });
    document.getElementById('speed').addEventListener('change', (event) => {
      state.speed = Number(event.target.value);
      clock = performance.now(); startFrame = state.frame;
    });
    document.getElementById('layout').addEventListener('change', drawPlayer);
    const up = document.getElementById('up-axis');
    up.value = upAxis;
    up.addEventListener('change', () => { upAxis = up.value; measureClip(); drawPlayer(); });
    let drag = null;
    player.addEventListener('pointerdown', (event) => {
      drag = { x: event.clientX, y: event.clientY, yaw: camera.yaw, pitch: camera.pitch, moved: false };
      player.setPointerCapture(event.pointerId);
    });
    player.addEventListener('pointermove', (event) => {
      if (!drag) return;
      const dx = event.clientX - drag.x, dy = event.clientY - drag.y;
      if (Math.abs(dx) + Math.abs(dy) > 3) drag.moved = true;
      camera.yaw = drag.yaw + dx * 0.01;
      camera.pitch = Math.max(-1.4, Math.min(1.4, drag.pitch + dy * 0.01));
      drawPlayer();
    });
    player.addEventListener('pointerup', (event) => {
      if (drag && !drag.moved) pickPoint(event);
      drag = null;
    });
    player.addEventListener('wheel', (event) => {
      event.preventDefault();
      camera.zoom = Math.max(0.2, Math.min(20, camera.zoom * Math.exp(-event.deltaY * 0.001)));
      drawPlayer();
    }, { passive: false });
  }
  function pickPoint(event) {
    const rect = player.getBoundingClientRect();
    const x = (event.clientX - rect.left) * player.width / rect.width;
    const y = (event.clientY - rect.top) * player.height / rect.height;
    let best = -1, bestDistance = 20;
    const offset = document.getElementById('layout').value === 'side' ? player.width / 2 : 0;
    lastPoints.forEach((p, i) => {
      if (!p) return;
      const d = Math.hypot(p[0] + offset - x, p[1] - y);
      if (d < bestDistance) { bestDistance = d; best = i; }
    });
    selectOwner(best, true);
  }

  // ---- error over time ------------------------------------------------------------------
  const errorCanvas = document.getElementById('error-plot');
  const margin = { left: 78, right: 16, top: 26, bottom: 34 };
  function frameAxis(ctx, x0, x1, y, f0, f1, width) {
    ctx.fillStyle = '#2d3748'; ctx.font = '12px system-ui, sans-serif'; ctx.textAlign = 'center';
    const fps = 1 / data.frame_time;
    for (const t of ticks(f0 * data.frame_time, f1 * data.frame_time, Math.max(2, width / 110))) {
      const x = x0 + (t * fps - f0) / (f1 - f0) * (x1 - x0);
      ctx.fillRect(x, y, 1, 4);
      ctx.fillText(fmt(t, 4) + ' s', x, y + 16);
    }
    ctx.textAlign = 'left';
  }
  function valueAxis(ctx, x, right, top, bottom, lo, hi, label) {
    ctx.fillStyle = '#2d3748'; ctx.font = '12px system-ui, sans-serif'; ctx.textAlign = 'right';
    for (const v of ticks(lo, hi, Math.max(2, (bottom - top) / 36))) {
      const y = bottom - (v - lo) / (hi - lo) * (bottom - top);
      ctx.fillStyle = '#e6e9ee'; ctx.fillRect(x, y, right - x, 1);
      ctx.fillStyle = '#2d3748'; ctx.fillText(fmt(v, 3), x - 6, y + 4);
    }
    ctx.save(); ctx.translate(14, (top + bottom) / 2); ctx.rotate(-Math.PI / 2); ctx.textAlign = 'center';
    ctx.fillText(label, 0, 0); ctx.restore();
    ctx.textAlign = 'left';
  }
  function drawErrorPlot() {
    const ctx = errorCanvas.getContext('2d');
    const width = errorCanvas.width, height = errorCanvas.height;
    ctx.fillStyle = '#ffffff'; ctx.fillRect(0, 0, width, height);
    const x0 = margin.left, x1 = width - margin.right, top = margin.top, bottom = height - margin.bottom;
    let hi = figure.tolerance || 0;
    for (let f = 0; f < frames; ++f) hi = Math.max(hi, figure.worst[f]);
    hi = hi > 0 ? hi * 1.08 : 1;
    valueAxis(ctx, x0, x1, top, bottom, 0, hi, 'error (' + unit + ')');
    ctx.save(); ctx.beginPath(); ctx.rect(x0, top - 2, x1 - x0, bottom - top + 4); ctx.clip();
    const X = (f) => x0 + f / Math.max(1, frames - 1) * (x1 - x0), Y = (e) => bottom - e / hi * (bottom - top);
    const line = (values, stride, offset, colour, lineWidth) => {
      ctx.strokeStyle = colour; ctx.lineWidth = lineWidth; ctx.beginPath();
      let pen = false;
      for (let f = 0; f < frames; ++f) {
        const e = values[f * stride + offset];
        if (!isFinite(e)) { pen = false; continue; }
        if (pen) ctx.lineTo(X(f), Y(e)); else ctx.moveTo(X(f), Y(e));
        pen = true;
      }
      ctx.stroke();
    };
    if (figure.tolerance) {
      ctx.setLineDash([6, 4]); ctx.strokeStyle = '#c53030'; ctx.lineWidth = 1;
      ctx.beginPath(); ctx.moveTo(x0, Y(figure.tolerance)); ctx.lineTo(x1, Y(figure.tolerance)); ctx.stroke();
      ctx.setLineDash([]);
    }
    line(figure.worst, 1, 0, '#dd6b20', 1.5);
    if (state.selected >= 0) line(figure.error, figure.count, state.selected, '#2b6cb0', 1.5);
    ctx.restore();
    ctx.fillStyle = '#1a202c'; ctx.fillRect(X(state.frame), top, 1.5, bottom - top);
    ctx.strokeStyle = '#a0aec0'; ctx.lineWidth = 1; ctx.strokeRect(x0, top, x1 - x0, bottom - top);
    frameAxis(ctx, x0, x1, bottom, 0, Math.max(1, frames - 1), x1 - x0);
    ctx.font = '12px system-ui, sans-serif';
    const kind = figure.skeleton ? 'joint' : 'marker';
    const legend = [['#dd6b20', 'worst ' + kind]];
    if (state.selected >= 0) legend.push(['#2b6cb0', figure.names[state.selected]]);
    if (figure.tolerance) legend.push(['#c53030', figure.scaleName + ' (dashed)']);
    let lx = x1 - 8;
    for (const [colour, text] of legend.reverse()) {
      const w = ctx.measureText(text).width;
      lx -= w + 26;
      ctx.fillStyle = colour; ctx.fillRect(lx, top - 14, 16, 3);
      ctx.fillStyle = '#1a202c'; ctx.fillText(text, lx + 20, top - 9);
    }
  }
  errorCanvas.addEventListener('click', (event) => {
    const rect = errorCanvas.getBoundingClientRect();
    const x = (event.clientX - rect.left) * errorCanvas.width / rect.width;
    setFrame((x - margin.left) / (errorCanvas.width - margin.left - margin.right) * (frames - 1));
  });

  // ---- channels -------------------------------------------------------------------------
  const plot = document.getElementById('channel-plot');
  function residual(s, frame) {
    let r = s.data[frame] - s.curve(frame);
    if (s.rotation) r -= 360 * Math.round(r / 360);
    return r;
  }
  function drawChannelPlot() {
    const ctx = plot.getContext('2d');
    const width = plot.width, height = plot.height;
    ctx.fillStyle = '#ffffff'; ctx.fillRect(0, 0, width, height);
    const s = series[state.seriesIndex];
    if (!s) {
      ctx.fillStyle = '#2d3748'; ctx.font = '14px system-ui, sans-serif';
      ctx.fillText('No channels.', 20, 30);
      return;
    }
    const [f0, f1] = state.view;
    const x0 = margin.left, x1 = width - margin.right;
    const top1 = margin.top, bottom1 = Math.round(height * 0.6), top2 = bottom1 + 26, bottom2 = height - margin.bottom;
    const X = (f) => x0 + (f - f0) / (f1 - f0) * (x1 - x0);
    const first = Math.max(0, Math.floor(f0)), last = Math.min(frames - 1, Math.ceil(f1));
    // Value range of the data and the curve in view.
    let lo = Infinity, hi = -Infinity, rmax = 0;
    for (let f = first; f <= last; ++f) {
      const v = s.data[f], c = s.curve(f);
      for (const value of [v, c]) if (isFinite(value)) { lo = Math.min(lo, value); hi = Math.max(hi, value); }
      const r = residual(s, f);
      if (isFinite(r)) rmax = Math.max(rmax, Math.abs(r));
    }
    if (!isFinite(lo)) { lo = -1; hi = 1; }
    const pad = Math.max((hi - lo) * 0.08, 1e-6 * Math.max(1, Math.abs(hi)));
    lo -= pad; hi += pad;
    const Y = (v) => bottom1 - (v - lo) / (hi - lo) * (bottom1 - top1);
    const band = s.tolerance > 0 ? s.tolerance : 0;
    const rhi = Math.max(band * 1.25, rmax * 1.1, 1e-9);
    const R = (r) => (top2 + bottom2) / 2 - r / rhi * (bottom2 - top2) / 2;
    const u = s.rotation ? 'deg' : s.unit;

    // Upper pane: data, curve, keys.
    valueAxis(ctx, x0, x1, top1, bottom1, lo, hi, 'value (' + u + ')');
    ctx.save(); ctx.beginPath(); ctx.rect(x0, top1, x1 - x0, bottom1 - top1); ctx.clip();
    const dot = Math.max(1.2, Math.min(3, 0.5 * (x1 - x0) / (last - first + 1)));
    ctx.fillStyle = '#4a90d9';
    for (let f = first; f <= last; ++f) {
      if (!isFinite(s.data[f])) continue;
      ctx.beginPath(); ctx.arc(X(f), Y(s.data[f]), dot, 0, 2 * Math.PI); ctx.fill();
    }
    // The curve at every pixel column: the real curve between frames, not a polyline of them.
    ctx.strokeStyle = '#1a202c'; ctx.lineWidth = 1.6; ctx.beginPath();
    let pen = false;
    for (let px = x0; px <= x1; px += 1) {
      const f = f0 + (px - x0) / (x1 - x0) * (f1 - f0);
      const v = f < 0 || f > frames - 1 ? NaN : s.curve(f);
      if (!isFinite(v)) { pen = false; continue; }
      if (pen) ctx.lineTo(px, Y(v)); else ctx.moveTo(px, Y(v));
      pen = true;
    }
    ctx.stroke();
    const keys = s.keyPoints().filter((k) => k.frame >= f0 - (f1 - f0) && k.frame <= f1 + (f1 - f0));
    const showHandles = keys.length < 400;
    for (const k of keys) {
      const kx = X(k.frame), ky = Y(k.value);
      if (showHandles) {
        ctx.strokeStyle = '#b7791f'; ctx.lineWidth = 1;
        for (const [h, skip] of [[k.before, k.first], [k.after, k.last]]) {
          if (skip) continue;
          const hx = X(h[0]), hy = Y(h[1]);
          ctx.beginPath(); ctx.moveTo(kx, ky); ctx.lineTo(hx, hy); ctx.stroke();
          ctx.fillStyle = '#ffffff'; ctx.beginPath(); ctx.arc(hx, hy, 3, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
        }
      }
      ctx.fillStyle = '#dd6b20'; ctx.fillRect(kx - 4, ky - 4, 8, 8);
      ctx.strokeStyle = '#7b341e'; ctx.strokeRect(kx - 4, ky - 4, 8, 8);
    }
    ctx.fillStyle = '#1a202c'; ctx.fillRect(X(state.frame), top1, 1.5, bottom1 - top1);
    ctx.restore();
    ctx.strokeStyle = '#a0aec0'; ctx.lineWidth = 1; ctx.strokeRect(x0, top1, x1 - x0, bottom1 - top1);
    ctx.font = 'bold 13px system-ui, sans-serif';
    ctx.fillStyle = 'rgba(255, 255, 255, 0.85)';
    ctx.fillRect(x0 + 2, top1 + 2, ctx.measureText(s.label).width + 12, 21);
    ctx.fillStyle = '#1a202c';
    ctx.fillText(s.label, x0 + 8, top1 + 17);

    // Lower pane: the residual and the tolerance band.
    if (band > 0) { ctx.fillStyle = 'rgba(72, 187, 120, 0.18)'; ctx.fillRect(x0, R(band), x1 - x0, R(-band) - R(band)); }
    valueAxis(ctx, x0, x1, top2, bottom2, -rhi, rhi, 'residual (' + u + ')');
    ctx.save(); ctx.beginPath(); ctx.rect(x0, top2, x1 - x0, bottom2 - top2); ctx.clip();
    if (band > 0) {
      ctx.strokeStyle = '#2f855a'; ctx.setLineDash([5, 4]);
      for (const b of [band, -band]) { ctx.beginPath(); ctx.moveTo(x0, R(b)); ctx.lineTo(x1, R(b)); ctx.stroke(); }
      ctx.setLineDash([]);
    }
    ctx.strokeStyle = '#718096'; ctx.beginPath(); ctx.moveTo(x0, R(0)); ctx.lineTo(x1, R(0)); ctx.stroke();
    ctx.fillStyle = '#c53030';
    for (let f = first; f <= last; ++f) {
      const r = residual(s, f);
      if (!isFinite(r)) continue;
      ctx.beginPath(); ctx.arc(X(f), R(r), Math.max(1, dot * 0.8), 0, 2 * Math.PI); ctx.fill();
    }
    ctx.fillStyle = '#1a202c'; ctx.fillRect(X(state.frame), top2, 1.5, bottom2 - top2);
    ctx.restore();
    ctx.strokeStyle = '#a0aec0'; ctx.strokeRect(x0, top2, x1 - x0, bottom2 - top2);
    frameAxis(ctx, x0, x1, bottom2, f0, f1, x1 - x0);
    ctx.font = '12px system-ui, sans-serif'; ctx.fillStyle = '#1a202c';
    ctx.fillText('residual = data - curve', x0 + 8, top2 - 8);
  }
  function renderChannelLegend() {
    const item = (style, text) => element('div', {}, [element('span', { class: 'swatch', style: style }), text]);
    document.getElementById('channel-legend').replaceChildren(
      item('background:#4a90d9;border-radius:7px', 'data (one dot per frame)'),
      item('background:#1a202c;height:2px', 'fitted curve'),
      item('background:#dd6b20', 'key'),
      item('background:#fff;border-color:#b7791f;border-radius:7px', 'tangent handle'),
      item('background:#c53030;border-radius:7px', 'residual'),
      item('background:rgba(72,187,120,0.35)', series.some((s) => s.tolerance > 0) ? 'tolerance band'
        : 'tolerance band (none: the paper\'s method has no tolerance)'),
      item('background:#1a202c;width:2px', 'player frame'));
  }
  function renderChannelFigures() {
    const s = series[state.seriesIndex];
    const box = document.getElementById('channel-figures');
    if (!s) { box.textContent = ''; return; }
    const u = s.rotation ? 'deg' : s.unit;
    box.textContent = s.label + ': ' + s.keys + ' keys for ' + frames + ' frames; RMS error ' + fmt(s.rms) + ' ' + u +
      ', max ' + fmt(s.max) + ' ' + u + ' at frame ' + s.maxFrame +
      (s.tolerance > 0 ? '; ' + s.toleranceName + ' ' + fmt(s.tolerance) + ' ' + u + ' (max is ' + (100 * s.max / s.tolerance).toFixed(0) + '% of it)' : '') +
      '; estimated jitter ' + fmt(s.jitter) + ' ' + u + '.' +
      (s.markerFigures ? ' Marker figures are 3D distances; gaps show no dots and no curve.' : '');
  }
  function fillChannelSelect() {
    const select = document.getElementById('channel-select');
    const owner = Number(document.getElementById('joint-filter').value);
    select.replaceChildren();
    series.forEach((s, i) => {
      if (owner >= 0 && s.owner !== owner) return;
      const u = s.rotation ? 'deg' : s.unit;
      const share = s.tolerance > 0 ? ', ' + (100 * s.max / s.tolerance).toFixed(0) + '% of tolerance' : '';
      select.append(element('option', { value: String(i) }, [s.label + ' - max ' + fmt(s.max, 3) + ' ' + u + share]));
    });
    if (select.options.length) {
      if (!Array.from(select.options).some((o) => Number(o.value) === state.seriesIndex)) {
        state.seriesIndex = Number(select.options[0].value);
      }
      select.value = String(state.seriesIndex);
    }
    renderChannelFigures();
    drawChannelPlot();
  }
  // Selects a joint (or marker): its channels in the list, its error over time, its ring.
  function selectOwner(owner, fromPlayer) {
    state.selected = owner;
    const filter = document.getElementById('joint-filter');
    if (fromPlayer) filter.value = String(owner);
    fillChannelSelect();
    drawPlayer();
    drawErrorPlot();
  }
  function startChannels() {
    const filter = document.getElementById('joint-filter');
    document.getElementById('owner-label').textContent = figure.skeleton ? 'Joint' : 'Marker';
    filter.append(element('option', { value: '-1' }, ['every ' + (figure.skeleton ? 'joint' : 'marker')]));
    const owners = new Set(series.map((s) => s.owner));
    figure.names.forEach((name, i) => {
      if (owners.has(i)) filter.append(element('option', { value: String(i) }, [name]));
    });
    filter.addEventListener('change', () => selectOwner(Number(filter.value), false));
    const select = document.getElementById('channel-select');
    select.addEventListener('change', () => {
      state.seriesIndex = Number(select.value);
      state.selected = series[state.seriesIndex].owner;
      renderChannelFigures();
      drawChannelPlot(); drawPlayer(); drawErrorPlot();
    });
    document.getElementById('reset-zoom').addEventListener('click', () => { state.view = [0, Math.max(1, frames - 1)]; drawChannelPlot(); });
    const frameAt = (event) => {
      const rect = plot.getBoundingClientRect();
      const x = (event.clientX - rect.left) * plot.width / rect.width;
      return state.view[0] + (x - margin.left) / (plot.width - margin.left - margin.right) * (state.view[1] - state.view[0]);
    };
    plot.addEventListener('wheel', (event) => {
      event.preventDefault();
      const at = frameAt(event), factor = Math.exp(event.deltaY * 0.0015);
      let [a, b] = state.view;
      a = at - (at - a) * factor; b = at + (b - at) * factor;
      if (b - a < 4) { const m = (a + b) / 2; a = m - 2; b = m + 2; }
      state.view = [Math.max(-0.5, a), Math.min(frames - 0.5, b)];
      drawChannelPlot();
    }, { passive: false });
    let drag = null;
    plot.addEventListener('pointerdown', (event) => {
      drag = { x: event.clientX, view: state.view.slice(), moved: false };
      plot.setPointerCapture(event.pointerId);
    });
    plot.addEventListener('pointermove', (event) => {
      if (!drag) return;
      const rect = plot.getBoundingClientRect();
      const dx = (event.clientX - drag.x) * plot.width / rect.width;
      if (Math.abs(dx) > 3) drag.moved = true;
      const shift = -dx / (plot.width - margin.left - margin.right) * (drag.view[1] - drag.view[0]);
      state.view = [drag.view[0] + shift, drag.view[1] + shift];
      drawChannelPlot();
    });
    plot.addEventListener('pointerup', (event) => {
      if (drag && !drag.moved) setFrame(frameAt(event));
      drag = null;
    });
    plot.addEventListener('dblclick', () => { state.view = [0, Math.max(1, frames - 1)]; drawChannelPlot(); });
    if (series.length) {
      // Open on the worst channel, zoomed around its largest error.
      const worst = series[0];
      state.selected = worst.owner;
      const half = Math.max(30, Math.round(frames / 12));
      state.view = [Math.max(0, worst.maxFrame - half), Math.min(frames - 1, worst.maxFrame + half)];
      if (state.view[1] - state.view[0] < 4) state.view = [0, Math.max(1, frames - 1)];
      state.frame = worst.maxFrame;
    }
    fillChannelSelect();
  }

  renderSummary();
  measureClip();
  renderPlayerLegend();
  renderChannelLegend();
  startPlayer();
  startChannels();
  setFrame(state.frame);

  // For tests and scripts: the data as embedded, and the curves as this page evaluates them.
  window.keyfitReport = {
    data: data,
    frame: () => state.frame,
    channelValue: (c, frame) => evaluateCurve(float64s(data.channels[c].key_data), frame),
    markerValue: (m, axis, frame) => evaluateMarker(data.markers[m].spansDecoded, axis, frame),
    worstSeries: () => series.slice(0, 5).map((s) => s.label),
    // World positions as the page computes them: x y z of every joint at `frame`.
    positions: (which, frame) => Array.from((which === 'fitted' ? figure.fitted : figure.data)
      .subarray(3 * frame * figure.count, 3 * (frame + 1) * figure.count)),
    ready: true,
  };
})();
