// fbm view: the markers of a capture in 3-D, coloured by FBM group (or by true segment), the
// parent links between groups, joint centres, playback. Started by the page's loader with
// three.js, OrbitControls and the data fbm view wrote into the page (see view_page.h):
//   meta       markers, groups, tree, truth, joints, frames, rate, step, static frame, up axis
//   positions  float32, frame-major: (frame * markers + marker) * 3 + axis, mm; NaN = not seen
//   joints     float32, (frame * tracks + track) * 3 + axis, mm, one track per joint of meta.joints
//              with a centre (its `track`); NaN = no centre in that frame
// window.fbmView exposes the state the browser test reads.

const BACKGROUND = 0xf4f4f2;
const LINK_COLOUR = 0x333333;
const WARN_COLOUR = 0xe8590c;
const FLAG_COLOUR = 0xd7191c;
const OTHER_COLOUR = 0x9a9a9a;  // unassigned and computed points

// 20 colours that stay apart (Tableau 20 reordered: the strong ones first), then golden-angle hues.
const PALETTE = [0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd, 0x8c564b, 0xe377c2, 0x17becf, 0xbcbd22,
  0x7f7f7f, 0xaec7e8, 0xffbb78, 0x98df8a, 0xff9896, 0xc5b0d5, 0xc49c94, 0xf7b6d2, 0x9edae5, 0xdbdb8d, 0x393b79];
function paletteColour(THREE, i) {
  if (i < PALETTE.length) return new THREE.Color(PALETTE[i]);
  return new THREE.Color().setHSL(((i * 137.508) % 360) / 360, 0.65, 0.5);
}

function hex(colour) { return '#' + colour.getHexString(); }
function fmt(x, digits) { return x === null || x === undefined || !Number.isFinite(x) ? 'unknown' : x.toFixed(digits); }

