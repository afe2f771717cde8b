// SPDX-License-Identifier: MIT
// The polyvol viewer page: sends views and settings over one WebSocket, draws the frames the
// server renders. Plain modern JS, no library. The protocol: viewer/README.md.
'use strict';

(() => {
  const $ = (id) => document.getElementById(id);
  const canvas = $('view');
  const ctx = canvas.getContext('2d');
  const tfCanvas = $('tf');
  const tfCtx = tfCanvas.getContext('2d');
  const params = new URLSearchParams(location.search);

  const initialView = () => ({ azimuth: 30, elevation: 20, zoom: 1, pan: [0, 0], perspective: false, fov: 30 });
  const st = {
    ws: null,
    hello: null,
    server: null,          // the last state the server sent
    view: initialView(),
    nextId: 1,
    lastSentView: null,
    frame: null,           // the last frame's header
    bitmap: null,          // and its image, at its own size
    frameTimes: [],
    tf: { color: [], opacity: [] },
    selected: null,        // {kind: 'color'|'opacity', index}
    drag: null,
    pendingMove: false,
    boxMode: false,
    boxes: [],
    wheelTimer: 0,
    tfTimer: 0,
  };

  // What the browser test and scripts read.
  const api = {
    ready: false,
    frames: 0,
    stillFrames: 0,
    lastFrame: null,
    lastState: null,
    errors: [],
    metric: null,
    frameDataURL() {
      if (!st.bitmap) return null;
      const c = document.createElement('canvas');
      c.width = st.bitmap.width;
      c.height = st.bitmap.height;
      c.getContext('2d').drawImage(st.bitmap, 0, 0);
      return c.toDataURL('image/png');
    },
    canvasDataURL() { return canvas.toDataURL('image/png'); },
    send(msg) { send(msg); },
    view() { return JSON.parse(JSON.stringify(st.view)); },
  };
  window.polyvol = api;

  // ------------------------------------------------------------------ connection

  function connect() {
    const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
    const token = params.get('token');
    const url = `${proto}//${location.host}/ws` + (token ? `?token=${encodeURIComponent(token)}` : '');
    const ws = new WebSocket(url);
    ws.binaryType = 'arraybuffer';
    ws.onmessage = (ev) => (typeof ev.data === 'string' ? onText(ev.data) : onFrame(ev.data));
    ws.onclose = () => showMessage('disconnected from the server; reload the page to reconnect');
    ws.onerror = () => showMessage('cannot reach the server');
    st.ws = ws;
  }

  function send(msg) {
    if (st.ws && st.ws.readyState === WebSocket.OPEN) st.ws.send(JSON.stringify(msg));
  }

  function showMessage(text) {
    const m = $('message');
    m.textContent = text;
    m.hidden = !text;
    if (text) {
      clearTimeout(showMessage.timer);
      showMessage.timer = setTimeout(() => { m.hidden = true; }, 6000);
    }
  }

  function onText(text) {
    const msg = JSON.parse(text);
    switch (msg.type) {
      case 'hello':
        st.hello = msg;
        setupFromHello(msg);
        applyState(msg.state);
        api.ready = true;
        sendView(false);
        break;
      case 'state':
        applyState(msg);
        break;
      case 'error':
        api.errors.push(msg);
        showMessage(`${msg.request || 'message'}: ${msg.message}`);
        break;
      case 'dropped':
        break;
      case 'progress':
        $('error-progress').hidden = false;
        $('error-progress').value = msg.total ? msg.done / msg.total : 0;
        $('error-result').textContent = `${msg.phase}…`;
        break;
      case 'metric':
        api.metric = msg;
        $('error-progress').hidden = true;
        $('error-result').textContent =
          `x-ray error ${msg.error.toFixed(4)} (worst view ${msg.max_view_error.toFixed(4)}) at ` +
          `${(100 * msg.decimation).toFixed(1)}% decimation, ${msg.views} views of ${msg.size}², ${msg.seconds.toFixed(2)} s`;
        break;
      default:
        break;
    }
  }

  async function onFrame(buffer) {
    const bytes = new Uint8Array(buffer);
    const n = bytes[0] | (bytes[1] << 8) | (bytes[2] << 16) | (bytes[3] << 24);
    const header = JSON.parse(new TextDecoder().decode(bytes.subarray(4, 4 + n)));
    const blob = new Blob([bytes.subarray(4 + n)], { type: header.format === 'png' ? 'image/png' : 'image/jpeg' });
    if (header.purpose === 'screenshot') {
      download(blob, 'polyvol.png');
      return;
    }
    // Frames of views older than one already drawn are of no use.
    if (st.frame && header.id < st.frame.id) return;
    const bitmap = await createImageBitmap(blob, { colorSpaceConversion: 'none', premultiplyAlpha: 'none' });
    if (st.frame && header.id < st.frame.id) return;
    st.frame = header;
    st.bitmap = bitmap;
    draw();
    const now = performance.now();
    st.frameTimes.push(now);
    while (st.frameTimes.length && now - st.frameTimes[0] > 1000) st.frameTimes.shift();
    api.frames += 1;
    if (header.still) api.stillFrames += 1;
    api.lastFrame = header;
    showStats();
  }

  function draw() {
    if (!st.bitmap) return;
    const f = st.frame;
    if (canvas.width !== f.view_width || canvas.height !== f.view_height) {
      canvas.width = f.view_width;
      canvas.height = f.view_height;
    }
    // A reduced-resolution frame is stretched to the view; a full one is drawn pixel for pixel.
    ctx.imageSmoothingEnabled = st.bitmap.width !== canvas.width;
    ctx.drawImage(st.bitmap, 0, 0, canvas.width, canvas.height);
  }

  function showStats() {
    const f = st.frame;
    const fps = st.frameTimes.length;
    $('stats').textContent =
      `decimation ${(100 * f.decimation).toFixed(1)}%  level ${f.level + 1}/${f.levels}` +
      `${f.scale < 1 ? `  resolution ${Math.round(100 * f.scale)}%` : ''}\n` +
      `faces drawn ${f.faces_drawn.toLocaleString()} of ${f.faces.toLocaleString()}\n` +
      `frame ${f.frame_ms.toFixed(1)} ms` + (f.still ? '' : ` (predicted ${f.predicted_ms.toFixed(1)}, budget ${f.budget_ms})`) +
      `  ${fps} fps  ${f.still ? 'still · png' : 'moving · jpeg'}`;
  }

  // ------------------------------------------------------------------ views

  function viewSize() {
    const fixed = $('size').value;
    if (fixed !== 'fit') {
      const [w, h] = fixed.split('x').map(Number);
      return [w, h];
    }
    const stage = $('stage');
    const dpr = window.devicePixelRatio || 1;
    return [Math.max(16, Math.floor(stage.clientWidth * dpr)), Math.max(16, Math.floor(stage.clientHeight * dpr))];
  }

  function layoutCanvas() {
    const [w, h] = viewSize();
    const dpr = window.devicePixelRatio || 1;
    canvas.style.width = `${w / dpr}px`;
    canvas.style.height = `${h / dpr}px`;
  }

  function sendView(moving) {
    const [width, height] = viewSize();
    layoutCanvas();
    const v = st.view;
    const msg = {
      type: 'view', id: st.nextId++, azimuth: v.azimuth, elevation: v.elevation, zoom: v.zoom,
      pan: v.pan, perspective: v.perspective, fov: v.fov, width, height, moving,
    };
    st.lastSentView = msg;
    send(msg);
  }

  // One moving view per animation frame at most; the server keeps only the newest anyway.
  function requestMove() {
    if (st.pendingMove) return;
    st.pendingMove = true;
    requestAnimationFrame(() => {
      st.pendingMove = false;
      sendView(true);
    });
  }

  canvas.addEventListener('pointerdown', (ev) => {
    canvas.setPointerCapture(ev.pointerId);
    st.drag = { x: ev.clientX, y: ev.clientY, x0: ev.offsetX, y0: ev.offsetY, pan: ev.shiftKey, box: st.boxMode, moved: false };
    canvas.classList.add('dragging');
  });
  canvas.addEventListener('pointermove', (ev) => {
    const d = st.drag;
    if (!d) return;
    const dx = ev.clientX - d.x;
    const dy = ev.clientY - d.y;
    if (d.box) {
      drawBoxOverlay(d.x0, d.y0, ev.offsetX, ev.offsetY);
      return;
    }
    d.x = ev.clientX;
    d.y = ev.clientY;
    d.moved = true;
    const v = st.view;
    if (d.pan) {
      const h = canvas.clientHeight || 1;
      v.pan = [v.pan[0] - dx / h, v.pan[1] + dy / h];
    } else {
      v.azimuth -= 0.4 * dx;
      v.elevation = Math.max(-89.9, Math.min(89.9, v.elevation + 0.4 * dy));
    }
    requestMove();
  });
  const endDrag = (ev) => {
    const d = st.drag;
    if (!d) return;
    st.drag = null;
    canvas.classList.remove('dragging');
    if (d.box) {
      finishBox(d.x0, d.y0, ev.offsetX, ev.offsetY);
      return;
    }
    if (d.moved) sendView(false);
  };
  canvas.addEventListener('pointerup', endDrag);
  canvas.addEventListener('pointercancel', endDrag);
  canvas.addEventListener('wheel', (ev) => {
    ev.preventDefault();
    st.view.zoom = Math.max(0.05, Math.min(1000, st.view.zoom * Math.exp(-0.0015 * ev.deltaY)));
    requestMove();
    clearTimeout(st.wheelTimer);
    st.wheelTimer = setTimeout(() => sendView(false), 250);
  }, { passive: false });
  window.addEventListener('resize', () => sendView(false));

  $('reset').onclick = () => {
    const p = st.view.perspective;
    const fov = st.view.fov;
    st.view = initialView();
    st.view.perspective = p;
    st.view.fov = fov;
    sendView(false);
  };
  $('preset').onchange = () => {
    const i = $('preset').value;
    if (i === '') return;
    const p = st.hello.presets[Number(i)];
    Object.assign(st.view, { azimuth: p.azimuth, elevation: p.elevation, pan: [0, 0] });
    sendView(false);
  };
  $('perspective').onchange = () => { st.view.perspective = $('perspective').checked; sendView(false); };
  $('fov').onchange = () => { st.view.fov = Number($('fov').value) || 30; sendView(false); };
  $('size').onchange = () => sendView(false);

  // ------------------------------------------------------------------ importance boxes

  function drawBoxOverlay(x0, y0, x1, y1) {
    const o = $('box-overlay');
    const r = canvas.getBoundingClientRect();
    const s = $('stage').getBoundingClientRect();
    o.hidden = false;
    o.style.left = `${r.left - s.left + Math.min(x0, x1)}px`;
    o.style.top = `${r.top - s.top + Math.min(y0, y1)}px`;
    o.style.width = `${Math.abs(x1 - x0)}px`;
    o.style.height = `${Math.abs(y1 - y0)}px`;
  }

  // The world box whose points project into a screen rectangle of the last frame's camera,
  // over the depth of the scene's bounds, clipped to the bounds.
  function finishBox(x0, y0, x1, y1) {
    $('box-overlay').hidden = true;
    setBoxMode(false);
    const f = st.frame;
    if (!f || Math.abs(x1 - x0) < 3 || Math.abs(y1 - y0) < 3) return;
    const c = f.camera;
    const sub = (a, b) => a.map((x, i) => x - b[i]);
    const add = (a, b) => a.map((x, i) => x + b[i]);
    const mul = (a, s) => a.map((x) => x * s);
    const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    const norm = (a) => mul(a, 1 / Math.hypot(...a));
    const fwd = norm(sub(c.centre, c.eye));
    const right = norm(cross(fwd, c.up));
    const up = cross(right, fwd);
    const b = st.hello.bounds;
    const diag = Math.hypot(...sub(b.max, b.min));
    const viewH = c.perspective ? 2 * Math.hypot(...sub(c.centre, c.eye)) * Math.tan((c.fov * Math.PI) / 360) : diag / c.zoom;
    const cw = canvas.clientWidth;
    const ch = canvas.clientHeight;
    const viewW = (viewH * cw) / ch;
    let tmin = Infinity;
    let tmax = -Infinity;
    for (let i = 0; i < 8; ++i) {
      const p = [i & 1 ? b.max[0] : b.min[0], i & 2 ? b.max[1] : b.min[1], i & 4 ? b.max[2] : b.min[2]];
      const t = dot(sub(p, c.centre), fwd);
      tmin = Math.min(tmin, t);
      tmax = Math.max(tmax, t);
    }
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    for (const [sx, sy] of [[x0, y0], [x1, y0], [x0, y1], [x1, y1]]) {
      const u = (sx / cw - 0.5) * viewW;
      const v = (0.5 - sy / ch) * viewH;
      for (const t of [tmin, tmax]) {
        const p = add(add(add(c.centre, mul(right, u)), mul(up, v)), mul(fwd, t));
        for (let k = 0; k < 3; ++k) {
          lo[k] = Math.min(lo[k], p[k]);
          hi[k] = Math.max(hi[k], p[k]);
        }
      }
    }
    for (let k = 0; k < 3; ++k) {
      lo[k] = Math.max(lo[k], b.min[k]);
      hi[k] = Math.min(hi[k], b.max[k]);
    }
    if (lo.some((x, k) => x > hi[k])) return;
    st.boxes.push({ min: lo, max: hi });
    sendDecimation();
  }

  function setBoxMode(on) {
    st.boxMode = on;
    canvas.classList.toggle('boxing', on);
    $('box').textContent = on ? 'Drag a box in the view…' : 'Draw importance box';
  }
  $('box').onclick = () => setBoxMode(!st.boxMode);
  $('box-clear').onclick = () => { st.boxes = []; sendDecimation(); };

  // ------------------------------------------------------------------ settings

  function setupFromHello(h) {
    const field = $('field');
    field.replaceChildren(...h.fields.map((f) => new Option(f, f)));
    const strategy = $('strategy');
    strategy.replaceChildren(...h.strategies.map((s) => new Option(s || 'none', s)));
    const preset = $('preset');
    h.presets.forEach((p, i) => preset.add(new Option(`${i + 1}: az ${p.azimuth.toFixed(0)}°, el ${p.elevation.toFixed(0)}°`, String(i))));
    const grids = $('grids');
    grids.replaceChildren(...h.grids.map((g, i) => {
      const label = document.createElement('label');
      const box = document.createElement('input');
      box.type = 'checkbox';
      box.checked = true;
      box.dataset.grid = String(i);
      box.onchange = sendHidden;
      label.append(box, ` ${g.name} (${g.kind}, ${g.faces.toLocaleString()} faces)`);
      return label;
    }));
    if (params.get('size')) $('size').value = params.get('size');
  }

  function applyState(s) {
    st.server = s;
    api.lastState = s;
    $('field').value = s.field;
    $('xray').checked = s.xray;
    $('overlap').value = s.overlap;
    $('walls').value = s.walls.join(', ');
    $('opacity-unit').value = s.opacity_unit;
    const d = s.decimation;
    $('strategy').value = d.strategy;
    $('buckets').value = d.buckets ?? '';
    $('target').value = d.target ?? '';
    $('linear').checked = d.linear !== null;
    if (d.linear !== null) $('linear-tolerance').value = d.linear;
    st.boxes = d.keep.map((b) => ({ min: b.min, max: b.max }));
    $('boxes').textContent = st.boxes.map((b) =>
      `kept: [${b.min.map((x) => x.toPrecision(3)).join(', ')}] – [${b.max.map((x) => x.toPrecision(3)).join(', ')}]`).join('\n');
    $('budget').value = s.budget_ms;
    $('budget-on').checked = s.budget;
    for (const box of $('grids').querySelectorAll('input')) box.checked = !s.hidden.includes(Number(box.dataset.grid));
    const lv = s.level;
    $('level').textContent =
      `level: ${(100 * lv.decimation).toFixed(1)}% of faces removed (${lv.faces_kept.toLocaleString()} of ${lv.faces.toLocaleString()} kept)` +
      (lv.boundaries.length ? `, ${lv.boundaries.length} boundaries` : '') +
      `; while moving up to ${s.ladder.length - 1} coarser levels`;
    if (st.tfDrag) return;  // the editor's own points lead while a point is dragged
    st.tf = { color: s.tf.color.map((p) => ({ value: p.value, rgb: p.rgb.slice() })),
              opacity: s.tf.opacity.map((p) => ({ value: p.value, alpha: p.alpha })) };
    drawTF();
  }

  function sendSettings(settings) { send({ type: 'settings', id: st.nextId++, ...settings }); }

  $('field').onchange = () => sendSettings({ field: $('field').value });
  $('xray').onchange = () => sendSettings({ xray: $('xray').checked });
  $('overlap').onchange = () => sendSettings({ overlap: $('overlap').value });
  $('walls').onchange = () => sendSettings({ walls: $('walls').value.split(',').map((x) => x.trim()).filter((x) => x) });
  $('budget').onchange = () => sendSettings({ budget_ms: Number($('budget').value) });
  $('budget-on').onchange = () => sendSettings({ budget: $('budget-on').checked });
  function sendHidden() {
    const hidden = [...$('grids').querySelectorAll('input')].filter((b) => !b.checked).map((b) => Number(b.dataset.grid));
    sendSettings({ hidden });
  }

  function decimationRequest() {
    const strategy = $('strategy').value;
    const d = { strategy, keep: st.boxes };
    const n = $('buckets').value;
    const t = $('target').value;
    const counted = ['uniform-range', 'uniform-histogram', 'curvature', 'features'].includes(strategy);
    if (strategy && t !== '') d.target = Number(t);
    else if (strategy === 'auto') {
      d.target = 0.6;  // auto searches a target; 60% until the user picks one
      $('target').value = '0.6';
    } else if (counted && n !== '') d.buckets = Number(n);
    else if (counted) {
      d.buckets = 4;  // the paper's usual N until the user picks one
      $('buckets').value = '4';
    }
    if (strategy && $('linear').checked && strategy !== 'local' && strategy !== 'auto') d.linear = Number($('linear-tolerance').value);
    return d;
  }
  function sendDecimation() { sendSettings({ decimation: decimationRequest() }); }
  for (const id of ['strategy', 'buckets', 'target', 'linear', 'linear-tolerance']) $(id).onchange = sendDecimation;

  $('error').onclick = () => {
    $('error-progress').hidden = false;
    $('error-progress').value = 0;
    $('error-result').textContent = 'measuring…';
    send({ type: 'error_metric', id: st.nextId++, views: 16, size: 200 });
  };
  $('screenshot').onclick = () => send({ type: 'screenshot', id: st.nextId++ });

  function download(blob, name) {
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = name;
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  }

  $('session-save').onclick = () => {
    const s = st.server;
    const session = {
      polyvol_session: 1,
      view: st.view,
      size: $('size').value,
      settings: {
        field: s.field, xray: s.xray, xray_range: s.xray_range, overlap: s.overlap, walls: s.walls, hidden: s.hidden,
        tf: s.tf_json, opacity_unit: s.opacity_unit, decimation: decimationRequest(), budget_ms: s.budget_ms, budget: s.budget,
      },
    };
    download(new Blob([JSON.stringify(session, null, 1)], { type: 'application/json' }), 'polyvol-session.json');
  };
  $('session-load').onchange = async () => {
    const file = $('session-load').files[0];
    if (!file) return;
    $('session-load').value = '';
    try {
      const s = JSON.parse(await file.text());
      if (s.polyvol_session !== 1) throw new Error('not a polyvol session file');
      st.view = Object.assign(initialView(), s.view);
      $('perspective').checked = st.view.perspective;
      $('fov').value = st.view.fov;
      if (s.size) $('size').value = s.size;
      const { field, ...rest } = s.settings;
      sendSettings({ field });  // the field first: its transfer function follows
      sendSettings(rest);
      sendView(false);
    } catch (e) {
      showMessage(`session: ${e.message}`);
    }
  };

  // ------------------------------------------------------------------ transfer function editor

  const TF = { colourStrip: 18, pad: 6, radius: 5 };
  function tfRange() {
    const h = st.server.histogram;
    return h.max > h.min ? [h.min, h.max] : [h.min - 0.5, h.min + 0.5];
  }
  const plotH = () => tfCanvas.height - TF.colourStrip - TF.pad;
  const toX = (v) => { const [lo, hi] = tfRange(); return TF.pad + ((v - lo) / (hi - lo)) * (tfCanvas.width - 2 * TF.pad); };
  const fromX = (x) => { const [lo, hi] = tfRange(); return lo + ((x - TF.pad) / (tfCanvas.width - 2 * TF.pad)) * (hi - lo); };
  const toY = (a) => TF.pad + (1 - a) * (plotH() - TF.pad);
  const fromY = (y) => Math.max(0, Math.min(1, 1 - (y - TF.pad) / (plotH() - TF.pad)));
  const hex = (rgb) => '#' + rgb.map((c) => Math.round(Math.max(0, Math.min(1, c)) * 255).toString(16).padStart(2, '0')).join('');
  const rgbOf = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16) / 255);

  function colourAt(v) {
    const c = st.tf.color;
    if (v <= c[0].value) return c[0].rgb;
    for (let i = 1; i < c.length; ++i)
      if (v <= c[i].value) {
        const t = (v - c[i - 1].value) / (c[i].value - c[i - 1].value);
        return c[i - 1].rgb.map((x, k) => x + t * (c[i].rgb[k] - x));
      }
    return c[c.length - 1].rgb;
  }

  function drawTF() {
    if (!st.server) return;
    const w = tfCanvas.width;
    const h = tfCanvas.height;
    tfCtx.clearRect(0, 0, w, h);
    // The histogram (log counts) behind.
    const counts = st.server.histogram.counts;
    const top = Math.log1p(Math.max(...counts)) || 1;
    const bw = (w - 2 * TF.pad) / counts.length;
    tfCtx.fillStyle = '#3a3a3a';
    counts.forEach((c, i) => {
      const bh = (Math.log1p(c) / top) * (plotH() - TF.pad);
      tfCtx.fillRect(TF.pad + i * bw, plotH() - bh, Math.max(1, bw), bh);
    });
    // Opacity curve and its points.
    const op = st.tf.opacity;
    tfCtx.strokeStyle = '#eee';
    tfCtx.beginPath();
    tfCtx.moveTo(TF.pad, toY(op[0].alpha));
    for (const p of op) tfCtx.lineTo(toX(p.value), toY(p.alpha));
    tfCtx.lineTo(w - TF.pad, toY(op[op.length - 1].alpha));
    tfCtx.stroke();
    op.forEach((p, i) => {
      tfCtx.fillStyle = hex(colourAt(p.value));
      tfCtx.strokeStyle = st.selected && st.selected.kind === 'opacity' && st.selected.index === i ? '#ffcc33' : '#fff';
      tfCtx.beginPath();
      tfCtx.arc(toX(p.value), toY(p.alpha), TF.radius, 0, 2 * Math.PI);
      tfCtx.fill();
      tfCtx.stroke();
    });
    // The colour strip and its markers.
    const y0 = h - TF.colourStrip;
    for (let x = TF.pad; x < w - TF.pad; ++x) {
      tfCtx.fillStyle = hex(colourAt(fromX(x)));
      tfCtx.fillRect(x, y0 + 4, 1, TF.colourStrip - 4);
    }
    st.tf.color.forEach((p, i) => {
      const x = toX(p.value);
      tfCtx.fillStyle = st.selected && st.selected.kind === 'color' && st.selected.index === i ? '#ffcc33' : '#fff';
      tfCtx.beginPath();
      tfCtx.moveTo(x, y0 + 8);
      tfCtx.lineTo(x - 5, y0);
      tfCtx.lineTo(x + 5, y0);
      tfCtx.fill();
    });
  }

  function hitTF(x, y) {
    if (y >= tfCanvas.height - TF.colourStrip - 2) {
      let best = null;
      st.tf.color.forEach((p, i) => { if (Math.abs(toX(p.value) - x) <= 6 && (!best || Math.abs(toX(p.value) - x) < best.d)) best = { kind: 'color', index: i, d: Math.abs(toX(p.value) - x) }; });
      return best || { kind: 'color', index: -1 };
    }
    let best = null;
    st.tf.opacity.forEach((p, i) => {
      const d = Math.hypot(toX(p.value) - x, toY(p.alpha) - y);
      if (d <= 8 && (!best || d < best.d)) best = { kind: 'opacity', index: i, d };
    });
    return best || { kind: 'opacity', index: -1 };
  }

  // Control points stay strictly increasing: a point moves between its neighbours.
  function placeValue(list, i, v) {
    const [lo, hi] = tfRange();
    const eps = (hi - lo) * 1e-4;
    const min = i > 0 ? list[i - 1].value + eps : lo - (hi - lo);
    const max = i < list.length - 1 ? list[i + 1].value - eps : hi + (hi - lo);
    list[i].value = Math.max(min, Math.min(max, v));
  }

  function insertPoint(list, point) {
    let i = list.findIndex((p) => p.value > point.value);
    if (i < 0) i = list.length;
    if ((i > 0 && list[i - 1].value === point.value)) return i - 1;
    list.splice(i, 0, point);
    return i;
  }

  tfCanvas.addEventListener('contextmenu', (ev) => ev.preventDefault());
  tfCanvas.addEventListener('pointerdown', (ev) => {
    if (!st.server) return;
    const hit = hitTF(ev.offsetX, ev.offsetY);
    const list = st.tf[hit.kind];
    if (ev.button === 2) {
      if (hit.index >= 0 && list.length > 1) {
        list.splice(hit.index, 1);
        st.selected = null;
        tfChanged();
      }
      return;
    }
    let index = hit.index;
    if (index < 0) {
      const v = fromX(ev.offsetX);
      index = hit.kind === 'color' ? insertPoint(list, { value: v, rgb: colourAt(v).slice() })
                                   : insertPoint(list, { value: v, alpha: fromY(ev.offsetY) });
      tfChanged();
    }
    st.selected = { kind: hit.kind, index };
    if (hit.kind === 'color') $('tf-color').value = hex(list[index].rgb);
    tfCanvas.setPointerCapture(ev.pointerId);
    st.tfDrag = true;
    drawTF();
  });
  tfCanvas.addEventListener('pointermove', (ev) => {
    if (!st.tfDrag || !st.selected) return;
    const list = st.tf[st.selected.kind];
    placeValue(list, st.selected.index, fromX(ev.offsetX));
    if (st.selected.kind === 'opacity') list[st.selected.index].alpha = fromY(ev.offsetY);
    tfChanged();
  });
  const endTFDrag = () => { st.tfDrag = false; };
  tfCanvas.addEventListener('pointerup', endTFDrag);
  tfCanvas.addEventListener('pointercancel', endTFDrag);
  $('tf-color').oninput = () => {
    if (!st.selected || st.selected.kind !== 'color') return;
    st.tf.color[st.selected.index].rgb = rgbOf($('tf-color').value);
    tfChanged();
  };
  $('opacity-unit').onchange = () => sendSettings({ opacity_unit: Number($('opacity-unit').value), tf: tfJSON() });

  function tfJSON() {
    return {
      field: st.server.field,
      opacity_unit_length: Number($('opacity-unit').value) || 1,
      color: st.tf.color.map((p) => ({ value: p.value, rgb: p.rgb })),
      opacity: st.tf.opacity.map((p) => ({ value: p.value, alpha: Math.min(1, Math.max(0, p.alpha)) })),
    };
  }

  // Redraw the editor at once; send at most one transfer function an animation frame.
  function tfChanged() {
    drawTF();
    if (st.tfTimer) return;
    st.tfTimer = requestAnimationFrame(() => {
      st.tfTimer = 0;
      sendSettings({ tf: tfJSON(), opacity_unit: Number($('opacity-unit').value) || 1 });
    });
  }

  $('tf-load').onchange = async () => {
    const file = $('tf-load').files[0];
    if (!file) return;
    $('tf-load').value = '';
    sendSettings({ tf: await file.text(), opacity_unit: Number($('opacity-unit').value) || 1 });  // content, never a path
  };
  $('tf-save').onclick = () => {
    // ParaView's colour map JSON: RGBPoints x,r,g,b; Points x,alpha,midpoint,sharpness.
    const map = [{
      Name: `polyvol ${st.server.field}`,
      ColorSpace: 'RGB',
      RGBPoints: st.tf.color.flatMap((p) => [p.value, ...p.rgb]),
      Points: st.tf.opacity.flatMap((p) => [p.value, p.alpha, 0.5, 0.0]),
    }];
    download(new Blob([JSON.stringify(map, null, 1)], { type: 'application/json' }), `${st.server.field}_colormap.json`);
  };

  connect();
})();
