// The 3-D replay of recorded UAV runs (marl-run view): one view per run, side by side, on one
// clock. Reads the trajectory format of docs/design.md ("Trajectories and the 3-D viewer"),
// version 1. The world is the simulator's: metres, x east, y north, z up; the vehicles' body
// frames are x forward, z up. window.marlViewer is the page's interface for its tests.
'use strict';

(function () {
  const FORMAT = 'marl-run trajectory';
  const VERSION = 1;
  // The 2-D renderer's vehicle colours (render/draw_uav_team.cpp), as RGB.
  const COLOURS = [0xff6f3f, 0x3fa8ff, 0xffd23f, 0xbb6fff, 0x5fe08f, 0xff5fb8, 0x9fd7ff, 0xc8a060];
  const TRAIL_SECONDS = 60;
  const F = { x: 0, y: 1, z: 2, qw: 3, qx: 4, qy: 5, qz: 6, vx: 7, vy: 8, vz: 9, energy: 10,
              linked: 11, group: 12, sensor: 13, actuator: 14, crashed: 15 };

  // One trajectory file: the header and its episodes' frames, decisions and ends.
  function parseTrajectory(text) {
    const lines = text.split('\n').filter((l) => l.length > 0);
    const header = JSON.parse(lines[0]);
    if (header.format !== FORMAT || header.version !== VERSION) {
      throw new Error('not a version ' + VERSION + ' trajectory: ' + lines[0].slice(0, 80));
    }
    const episodes = [];
    const episode = (k) => episodes[k] || (episodes[k] = { frames: [], decisions: [], end: null });
    for (let i = 1; i < lines.length; ++i) {
      const row = JSON.parse(lines[i]);
      if (row[0] === 'frame') {
        episode(row[1]).frames.push({ t: row[2], v: row[3] });
      } else if (row[0] === 'decision') {
        episode(row[1]).decisions.push({ k: row[2], t: row[3], actions: row[4], rewards: row[5],
                                         ages: row[6], beliefs: row[7] });
      } else if (row[0] === 'end') {
        episode(row[1]).end = { t: row[2], ret: row[3], terminated: row[4] };
      } else {
        throw new Error('line ' + (i + 1) + ': unknown row kind ' + JSON.stringify(row[0]));
      }
    }
    for (const e of episodes) {
      let oldest = 0;
      for (const d of e.decisions) for (const a of d.ages) oldest = Math.max(oldest, a);
      e.oldest = Math.max(oldest, header.decision_seconds);
      e.duration = e.frames.length ? e.frames[e.frames.length - 1].t : 0;
    }
    return { header, episodes };
  }

  // The last index of `items` whose time is <= t (0 before the first).
  function lastAtOrBefore(items, t) {
    let lo = 0, hi = items.length - 1;
    if (hi < 0 || items[0].t > t) return 0;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (items[mid].t <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  function box(w, d, h, material, x = 0, y = 0, z = 0) {
    const m = new THREE.Mesh(new THREE.BoxGeometry(w, d, h), material);
    m.position.set(x, y, z);
    return m;
  }

  function disc(radius, material, x, y, z) {
    const m = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, 0.04, 20), material);
    m.rotation.x = Math.PI / 2;  // the cylinder's axis (y) onto z
    m.position.set(x, y, z);
    return m;
  }

  // A recognisable shape per kind, about 1.5 m across, body x forward, z up.
  function vehicleShape(kind, colour) {
    const body = new THREE.MeshLambertMaterial({ color: colour });
    const dark = new THREE.MeshLambertMaterial({ color: 0x2a2a2a });
    const rotor = new THREE.MeshBasicMaterial({ color: 0xdddddd, transparent: true, opacity: 0.45 });
    const g = new THREE.Group();
    if (kind === 'multirotor') {
      g.add(box(0.35, 0.35, 0.15, body));
      g.add(box(1.3, 0.07, 0.05, dark), box(0.07, 1.3, 0.05, dark));
      for (const [x, y] of [[0.62, 0], [-0.62, 0], [0, 0.62], [0, -0.62]]) {
        g.add(disc(0.28, rotor, x, y, 0.08));
      }
      g.add(box(0.12, 0.06, 0.06, dark, 0.2, 0, 0.1));  // the nose: which way is forward
    } else if (kind === 'helicopter') {
      const cabin = new THREE.Mesh(new THREE.SphereGeometry(0.35, 16, 12), body);
      cabin.scale.set(1.4, 0.9, 0.9);
      g.add(cabin);
      g.add(box(1.1, 0.08, 0.08, body, -0.9, 0, 0.05));          // tail boom
      g.add(box(0.06, 0.02, 0.35, dark, -1.42, 0.06, 0.12));     // tail rotor
      g.add(box(0.05, 0.05, 0.25, dark, 0, 0, 0.38));            // mast
      g.add(box(2.2, 0.1, 0.02, dark, 0, 0, 0.5), box(0.1, 2.2, 0.02, dark, 0, 0, 0.5));
      g.add(box(0.7, 0.05, 0.05, dark, 0, 0.2, -0.35), box(0.7, 0.05, 0.05, dark, 0, -0.2, -0.35));
    } else if (kind === 'fixed_wing') {
      const fuselage = new THREE.Mesh(new THREE.CylinderGeometry(0.09, 0.06, 1.6, 12), body);
      fuselage.rotation.z = -Math.PI / 2;  // the cylinder's axis (y) onto x
      g.add(fuselage);
      g.add(box(0.32, 2.4, 0.04, body, 0.1, 0, 0.04));      // wing
      g.add(box(0.2, 0.8, 0.03, body, -0.72, 0, 0.05));     // tail plane
      g.add(box(0.22, 0.03, 0.3, body, -0.72, 0, 0.2));     // fin
      const propeller = disc(0.2, rotor, 0.82, 0, 0);
      propeller.rotation.set(0, 0, Math.PI / 2);  // the disc's axis onto x
      g.add(propeller);
    } else {
      g.add(new THREE.Mesh(new THREE.SphereGeometry(0.4, 12, 8), body));
    }
    return g;
  }

  function ageColour(age, oldest, out) {
    // Fresh cells green, then yellow, then red at the oldest age of the episode.
    const a = Math.min(1, Math.max(0, age / oldest));
    out.setRGB(a < 0.5 ? 2 * a : 1, a < 0.5 ? 0.85 : 0.85 * (2 - 2 * a) + 0.1 * (2 * a - 1), 0.25);
    return out;
  }

  // Orbit (left drag), pan (right or shift drag), zoom (wheel) around a target on z-up.
  class OrbitCamera {
    constructor(camera, element, target, radius) {
      this.camera = camera;
      this.target = target.clone();
      this.radius = radius;
      this.azimuth = -Math.PI / 2 + 0.5;
      this.elevation = 0.75;
      this.follow = null;
      let last = null, panning = false;
      element.addEventListener('contextmenu', (e) => e.preventDefault());
      element.addEventListener('pointerdown', (e) => {
        last = [e.clientX, e.clientY];
        panning = e.button === 2 || e.shiftKey;
        element.setPointerCapture(e.pointerId);
      });
      element.addEventListener('pointerup', () => { last = null; });
      element.addEventListener('pointermove', (e) => {
        if (!last) return;
        const dx = e.clientX - last[0], dy = e.clientY - last[1];
        last = [e.clientX, e.clientY];
        if (panning && !this.follow) {
          const s = this.radius * 0.0015;
          const right = new THREE.Vector3(-Math.sin(this.azimuth), Math.cos(this.azimuth), 0);
          const ahead = new THREE.Vector3(-Math.cos(this.azimuth), -Math.sin(this.azimuth), 0);
          this.target.addScaledVector(right, -dx * s).addScaledVector(ahead, dy * s);
        } else {
          this.azimuth -= dx * 0.006;
          this.elevation = Math.min(1.52, Math.max(0.05, this.elevation + dy * 0.006));
        }
      });
      element.addEventListener('wheel', (e) => {
        e.preventDefault();
        this.radius = Math.min(2e4, Math.max(5, this.radius * Math.exp(e.deltaY * 0.001)));
      }, { passive: false });
    }

    // Azimuth, elevation, distance and the point looked at: what a link carries.
    state() {
      return [this.azimuth, this.elevation, this.radius, this.target.x, this.target.y, this.target.z];
    }

    setState(values) {
      if (values.length !== 6 || !values.every(Number.isFinite)) return false;
      [this.azimuth, this.elevation, this.radius] = values;
      this.elevation = Math.min(1.52, Math.max(0.05, this.elevation));
      this.radius = Math.min(2e4, Math.max(5, this.radius));
      this.target.set(values[3], values[4], values[5]);
      return true;
    }

    update() {
      if (this.follow) this.target.copy(this.follow.position);
      const c = Math.cos(this.elevation);
      this.camera.position.set(
          this.target.x + this.radius * c * Math.cos(this.azimuth),
          this.target.y + this.radius * c * Math.sin(this.azimuth),
          this.target.z + this.radius * Math.sin(this.elevation));
      this.camera.lookAt(this.target);
    }
  }

  // One run's scene, camera and panel.
  class RunView {
    constructor(run, container) {
      this.name = run.name;
      const { header, episodes } = parseTrajectory(run.text);
      this.header = header;
      this.episodes = episodes;
      this.episode = 0;
      const h = header;
      const width = h.cols * h.cell_size, depth = h.rows * h.cell_size;
      this.scale = Math.max(6, Math.max(width, depth) / 25);  // vehicles drawn larger than life

      this.element = document.createElement('div');
      this.element.className = 'view';
      container.appendChild(this.element);
      this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
      this.renderer.setPixelRatio(window.devicePixelRatio || 1);
      this.element.appendChild(this.renderer.domElement);
      this.scene = new THREE.Scene();
      this.scene.background = new THREE.Color(0xa9c7e0);
      this.camera = new THREE.PerspectiveCamera(50, 1, 1, 5e4);
      this.camera.up.set(0, 0, 1);
      const centre = new THREE.Vector3(width / 2, depth / 2, 0);
      this.orbit = new OrbitCamera(this.camera, this.renderer.domElement, centre,
                                   1.35 * Math.max(width, depth) + 100);
      this.scene.add(new THREE.HemisphereLight(0xffffff, 0x556655, 0.9));
      const sun = new THREE.DirectionalLight(0xffffff, 0.6);
      sun.position.set(-0.4, -0.6, 1);
      this.scene.add(sun);

      // The ground beyond the area, the cells, the base.
      const margin = 0.5 * Math.max(width, depth);
      const ground = new THREE.Mesh(new THREE.PlaneGeometry(width + 2 * margin, depth + 2 * margin),
                                    new THREE.MeshLambertMaterial({ color: 0x6b7b5a }));
      ground.position.set(width / 2, depth / 2, -0.5);
      this.scene.add(ground);
      this.cells = [];
      const cellGeometry = new THREE.PlaneGeometry(0.96 * h.cell_size, 0.96 * h.cell_size);
      for (let r = 0; r < h.rows; ++r) {
        for (let c = 0; c < h.cols; ++c) {
          const cell = new THREE.Mesh(cellGeometry, new THREE.MeshLambertMaterial({ color: 0x55aa55 }));
          cell.position.set((c + 0.5) * h.cell_size, (r + 0.5) * h.cell_size, 0);
          cell.name = 'cell-' + r + '-' + c;
          this.scene.add(cell);
          this.cells.push(cell);
        }
      }
      const base = new THREE.Group();
      const pad = new THREE.Mesh(new THREE.CylinderGeometry(h.base_radius, h.base_radius, 1, 32),
                                 new THREE.MeshLambertMaterial({ color: 0x3b4a8c }));
      pad.rotation.x = Math.PI / 2;
      pad.position.z = 0.5;
      const mast = box(2, 2, 0.5 * h.base_radius, new THREE.MeshLambertMaterial({ color: 0xeeeeee }),
                       0, 0, 0.25 * h.base_radius);
      base.add(pad, mast);
      base.position.set(h.base[0], h.base[1], 0);
      base.name = 'base';
      this.scene.add(base);

      // Per vehicle: its shape, trail, altitude line and sensor footprint.
      this.vehicles = [];
      h.vehicles.forEach((v, i) => {
        const colour = COLOURS[i % COLOURS.length];
        const shape = vehicleShape(v.kind, colour);
        shape.scale.setScalar(this.scale);
        shape.name = 'vehicle-' + i;
        shape.userData = { vehicle: i, kind: v.kind };
        this.scene.add(shape);
        const line = (points) => {
          const g = new THREE.BufferGeometry();
          g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(points * 3), 3));
          return g;
        };
        const trail = new THREE.Line(line(Math.ceil(TRAIL_SECONDS * h.rate_hz) + 2),
                                     new THREE.LineBasicMaterial({ color: colour }));
        const altitude = new THREE.Line(line(2), new THREE.LineBasicMaterial({
          color: colour, transparent: true, opacity: 0.6 }));
        const footprint = new THREE.Mesh(new THREE.CircleGeometry(h.sensor_radius, 48),
                                         new THREE.MeshBasicMaterial({ color: colour,
                                           transparent: true, opacity: 0.28, depthWrite: false }));
        for (const o of [trail, altitude]) o.frustumCulled = false;
        this.scene.add(trail, altitude, footprint);
        this.vehicles.push({ shape, trail, altitude, footprint, colour });
      });
      const links = new THREE.BufferGeometry();
      const n = h.vehicles.length;
      links.setAttribute('position', new THREE.BufferAttribute(new Float32Array((n * n + n) * 6), 3));
      this.links = new THREE.LineSegments(links, new THREE.LineBasicMaterial({ color: 0xffffff }));
      this.links.frustumCulled = false;
      this.scene.add(this.links);

      this.panel = document.createElement('div');
      this.panel.className = 'panel';
      this.element.appendChild(this.panel);
      const legend = document.createElement('div');
      legend.className = 'legend';
      legend.textContent = 'cells: green fresh, red old; discs: sensor footprints; ' +
                           'white lines: links; drag to orbit, right-drag to pan, wheel to zoom';
      this.element.appendChild(legend);
      this.time = 0;
      this.beliefOf = -1;
    }

    duration() {
      const e = this.episodes[this.episode];
      return e ? e.duration : 0;
    }

    resize(w, h) {
      this.renderer.setSize(w, h);
      this.camera.aspect = w / Math.max(1, h);
      this.camera.updateProjectionMatrix();
    }

    // Puts every object where the recording had it at time t of the current episode.
    setTime(t) {
      const e = this.episodes[this.episode];
      if (!e || e.frames.length === 0) return;
      this.time = Math.min(Math.max(0, t), e.duration);
      const frames = e.frames;
      const i = lastAtOrBefore(frames, this.time);
      const a = frames[i], b = frames[Math.min(i + 1, frames.length - 1)];
      const alpha = b.t > a.t ? (this.time - a.t) / (b.t - a.t) : 0;
      const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
      this.vehicles.forEach((v, k) => {
        const va = a.v[k], vb = b.v[k];
        v.shape.position.set(va[F.x] + alpha * (vb[F.x] - va[F.x]),
                             va[F.y] + alpha * (vb[F.y] - va[F.y]),
                             va[F.z] + alpha * (vb[F.z] - va[F.z]));
        qa.set(va[F.qx], va[F.qy], va[F.qz], va[F.qw]);
        qb.set(vb[F.qx], vb[F.qy], vb[F.qz], vb[F.qw]);
        v.shape.quaternion.slerpQuaternions(qa, qb, alpha);
        const p = v.shape.position;
        const alt = v.altitude.geometry.attributes.position;
        alt.setXYZ(0, p.x, p.y, p.z);
        alt.setXYZ(1, p.x, p.y, 0);
        alt.needsUpdate = true;
        v.footprint.position.set(p.x, p.y, 0.3);
        v.footprint.material.color.setHex(va[F.sensor] ? v.colour : 0x777777);
        const trail = v.trail.geometry.attributes.position;
        const first = Math.max(0, i - Math.ceil(TRAIL_SECONDS * this.header.rate_hz));
        let count = 0;
        for (let j = first; j <= i; ++j) trail.setXYZ(count++, frames[j].v[k][F.x], frames[j].v[k][F.y], frames[j].v[k][F.z]);
        trail.setXYZ(count++, p.x, p.y, p.z);
        trail.needsUpdate = true;
        v.trail.geometry.setDrawRange(0, count);
      });
      // Links: pairs in one group at the last exchange, and each vehicle that reached the base.
      const seg = this.links.geometry.attributes.position;
      let s = 0;
      const put = (p, q) => { seg.setXYZ(s++, p.x, p.y, p.z); seg.setXYZ(s++, q.x, q.y, q.z); };
      const basePoint = new THREE.Vector3(this.header.base[0], this.header.base[1], 2);
      for (let p = 0; p < this.vehicles.length; ++p) {
        for (let q = p + 1; q < this.vehicles.length; ++q) {
          if (a.v[p][F.group] === a.v[q][F.group]) put(this.vehicles[p].shape.position, this.vehicles[q].shape.position);
        }
        if (a.v[p][F.linked]) put(this.vehicles[p].shape.position, basePoint);
      }
      seg.needsUpdate = true;
      this.links.geometry.setDrawRange(0, s);
      // Cells by age (true or as one vehicle believes) at the last decision.
      const di = lastAtOrBefore(e.decisions, this.time), d = e.decisions[di];
      const ages = this.beliefOf >= 0 ? d.beliefs[this.beliefOf] : d.ages;
      this.cells.forEach((cell, c) => ageColour(ages[c], e.oldest, cell.material.color));
      this.updatePanel(e, i, di);
    }

    updatePanel(e, frameIndex, di) {
      const frame = e.frames[frameIndex], d = e.decisions[di], next = e.decisions[di + 1];
      let teamReturn = 0;
      for (let k = 0; k <= di; ++k) for (const r of e.decisions[k].rewards) teamReturn += r;
      const h = this.header;
      let html = '<h2>' + escapeHtml(this.name) + '</h2><div>' + escapeHtml(h.label) + '</div>' +
                 '<div>t = ' + this.time.toFixed(1) + ' s, decision ' + d.k + '</div>' +
                 '<div>team return so far: <b class="return">' + teamReturn.toFixed(2) + '</b></div>';
      h.vehicles.forEach((v, i) => {
        const energy = frame.v[i][F.energy];
        const action = next ? h.actions[next.actions[i]] : '';
        const state = frame.v[i][F.crashed] ? ' crashed' : !frame.v[i][F.actuator] ? ' actuator failed'
                    : !frame.v[i][F.sensor] ? ' sensor failed' : '';
        html += '<div class="row"><span class="swatch" style="background:#' +
                this.vehicles[i].colour.toString(16).padStart(6, '0') + '"></span>' +
                '<span style="min-width:72px">' + v.kind + '</span><span class="bar"><div class="fill" ' +
                'style="width:' + (100 * energy).toFixed(0) + '%"></div></span><span class="energy">' +
                (100 * energy).toFixed(0) + '%</span><span>' + action + state + '</span></div>';
      });
      if (e.end && this.time >= e.end.t) {
        html += '<div>episode return ' + e.end.ret.toFixed(2) + (e.end.terminated ? ' (crash)' : '') + '</div>';
      }
      this.panel.innerHTML = html;
    }

    render() {
      this.orbit.update();
      this.renderer.render(this.scene, this.camera);
    }
  }

  function escapeHtml(s) {
    return String(s).replace(/[&<>"]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[c]);
  }

  function main() {
    const runs = JSON.parse(document.getElementById('marl-runs').textContent);
    const container = document.getElementById('views');
    const views = runs.map((r) => new RunView(r, container));
    // One age scale for every run and episode, so that side by side the colours compare.
    const oldest = Math.max(...views.flatMap((v) => v.episodes.map((e) => e.oldest)));
    for (const v of views) for (const e of v.episodes) e.oldest = oldest;
    const slider = document.getElementById('slider');
    slider.step = 'any';  // any recorded time, not a grid of the slider's
    const play = document.getElementById('play');
    const speed = document.getElementById('speed');
    const label = document.getElementById('time');
    const episodeSelect = document.getElementById('episode');
    const follow = document.getElementById('follow');
    const ages = document.getElementById('ages');
    let playing = false, time = 0, last = null;

    const episodes = Math.max(...views.map((v) => v.episodes.length));
    for (let k = 0; k < episodes; ++k) episodeSelect.add(new Option(String(k), String(k)));
    const team = Math.max(...views.map((v) => v.vehicles.length));
    for (let i = 0; i < team; ++i) {
      const kind = views[0].header.vehicles[i] ? views[0].header.vehicles[i].kind : '';
      follow.add(new Option(i + ' ' + kind, String(i)));
      ages.add(new Option('believed by ' + i, String(i)));
    }
    const duration = () => Math.max(...views.map((v) => v.duration()));
    const setTime = (t) => {
      time = Math.min(Math.max(0, t), duration());
      slider.max = String(duration());
      slider.value = String(time);
      label.textContent = 't = ' + time.toFixed(1) + ' s';
      for (const v of views) v.setTime(time);
    };
    const layout = () => {
      const w = Math.floor(container.clientWidth / views.length), h = container.clientHeight;
      for (const v of views) v.resize(w, h);
    };
    const renderAll = () => { for (const v of views) v.render(); };
    slider.addEventListener('input', () => { setTime(Number(slider.value)); renderAll(); });
    play.addEventListener('click', () => {
      if (!playing && time >= duration()) setTime(0);
      playing = !playing;
      play.textContent = playing ? 'pause' : 'play';
      last = null;
    });
    document.addEventListener('keydown', (e) => { if (e.key === ' ') { e.preventDefault(); play.click(); } });
    episodeSelect.addEventListener('change', () => {
      for (const v of views) v.episode = Math.min(Number(episodeSelect.value), v.episodes.length - 1);
      setTime(0);
    });
    follow.addEventListener('change', () => {
      const i = Number(follow.value);
      for (const v of views) v.orbit.follow = i >= 0 && v.vehicles[i] ? v.vehicles[i].shape : null;
      if (i >= 0) for (const v of views) v.orbit.radius = Math.min(v.orbit.radius, 40 * v.scale);
    });
    ages.addEventListener('change', () => {
      for (const v of views) v.beliefOf = Math.min(Number(ages.value), v.vehicles.length - 1);
      setTime(time);
    });
    window.addEventListener('resize', () => { layout(); renderAll(); });

    // The age colour scale: the colours of ages 0 to the oldest, and whose ages they are.
    const scale = document.getElementById('agescale');
    const colour = new THREE.Color();
    const stops = [0, 0.25, 0.5, 0.75, 1].map((a) => '#' + ageColour(a, 1, colour).getHexString());
    scale.querySelector('.gradient').style.background = 'linear-gradient(to right, ' + stops.join(', ') + ')';
    scale.querySelector('.oldest').textContent = oldest.toFixed(0) + ' s';
    const scaleTitle = () => {
      scale.querySelector('.whose').textContent =
          ages.value === '-1' ? 'cell age' : 'cell age believed by ' + ages.value;
    };
    ages.addEventListener('change', scaleTitle);
    scaleTitle();

    // The moment, episode, followed vehicle, ages and camera live in the page's address
    // (#t=..&episode=..&follow=..&ages=..&camera=azimuth,elevation,distance,x,y,z), so that a
    // link opens on what its sender saw; a value that is not one of the page's is passed over.
    const linkState = () => {
      const camera = views[0].orbit.state().map((x) => Number(x.toFixed(3))).join(',');
      return '#t=' + time.toFixed(2) + '&episode=' + episodeSelect.value + '&follow=' +
             follow.value + '&ages=' + ages.value + '&camera=' + camera;
    };
    const choose = (select, value) => {
      if (value === null || ![...select.options].some((o) => o.value === value)) return;
      select.value = value;
      select.dispatchEvent(new Event('change'));
    };
    const applyLink = () => {
      const link = new URLSearchParams(location.hash.slice(1));
      choose(episodeSelect, link.get('episode'));
      choose(follow, link.get('follow'));
      choose(ages, link.get('ages'));
      if (link.has('camera')) {
        const values = link.get('camera').split(',').map(Number);
        for (const v of views) v.orbit.setState(values);
      }
      const t = Number(link.get('t'));
      if (link.has('t') && Number.isFinite(t)) setTime(t);
    };
    let written = '';
    const writeLink = () => {
      const state = linkState();
      if (state !== written && state !== location.hash) history.replaceState(null, '', state);
      written = state;
    };

    const tick = (now) => {
      if (playing) {
        if (last !== null) setTime(time + ((now - last) / 1000) * Number(speed.value));
        if (time >= duration()) { playing = false; play.textContent = 'play'; }
      }
      last = now;
      renderAll();
      writeLink();
      requestAnimationFrame(tick);
    };
    layout();
    setTime(0);
    applyLink();
    window.addEventListener('hashchange', () => { if (location.hash !== written) { applyLink(); renderAll(); } });
    renderAll();
    requestAnimationFrame(tick);

    window.marlViewer = {
      ready: true,
      runs: views.map((v) => v.name),
      duration,
      time: () => time,
      setTime: (t) => { setTime(t); renderAll(); },
      // The vehicle objects of run r's scene (found by name, as a person's script would).
      vehicleCount: (r) => views[r].scene.children.filter((o) => o.userData.vehicle !== undefined).length,
      vehiclePositions: (r) => views[r].vehicles.map((v) => v.shape.position.toArray()),
      vehicleQuaternions: (r) => views[r].vehicles.map((v) => v.shape.quaternion.toArray()),
      teamReturn: (r) => Number(views[r].panel.querySelector('.return').textContent),
      frameTimes: (r) => views[r].episodes[views[r].episode].frames.map((f) => f.t),
      camera: (r) => views[r].orbit.state(),
      link: linkState,
      ageScale: () => ({ title: scale.querySelector('.whose').textContent, oldest }),
    };
  }

  window.addEventListener('load', () => {
    try {
      main();
    } catch (e) {
      console.error('marl-run viewer: ' + e.message);
      document.body.insertAdjacentHTML('beforeend', '<pre style="color:#f88;padding:20px">' +
                                       escapeHtml(e.stack || e.message) + '</pre>');
    }
  });
})();