export function start({ THREE, OrbitControls, meta, positions, joints }) {
  const M = meta.markers.length;
  const F = meta.frames;
  const G = meta.groups.length;
  const J = meta.joint_tracks || 0;  // joint centres with positions
  const hasTruth = meta.truth !== null;
  const first = Math.min(Math.max(meta.static_frame, 0), F - 1);
  const state = { frame: first, playing: false, speed: 1, cursor: first, highlight: -1,
                  colourBy: hasTruth ? 'truth' : 'group', renders: 0 };
  window.fbmView = { ready: false, groups: G, markers: M, frames: F, state };

  // ---- the scene
  const canvas = document.getElementById('scene');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(BACKGROUND);
  const upIndex = { x: 0, y: 1, z: 2 }[meta.up] ?? 2;
  const up = new THREE.Vector3().setComponent(upIndex, 1);
  const camera = new THREE.PerspectiveCamera(35, 1, 1, 1e7);
  camera.up.copy(up);
  const controls = new OrbitControls(camera, canvas);
  controls.enableDamping = false;
  scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 2.2).translateOnAxis(up, 1));
  const sun = new THREE.DirectionalLight(0xffffff, 1.2);
  sun.position.copy(up).multiplyScalar(1000).add(new THREE.Vector3(500, 300, 200));
  scene.add(sun);

  const at = (f, m) => 3 * (f * M + m);
  const seen = (f, m) => Number.isFinite(positions[at(f, m)]);

  // The body's extent at a frame (over all frames where that one shows nothing).
  function bounds(frames) {
    const box = new THREE.Box3();
    const p = new THREE.Vector3();
    for (const f of frames) {
      for (let m = 0; m < M; ++m) {
        if (seen(f, m)) box.expandByPoint(p.fromArray(positions, at(f, m)));
      }
    }
    return box;
  }
  let box = bounds([state.frame]);
  if (box.isEmpty()) box = bounds(Array.from({ length: F }, (_, f) => f));
  if (box.isEmpty()) box.set(new THREE.Vector3(-500, -500, -500), new THREE.Vector3(500, 500, 500));
  const size = Math.max(box.getSize(new THREE.Vector3()).length(), 100);
  const radius = Math.min(Math.max(size * 0.008, 4), 40);

  // Markers: one instanced sphere each; a gap hides the instance (scale 0), never draws it at 0.
  const markerMesh = new THREE.InstancedMesh(new THREE.SphereGeometry(radius, 16, 12),
                                             new THREE.MeshLambertMaterial(), M);
  markerMesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
  scene.add(markerMesh);
  const flaggedMarkers = hasTruth ? meta.markers.map((e, m) => (e.flagged ? m : -1)).filter((m) => m >= 0) : [];
  const haloMesh = new THREE.InstancedMesh(new THREE.SphereGeometry(radius * 1.9, 16, 12),
                                           new THREE.MeshBasicMaterial({ color: FLAG_COLOUR, transparent: true, opacity: 0.35, depthWrite: false }),
                                           Math.max(flaggedMarkers.length, 1));
  haloMesh.count = flaggedMarkers.length;
  scene.add(haloMesh);

  // Links: parent centroid to child centroid, through the joint centre where joints.json has one.
  const jointOfChild = new Map();
  if (meta.joints) meta.joints.forEach((j, k) => jointOfChild.set(j.child, k));
  const links = meta.groups.filter((g) => g.parent !== null && g.parent >= 0);
  const linkGeometry = new THREE.BufferGeometry();
  const linkPositions = new Float32Array(links.length * 4 * 3);
  const linkColours = new Float32Array(links.length * 4 * 3);
  linkGeometry.setAttribute('position', new THREE.BufferAttribute(linkPositions, 3).setUsage(THREE.DynamicDrawUsage));
  linkGeometry.setAttribute('color', new THREE.BufferAttribute(linkColours, 3));
  links.forEach((g, k) => {
    const j = jointOfChild.get(g.id);
    const c = new THREE.Color(j !== undefined && meta.joints[j].flagged ? WARN_COLOUR : LINK_COLOUR);
    for (let v = 0; v < 4; ++v) c.toArray(linkColours, 3 * (4 * k + v));
  });
  scene.add(new THREE.LineSegments(linkGeometry, new THREE.LineBasicMaterial({ vertexColors: true })));
  const jointMesh = new THREE.InstancedMesh(new THREE.SphereGeometry(radius * 1.3, 16, 12), new THREE.MeshLambertMaterial(), Math.max(J, 1));
  jointMesh.count = J;
  if (meta.joints) {
    for (const j of meta.joints) {
      if (j.track >= 0) jointMesh.setColorAt(j.track, new THREE.Color(j.flagged ? WARN_COLOUR : 0x444444));
    }
  }
  scene.add(jointMesh);
  // The root: a ring around its group's centroid.
  const rootRing = new THREE.Mesh(new THREE.TorusGeometry(radius * 4, radius * 0.18, 8, 48),
                                  new THREE.MeshBasicMaterial({ color: 0x111111, transparent: true, opacity: 0.6 }));
  rootRing.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), up);
  scene.add(rootRing);
  // The floor: a grid under the body at its lowest point.
  const grid = new THREE.GridHelper(Math.ceil(size * 3 / 1000) * 1000, Math.ceil(size * 3 / 1000) * 10, 0xbbbbbb, 0xdddddd);
  grid.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), up);
  grid.position.copy(box.getCenter(new THREE.Vector3()));
  grid.position.setComponent(upIndex, box.min.getComponent(upIndex));
  scene.add(grid);

  // ---- colours
  const groupColour = meta.groups.map((g, i) => paletteColour(THREE, i));
  const segmentColour = hasTruth ? meta.truth.segments.map((s, i) => paletteColour(THREE, i)) : [];
  const background = new THREE.Color(BACKGROUND);
  function markerColour(m) {
    const e = meta.markers[m];
    let c;
    if (state.colourBy === 'truth') {
      c = e.segment >= 0 ? segmentColour[e.segment] : new THREE.Color(OTHER_COLOUR);
    } else {
      c = e.group >= 0 ? groupColour[e.group] : new THREE.Color(OTHER_COLOUR);
    }
    if (state.highlight >= 0 && e.group !== state.highlight) c = c.clone().lerp(background, 0.8);
    return c;
  }
  function recolour() {
    for (let m = 0; m < M; ++m) markerMesh.setColorAt(m, markerColour(m));
    markerMesh.instanceColor.needsUpdate = true;
  }

  // ---- one frame
  const matrix = new THREE.Matrix4();
  const hidden = new THREE.Matrix4().makeScale(0, 0, 0);
  const computedScale = new THREE.Vector3(0.55, 0.55, 0.55);
  const p = new THREE.Vector3();
  const centroids = meta.groups.map(() => new THREE.Vector3());
  const centroidSeen = new Array(G).fill(false);
  function showFrame(f) {
    for (let m = 0; m < M; ++m) {
      if (!seen(f, m)) {
        markerMesh.setMatrixAt(m, hidden);
        continue;
      }
      matrix.makeTranslation(p.fromArray(positions, at(f, m)));
      if (meta.markers[m].role === 'computed') matrix.scale(computedScale);
      markerMesh.setMatrixAt(m, matrix);
    }
    markerMesh.instanceMatrix.needsUpdate = true;
    markerMesh.computeBoundingSphere();
    flaggedMarkers.forEach((m, k) => haloMesh.setMatrixAt(k, seen(f, m) ? matrix.makeTranslation(p.fromArray(positions, at(f, m))) : hidden));
    haloMesh.instanceMatrix.needsUpdate = true;
    haloMesh.computeBoundingSphere();
    meta.groups.forEach((g, i) => {
      centroids[i].set(0, 0, 0);
      let n = 0;
      for (const m of g.markers) {
        if (!seen(f, m)) continue;
        centroids[i].add(p.fromArray(positions, at(f, m)));
        ++n;
      }
      centroidSeen[i] = n > 0;
      if (n > 0) centroids[i].divideScalar(n);
    });
    const jointAt = (k) => p.fromArray(joints, 3 * (f * J + k));
    links.forEach((g, k) => {
      const a = centroids[g.parent], b = centroids[g.id];
      const base = 12 * k;
      if (!centroidSeen[g.parent] || !centroidSeen[g.id]) {
        linkPositions.fill(0, base, base + 12);  // a zero-length segment at the origin draws nothing
        return;
      }
      const j = jointOfChild.get(g.id);
      const t = j === undefined ? -1 : meta.joints[j].track;
      const mid = t >= 0 && Number.isFinite(joints[3 * (f * J + t)]) ? jointAt(t).clone()
                                                                             : a.clone().add(b).multiplyScalar(0.5);
      a.toArray(linkPositions, base);
      mid.toArray(linkPositions, base + 3);
      mid.toArray(linkPositions, base + 6);
      b.toArray(linkPositions, base + 9);
    });
    linkGeometry.attributes.position.needsUpdate = true;
    linkGeometry.computeBoundingSphere();
    for (let k = 0; k < J; ++k) {
      jointMesh.setMatrixAt(k, Number.isFinite(joints[3 * (f * J + k)]) ? matrix.makeTranslation(jointAt(k)) : hidden);
    }
    jointMesh.instanceMatrix.needsUpdate = true;
    jointMesh.computeBoundingSphere();
    const root = meta.root_group;
    rootRing.visible = root >= 0 && root < G && centroidSeen[root];
    if (rootRing.visible) rootRing.position.copy(centroids[root]);
    slider.value = String(f);
    const sourceFrame = f * meta.step;
    frameLabel.textContent = 'frame ' + (meta.first_frame + sourceFrame) + ' / ' + (meta.first_frame + meta.source_frames - 1) +
                             (meta.rate_known ? '  ' + (sourceFrame / meta.rate_hz).toFixed(2) + ' s' : '');
    frameLabel.dataset.frame = String(f);
  }

  // ---- camera
  function resetCamera() {
    const b = bounds([state.frame]);
    const centre = (b.isEmpty() ? box : b).getCenter(new THREE.Vector3());
    const extent = Math.max((b.isEmpty() ? box : b).getSize(new THREE.Vector3()).length(), 100);
    const distance = extent / (2 * Math.tan((camera.fov * Math.PI) / 360)) * 0.85;
    // Obliquely from the side, a little above.
    const side = new THREE.Vector3().setComponent((upIndex + 1) % 3, 1);
    const other = new THREE.Vector3().setComponent((upIndex + 2) % 3, 1);
    const direction = side.multiplyScalar(0.8).add(other.multiplyScalar(-0.55)).add(up.clone().multiplyScalar(0.25)).normalize();
    camera.position.copy(centre).addScaledVector(direction, distance);
    camera.near = Math.max(distance / 1000, 0.1);
    camera.far = distance * 100;
    camera.updateProjectionMatrix();
    controls.target.copy(centre);
    controls.update();
  }

  function render() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
      renderer.setSize(w, h, false);
      camera.aspect = w / Math.max(h, 1);
      camera.updateProjectionMatrix();
    }
    renderer.render(scene, camera);
    state.renders += 1;
  }

  // ---- the panel
  const slider = document.getElementById('slider');
  const frameLabel = document.getElementById('frame-label');
  const playButton = document.getElementById('play');
  document.getElementById('title').textContent = meta.title;
  const unassigned = meta.markers.filter((e) => e.role === 'unassigned').length;
  const computed = meta.markers.filter((e) => e.role === 'computed').length;
  document.getElementById('summary').textContent =
      M + ' markers, ' + G + ' groups (' + meta.method + ' method), ' + F + ' frames' +
      (meta.step > 1 ? ' (every ' + meta.step + '-th of ' + meta.source_frames + ')' : '') +
      (meta.rate_known ? ' at ' + meta.rate_hz + ' Hz' : '') + (meta.joints ? ', ' + J + ' of ' + meta.joints.length + ' joint centres' : '') + '.';
  slider.max = String(F - 1);

  const legend = document.getElementById('legend');
  const entries = meta.groups.map((g, i) => {
    const e = document.createElement('div');
    e.className = 'entry';
    e.dataset.group = String(g.id);
    const sw = document.createElement('span');
    sw.className = 'swatch';
    sw.style.background = hex(groupColour[i]);
    const text = document.createElement('span');
    const j = jointOfChild.get(g.id);
    const flaggedLink = j !== undefined && meta.joints[j].flagged;
    text.textContent = 'G' + g.id + ' \u00b7 ' + g.markers.length + (g.markers.length === 1 ? ' marker' : ' markers') + ' \u00b7 ' +
                       (g.parent === null || g.parent < 0 ? 'root' : 'parent G' + g.parent) + (flaggedLink ? ' \u00b7 link flagged' : '');
    if (flaggedLink) text.classList.add('warn');
    e.title = g.markers.map((m) => meta.markers[m].label).join(' ');
    e.append(sw, text);
    e.addEventListener('click', () => {
      state.highlight = state.highlight === g.id ? -1 : g.id;
      entries.forEach((x) => {
        x.classList.toggle('selected', Number(x.dataset.group) === state.highlight);
        x.classList.toggle('dimmed', state.highlight >= 0 && Number(x.dataset.group) !== state.highlight);
      });
      recolour();
      render();
    });
    legend.append(e);
    return e;
  });
  const others = document.getElementById('others');
  if (unassigned || computed) {
    others.className = 'note';
    others.textContent = [unassigned ? unassigned + ' unassigned markers (grey): in no group.' : '',
                          computed ? computed + ' computed points (model outputs; drawn smaller) ride with the group of the point they follow.' : '']
                             .filter((s) => s).join(' ');
  }
  if (hasTruth) {
    const mode = document.getElementById('colour-mode');
    mode.innerHTML = 'colour by <label><input type="radio" name="colour" value="truth" checked> true segment</label> ' +
                     '<label><input type="radio" name="colour" value="group"> group</label>';
    mode.addEventListener('change', (ev) => {
      state.colourBy = ev.target.value;
      recolour();
      render();
    });
    const key = document.getElementById('truth-key');
    const h = document.createElement('h2');
    h.textContent = 'True segments';
    key.append(h);
    const flagNote = document.createElement('div');
    flagNote.className = 'note warn';
    flagNote.textContent = flaggedMarkers.length + ' markers disagree with the truth (red halo): in a group that is mostly another segment, or outside the group that holds most of their segment.';
    key.append(flagNote);
    meta.truth.segments.forEach((s, i) => {
      const row = document.createElement('div');
      row.className = 'key';
      const sw = document.createElement('span');
      sw.className = 'swatch';
      sw.style.background = hex(segmentColour[i]);
      const t = document.createElement('span');
      t.textContent = s;
      row.append(sw, t);
      key.append(row);
    });
  }

  // ---- playback
  function setFrame(f) {
    state.frame = Math.min(Math.max(Math.round(f), 0), F - 1);
    state.cursor = state.frame;
    showFrame(state.frame);
    render();
  }
  function setPlaying(on) {
    state.playing = on && F > 1;
    playButton.textContent = state.playing ? 'Pause' : 'Play';
    last = performance.now();
  }
  let last = performance.now();
  function tick(now) {
    if (state.playing) {
      const seconds = (now - last) / 1000;
      state.cursor += (seconds * meta.rate_hz * state.speed) / meta.step;
      if (state.cursor >= F) state.cursor %= F;
      const f = Math.floor(state.cursor);
      if (f !== state.frame) {
        state.frame = f;
        showFrame(f);
      }
      render();
    }
    last = now;
    requestAnimationFrame(tick);
  }
  playButton.addEventListener('click', () => setPlaying(!state.playing));
  document.getElementById('speed').addEventListener('change', (ev) => { state.speed = Number(ev.target.value); });
  slider.addEventListener('input', () => setFrame(Number(slider.value)));
  document.getElementById('reset').addEventListener('click', () => {
    setPlaying(false);
    setFrame(meta.static_frame);
    resetCamera();
    render();
  });
  window.addEventListener('keydown', (ev) => {
    if (ev.code === 'Space' && ev.target.tagName !== 'SELECT' && ev.target.tagName !== 'BUTTON') {
      ev.preventDefault();
      setPlaying(!state.playing);
    }
  });
  controls.addEventListener('change', () => { if (!state.playing) render(); });
  window.addEventListener('resize', render);

  // ---- hover: label, group, and R^E, R^c to the group's initial marker
  const tooltip = document.getElementById('tooltip');
  const raycaster = new THREE.Raycaster();
  const pointer = new THREE.Vector2();
  canvas.addEventListener('pointermove', (ev) => {
    const r = canvas.getBoundingClientRect();
    pointer.set(((ev.clientX - r.left) / r.width) * 2 - 1, -((ev.clientY - r.top) / r.height) * 2 + 1);
    raycaster.setFromCamera(pointer, camera);
    const hit = raycaster.intersectObject(markerMesh, false)[0];
    if (!hit || hit.instanceId === undefined || !seen(state.frame, hit.instanceId)) {
      tooltip.hidden = true;
      return;
    }
    const e = meta.markers[hit.instanceId];
    const pc = meta.range_percentiles;
    const lines = [e.label];
    if (e.group >= 0) {
      lines.push('group G' + e.group + (e.initial === e.label ? ' (its initial marker)' : '') +
                 (e.role === 'computed' ? ', a computed point' : ''));
      if (e.initial !== e.label) {
        lines.push('to ' + e.initial + ': R^E ' + fmt(e.distance_range_mm, 1) + ' mm (P' + pc.distance[0] + '-P' + pc.distance[1] + ')');
        lines.push('            R^c ' + fmt(e.coherence_range, 3) + ' (P' + pc.coherence[0] + '-P' + pc.coherence[1] + ')');
      }
    } else {
      lines.push('unassigned, in no group');
    }
    if (hasTruth) {
      lines.push('true segment: ' + (e.segment >= 0 ? meta.truth.segments[e.segment] : 'none'));
      if (e.flagged) lines.push('its group disagrees with the truth');
    }
    tooltip.textContent = lines.join('\n');
    tooltip.style.left = ev.clientX + 14 + 'px';
    tooltip.style.top = ev.clientY + 14 + 'px';
    tooltip.hidden = false;
  });
  canvas.addEventListener('pointerleave', () => { tooltip.hidden = true; });

  recolour();
  showFrame(state.frame);
  resetCamera();
  render();
  window.fbmView.ready = true;
  requestAnimationFrame(tick);
}
