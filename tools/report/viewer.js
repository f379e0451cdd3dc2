// swarmnav report viewer. Hand-written, no libraries, nothing fetched: the data is the JSON in
// script element #swarmnav-data written by `swarmnav report` (schema in docs/REPORT.md).
// Open with the fragment #selftest to make the page play, move its slider, inspect what it drew
// and write a JSON verdict into the element #selftest-verdict (used by the browser test).
(function () {
  'use strict';

  const DATA = JSON.parse(document.getElementById('swarmnav-data').textContent);
  const SELFTEST = location.hash === '#selftest';
  const STATE_COLORS = { INIT: '#9e9e9e', FORM: '#fb8c00', FLOW: '#1e88e5', LEAD: '#d81b60', STOP: '#43a047', FOLLOW: '#1e88e5' };
  const PALETTE = ['#1e66d0', '#d81b60', '#2e7d32', '#f57c00', '#6a1b9a', '#00838f', '#5d4037', '#c0ca33', '#455a64', '#e53935'];
  const COMP_NAMES = { r: ['north', 'east', 'down'], v: ['north', 'east', 'down'], u: ['north', 'east', 'down'] };
  const TICK_MS = 16;  // animation timer period; setTimeout (not requestAnimationFrame) so that headless virtual time drives it

  // ---------------------------------------------------------------- DOM helpers
  function el(tag, attrs, children) {
    const e = document.createElement(tag);
    if (attrs) for (const k in attrs) {
      if (k === 'text') e.textContent = attrs[k];
      else if (k === 'class') e.className = attrs[k];
      else if (k.startsWith('on')) e.addEventListener(k.slice(2), attrs[k]);
      else e.setAttribute(k, attrs[k]);
    }
    if (children) for (const c of children) if (c) e.appendChild(typeof c === 'string' ? document.createTextNode(c) : c);
    return e;
  }
  function fmt(x, digits) {
    if (x === null || x === undefined || !isFinite(x)) return '–';
    const a = Math.abs(x);
    if (digits === undefined) digits = a >= 100 ? 1 : a >= 10 ? 2 : 3;
    return Number(x).toFixed(digits);
  }
  function download(name, href) {
    const a = el('a', { href: href, download: name });
    document.body.appendChild(a);
    a.click();
    a.remove();
  }
  function escapeXml(s) {
    return String(s).replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;').replace(/"/g, '&quot;');
  }
  function stateColor(name, index) { return STATE_COLORS[name] || PALETTE[(index + 3) % PALETTE.length]; }

  // ---------------------------------------------------------------- painters
  // The same drawing code renders a plot to a canvas (screen, PNG) or to SVG markup (SVG export).
  class CanvasPainter {
    constructor(ctx) { this.ctx = ctx; }
    line(pts, color, width, dash) {
      const c = this.ctx;
      c.save(); c.strokeStyle = color; c.lineWidth = width || 1; c.setLineDash(dash || []);
      c.beginPath();
      let pen = false;
      for (const p of pts) {
        if (!p) { pen = false; continue; }
        if (pen) c.lineTo(p[0], p[1]); else { c.moveTo(p[0], p[1]); pen = true; }
      }
      c.stroke(); c.restore();
    }
    rect(x, y, w, h, fill, stroke) {
      const c = this.ctx;
      if (fill) { c.fillStyle = fill; c.fillRect(x, y, w, h); }
      if (stroke) { c.strokeStyle = stroke; c.lineWidth = 1; c.strokeRect(x + 0.5, y + 0.5, w - 1, h - 1); }
    }
    circle(x, y, r, fill, stroke, width) {
      const c = this.ctx;
      c.beginPath(); c.arc(x, y, r, 0, 2 * Math.PI);
      if (fill) { c.fillStyle = fill; c.fill(); }
      if (stroke) { c.strokeStyle = stroke; c.lineWidth = width || 1; c.stroke(); }
    }
    text(x, y, s, opt) {
      const c = this.ctx; opt = opt || {};
      c.save(); c.fillStyle = opt.color || '#1d2330'; c.font = (opt.bold ? 'bold ' : '') + (opt.size || 11) + 'px system-ui, sans-serif';
      c.textAlign = opt.align || 'left'; c.textBaseline = opt.baseline || 'alphabetic';
      c.translate(x, y); if (opt.rotate) c.rotate(opt.rotate); c.fillText(s, 0, 0); c.restore();
    }
    clip(x, y, w, h) { this.ctx.save(); this.ctx.beginPath(); this.ctx.rect(x, y, w, h); this.ctx.clip(); }
    unclip() { this.ctx.restore(); }
  }
  class SvgPainter {
    constructor(w, h) { this.w = w; this.h = h; this.parts = []; this.clips = 0; this.inClip = false; }
    line(pts, color, width, dash) {
      let seg = [];
      const flush = () => {
        if (seg.length > 1) this.parts.push('<polyline fill="none" stroke="' + color + '" stroke-width="' + (width || 1) + '"' +
          (dash && dash.length ? ' stroke-dasharray="' + dash.join(',') + '"' : '') + ' points="' + seg.join(' ') + '"/>');
        seg = [];
      };
      for (const p of pts) { if (!p) flush(); else seg.push(p[0].toFixed(2) + ',' + p[1].toFixed(2)); }
      flush();
    }
    rect(x, y, w, h, fill, stroke) {
      this.parts.push('<rect x="' + x.toFixed(2) + '" y="' + y.toFixed(2) + '" width="' + w.toFixed(2) + '" height="' + h.toFixed(2) +
        '" fill="' + (fill || 'none') + '"' + (stroke ? ' stroke="' + stroke + '"' : '') + '/>');
    }
    circle(x, y, r, fill, stroke, width) {
      this.parts.push('<circle cx="' + x.toFixed(2) + '" cy="' + y.toFixed(2) + '" r="' + r.toFixed(2) + '" fill="' + (fill || 'none') + '"' +
        (stroke ? ' stroke="' + stroke + '" stroke-width="' + (width || 1) + '"' : '') + '/>');
    }
    text(x, y, s, opt) {
      opt = opt || {};
      const anchor = { left: 'start', center: 'middle', right: 'end' }[opt.align || 'left'];
      const base = { top: 'hanging', middle: 'central', bottom: 'text-after-edge', alphabetic: 'auto' }[opt.baseline || 'alphabetic'];
      const rot = opt.rotate ? ' transform="rotate(' + (opt.rotate * 180 / Math.PI).toFixed(1) + ' ' + x.toFixed(2) + ' ' + y.toFixed(2) + ')"' : '';
      this.parts.push('<text x="' + x.toFixed(2) + '" y="' + y.toFixed(2) + '" font-family="sans-serif" font-size="' + (opt.size || 11) + '"' +
        (opt.bold ? ' font-weight="bold"' : '') + ' fill="' + (opt.color || '#1d2330') + '" text-anchor="' + anchor + '" dominant-baseline="' + base + '"' + rot + '>' +
        escapeXml(s) + '</text>');
    }
    clip(x, y, w, h) {
      const id = 'c' + (++this.clips);
      this.parts.push('<clipPath id="' + id + '"><rect x="' + x + '" y="' + y + '" width="' + w + '" height="' + h + '"/></clipPath><g clip-path="url(#' + id + ')">');
    }
    unclip() { this.parts.push('</g>'); }
    toString() {
      return '<?xml version="1.0" encoding="UTF-8"?>\n<svg xmlns="http://www.w3.org/2000/svg" width="' + this.w + '" height="' + this.h +
        '" viewBox="0 0 ' + this.w + ' ' + this.h + '">' + this.parts.join('') + '</svg>\n';
    }
  }

  // ---------------------------------------------------------------- axes
  function niceTicks(lo, hi, count) {
    if (!(hi > lo)) { const d = Math.abs(lo) > 0 ? Math.abs(lo) * 0.1 : 1; lo -= d; hi += d; }
    const raw = (hi - lo) / Math.max(1, count);
    const mag = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 2.5, 5, 10].map(m => m * mag).find(s => s >= raw) || 10 * mag;
    const ticks = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) ticks.push(Math.abs(v) < step * 1e-9 ? 0 : v);
    return { ticks: ticks, step: step, lo: lo, hi: hi };
  }
  function tickLabel(v, step) {
    const d = step >= 1 ? 0 : Math.min(6, Math.ceil(-Math.log10(step) + 1e-9));
    return v.toFixed(d);
  }

  // ---------------------------------------------------------------- line plot
  // lines: [{label, x: [...], y: [...], color, width, dash}], refs: [{label, y}].
  class Plot {
    constructor(parent, opts) {
      this.opts = opts;
      this.lines = [];
      this.refs = opts.refs || [];
      this.zoom = null;          // [x0, x1] when zoomed
      this.cursor = null;        // time cursor (s)
      this.pointsDrawn = 0;
      this.card = el('div', { class: 'card plot' });
      this.card.appendChild(el('h3', { text: opts.title }));
      this.canvas = el('canvas');
      this.card.appendChild(this.canvas);
      const bar = el('div', { class: 'bar' });
      this.legend = el('span', { class: 'grow' });
      bar.appendChild(this.legend);
      bar.appendChild(el('button', { text: 'PNG', title: 'download this plot as PNG', onclick: () => this.exportPNG() }));
      bar.appendChild(el('button', { text: 'SVG', title: 'download this plot as SVG', onclick: () => this.exportSVG() }));
      if (!opts.heatmap) bar.appendChild(el('button', { text: 'reset zoom', title: 'or double-click the plot', onclick: () => { this.zoom = null; this.redraw(); } }));
      this.card.appendChild(bar);
      parent.appendChild(this.card);
      this.base = document.createElement('canvas');  // plot without cursor, blitted under the cursor
      if (!opts.heatmap) this.installMouse();
      window.addEventListener('resize', () => this.redraw());
    }
    setLines(lines) {
      this.lines = lines;
      this.legend.textContent = '';
      for (const l of lines) {
        const s = el('span', {}, [el('span', { class: 'ln', style: 'border-top-color:' + l.color + (l.dash ? ';border-top-style:dashed' : '') }), l.label + '  ']);
        this.legend.appendChild(s);
      }
      for (const r of this.refs) this.legend.appendChild(el('span', {}, [el('span', { class: 'ln', style: 'border-top-color:#999;border-top-style:dotted' }), r.label + ' = ' + fmt(r.y) + '  ']));
      this.redraw();
    }
    size() {
      const w = Math.max(200, Math.round(this.canvas.clientWidth || 480)), h = Math.max(120, Math.round(this.canvas.clientHeight || 260));
      return [w, h];
    }
    xRange() {
      if (this.zoom) return this.zoom;
      let lo = Infinity, hi = -Infinity;
      for (const l of this.lines) for (let i = 0; i < l.x.length; ++i) if (l.y[i] !== null && isFinite(l.y[i])) { lo = Math.min(lo, l.x[i]); hi = Math.max(hi, l.x[i]); }
      if (this.opts.xMin !== undefined) lo = this.opts.xMin;
      if (this.opts.xMax !== undefined) hi = this.opts.xMax;
      return isFinite(lo) ? [lo, hi] : [0, 1];
    }
    yRange(x0, x1) {
      let lo = Infinity, hi = -Infinity;
      for (const l of this.lines) for (let i = 0; i < l.x.length; ++i) {
        const y = l.y[i];
        if (y === null || !isFinite(y) || l.x[i] < x0 || l.x[i] > x1) continue;
        lo = Math.min(lo, y); hi = Math.max(hi, y);
      }
      for (const r of this.refs) if (isFinite(lo) && r.y >= lo - 0.5 * (hi - lo + 1e-9) && r.y <= hi + 0.5 * (hi - lo + 1e-9)) { lo = Math.min(lo, r.y); hi = Math.max(hi, r.y); }
      if (this.opts.yMin !== undefined) lo = this.opts.yMin;
      if (this.opts.yMax !== undefined) hi = this.opts.yMax;
      if (!isFinite(lo)) return [0, 1];
      // Fixed limits (e.g. 0-100 %) keep a small margin so a line on a limit stays visible.
      const pad = (hi - lo) * 0.05 || Math.abs(hi) * 0.05 || 0.5;
      return [lo - (this.opts.yMin !== undefined ? 0.6 : 1) * pad, hi + (this.opts.yMax !== undefined ? 0.6 : 1) * pad];
    }
    // Draws the plot with painter p into a w x h area; returns the number of finite points drawn.
    render(p, w, h) {
      const L = 58, R = 12, T = 10, B = 36;
      this.frame = { L: L, R: R, T: T, B: B, w: w, h: h };
      p.rect(0, 0, w, h, '#ffffff');
      const [x0, x1] = this.xRange();
      const [y0, y1] = this.yRange(x0, x1);
      const xt = niceTicks(x0, x1, Math.max(2, Math.floor((w - L - R) / 80)));
      const yt = niceTicks(y0, y1, Math.max(2, Math.floor((h - T - B) / 40)));
      const X = x => L + (x - x0) / ((x1 - x0) || 1) * (w - L - R);
      const Y = y => h - B - (y - y0) / ((y1 - y0) || 1) * (h - T - B);
      this.X = X; this.xInv = px => x0 + (px - L) / (w - L - R) * ((x1 - x0) || 1);
      for (const v of xt.ticks) if (v >= x0 && v <= x1) { p.line([[X(v), T], [X(v), h - B]], '#eceff3', 1); p.text(X(v), h - B + 14, tickLabel(v, xt.step), { align: 'center', color: '#667085' }); }
      for (const v of yt.ticks) if (v >= y0 && v <= y1) { p.line([[L, Y(v)], [w - R, Y(v)]], '#eceff3', 1); p.text(L - 6, Y(v) + 4, tickLabel(v, yt.step), { align: 'right', color: '#667085' }); }
      p.rect(L, T, w - L - R, h - T - B, null, '#b8bfca');
      p.text(L + (w - L - R) / 2, h - 6, this.opts.xLabel || 't (s)', { align: 'center', color: '#667085' });
      p.text(14, T + (h - T - B) / 2, this.opts.yLabel || '', { align: 'center', color: '#667085', rotate: -Math.PI / 2 });
      p.clip(L, T, w - L - R, h - T - B);
      for (const r of this.refs) { p.line([[L, Y(r.y)], [w - R, Y(r.y)]], '#8a8f98', 1, [2, 3]); p.text(w - R - 4, Y(r.y) - 3, r.label, { align: 'right', color: '#8a8f98', size: 10 }); }
      let count = 0;
      for (const l of this.lines) {
        const pts = [];
        for (let i = 0; i < l.x.length; ++i) {
          const y = l.y[i];
          if (y === null || !isFinite(y)) { pts.push(null); continue; }
          if (l.x[i] < x0 - (x1 - x0) || l.x[i] > x1 + (x1 - x0)) continue;
          pts.push([X(l.x[i]), Y(y)]);
          if (l.x[i] >= x0 && l.x[i] <= x1) ++count;
        }
        p.line(pts, l.color, l.width || 1.5, l.dash);
        if (this.opts.markers) for (const q of pts) if (q) p.circle(q[0], q[1], 3, l.color);
      }
      p.unclip();
      return count;
    }
    redraw() {
      const [w, h] = this.size();
      const dpr = window.devicePixelRatio || 1;
      for (const c of [this.canvas, this.base]) { c.width = Math.round(w * dpr); c.height = Math.round(h * dpr); }
      const ctx = this.base.getContext('2d');
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      this.pointsDrawn = this.render(new CanvasPainter(ctx), w, h);
      this.drawCursor();
    }
    setCursor(t) { this.cursor = t; this.drawCursor(); }
    drawCursor() {
      const ctx = this.canvas.getContext('2d');
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      ctx.drawImage(this.base, 0, 0);
      if (this.cursor === null || !this.X || this.opts.heatmap) return;
      const dpr = window.devicePixelRatio || 1;
      const x = this.X(this.cursor), f = this.frame;
      if (x < f.L || x > f.w - f.R) return;
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      ctx.strokeStyle = 'rgba(216,27,96,0.7)'; ctx.lineWidth = 1; ctx.beginPath(); ctx.moveTo(x, f.T); ctx.lineTo(x, f.h - f.B); ctx.stroke();
    }
    installMouse() {
      let start = null;
      const pos = ev => { const b = this.canvas.getBoundingClientRect(); return ev.clientX - b.left; };
      this.canvas.addEventListener('mousedown', ev => { start = pos(ev); });
      this.canvas.addEventListener('mouseup', ev => {
        if (start === null || !this.xInv) return;
        const end = pos(ev);
        if (Math.abs(end - start) > 5) { const a = this.xInv(Math.min(start, end)), b = this.xInv(Math.max(start, end)); this.zoom = [a, b]; this.redraw(); }
        else if (this.opts.onSeek) this.opts.onSeek(this.xInv(end));
        start = null;
      });
      this.canvas.addEventListener('dblclick', () => { this.zoom = null; this.redraw(); });
    }
    fileName(ext) { return (this.opts.id || 'plot') + '.' + ext; }
    toPNG() { return this.base.toDataURL('image/png'); }
    toSVG() { const [w, h] = this.size(); const p = new SvgPainter(w, h); this.render(p, w, h); return p.toString(); }
    exportPNG() { download(this.fileName('png'), this.toPNG()); }
    exportSVG() { download(this.fileName('svg'), URL.createObjectURL(new Blob([this.toSVG()], { type: 'image/svg+xml' }))); }
    nonBlankPixels() {
      // Pixels inside the plot area that are not white or grid grey: proof something was drawn.
      const f = this.frame, dpr = window.devicePixelRatio || 1;
      const ctx = this.base.getContext('2d');
      const x = Math.round((f.L + 2) * dpr), y = Math.round((f.T + 2) * dpr);
      const w = Math.max(1, Math.round((f.w - f.L - f.R - 4) * dpr)), h = Math.max(1, Math.round((f.h - f.T - f.B - 4) * dpr));
      const img = ctx.getImageData(x, y, w, h).data;
      let n = 0;
      for (let i = 0; i < img.length; i += 4) {
        const r = img[i], g = img[i + 1], b = img[i + 2];
        const grey = Math.abs(r - g) < 8 && Math.abs(g - b) < 8;
        if (!grey) ++n;
      }
      return n;
    }
  }

  // ---------------------------------------------------------------- heat map
  const RAMP = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  function ramp(u) {
    u = Math.max(0, Math.min(1, u)) * (RAMP.length - 1);
    const i = Math.min(RAMP.length - 2, Math.floor(u)), f = u - i;
    const c = RAMP[i].map((v, k) => Math.round(v + f * (RAMP[i + 1][k] - v)));
    return 'rgb(' + c.join(',') + ')';
  }
  class HeatMap extends Plot {
    constructor(parent, fig) { super(parent, { title: fig.title, id: fig.id, heatmap: true }); this.fig = fig; this.setLines([]); }
    render(p, w, h) {
      const fig = this.fig, L = 64, R = 80, T = 10, B = 40;
      this.frame = { L: L, R: R, T: T, B: B, w: w, h: h };
      p.rect(0, 0, w, h, '#ffffff');
      const nx = fig.x.length, ny = fig.y.length;
      let lo = fig.z_min, hi = fig.z_max, count = 0;
      if (lo === undefined || hi === undefined) {
        lo = Infinity; hi = -Infinity;
        for (const row of fig.z) for (const v of row) if (v !== null) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
        if (!isFinite(lo)) { lo = 0; hi = 1; }
      }
      const cw = (w - L - R) / Math.max(1, nx), ch = (h - T - B) / Math.max(1, ny);
      for (let j = 0; j < ny; ++j) for (let i = 0; i < nx; ++i) {
        const v = fig.z[j][i], x = L + i * cw, y = h - B - (j + 1) * ch;
        if (v === null) { p.rect(x, y, cw, ch, '#e6e8ec', '#ffffff'); continue; }
        ++count;
        const u = hi > lo ? (v - lo) / (hi - lo) : 0.5;
        p.rect(x, y, cw, ch, ramp(u), '#ffffff');
        if (cw > 34 && ch > 16) p.text(x + cw / 2, y + ch / 2 + 4, fmt(v, Math.abs(v) >= 10 ? 0 : 2), { align: 'center', color: u > 0.6 ? '#1d2330' : '#ffffff', size: 10 });
      }
      for (let i = 0; i < nx; ++i) p.text(L + (i + 0.5) * cw, h - B + 14, String(fig.x[i]), { align: 'center', color: '#667085' });
      for (let j = 0; j < ny; ++j) p.text(L - 6, h - B - (j + 0.5) * ch + 4, String(fig.y[j]), { align: 'right', color: '#667085' });
      p.text(L + (w - L - R) / 2, h - 6, fig.x_label || '', { align: 'center', color: '#667085' });
      p.text(14, T + (h - T - B) / 2, fig.y_label || '', { align: 'center', color: '#667085', rotate: -Math.PI / 2 });
      const bx = w - R + 16, steps = 24, bh = (h - T - B) / steps;
      for (let s = 0; s < steps; ++s) p.rect(bx, h - B - (s + 1) * bh, 14, bh + 0.5, ramp((s + 0.5) / steps));
      p.text(bx + 18, h - B, fmt(lo), { color: '#667085', size: 10 });
      p.text(bx + 18, T + 8, fmt(hi), { color: '#667085', size: 10 });
      p.text(bx + 56, T + (h - T - B) / 2, fig.z_label || '', { align: 'center', color: '#667085', size: 10, rotate: -Math.PI / 2 });
      return count;
    }
    nonBlankPixels() {
      const f = this.frame, ctx = this.base.getContext('2d'), dpr = window.devicePixelRatio || 1;
      const img = ctx.getImageData(Math.round(f.L * dpr), Math.round(f.T * dpr), Math.max(1, Math.round((f.w - f.L - f.R) * dpr)), Math.max(1, Math.round((f.h - f.T - f.B) * dpr))).data;
      let n = 0;
      for (let i = 0; i < img.length; i += 4) if (!(Math.abs(img[i] - img[i + 1]) < 8 && Math.abs(img[i + 1] - img[i + 2]) < 8)) ++n;
      return n;
    }
  }

  // ---------------------------------------------------------------- run: top view
  class TopView {
    constructor(parent, data) {
      this.data = data;
      this.F = data.frames.t.length;
      this.frame = 0;
      this.opt = { trails: true, trailSec: 20, edges: true, targets: false, labels: data.agents.length <= 40, ranks: data.mode === 'indoor' && data.agents.length <= 60, colorBy: 'state' };
      this.canvas = el('canvas', { class: 'topview' });
      parent.appendChild(this.canvas);
      this.rendered = null;
      this.view = null;  // {cn, ce, scale}: world centre and px per metre
      this.fitWorld();
      this.installMouse();
      window.addEventListener('resize', () => this.draw());
    }
    fitWorld() {
      const d = this.data, m = d.meta || {};
      let nlo = Infinity, nhi = -Infinity, elo = Infinity, ehi = -Infinity;
      const add = (n, e) => { if (n === null || e === null || !isFinite(n) || !isFinite(e)) return; nlo = Math.min(nlo, n); nhi = Math.max(nhi, n); elo = Math.min(elo, e); ehi = Math.max(ehi, e); };
      for (const a of d.agents) for (let f = 0; f < this.F; ++f) add(a.n[f], a.e[f]);
      for (const w of (m.waypoints || [])) add(w[0], w[1]);
      for (const h of (m.homes || [])) add(h[0], h[1]);
      for (const w of (m.walls || [])) { add(w[0], w[1]); add(w[2], w[3]); }
      if (!isFinite(nlo)) { nlo = -1; nhi = 1; elo = -1; ehi = 1; }
      this.world = { nlo: nlo, nhi: nhi, elo: elo, ehi: ehi };
      this.view = null;
    }
    ensureView(w, h) {
      if (this.view) return;
      const b = this.world, pad = 0.06;
      const sn = (b.nhi - b.nlo) || 1, se = (b.ehi - b.elo) || 1;
      const scale = Math.min(w / (se * (1 + 2 * pad)), h / (sn * (1 + 2 * pad)));
      this.view = { cn: (b.nlo + b.nhi) / 2, ce: (b.elo + b.ehi) / 2, scale: scale };
    }
    // North up, east right: screen x grows with east, screen y shrinks with north.
    toScreen(n, e) { const v = this.view; return [this.w / 2 + (e - v.ce) * v.scale, this.h / 2 - (n - v.cn) * v.scale]; }
    installMouse() {
      let drag = null;
      this.canvas.addEventListener('wheel', ev => {
        ev.preventDefault();
        const f = ev.deltaY < 0 ? 1.2 : 1 / 1.2;
        this.view.scale *= f; this.draw();
      }, { passive: false });
      this.canvas.addEventListener('mousedown', ev => { drag = [ev.clientX, ev.clientY]; });
      window.addEventListener('mouseup', () => { drag = null; });
      this.canvas.addEventListener('mousemove', ev => {
        if (!drag) return;
        this.view.ce -= (ev.clientX - drag[0]) / this.view.scale; this.view.cn += (ev.clientY - drag[1]) / this.view.scale;
        drag = [ev.clientX, ev.clientY]; this.draw();
      });
      this.canvas.addEventListener('dblclick', () => { this.view = null; this.draw(); });
    }
    isLeader(a, f) {
      const code = a.st[f];
      if (code === '.') return false;
      return this.data.states[code.charCodeAt(0) - 97] === 'LEAD';
    }
    agentColor(a, f) {
      const d = this.data;
      if (this.opt.colorBy === 'rank' && a.rank && a.rank[f] !== null) {
        const N = d.agents.length;
        return ramp(Math.min(1, a.rank[f] / Math.max(1, N)));
      }
      const idx = a.st.charCodeAt(f) - 97;
      return stateColor(d.states[idx], idx);
    }
    draw() {
      const d = this.data, m = d.meta || {}, f = this.frame;
      const dpr = window.devicePixelRatio || 1;
      const w = Math.max(300, this.canvas.clientWidth || 800), h = Math.max(240, this.canvas.clientHeight || 620);
      this.w = w; this.h = h;
      this.canvas.width = Math.round(w * dpr); this.canvas.height = Math.round(h * dpr);
      const ctx = this.canvas.getContext('2d');
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      const p = new CanvasPainter(ctx);
      this.ensureView(w, h);
      p.rect(0, 0, w, h, '#fbfcfd');
      this.drawGrid(p);
      const S = (n, e) => this.toScreen(n, e);
      for (const wl of (m.walls || [])) p.line([S(wl[0], wl[1]), S(wl[2], wl[3])], '#37474f', 3);
      const wps = m.waypoints || [];
      if (wps.length) {
        p.line(wps.map(q => S(q[0], q[1])), '#9c27b0', 1.5, [6, 4]);
        // Numbered markers; a dense path (many waypoints) gets dots, numbered at its ends only.
        const dense = wps.length > 12;
        wps.forEach((q, i) => {
          const s = S(q[0], q[1]);
          if (dense && i !== 0 && i !== wps.length - 1) { p.circle(s[0], s[1], 2.5, '#9c27b0'); return; }
          p.circle(s[0], s[1], 7, '#ffffff', '#9c27b0', 1.5);
          p.text(s[0], s[1] + 4, String(i + 1), { align: 'center', color: '#9c27b0', size: 10, bold: true });
        });
      }
      for (const hm of (m.homes || [])) { const s = S(hm[0], hm[1]); p.rect(s[0] - 3, s[1] - 3, 6, 6, null, '#78909c'); }
      if (this.opt.edges && d.edges && d.edges[f]) {
        const ed = d.edges[f];
        ctx.save(); ctx.strokeStyle = 'rgba(96,125,139,0.55)'; ctx.lineWidth = 1; ctx.beginPath();
        for (let k = 0; k + 1 < ed.length; k += 2) {
          const a = d.agents[ed[k]], b = d.agents[ed[k + 1]];
          if (a.n[f] === null || b.n[f] === null) continue;
          const sa = S(a.n[f], a.e[f]), sb = S(b.n[f], b.e[f]);
          ctx.moveTo(sa[0], sa[1]); ctx.lineTo(sb[0], sb[1]);
        }
        ctx.stroke(); ctx.restore();
      }
      if (this.opt.trails) {
        const t0 = d.frames.t[f] - this.opt.trailSec;
        let f0 = f; while (f0 > 0 && d.frames.t[f0 - 1] >= t0) --f0;
        for (const a of d.agents) {
          const pts = [];
          for (let k = f0; k <= f; ++k) pts.push(a.n[k] === null ? null : S(a.n[k], a.e[k]));
          p.line(pts, 'rgba(84,110,122,0.35)', 1);
        }
      }
      if (this.opt.targets && d.frames.with_targets) {
        for (const a of d.agents) {
          if (a.n[f] === null || a.tn[f] === null) continue;
          const s = S(a.n[f], a.e[f]), t = S(a.tn[f], a.te[f]);
          p.line([s, t], 'rgba(251,140,0,0.6)', 1, [3, 3]);
          p.line([[t[0] - 3, t[1] - 3], [t[0] + 3, t[1] + 3]], 'rgba(251,140,0,0.8)', 1);
          p.line([[t[0] - 3, t[1] + 3], [t[0] + 3, t[1] - 3]], 'rgba(251,140,0,0.8)', 1);
        }
      }
      // Agents. Radius: the quadrotor (d_q) or half the collision distance, at least 4 px.
      const P = d.params || {}, radius_m = P.d_q ? P.d_q / 2 : (P.d_c ? P.d_c / 2 : 0.25);
      const r = Math.max(4, Math.min(14, radius_m * this.view.scale));
      const positions = [], colors = [], failed = [];
      const anyLead = d.agents.some(a => a.n[f] !== null && this.isLeader(a, f));
      d.agents.forEach((a, i) => {
        let n = a.n[f], e = a.e[f], dead = a.alive[f] === '0';
        if (n === null) {
          // No row: not yet started, or gone (a failed agent stops writing rows): mark where last seen.
          let k = f; while (k >= 0 && a.n[k] === null) --k;
          if (k >= 0) { n = a.n[k]; e = a.e[k]; dead = true; }
        }
        if (n === null) { positions.push(null); colors.push(null); failed.push(false); return; }
        const s = S(n, e);
        failed.push(dead);
        if (dead) {
          positions.push(s); colors.push(null);
          p.line([[s[0] - r, s[1] - r], [s[0] + r, s[1] + r]], '#c62828', 2.5);
          p.line([[s[0] - r, s[1] + r], [s[0] + r, s[1] - r]], '#c62828', 2.5);
          if (this.opt.labels) p.text(s[0] + r + 2, s[1] - r, String(a.id), { size: 10, color: '#c62828' });
          return;
        }
        const leader = anyLead ? this.isLeader(a, f) : a.id === m.leader;
        if (leader) { p.circle(s[0], s[1], r + 6, 'rgba(216,27,96,0.15)', '#d81b60', 2); }
        const c = this.agentColor(a, f);
        p.circle(s[0], s[1], r, c, 'rgba(0,0,0,0.45)', 1);
        positions.push(s); colors.push(c);
        if (this.opt.labels) p.text(s[0] + r + 2, s[1] - r, String(a.id), { size: 10, color: '#37474f' });
        if (this.opt.ranks && a.rank && a.rank[f] !== null) p.text(s[0] + r + 2, s[1] + r + 8, 'ρ' + a.rank[f], { size: 10, color: '#6a1b9a' });
      });
      p.text(10, 18, 't = ' + fmt(d.frames.t[f], 2) + ' s   (tick ' + d.frames.tick[f] + ')', { size: 13, bold: true });
      p.text(w - 20, 24, 'N', { align: 'center', size: 12, bold: true });
      p.line([[w - 20, 60], [w - 20, 30]], '#37474f', 2);
      p.line([[w - 25, 36], [w - 20, 28], [w - 15, 36]], '#37474f', 2);
      this.rendered = { frame: f, positions: positions, colors: colors, failed: failed, radius: r };
      if (this.onDraw) this.onDraw(f);
    }
    drawGrid(p) {
      const v = this.view, w = this.w, h = this.h;
      const spanE = w / v.scale;
      const g = niceTicks(0, spanE, 8).step;
      const eMin = v.ce - w / 2 / v.scale, eMax = v.ce + w / 2 / v.scale, nMin = v.cn - h / 2 / v.scale, nMax = v.cn + h / 2 / v.scale;
      for (let e = Math.ceil(eMin / g) * g; e <= eMax; e += g) { const x = this.toScreen(0, e)[0]; p.line([[x, 0], [x, h]], '#edf0f3', 1); }
      for (let n = Math.ceil(nMin / g) * g; n <= nMax; n += g) { const y = this.toScreen(n, 0)[1]; p.line([[0, y], [w, y]], '#edf0f3', 1); }
      const len = g * v.scale;
      p.line([[12, h - 14], [12 + len, h - 14]], '#37474f', 2);
      p.text(12 + len / 2, h - 20, tickLabel(g, g) + ' m', { align: 'center', size: 11 });
    }
    toPNG() { return this.canvas.toDataURL('image/png'); }
  }

  // ---------------------------------------------------------------- run page
  function flatten(obj, prefix, out) {
    if (obj === null || typeof obj !== 'object' || Array.isArray(obj)) { out.push([prefix, Array.isArray(obj) ? JSON.stringify(obj) : obj]); return out; }
    for (const k of Object.keys(obj)) flatten(obj[k], prefix ? prefix + '.' + k : k, out);
    return out;
  }
  function kvTable(obj) {
    const t = el('table');
    for (const [k, v] of flatten(obj, '', [])) {
      let cls = '';
      if (v === true) cls = 'ok'; else if (v === false) cls = 'bad';
      const txt = typeof v === 'number' ? (Number.isInteger(v) ? String(v) : fmt(v, 4)) : String(v);
      t.appendChild(el('tr', {}, [el('th', { text: k }), el('td', { class: cls, text: txt.length > 160 ? txt.slice(0, 160) + '…' : txt })]));
    }
    return t;
  }

  function buildRun(app) {
    const d = DATA, m = d.meta || {};
    document.getElementById('title').textContent = 'swarmnav report — ' + (d.title || 'run') + ' (' + d.mode + ')';
    document.getElementById('subtitle').textContent = d.agents.length + ' agents, ' + d.ticks_total + ' ticks, ' + fmt(d.t_end, 1) + ' s, Ts = ' +
      (m.Ts !== undefined ? m.Ts + ' s' : '?') + ', clock ' + (m.clock || '?') + '. Animation: every ' + d.frames.stride + ' tick(s) (' + d.frames.t.length +
      ' frames); agent plots every ' + d.agent_series.stride + ' tick(s); swarm metrics computed at every tick.';
    const row = el('div', { class: 'row' });
    const left = el('div', { class: 'card viewer' }), right = el('div', { class: 'side' });
    row.appendChild(left); row.appendChild(right); app.appendChild(row);
    const view = new TopView(left, d);
    const F = view.F;

    // Controls
    const ctl = el('div', { class: 'controls' });
    const playBtn = el('button', { id: 'play', text: '▶ play' });
    const slider = el('input', { id: 'slider', type: 'range', min: '0', max: String(Math.max(0, F - 1)), step: '1', value: '0' });
    const speed = el('select', { id: 'speed' });
    for (const s of [0.25, 0.5, 1, 2, 5, 10, 20, 50, 100]) speed.appendChild(el('option', { value: String(s), text: s + '×' }));
    speed.value = d.t_end > 300 ? '20' : d.t_end > 60 ? '5' : '1';
    const tlabel = el('span', { id: 'tlabel' });
    ctl.appendChild(playBtn); ctl.appendChild(slider); ctl.appendChild(el('label', {}, ['speed ', speed])); ctl.appendChild(tlabel);
    left.appendChild(ctl);
    const opts = el('div', { class: 'controls' });
    const check = (key, label) => {
      const c = el('input', { type: 'checkbox' }); c.checked = view.opt[key];
      c.addEventListener('change', () => { view.opt[key] = c.checked; view.draw(); });
      return el('label', {}, [c, ' ' + label]);
    };
    opts.appendChild(check('trails', 'trails'));
    const trailSel = el('select');
    for (const s of [5, 10, 20, 60, 1e9]) trailSel.appendChild(el('option', { value: String(s), text: s > 1e8 ? 'all' : s + ' s' }));
    trailSel.value = '20'; trailSel.addEventListener('change', () => { view.opt.trailSec = Number(trailSel.value); view.draw(); });
    opts.appendChild(trailSel);
    if (d.edges) opts.appendChild(check('edges', 'edges of G_σ'));
    if (d.frames.with_targets) opts.appendChild(check('targets', 'targets'));
    opts.appendChild(check('labels', 'ids'));
    if (d.mode === 'indoor') {
      opts.appendChild(check('ranks', 'ranks ρ'));
      const cb = el('select'); cb.appendChild(el('option', { value: 'state', text: 'colour: task state' })); cb.appendChild(el('option', { value: 'rank', text: 'colour: rank' }));
      cb.addEventListener('change', () => { view.opt.colorBy = cb.value; view.draw(); buildLegend(); });
      opts.appendChild(cb);
    }
    opts.appendChild(el('button', { text: 'PNG', title: 'download the top view as PNG', onclick: () => download('topview.png', view.toPNG()) }));
    opts.appendChild(el('span', { class: 'note', text: 'wheel: zoom, drag: pan, double-click: fit' }));
    left.appendChild(opts);
    const legend = el('div', { class: 'legend' });
    left.appendChild(legend);
    function buildLegend() {
      legend.textContent = '';
      if (view.opt.colorBy === 'rank') legend.appendChild(el('span', {}, [el('span', { class: 'sw', style: 'background:' + ramp(0) }), 'rank 0 … ', el('span', { class: 'sw', style: 'background:' + ramp(1) }), 'rank N']));
      else d.states.forEach((s, i) => legend.appendChild(el('span', {}, [el('span', { class: 'sw', style: 'background:' + stateColor(s, i) }), s])));
      legend.appendChild(el('span', {}, [el('span', { class: 'sw', style: 'background:rgba(216,27,96,0.15);border:2px solid #d81b60' }), 'leader']));
      legend.appendChild(el('span', {}, [el('span', { style: 'color:#c62828;font-weight:bold' }, ['✕ ']), 'failed']));
      legend.appendChild(el('span', {}, [el('span', { class: 'ln', style: 'border-top-color:#9c27b0;border-top-style:dashed' }), 'path / waypoints']));
      legend.appendChild(el('span', {}, [el('span', { class: 'sw', style: 'border-radius:0;border-color:#78909c;background:none' }), 'homes']));
      if ((m.walls || []).length) legend.appendChild(el('span', {}, [el('span', { class: 'ln', style: 'border-top:3px solid #37474f' }), 'walls']));
      if (d.edges) legend.appendChild(el('span', {}, [el('span', { class: 'ln', style: 'border-top-color:#607d8b' }), 'G_σ edges']));
    }
    buildLegend();

    // Playback: simulated time advances by wall time x speed.
    const player = { playing: false, simT: d.frames.t[0] || 0, last: 0, timer: null };
    function frameAt(t) {
      let lo = 0, hi = F - 1;
      if (t >= d.frames.t[hi]) return hi;
      while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (d.frames.t[mid] <= t) lo = mid; else hi = mid - 1; }
      return lo;
    }
    function show(f) {
      view.frame = Math.max(0, Math.min(F - 1, f));
      slider.value = String(view.frame);
      view.draw();
      tlabel.textContent = fmt(d.frames.t[view.frame], 2) + ' / ' + fmt(d.t_end, 2) + ' s';
      for (const pl of timePlots) pl.setCursor(d.frames.t[view.frame]);
    }
    function step() {
      if (!player.playing) return;
      const now = performance.now();
      player.simT += (now - player.last) / 1000 * Number(speed.value);
      player.last = now;
      if (player.simT >= d.t_end) { player.simT = d.t_end; show(F - 1); pause(); return; }
      show(frameAt(player.simT));
      player.timer = setTimeout(step, TICK_MS);
    }
    function play() {
      if (view.frame >= F - 1) { view.frame = 0; player.simT = d.frames.t[0]; }
      player.playing = true; player.last = performance.now(); playBtn.textContent = '❚❚ pause';
      player.timer = setTimeout(step, TICK_MS);
    }
    function pause() { player.playing = false; clearTimeout(player.timer); playBtn.textContent = '▶ play'; }
    playBtn.addEventListener('click', () => { if (player.playing) pause(); else play(); });
    slider.addEventListener('input', () => { player.simT = d.frames.t[Number(slider.value)]; show(Number(slider.value)); });
    const seek = t => { player.simT = t; show(frameAt(t)); };

    // Side: what the reader passed over, summary, parameters, events
    if (d.warnings && d.warnings.length) {
      const warn = el('div', { class: 'card' }, [el('h2', { text: 'Warnings' })]);
      for (const w of d.warnings) warn.appendChild(el('div', { class: 'note warning', text: w }));
      right.appendChild(warn);
    }
    const sum = el('div', { class: 'card' }, [el('h2', { text: 'Summary' })]);
    sum.appendChild(d.summary ? kvTable(d.summary) : el('div', { class: 'note', text: 'no summary.json in this run folder' }));
    right.appendChild(sum);
    const par = el('div', { class: 'card' }, [el('h2', { text: 'Parameters (meta.json)' })]);
    const shown = {};
    for (const k of Object.keys(m)) if (!['agents', 'homes', 'waypoints', 'walls'].includes(k)) shown[k] = m[k];
    par.appendChild(kvTable(shown));
    right.appendChild(par);
    const evc = el('div', { class: 'card' }, [el('h2', { text: 'Events (' + d.events.length + ')' })]);
    const evt = el('table'); evt.appendChild(el('tr', {}, [el('th', { text: 't (s)' }), el('th', { text: 'id' }), el('th', { text: 'kind' }), el('th', { text: 'detail' })]));
    for (const e of d.events.slice(0, 5000)) evt.appendChild(el('tr', { title: 'jump to this time', onclick: () => seek(e[0]) }, [el('td', { text: fmt(e[0], 2) }), el('td', { text: e[1] }), el('td', { text: e[2] }), el('td', { text: e[3] })]));
    evc.appendChild(el('div', { class: 'events' }, [evt]));
    right.appendChild(evc);

    // Plots
    const follower = el('select', { id: 'follower' });
    const leaderIdx = d.ids.indexOf(m.leader);
    d.ids.forEach((id, i) => { if (i !== leaderIdx) follower.appendChild(el('option', { value: String(i), text: 'agent ' + id })); });
    const plotHead = el('div', { class: 'card controls' }, [el('strong', { text: 'Plots' }), el('label', {}, ['follower shown with the leader ' + (leaderIdx >= 0 ? '(agent ' + m.leader + ')' : '') + ': ', follower]),
      el('span', { class: 'note', text: 'drag on a plot: zoom; click: seek the replay; PNG/SVG buttons export.' })]);
    app.appendChild(plotHead);
    const grid = el('div', { class: 'plots' });
    app.appendChild(grid);
    const timePlots = [], agentPlots = [];
    const comps = d.mode === 'indoor' ? [0, 1] : [0, 1, 2];
    const keys = { r: ['rn', 're', 'rd'], v: ['vn', 've', 'vd'], u: ['un', 'ue', 'ud'] };
    // A figure names its series either by quantity (r, v, u: one plot per NED component) or by
    // explicit keys of agent_series (quadrotor attitude, thrust: one plot per key).
    const seriesKeys = fig => fig.keys || keys[fig.quantity];
    function agentLines(fig, c) {
      const as = d.agent_series, fi = Number(follower.value);
      const out = [];
      if (fig.type === 'agent_keys') {  // every key of the selected follower in one plot
        if (!isNaN(fi) && as.agents[fi]) fig.keys.forEach((k, i) => out.push({ label: k + ' agent ' + d.ids[fi], x: as.t, y: as.agents[fi][k], color: PALETTE[i % PALETTE.length], width: 1.5 }));
        return out;
      }
      const key = seriesKeys(fig)[c];
      if (leaderIdx >= 0) out.push({ label: 'leader ' + m.leader, x: as.t, y: as.agents[leaderIdx][key], color: '#d81b60', width: 1.8 });
      if (!isNaN(fi) && as.agents[fi]) out.push({ label: 'follower ' + d.ids[fi], x: as.t, y: as.agents[fi][key], color: '#1e66d0', width: 1.5, dash: [5, 3] });
      return out;
    }
    for (const fig of d.figures) {
      if (fig.type === 'agent') {
        for (const c of (fig.keys ? fig.keys.map((_, i) => i) : comps)) {
          const name = fig.keys ? fig.keys[c] : COMP_NAMES[fig.quantity][c];
          const yLabel = fig.keys ? name + ' (' + fig.unit + ')' : fig.quantity + '_' + 'ned'[c] + ' (' + fig.unit + ')';
          const pl = new Plot(grid, { title: fig.keys && fig.keys.length === 1 ? fig.title : fig.title + ' — ' + name, id: fig.id + '_' + name, yLabel, onSeek: seek });
          pl.fig = fig; pl.comp = c; agentPlots.push(pl); timePlots.push(pl);
        }
      } else if (fig.type === 'agent_keys') {
        const pl = new Plot(grid, { title: fig.title, id: fig.id, yLabel: '(' + fig.unit + ')', onSeek: seek });
        pl.fig = fig; pl.comp = -1; agentPlots.push(pl); timePlots.push(pl);
      } else if (fig.type === 'agent_pair') {
        const pl = new Plot(grid, { title: fig.title, id: fig.id, yLabel: fig.quantity + '_' + 'ned'[fig.component] + ' (' + fig.unit + ')', onSeek: seek });
        pl.fig = fig; pl.comp = fig.component; agentPlots.push(pl); timePlots.push(pl);
        if (fig.id === 'delay') { pl.caption = el('div', { class: 'note' }); pl.card.insertBefore(pl.caption, pl.canvas); }
      } else if (fig.type === 'metric') {
        const pl = new Plot(grid, { title: fig.title, id: fig.id, yLabel: fig.unit ? '(' + fig.unit + ')' : '', refs: fig.refs, onSeek: seek });
        const lines = [];
        fig.lines.forEach((l, i) => {
          const s = d.metrics[l.series[0]];
          if (!s) return;
          lines.push({ label: l.label, x: s.t, y: s.v, color: PALETTE[i % PALETTE.length], width: l.style === 'thin' ? 1 : 1.8, dash: l.style === 'dash' ? [5, 3] : null });
        });
        pl.setLines(lines); timePlots.push(pl);
      }
    }
    // Fig 4.23 caption: the command lag of the selected follower and the median over followers.
    function delayCaption() {
      const ds = d.delays || [];
      if (!ds.length) return 'no follower in FLOW long enough to estimate the delay';
      const lags = ds.map(x => x.lag).sort((a, b) => a - b);
      const med = lags[Math.floor((lags.length - 1) / 2)];
      const mine = ds.find(x => x.id === d.ids[Number(follower.value)]);
      return 'command lag behind the leader (cross-correlation): ' + (mine ? 'this follower ' + fmt(mine.lag, 2) + ' s (c = ' + fmt(mine.correlation, 2) + '), ' : '') +
        'median ' + fmt(med, 2) + ' s over ' + ds.length + ' followers (τ_com = ' + (m.params && m.params.tau_com !== undefined ? m.params.tau_com + ' s' : '?') + ')';
    }
    const refreshAgentPlots = () => {
      for (const pl of agentPlots) { pl.setLines(agentLines(pl.fig, pl.comp)); pl.setCursor(d.frames.t[view.frame]); if (pl.caption) pl.caption.textContent = delayCaption(); }
    };
    follower.addEventListener('change', refreshAgentPlots);
    refreshAgentPlots();
    show(0);
    // Deep link: report.html#t=95 opens the replay at t = 95 s.
    const m_t = /(?:^#|&)t=([0-9.]+)/.exec(location.hash);
    if (m_t) seek(Number(m_t[1]));
    return { view: view, slider: slider, playBtn: playBtn, speed: speed, plots: timePlots, player: player, show: show };
  }

  // ---------------------------------------------------------------- study page
  // Study and controller pages: a list of figures ("xy" lines, "heatmap"), grouped by fig.group.
  function buildFigures(app, figures) {
    const plots = [];
    let grid = null, group;
    for (const fig of figures) {
      if (!grid || fig.group !== group) {
        group = fig.group;
        if (group) app.appendChild(el('h2', { text: group }));
        grid = el('div', { class: 'plots' });
        app.appendChild(grid);
      }
      if (fig.type === 'xy') {
        const pl = new Plot(grid, { title: fig.title, id: fig.id, xLabel: fig.x_label, yLabel: fig.unit ? '(' + fig.unit + ')' : '', yMin: fig.y_min, yMax: fig.y_max, markers: fig.markers });
        pl.setLines(fig.lines.map((l, i) => ({ label: l.label, x: l.x, y: l.y, color: PALETTE[i % PALETTE.length], width: l.dash ? 1.5 : 2, dash: l.dash ? [5, 3] : null })));
        if (fig.caption) pl.card.insertBefore(el('div', { class: 'note', text: fig.caption }), pl.canvas);
        plots.push(pl);
      } else if (fig.type === 'heatmap') {
        plots.push(new HeatMap(grid, fig));
      }
    }
    return plots;
  }

  function buildControllers(app) {
    const d = DATA;
    document.getElementById('title').textContent = 'swarmnav — controller responses (thesis Figs 3.5–3.17)';
    document.getElementById('subtitle').textContent = 'Simulated by the project\'s control code (agent/control_responses.hpp) on the one-axis design model, Ts = 0.1 s; noise seed ' + d.seed + '.';
    return { plots: buildFigures(app, d.figures) };
  }

  function buildStudy(app) {
    const d = DATA;
    document.getElementById('title').textContent = 'swarmnav study — ' + (d.title || '');
    document.getElementById('subtitle').textContent = (d.runs_count !== undefined ? d.runs_count + ' runs (runs.csv)' : '') +
      (d.sweep_count !== undefined ? (d.runs_count !== undefined ? ', ' : '') + d.sweep_count + ' sweep runs (sweep.csv)' : '') +
      (d.faults_count !== undefined ? (d.runs_count !== undefined || d.sweep_count !== undefined ? ', ' : '') + d.faults_count + ' fault trials (faults.csv)' : '');
    const plots = buildFigures(app, d.figures);
    if (d.runs_table) {
      const card = el('div', { class: 'card' }, [el('h2', { text: 'Runs by shape and width' })]);
      const t = el('table');
      t.appendChild(el('tr', {}, ['shape', 'width (m)', 'runs', 'success (%)', 'failure causes', 'min pair dist (m)', 'min wall dist (m)', 'max rank', 'mean time (s)'].map(h => el('th', { text: h }))));
      for (const r of d.runs_table) {
        const causes = Object.keys(r.failure_causes).map(k => k + ' ×' + r.failure_causes[k]).join(', ');
        t.appendChild(el('tr', {}, [r.shape, fmt(r.width, 2), String(r.runs), fmt(r.success_rate, 1), causes || '–', fmt(r.min_pair_distance), fmt(r.min_wall_distance), r.max_rank === null ? '–' : String(r.max_rank), fmt(r.mean_time, 1)].map(v => el('td', { text: v }))));
      }
      card.appendChild(t); app.appendChild(card);
    }
    if (d.faults_table) {
      const card = el('div', { class: 'card' }, [el('h2', { text: 'Fault campaign (faults.csv)' })]);
      const t = el('table');
      t.appendChild(el('tr', {}, ['fault', 'duration (s)', 'tau_com (s)', 'loss', 'success', 'failure causes', 'failover median (s)', 'failover max (s)', 'two leaders max (s)', 'closest pair (m)'].map(h => el('th', { text: h }))));
      for (const r of d.faults_table) {
        const causes = Object.keys(r.failure_causes).map(k => k + ' ×' + r.failure_causes[k]).join(', ');
        t.appendChild(el('tr', {}, [r.fault, r.duration === null ? '–' : fmt(r.duration, 1), fmt(r.tau_com, 2), fmt(r.loss, 2), r.successes + '/' + r.trials, causes || '–', fmt(r.failover_s_median, 2), fmt(r.failover_s_max, 2), fmt(r.two_leaders_s_max, 2), fmt(r.min_distance_min, 2)].map(v => el('td', { text: v }))));
      }
      card.appendChild(t);
      const failed = d.faults_table.flatMap(r => r.failed.map(f => Object.assign({ cell: r.fault + ', tau_com ' + r.tau_com + ' s, loss ' + r.loss }, f)));
      if (failed.length) {
        card.appendChild(el('h2', { text: 'Failed trials' }));
        const ft = el('table');
        ft.appendChild(el('tr', {}, ['cell', 'seed', 'agent', 'fault time (s)', 'cause', 'closest pair (m)'].map(h => el('th', { text: h }))));
        for (const f of failed) ft.appendChild(el('tr', {}, [f.cell, f.seed, f.agent, fmt(f.t, 1), f.cause, fmt(f.min_distance, 2)].map(v => el('td', { text: v }))));
        card.appendChild(ft);
      }
      app.appendChild(card);
    }
    if (d.study) { const card = el('div', { class: 'card' }, [el('h2', { text: 'study.json' })]); card.appendChild(kvTable(d.study)); app.appendChild(card); }
    return { plots: plots };
  }

  // ---------------------------------------------------------------- self test
  const sleep = ms => new Promise(r => setTimeout(r, ms));
  function snapshot(view) { return view.rendered ? { frame: view.rendered.frame, positions: view.rendered.positions.map(p => p && [p[0], p[1]]), colors: view.rendered.colors.slice(), failed: view.rendered.failed.slice() } : null; }
  function maxShift(a, b) {
    let m = 0;
    for (let i = 0; i < a.positions.length; ++i) {
      const p = a.positions[i], q = b.positions[i];
      if (p && q) m = Math.max(m, Math.hypot(p[0] - q[0], p[1] - q[1]));
    }
    return m;
  }
  // Live agents whose drawn centre pixel on the canvas has the agent's colour. Tested: the agents
  // no other agent (or halo) can cover (none within 2 r + 8 px); only when every agent is covered,
  // the last one drawn (labels and halos drawn later may still cover a covered agent).
  function pixelAgreement(view, snap) {
    const ctx = view.canvas.getContext('2d'), dpr = window.devicePixelRatio || 1;
    const probe = document.createElement('canvas').getContext('2d');
    // Another agent's disk, halo or id/rank label (drawn right of it, up to ~30 px) may cover a centre.
    const clearance = 2 * view.rendered.radius + 30;
    // The time stamp (top left) and the north arrow (top right) are drawn over the agents.
    const underOverlay = p => p[1] < 30 && (p[0] < 280 || p[0] > view.canvas.width / dpr - 40);
    let last = -1;
    snap.positions.forEach((p, i) => { if (p && snap.colors[i] && !snap.failed[i]) last = i; });
    const isCovered = (p, i) => underOverlay(p) || snap.positions.some((q, j) => j !== i && q && Math.hypot(q[0] - p[0], q[1] - p[1]) < clearance);
    const anyUncovered = snap.positions.some((p, i) => p && snap.colors[i] && !snap.failed[i] && !isCovered(p, i));
    let tested = 0, matched = 0;
    snap.positions.forEach((p, i) => {
      const c = snap.colors[i];
      if (!p || !c || snap.failed[i]) return;
      if (isCovered(p, i) && (anyUncovered || i !== last)) return;
      probe.fillStyle = c; probe.fillRect(0, 0, 1, 1);
      const want = probe.getImageData(0, 0, 1, 1).data;
      const x = Math.round(p[0] * dpr), y = Math.round(p[1] * dpr);
      if (x < 0 || y < 0 || x >= view.canvas.width || y >= view.canvas.height) return;
      const got = ctx.getImageData(x, y, 1, 1).data;
      ++tested;
      if (Math.abs(got[0] - want[0]) + Math.abs(got[1] - want[1]) + Math.abs(got[2] - want[2]) < 30) ++matched;
    });
    return { tested: tested, matched: matched };
  }
  function plotChecks(plots) {
    return plots.map(pl => {
      const svg = pl.toSVG(), png = pl.toPNG();
      return { id: pl.opts.id, title: pl.opts.title, points: pl.pointsDrawn, ink: pl.nonBlankPixels(),
        svg_ok: svg.startsWith('<?xml') && /<(polyline|rect|circle)/.test(svg) && svg.length > 500, png_ok: png.startsWith('data:image/png;base64,') && png.length > 1000 };
    });
  }
  async function selftestRun(ui) {
    const v = { kind: 'run', frames: ui.view.F, checks: {} };
    ui.show(0); await sleep(50);
    const s0 = snapshot(ui.view);
    v.checks.initial = { frame: s0.frame, drawn_agents: s0.positions.filter(p => p).length, pixels: pixelAgreement(ui.view, s0) };
    // Play: after a while of (virtual) time the frame must have advanced and agents moved on screen.
    const sp = String(Math.max(1, Math.ceil(DATA.t_end / 4)));
    if (!Array.from(ui.speed.options).some(o => o.value === sp)) ui.speed.appendChild(el('option', { value: sp, text: sp + '×' }));
    ui.speed.value = sp;
    ui.playBtn.click();
    await sleep(1500);
    const playing = ui.player.playing;
    ui.playBtn.click();
    await sleep(50);
    const s1 = snapshot(ui.view);
    v.checks.play = { was_playing: playing, frame_after: s1.frame, slider_after: Number(ui.slider.value), max_shift_px: maxShift(s0, s1), pixels: pixelAgreement(ui.view, s1),
      ok: playing && s1.frame > s0.frame && Number(ui.slider.value) === s1.frame && maxShift(s0, s1) > 1 && s1.positions.some(p => p) };
    // Slider: set it to the middle as a user would (input event) and check what was drawn.
    ui.show(0); await sleep(20);
    const target = Math.floor((ui.view.F - 1) / 2);
    ui.slider.value = String(target);
    ui.slider.dispatchEvent(new Event('input'));
    await sleep(50);
    const s2 = snapshot(ui.view);
    const px2 = pixelAgreement(ui.view, s2);
    v.checks.slider = { target: target, frame_drawn: s2.frame, max_shift_px: maxShift(s0, s2), pixels: px2,
      ok: s2.frame === target && maxShift(s0, s2) > 1 && px2.tested > 0 && px2.matched >= 0.9 * px2.tested };
    v.checks.initial.ok = s0.frame === 0 && v.checks.initial.drawn_agents > 0 && v.checks.initial.pixels.tested > 0 && v.checks.initial.pixels.matched >= 0.9 * v.checks.initial.pixels.tested;
    v.plots = plotChecks(ui.plots);
    v.checks.plots = { count: v.plots.length, ok: v.plots.length > 0 && v.plots.every(p => p.points > 0 && p.ink > 50 && p.svg_ok && p.png_ok) };
    v.checks.topview_png = { ok: ui.view.toPNG().length > 1000 };
    v.ok = Object.values(v.checks).every(c => c.ok);
    return v;
  }
  async function selftestStudy(ui) {
    await sleep(50);
    const v = { kind: DATA.kind, checks: {} };
    v.plots = plotChecks(ui.plots);
    v.checks.plots = { count: v.plots.length, ok: v.plots.length > 0 && v.plots.every(p => p.points > 0 && p.ink > 50 && p.svg_ok && p.png_ok) };
    v.ok = v.checks.plots.ok;
    return v;
  }
  function writeVerdict(v) {
    const pre = document.getElementById('selftest-verdict');
    pre.textContent = JSON.stringify(v);
    pre.hidden = false;
    document.title = 'selftest ' + (v.ok ? 'pass' : 'fail');
  }

  // ---------------------------------------------------------------- main
  const app = document.getElementById('app');
  app.textContent = '';
  let ui = null;
  try {
    if (DATA.kind === 'run') ui = buildRun(app);
    else if (DATA.kind === 'study') ui = buildStudy(app);
    else if (DATA.kind === 'controllers') ui = buildControllers(app);
    else app.appendChild(el('div', { class: 'card', text: 'unknown report kind: ' + DATA.kind }));
  } catch (e) {
    app.appendChild(el('div', { class: 'card bad', text: 'report error: ' + e }));
    if (SELFTEST) writeVerdict({ ok: false, error: String(e && e.stack || e) });
    throw e;
  }
  if (SELFTEST && ui) {
    const run = DATA.kind === 'run' ? selftestRun(ui) : selftestStudy(ui);
    run.then(writeVerdict, e => writeVerdict({ ok: false, error: String(e && e.stack || e) }));
  }
})();
