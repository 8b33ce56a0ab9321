#include "page_script.hpp"

namespace hvi::server {

// Plain ES2017, no libraries. Sections: helpers; the token; the submit form; the shown campaign
// (its table, steps, plot and Cancel button, refreshed while it is queued or running); the run view.
const char* const page_script = R"js('use strict';
(function () {
  const $ = (id) => document.getElementById(id);
  // An element with attributes and children; strings become text nodes, never markup.
  function el(tag, attrs, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (v === null || v === undefined || v === false) continue;
      if (k === 'class') e.className = v;
      else e.setAttribute(k, v === true ? '' : String(v));
    }
    for (const c of children) e.append(c instanceof Node ? c : document.createTextNode(String(c)));
    return e;
  }
  const fmt = (x, digits = 3) => (typeof x === 'number' && Number.isFinite(x) ? x.toFixed(digits) : '\u2013');
  const active = (state) => state === 'queued' || state === 'running';
  async function readJson(response) {
    try {
      return await response.json();
    } catch (e) {
      return { error: 'the server answered ' + response.status + ' without JSON', field: null };
    }
  }
  function errorText(body, status) {
    return (status ? status + ': ' : '') + (body && body.error ? body.error : 'failed') +
           (body && body.field ? ' (field ' + body.field + ')' : '');
  }

  // ---- the token: sent as "Authorization: Bearer T" on POST and DELETE when given ----
  const tokenKey = 'hvi.token';
  const tokenInput = $('f-token');
  if (tokenInput) {
    tokenInput.value = sessionStorage.getItem(tokenKey) || '';
    tokenInput.addEventListener('input', () => {
      if (tokenInput.value) sessionStorage.setItem(tokenKey, tokenInput.value);
      else sessionStorage.removeItem(tokenKey);
    });
  }
  function writeHeaders() {
    const headers = { 'Content-Type': 'application/json' };
    const token = sessionStorage.getItem(tokenKey) || '';
    if (token) headers.Authorization = 'Bearer ' + token;
    return headers;
  }

  // ---- submit a campaign: the form as a campaign document, POST /api/campaigns ----
  const form = $('submit-form');
  // The input a field of the server's error names ("velocities_km_s[1]" -> the velocities).
  const fieldInputs = { name: 'f-name', velocities_km_s: 'f-velocities', diameter_bracket_mm: 'f-bracket',
                        tolerance_mm: 'f-tolerance', shield_mesh_mm: 'f-mesh', Authorization: 'f-token' };
  function inputFor(field) {
    if (!field) return null;
    const base = field.split(/[.\[]/)[0];
    if (base === 'shield') return $($('f-shield').value === 'inline' ? 'f-scene' : 'f-shield');
    return fieldInputs[base] ? $(fieldInputs[base]) : null;
  }
  // Numbers where the text is one; anything else is sent as it is, for the server to name.
  const oneNumber = (t) => (t !== '' && Number.isFinite(Number(t)) ? Number(t) : t);
  const numbers = (text) => text.split(/[\s,;]+/).filter((t) => t !== '').map(oneNumber);
  function campaignDocument() {
    const doc = {};
    const name = $('f-name').value.trim();
    if (name) doc.name = name;
    if ($('f-shield').value === 'inline') {
      try {
        doc.shield = JSON.parse($('f-scene').value);
      } catch (e) {
        throw { error: 'the inline scene is not JSON: ' + e.message, field: 'shield' };
      }
    } else {
      doc.shield = $('f-shield').value;
    }
    const optional = { velocities_km_s: numbers($('f-velocities').value),
                       diameter_bracket_mm: numbers($('f-bracket').value) };
    for (const [key, list] of Object.entries(optional)) if (list.length) doc[key] = list;
    const tolerance = $('f-tolerance').value.trim();
    if (tolerance) doc.tolerance_mm = oneNumber(tolerance);
    const mesh = $('f-mesh').value.trim();
    if (mesh) doc.shield_mesh_mm = oneNumber(mesh);
    return doc;
  }
  function showSubmitError(body, status) {
    for (const e of form.querySelectorAll('.invalid')) {
      e.classList.remove('invalid');
      e.removeAttribute('aria-invalid');
    }
    $('submit-error').textContent = body ? errorText(body, status) : '';
    const input = body ? inputFor(body.field) : null;
    if (input) {
      input.classList.add('invalid');
      input.setAttribute('aria-invalid', 'true');
    }
  }
  if (form) {
    form.addEventListener('submit', async (event) => {
      event.preventDefault();
      showSubmitError(null);
      let doc;
      try {
        doc = campaignDocument();
      } catch (e) {
        showSubmitError(e);
        return;
      }
      const button = $('submit-button');
      button.disabled = true;
      $('submit-status').textContent = 'submitting\u2026';
      try {
        const response = await fetch(form.dataset.api, { method: 'POST', headers: writeHeaders(),
                                                          body: JSON.stringify(doc) });
        const body = await readJson(response);
        if (response.status === 202 && body.id) {
          location.assign('/?campaign=' + encodeURIComponent(body.id));
          return;
        }
        showSubmitError(body, response.status);
      } catch (e) {
        showSubmitError({ error: 'no answer from the server: ' + e.message, field: null });
      } finally {
        button.disabled = false;
        $('submit-status').textContent = '';
      }
    });
  }

  // ---- the shown campaign: progress per velocity, steps, plot, cancel ----
  const section = $('campaign');
  if (section) {
    const id = section.dataset.campaign;
    const url = '/api/campaigns/' + encodeURIComponent(id);
    let plotShows = section.dataset.state + ':' + section.dataset.runs;  // what the server drew
    const expanded = new Set();  // velocities whose steps are open, kept across refreshes

    function stepRow(step, label) {
      const link = el('a', { class: 'run-link', href: '/?run=' + encodeURIComponent(step.run_id) +
                                                      '&campaign=' + encodeURIComponent(id) },
                      'run ' + step.run_id);
      return el('tr', { class: 'step', 'data-run': step.run_id },
                el('td', {}, label), el('td', {}, fmt(step.diameter_mm)),
                el('td', { class: 'text outcome-' + (step.outcome || 'none') }, step.outcome || '\u2013'),
                el('td', { class: 'text' }, step.status + (step.error ? ': ' + step.error : '')),
                el('td', { class: 'text' }, step.stop_reason || ''), el('td', {}, fmt(step.wall_s, 2)),
                el('td', { class: 'text' }, link));
    }
    function stepsTable(v) {
      const table = el('table', { class: 'steps' },
                       el('tr', {}, ...['step', 'diameter mm', 'outcome', 'status', 'stopped', 'wall s', 'run']
                                          .map((h) => el('th', {}, h))));
      for (const step of v.steps) table.append(stepRow(step, step.sequence));
      if (v.mesh_check) {
        for (const end of ['d_no_fail', 'd_fail'])
          if (v.mesh_check[end]) table.append(stepRow(v.mesh_check[end], 'mesh check ' + end));
      }
      if (v.transition) for (const run of v.transition.runs) table.append(stepRow(run, 'scan'));
      if (!v.steps.length) table.append(el('tr', {}, el('td', { colspan: 7, class: 'text' }, 'no run yet')));
      return table;
    }
    function renderVelocities(doc) {
      const table = $('velocities');
      // With a transition scan, d50 and its 90% interval beside d_c (docs/campaign-format.md).
      const scan = doc.transition_scan !== null && doc.transition_scan !== undefined;
      const columns = ['V km/s', 'state', 'runs', 'no failure at mm', 'failure at mm', 'd_c mm',
                       ...(scan ? ['d50 mm (90%)'] : []), 'empirical d_c mm', 'anomalies', 'steps'];
      const d50 = (v) => {
        const f = v.transition && v.transition.fit;
        if (!f) return fmt(null);
        const [lo, hi] = f.d50_interval_90_mm;
        return fmt(f.d50_mm) + (lo !== null && hi !== null ? ' (' + fmt(lo) + '\u2013' + fmt(hi) + ')' : '');
      };
      const body = el('tbody');
      for (const v of doc.velocities) {
        const key = String(v.velocity_km_s);
        const open = expanded.has(key);
        const toggle = el('button', { type: 'button', class: 'toggle', 'aria-expanded': String(open) },
                          v.steps.length + (v.steps.length === 1 ? ' step' : ' steps'));
        const steps = el('tr', { class: 'steps', 'data-velocity': key, hidden: !open },
                         el('td', { colspan: columns.length, class: 'text' }, stepsTable(v)));
        toggle.addEventListener('click', () => {
          const now = steps.hidden;
          steps.hidden = !now;
          toggle.setAttribute('aria-expanded', String(now));
          if (now) expanded.add(key);
          else expanded.delete(key);
        });
        body.append(el('tr', { class: 'velocity', 'data-velocity': key, 'data-state': v.state },
                       el('td', {}, fmt(v.velocity_km_s, 2)),
                       el('td', { class: 'text state-' + v.state }, v.state), el('td', {}, v.runs),
                       el('td', {}, fmt(v.d_no_fail_mm)), el('td', {}, fmt(v.d_fail_mm)),
                       el('td', {}, fmt(v.d_c_mm)), ...(scan ? [el('td', {}, d50(v))] : []),
                       el('td', {}, fmt(v.empirical_d_c_mm)),
                       el('td', { class: 'text' }, v.anomalies.map((a) => a.message).join('; ')),
                       el('td', {}, toggle)),
                    steps);
      }
      table.replaceChildren(el('thead', {}, el('tr', {}, ...columns.map((c) => el('th', {}, c)))), body);
      table.dataset.live = doc.state;
    }
    async function refreshPlot() {
      const response = await fetch(url + '/ble.svg', { cache: 'no-store' });
      if (!response.ok) return;
      // The server's own SVG (hvi ble --svg), parsed as XML: no script of it runs.
      const svg = new DOMParser().parseFromString(await response.text(), 'image/svg+xml').documentElement;
      if (svg.namespaceURI === 'http://www.w3.org/2000/svg') $('ble-plot').replaceChildren(document.importNode(svg, true));
    }
    function renderState(doc) {
      const state = $('campaign-state');
      state.textContent = doc.state;
      state.className = 'state-' + doc.state;
      section.dataset.state = doc.state;
      $('cancel-button').hidden = !active(doc.state);
      const p = doc.progress;
      $('live-status').textContent = p.velocities_done + ' of ' + p.velocities_total + ' velocities done, ' +
                                     p.runs + ' runs' + (active(doc.state) ? ' (refreshing)' : '');
    }
    async function refresh() {
      let doc;
      try {
        const response = await fetch(url, { cache: 'no-store' });
        doc = await readJson(response);
        if (!response.ok) throw new Error(errorText(doc, response.status));
        renderState(doc);
        renderVelocities(doc);
        const shows = doc.state + ':' + doc.progress.runs;
        if (shows !== plotShows) {
          plotShows = shows;
          await refreshPlot();
        }
      } catch (e) {
        $('live-status').textContent = 'could not refresh: ' + e.message;
      }
      if (!doc || active(doc.state)) setTimeout(refresh, 2000);
    }
    $('cancel-button').addEventListener('click', async () => {
      const result = $('cancel-result');
      result.className = '';
      result.textContent = 'cancelling\u2026';
      try {
        const response = await fetch($('cancel-button').dataset.api, { method: 'DELETE', headers: writeHeaders() });
        const body = await readJson(response);
        if (response.ok) {
          result.textContent = 'cancel: ' + body.state;
        } else {
          result.className = 'error';
          result.textContent = errorText(body, response.status);
        }
      } catch (e) {
        result.className = 'error';
        result.textContent = 'no answer from the server: ' + e.message;
      }
      refresh();
    });
    refresh();
  }

  // ---- the run view: /?run=ID from GET /api/stored-runs/{id} ----
  const runView = $('run-view');
  if (runView) {
    const table = (id, rows) => el('table', { id: id },
                                   ...rows.map(([k, v]) => el('tr', {}, el('th', { class: 'text' }, k),
                                                              el('td', { class: 'text' }, v))));
    async function showRun() {
      const target = $('run-body');
      let doc, response;
      try {
        response = await fetch('/api/stored-runs/' + encodeURIComponent(runView.dataset.run), { cache: 'no-store' });
        doc = await readJson(response);
      } catch (e) {
        target.replaceChildren(el('p', { class: 'error' }, 'no answer from the server: ' + e.message));
        return;
      }
      if (!response.ok) {
        target.replaceChildren(el('p', { class: 'error' }, errorText(doc, response.status)));
        return;
      }
      const input = doc.input || {};
      const projectile = input.projectile || {};
      const parts = [];
      parts.push(el('p', { id: 'verdict', class: 'verdict' }, 'Verdict: ',
                    el('strong', { class: 'outcome-' + (doc.outcome || 'none') }, doc.outcome || 'none'),
                    ' (status ' + doc.status + (doc.stop_reason ? ', stopped: ' + doc.stop_reason : '') + ')'));
      if (doc.error) parts.push(el('p', { class: 'error' }, doc.error));
      parts.push(el('p', {}, 'Scene ' + (input.name || '?') + ': projectile ' + fmt(projectile.diameter_mm) +
                                 ' mm at ' + fmt(projectile.velocity_km_s, 2) + ' km/s.'));
      parts.push(el('h3', {}, 'Evidence'));
      const ev = doc.evidence;
      if (ev) {
        parts.push(table('evidence', [['criterion', ev.criterion], ['material', ev.material],
                                      ['mass g', fmt(ev.mass_g, 4)], ['count', ev.count],
                                      ['position r, z mm', fmt(ev.r_mm) + ', ' + fmt(ev.z_mm)],
                                      ['time after impact us', fmt(ev.time_us, 2)],
                                      ['hole diameter mm', fmt(ev.hole_diameter_mm)]]));
      } else {
        parts.push(el('p', { id: 'evidence' }, doc.outcome === 'no_failure'
                                                     ? 'none: the wall held (no failure leaves no evidence)'
                                                     : 'none (the run has no outcome)'));
      }
      parts.push(el('h3', {}, 'Measurements'));
      parts.push(table('measurements', Object.entries(doc.measurements || {}).map(([k, v]) => [k, fmt(v)])));
      parts.push(el('h3', {}, 'Run'));
      parts.push(table('run-facts', [['steps', doc.steps], ['elements', doc.elements], ['particles', doc.particles],
                                     ['energy error', fmt(doc.energy_error, 5)], ['wall s', fmt(doc.wall_s, 2)],
                                     ['input hash', doc.input_hash], ['solver build', doc.solver_build],
                                     ['stored at (UTC)', doc.stored_at]]));
      parts.push(el('p', {}, 'JSON: ', el('a', { href: '/api/stored-runs/' + doc.id }, '/api/stored-runs/' + doc.id)));
      parts.push(el('h3', {}, 'Section at the end of the run'));
      const picture = doc.picture || {};
      if (picture.available) {
        const note = el('p', { class: 'hint', id: 'picture-note' },
                        picture.cached ? 'The final state, mirrored about the axis.'
                                       : 'The run keeps no fields, so the first view runs its simulation again on ' +
                                         'the server: it takes as long as the run did (' + fmt(doc.wall_s, 1) +
                                         ' s); later views are instant.');
        const img = el('img', { id: 'section-img', src: picture.url, alt: 'section of run ' + doc.id + ', final state' });
        img.addEventListener('error', async () => {
          const r = await fetch(picture.url);
          note.className = 'error';
          note.textContent = 'no picture: ' + errorText(await readJson(r), r.status);
        });
        img.addEventListener('load', () => { if (!picture.cached) note.textContent = 'The final state, mirrored about the axis.'; });
        parts.push(el('figure', { id: 'section-picture' }, note, img));
      } else {
        parts.push(el('p', { id: 'section-picture', class: 'hint' }, 'No picture: ' + (picture.reason || 'unavailable')));
      }
      target.replaceChildren(...parts);
    }
    showRun();
  }
})();
)js";

}  // namespace hvi::server
