// The floorcast map console (docs/console.md). Plain JavaScript, no framework, nothing fetched
// but this server's own endpoints: /api/site once, /api/map/N.png per module, /api/events
// (Server-Sent Events) for the live status, POST /api/request for the operator's clicks.
// Map frame: metres, x right, y up, origin at the grid's lower-left corner (docs/frames.md);
// the canvas flips y once, in toCanvas/fromCanvas.
'use strict';
(() => {
  const $ = (id) => document.getElementById(id);
  const TAU = 2 * Math.PI;
  const DRAG_MIN_PX = 6; // a shorter drag is a click: the start keeps heading 0

  // Everything the page knows, on window for the browser test and for debugging.
  const app = {
    site: null, status: null, view: -1, mode: 'set_goal', follow: true,
    images: {}, drag: null, events: 0, renders: 0, requests: [], link: false,
  };
  window.floorcastConsole = app;

  const moduleById = (id) => (app.site ? app.site.modules.find((m) => m.id === id) : undefined);

  // The view of the current module on the canvas: s pixels per metre, the map centred.
  function frame() {
    const m = moduleById(app.view);
    const c = $('map');
    if (!m) return null;
    const wm = m.cols * m.resolution, hm = m.rows * m.resolution;
    const s = Math.min(c.width / wm, c.height / hm) * 0.98;
    return { m, s, wm, hm, ox: (c.width - wm * s) / 2, oy: (c.height - hm * s) / 2 };
  }
  function toCanvas(f, x, y) {
    return [f.ox + (x - f.m.origin[0]) * f.s, f.oy + (f.hm - (y - f.m.origin[1])) * f.s];
  }
  function fromCanvas(f, px, py) {
    return [f.m.origin[0] + (px - f.ox) / f.s, f.m.origin[1] + f.hm - (py - f.oy) / f.s];
  }
  // Map metres -> the page's client coordinates (where a click lands), for tests.
  app.toClient = (x, y) => {
    const f = frame();
    const c = $('map'), r = c.getBoundingClientRect();
    const [px, py] = toCanvas(f, x, y);
    return [r.left + px * r.width / c.width, r.top + py * r.height / c.height];
  };
  function eventPoint(ev) {
    const c = $('map'), r = c.getBoundingClientRect();
    return [(ev.clientX - r.left) * c.width / r.width, (ev.clientY - r.top) * c.height / r.height];
  }

  function resize() {
    const c = $('map');
    const m = moduleById(app.view);
    const w = Math.max(200, Math.floor(c.clientWidth));
    const aspect = m ? (m.rows / m.cols) : 0.6;
    c.width = w;
    c.height = Math.max(200, Math.min(Math.floor(window.innerHeight - 130), Math.floor(w * aspect)));
    render();
  }

  function setView(id) {
    if (!moduleById(id) || id === app.view) return;
    app.view = id;
    $('module').value = String(id);
    if (!app.images[id]) {
      const img = new Image();
      img.onload = render;
      img.src = moduleById(id).map;
      app.images[id] = img;
    }
    resize();
  }

  function drawPose(ctx, f, x, y, theta, colour, len) {
    const [px, py] = toCanvas(f, x, y);
    ctx.fillStyle = colour;
    ctx.beginPath();
    ctx.arc(px, py, 6, 0, TAU);
    ctx.fill();
    ctx.strokeStyle = colour;
    ctx.lineWidth = 3;
    ctx.beginPath();
    ctx.moveTo(px, py);
    ctx.lineTo(px + len * Math.cos(theta), py - len * Math.sin(theta));
    ctx.stroke();
  }

  function render() {
    app.renders++;
    const c = $('map'), ctx = c.getContext('2d');
    ctx.fillStyle = '#d9dde3';
    ctx.fillRect(0, 0, c.width, c.height);
    const f = frame();
    if (!f) return;
    const img = app.images[f.m.id];
    if (img && img.complete && img.naturalWidth) {
      ctx.imageSmoothingEnabled = false;
      ctx.drawImage(img, f.ox, f.oy, f.wm * f.s, f.hm * f.s);
    }
    // Portals: doors blue-grey, lifts purple.
    for (const p of app.site.portals) {
      for (const e of p.ends) {
        if (e.module !== f.m.id) continue;
        const [ax, ay] = toCanvas(f, e.a.x, e.a.y), [bx, by] = toCanvas(f, e.b.x, e.b.y);
        ctx.strokeStyle = p.kind === 'lift' ? '#9c36b5' : '#5c7cfa';
        ctx.lineWidth = 4;
        ctx.beginPath();
        ctx.moveTo(ax, ay);
        ctx.lineTo(bx, by);
        ctx.stroke();
      }
    }
    const st = app.status;
    if (st && st.has_goal && st.goal_module === f.m.id) {
      const [gx, gy] = toCanvas(f, st.goal.x, st.goal.y);
      ctx.strokeStyle = '#2f9e44';
      ctx.lineWidth = 3;
      ctx.beginPath();
      ctx.arc(gx, gy, 9, 0, TAU);
      ctx.moveTo(gx - 13, gy); ctx.lineTo(gx + 13, gy);
      ctx.moveTo(gx, gy - 13); ctx.lineTo(gx, gy + 13);
      ctx.stroke();
    }
    if (st && st.module === f.m.id) {
      if (st.path.length >= 4) {
        ctx.strokeStyle = '#1971c2';
        ctx.lineWidth = 3;
        ctx.beginPath();
        for (let i = 0; i + 1 < st.path.length; i += 2) {
          const [px, py] = toCanvas(f, st.path[i], st.path[i + 1]);
          if (i === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
        }
        ctx.stroke();
      }
      ctx.fillStyle = '#f08c00';
      for (let i = 0; i + 2 < st.particles.length; i += 3) {
        const [px, py] = toCanvas(f, st.particles[i], st.particles[i + 1]);
        ctx.fillRect(px - 1, py - 1, 2, 2);
      }
      ctx.fillStyle = '#e03131';
      for (let i = 0; i + 1 < st.scan.length; i += 2) {
        const [px, py] = toCanvas(f, st.scan[i], st.scan[i + 1]);
        ctx.fillRect(px - 1.5, py - 1.5, 3, 3);
      }
      if (st.localized) {
        const [px, py] = toCanvas(f, st.pose.x, st.pose.y);
        ctx.strokeStyle = '#7048e8';
        ctx.lineWidth = 2;
        ctx.beginPath();
        // The canvas's y runs down: the ellipse's angle turns the other way.
        ctx.ellipse(px, py, Math.max(1, st.ellipse.major * f.s), Math.max(1, st.ellipse.minor * f.s),
          -st.ellipse.angle, 0, TAU);
        ctx.stroke();
        drawPose(ctx, f, st.pose.x, st.pose.y, st.pose.theta, '#7048e8', 22);
      }
    }
    drawScale(ctx, f);
    if (app.drag && app.mode === 'set_start') {
      const [x0, y0] = toCanvas(f, app.drag.x, app.drag.y);
      ctx.strokeStyle = '#364fc7';
      ctx.lineWidth = 2;
      ctx.setLineDash([6, 4]);
      ctx.beginPath();
      ctx.moveTo(x0, y0);
      ctx.lineTo(app.drag.px, app.drag.py);
      ctx.stroke();
      ctx.setLineDash([]);
    }
  }

  // A number as text; the server sends null for a value that is not finite.
  const fix = (v, digits) => (typeof v === 'number' ? v.toFixed(digits) : '–');
  const DEG = 180 / Math.PI;

  // A scale bar at the lower left: the largest of 1, 2, 5, 10, 20 m that fits in 120 px.
  function drawScale(ctx, f) {
    const metres = [20, 10, 5, 2, 1, 0.5].find((m) => m * f.s <= 120) || 0.5;
    const x0 = f.ox + 24, y0 = f.oy + f.hm * f.s - 22, len = metres * f.s;
    ctx.fillStyle = 'rgba(255, 255, 255, 0.8)';
    ctx.fillRect(x0 - 4, y0 - 16, len + 8, 22);
    ctx.strokeStyle = '#1f2933';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x0, y0 - 4); ctx.lineTo(x0, y0); ctx.lineTo(x0 + len, y0); ctx.lineTo(x0 + len, y0 - 4);
    ctx.stroke();
    ctx.fillStyle = '#1f2933';
    ctx.font = '11px system-ui';
    ctx.fillText(metres + ' m', x0 + 3, y0 - 5);
  }

  function renderPanel() {
    const st = app.status;
    if (!st) return;
    const el = $('state');
    el.textContent = st.state;
    el.className = 'state ' + st.state;
    $('message').textContent = st.message;
    $('progress').value = st.progress || 0;
    $('progress-text').textContent = fix(st.progress * 100, 0) + ' %';
    $('battery').value = st.battery.fraction || 0;
    $('battery-text').textContent = st.battery.capacity_mah > 0
      ? `${fix(st.battery.fraction * 100, 0)} % ${fix(st.battery.voltage_v, 1)} V` : '–';
    const m = moduleById(st.module);
    $('pose').textContent = st.localized
      ? `${m ? m.name : 'module ' + st.module}: ${fix(st.pose.x, 2)}, ${fix(st.pose.y, 2)} m, ${fix(st.pose.theta * DEG, 0)}°`
      : 'not localized';
    // The ellipse's major semi-axis is 2 sigma: sigma in cm is major * 100 / 2.
    $('sigma').textContent = st.localized
      ? `${fix(st.ellipse.major * 50, 1)} cm, ${fix(st.heading_sigma * DEG, 1)}°` : '–';
    $('clock').textContent = fix(st.t, 1) + ' s';
    renderCycles(st.recent_total_ms.filter((v) => typeof v === 'number'));
  }

  // The last cycles' total time against the 20 ms budget (the appendix's Figure 31).
  function renderCycles(values) {
    const c = $('cycles'), ctx = c.getContext('2d');
    const W = c.width, H = c.height, pad = 22;
    ctx.clearRect(0, 0, W, H);
    const top = Math.max(30, ...values.map((v) => v * 1.1));
    const y = (v) => H - pad + (-(H - pad - 6) * v) / top;
    ctx.fillStyle = '#52606d';
    ctx.font = '11px system-ui';
    ctx.fillText(top.toFixed(0) + ' ms', 2, 12);
    ctx.fillText('0', 2, H - pad);
    ctx.strokeStyle = '#e03131';
    ctx.setLineDash([4, 3]);
    ctx.beginPath();
    ctx.moveTo(pad, y(20)); ctx.lineTo(W, y(20));
    ctx.stroke();
    ctx.setLineDash([]);
    ctx.fillText('20', 2, y(20) + 4);
    ctx.strokeStyle = '#1971c2';
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    const n = Math.max(2, values.length);
    values.forEach((v, i) => {
      const px = pad + (i * (W - pad)) / (n - 1);
      if (i === 0) ctx.moveTo(px, y(v)); else ctx.lineTo(px, y(v));
    });
    ctx.stroke();
    if (values.length) {
      const last = values[values.length - 1];
      ctx.fillText(`last ${last.toFixed(1)} ms, ${values.length} cycles`, pad + 4, H - 6);
    }
  }

  function hint(text, bad) {
    const h = $('hint');
    h.textContent = text;
    h.style.color = bad ? '#c92a2a' : '#52606d';
  }

  async function send(req) {
    const entry = { request: req, status: 0, reply: '' };
    app.requests.push(entry);
    try {
      const r = await fetch('/api/request', {
        method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(req),
      });
      entry.status = r.status;
      entry.reply = await r.text();
      if (!r.ok) hint(entry.reply, true);
      else hint(`sent ${req.kind}` + (req.module !== undefined ? ` in module ${req.module}` : ''));
    } catch (e) {
      entry.reply = String(e);
      hint('request failed: ' + e, true);
    }
  }

  function setMode(mode) {
    app.mode = mode;
    $('mode-start').classList.toggle('active', mode === 'set_start');
    $('mode-goal').classList.toggle('active', mode === 'set_goal');
    hint(mode === 'set_start' ? 'press at the start position and drag towards the heading'
      : 'click the goal');
  }

  function wire() {
    const c = $('map');
    c.addEventListener('mousedown', (ev) => {
      const f = frame();
      if (!f || ev.button !== 0) return;
      const [px, py] = eventPoint(ev);
      const [x, y] = fromCanvas(f, px, py);
      app.drag = { x, y, px0: px, py0: py, px, py };
      ev.preventDefault();
    });
    c.addEventListener('mousemove', (ev) => {
      const f = frame();
      if (f) {
        const [x, y] = fromCanvas(f, ...eventPoint(ev));
        $('cursor').textContent = `module ${f.m.id}: x ${x.toFixed(2)} m, y ${y.toFixed(2)} m`;
      }
      if (!app.drag) return;
      [app.drag.px, app.drag.py] = eventPoint(ev);
      render();
    });
    window.addEventListener('mouseup', (ev) => {
      const d = app.drag;
      app.drag = null;
      const f = frame();
      if (!d || !f) return;
      const [px, py] = eventPoint(ev);
      if (app.mode === 'set_goal') {
        send({ kind: 'set_goal', module: f.m.id, x: d.x, y: d.y });
      } else {
        const dx = px - d.px0, dy = d.py0 - py; // canvas y runs down
        const theta = Math.hypot(dx, dy) >= DRAG_MIN_PX ? Math.atan2(dy, dx) : 0;
        send({ kind: 'set_start', module: f.m.id, x: d.x, y: d.y, theta });
      }
      render();
    });
    $('mode-start').onclick = () => setMode('set_start');
    $('mode-goal').onclick = () => setMode('set_goal');
    $('mode-global').onclick = () => send({ kind: 'global', module: app.view });
    $('stop').onclick = () => send({ kind: 'stop' });
    $('resume').onclick = () => send({ kind: 'resume' });
    $('module').onchange = (ev) => {
      app.follow = false;
      $('follow').checked = false;
      setView(Number(ev.target.value));
    };
    $('follow').onchange = (ev) => {
      app.follow = ev.target.checked;
      if (app.follow && app.status) setView(app.status.module);
    };
    window.addEventListener('resize', resize);
  }

  function onStatus(st) {
    app.status = st;
    app.events++;
    if (app.follow && st.module >= 0 && st.module !== app.view) setView(st.module);
    render();
    renderPanel();
  }

  function connect() {
    const es = new EventSource('/api/events');
    es.addEventListener('status', (e) => onStatus(JSON.parse(e.data)));
    es.onopen = () => { app.link = true; $('link').textContent = 'live'; $('link').className = 'link up'; };
    es.onerror = () => {
      app.link = false;
      $('link').textContent = 'offline';
      $('link').className = 'link down';
      // The browser retries a dropped stream by itself, but gives up on an HTTP error (a 503
      // when every stream slot is taken): then start again after a while.
      if (es.readyState === EventSource.CLOSED) setTimeout(connect, 3000);
    };
  }

  async function main() {
    wire();
    setMode('set_goal');
    app.site = await (await fetch('/api/site')).json();
    $('site-name').textContent = app.site.name;
    const select = $('module');
    for (const fl of app.site.floors) {
      const group = document.createElement('optgroup');
      group.label = 'floor ' + fl.floor;
      for (const id of fl.modules) {
        const o = document.createElement('option');
        o.value = String(id);
        o.textContent = `${id} ${moduleById(id).name}`;
        group.appendChild(o);
      }
      select.appendChild(group);
    }
    const st = await (await fetch('/api/status')).json();
    setView(st.module >= 0 ? st.module : app.site.modules[0].id);
    if (st.sequence > 0) onStatus(st);
    connect();
  }
  main().catch((e) => hint('console failed to start: ' + e, true));
})();
