// The inspector page (render/inspector.h).
//
// Layout: the SVG fills a stage on the left; a fixed panel on the right
// shows the map's size, the cursor's map coordinates and the hovered
// region. The view is the SVG's viewBox (default preserveAspectRatio, so
// the map keeps its aspect ratio and is centred): zooming rewrites the
// viewBox and the browser redraws the vector picture, sharp at every scale.
// Chromium keeps path coordinates in single precision: near x = 1000 px a
// float is off by up to 3e-5 px, 0.3 screen px at a zoom of 10^4, so the zoom
// stops there (`faisceau zoom` renders windows in double precision). The
// outline lives in a second SVG on its own compositing layer, so that
// hovering repaints it alone and not the map's tens of thousands of paths.
//
// Escaping: every string from the map (object names) reaches the page only
// inside the JSON table, which is written with '<', '>' and '&' as \u
// escapes, so no "</script>" or "<!--" can end or disturb the script
// element; the script shows them with textContent, never as HTML. The title
// is HTML-escaped.
#include "render/inspector.h"

#include <algorithm>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "render/vector_picture.h"

namespace faisceau {
namespace {

using json = nlohmann::json;

json path_json(const std::vector<PathElement>& path) {
  json out = json::array();
  for (const PathElement& e : path) {
    json element = {{"face", e.face}, {"object", e.object}, {"event", path_event_name(e.event)}};
    if (e.lit) element["lit"] = *e.lit;
    if (e.truncated) element["truncated"] = true;
    if (!e.transmitted.empty()) element["transmitted"] = path_json(e.transmitted);
    out.push_back(std::move(element));
  }
  return out;
}

// The region table, in MapData::regions order, as JSON safe inside a
// <script> element: '<', '>' and '&' only occur inside JSON strings, where
// their \u escapes mean the same characters.
std::string region_table(const MapData& map) {
  json table = json::array();
  for (const Region& r : map.regions) {
    double area = 0;
    for (const Ring& ring : r.rings) area += ring_area(ring);
    table.push_back({{"id", r.id},
                     {"path", path_json(r.path)},
                     {"color", {r.color.r, r.color.g, r.color.b}},
                     {"area", area}});
  }
  // Invalid UTF-8 in a name is replaced (U+FFFD) rather than refused.
  const std::string text = table.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (c == '<') out += "\\u003c";
    else if (c == '>') out += "\\u003e";
    else if (c == '&') out += "\\u0026";
    else out += c;
  }
  return out;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string counted(std::size_t n, const char* noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

const char* const kStyle = R"css(
html, body { margin: 0; height: 100%; overflow: hidden; background: #3a3a3a;
  font: 13px/1.45 system-ui, sans-serif; }
#stage { position: fixed; left: 0; top: 0; bottom: 0; right: 24em; cursor: crosshair;
  touch-action: none; user-select: none; }
#stage.dragging { cursor: grabbing; }
#stage > svg { position: absolute; left: 0; top: 0; display: block; width: 100%; height: 100%; }
/* The outline has its own layer, so hovering repaints it alone, not the map. */
#overlay { pointer-events: none; will-change: transform; }
/* Only region fills take the pointer; strokes keep their width on screen. */
#stage path:not([data-region]) { pointer-events: none; vector-effect: non-scaling-stroke; }
#outline-under { fill: none; stroke: #000; stroke-width: 3.5px; stroke-linejoin: round; }
#outline { fill: none; stroke: #ff0; stroke-width: 1.5px; stroke-linejoin: round; }
#panel { position: fixed; top: 0; right: 0; bottom: 0; width: 24em; box-sizing: border-box;
  padding: 0.6em 0.9em; overflow: auto; background: #f3f3f0; color: #111;
  border-left: 1px solid #999; }
#panel h1 { font-size: 1.1em; margin: 0 0 0.3em; overflow-wrap: anywhere; }
#panel h2 { font-size: 1em; margin: 0.8em 0 0.2em; }
#panel ol { margin: 0.2em 0; padding-left: 1.6em; }
#panel .help { color: #555; }
#cursor { font-family: ui-monospace, monospace; }
#region { overflow-wrap: anywhere; }
)css";

const char* const kScript = R"js(
'use strict';
(() => {
  const regions = JSON.parse(document.getElementById('regions').textContent);
  const stage = document.getElementById('stage');
  const svg = stage.querySelector('svg');
  const overlay = document.getElementById('overlay');
  const cursorText = document.getElementById('cursor');
  const zoomText = document.getElementById('zoom');
  const info = document.getElementById('region');
  const NS = 'http://www.w3.org/2000/svg';
  const W = svg.viewBox.baseVal.width, H = svg.viewBox.baseVal.height;
  svg.removeAttribute('width');  // the stylesheet sizes the picture to the stage
  svg.removeAttribute('height');
  overlay.setAttribute('viewBox', svg.getAttribute('viewBox'));
  const outline = ['outline-under', 'outline'].map((id) => {
    const p = document.createElementNS(NS, 'path');
    p.id = id;
    overlay.appendChild(p);
    return p;
  });
  const maxZoom = 1e4, minZoom = 0.05;  // relative to the whole map (see inspector.cpp)
  let view = { x: 0, y: 0, w: W, h: H };

  const apply = () => {
    const box = `${view.x} ${view.y} ${view.w} ${view.h}`;
    svg.setAttribute('viewBox', box);
    overlay.setAttribute('viewBox', box);
    zoomText.textContent = `zoom \u00d7${(W / view.w).toPrecision(3)}`;
  };
  // Screen pixels per map pixel and the screen position of the view's corner
  // (xMidYMid meet: uniform scale, centred).
  const frame = () => {
    const r = svg.getBoundingClientRect();
    const s = Math.min(r.width / view.w, r.height / view.h);
    return { s, x0: r.left + (r.width - view.w * s) / 2, y0: r.top + (r.height - view.h * s) / 2 };
  };
  const toMap = (cx, cy) => {
    const f = frame();
    return { x: view.x + (cx - f.x0) / f.s, y: view.y + (cy - f.y0) / f.s, s: f.s };
  };
  const reset = () => {
    view = { x: 0, y: 0, w: W, h: H };
    apply();
  };
  // Zoom by `factor` (> 1: out) keeping the map point under (cx, cy) fixed.
  const zoomAt = (cx, cy, factor) => {
    const p = toMap(cx, cy);
    const f = Math.min(Math.max(factor, W / (maxZoom * view.w)), W / (minZoom * view.w));
    view = { x: p.x - (p.x - view.x) * f, y: p.y - (p.y - view.y) * f, w: view.w * f, h: view.h * f };
    apply();
  };

  const showCursor = (cx, cy) => {
    const p = toMap(cx, cy);
    const digits = Math.min(12, Math.max(1, Math.ceil(Math.log10(p.s)) + 2));
    cursorText.textContent = `x ${p.x.toFixed(digits)} px, y ${p.y.toFixed(digits)} px`;
  };

  const element = (tag, text) => {
    const e = document.createElement(tag);
    if (text !== undefined) e.textContent = text;
    return e;
  };
  const pathList = (path) => {
    const ol = element('ol');
    for (const e of path) {
      const bits = [`face ${e.face}`, `object ${JSON.stringify(e.object)}`, e.event,
                    e.lit ? `lit [${e.lit.join(', ')}]` : 'lit not computed'];
      if (e.truncated) bits.push('truncated');
      const li = element('li', bits.join(', '));
      if (e.transmitted) li.append(element('div', 'transmitted:'), pathList(e.transmitted));
      ol.append(li);
    }
    return ol;
  };
  const describe = (index) => {
    const r = regions[index];
    const c = r.color.map((v) => +v.toPrecision(4)).join(', ');
    info.replaceChildren(
      element('h2', `region ${index} (id ${r.id})`),
      element('div', `area ${+r.area.toPrecision(10)} px\u00b2, colour [${c}]`),
      r.path.length ? pathList(r.path) : element('div', 'background (empty path)'));
  };
  let hovered = null;
  const hover = (target) => {
    const index = target.getAttribute ? target.getAttribute('data-region') : null;
    if (index === hovered) return;
    hovered = index;
    if (index === null) {
      outline.forEach((p) => p.removeAttribute('d'));
      info.replaceChildren(element('div', 'no region under the pointer'));
      return;
    }
    const d = target.getAttribute('d');
    outline.forEach((p) => p.setAttribute('d', d));
    describe(+index);
  };

  // One set of listeners on the stage (event delegation).
  let drag = null;
  stage.addEventListener('pointerdown', (e) => {
    if (e.button !== 0) return;
    drag = { cx: e.clientX, cy: e.clientY, x: view.x, y: view.y, s: frame().s };
    stage.setPointerCapture(e.pointerId);
    stage.classList.add('dragging');
  });
  stage.addEventListener('pointermove', (e) => {
    if (drag) {
      view.x = drag.x - (e.clientX - drag.cx) / drag.s;
      view.y = drag.y - (e.clientY - drag.cy) / drag.s;
      apply();
    } else {
      hover(e.target);
    }
    showCursor(e.clientX, e.clientY);
  });
  const endDrag = () => {
    drag = null;
    stage.classList.remove('dragging');
  };
  stage.addEventListener('pointerup', endDrag);
  stage.addEventListener('pointercancel', endDrag);
  stage.addEventListener('pointerleave', () => {
    if (!drag) hover(stage);
    cursorText.textContent = '\u00a0';
  });
  stage.addEventListener('wheel', (e) => {
    e.preventDefault();
    const unit = e.deltaMode === 1 ? 16 : e.deltaMode === 2 ? frame().s * view.h : 1;
    zoomAt(e.clientX, e.clientY, Math.exp(e.deltaY * unit * 0.002));
    showCursor(e.clientX, e.clientY);
  }, { passive: false });
  document.getElementById('reset').addEventListener('click', reset);
  document.addEventListener('keydown', (e) => {
    if (e.key === '0' && !e.ctrlKey && !e.metaKey && !e.altKey) reset();
  });
  apply();
})();
)js";

}  // namespace

void write_inspector(const MapData& map, const InspectorOptions& options, std::ostream& out) {
  VectorStyle style;
  style.fill = options.fill;
  style.encoding = options.encoding;
  if (options.edges) style.edge_kinds = default_edge_kinds();
  style.region_indices = true;
  style.xml_declaration = false;
  style.data_path = false;  // the page's table has the paths
  style.reserved_ids = {"stage", "overlay", "outline-under", "outline", "panel", "zoom", "cursor", "region",
                        "reset", "regions"};
  std::ostringstream svg;
  write_svg(map, style, svg);

  const std::string title = html_escape(options.title);
  std::string page;
  page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>";
  page += title + " \xE2\x80\x94 faisceau inspect</title>\n<style>";
  page += kStyle;
  page += "</style>\n</head>\n<body>\n<div id=\"stage\">\n";
  page += svg.str();
  page += "<svg id=\"overlay\" xmlns=\"http://www.w3.org/2000/svg\"></svg>\n</div>\n<div id=\"panel\">\n<h1>" + title + "</h1>\n<div>" + std::to_string(map.width) +
          " \xC3\x97 " + std::to_string(map.height) + " px, " + counted(map.regions.size(), "region") +
          ", " + counted(std::size_t(std::max(map.lights, 0)), "light") + "</div>\n";
  page += "<div class=\"help\">drag: pan, wheel: zoom, 0: reset "
          "<button id=\"reset\" type=\"button\">reset view</button></div>\n";
  page += "<div id=\"zoom\"></div>\n<div id=\"cursor\">\xC2\xA0</div>\n";
  page += "<div id=\"region\">hover a region</div>\n</div>\n";
  page += "<script type=\"application/json\" id=\"regions\">" + region_table(map) + "</script>\n";
  page += "<script>";
  page += kScript;
  page += "</script>\n</body>\n</html>\n";
  out.write(page.data(), static_cast<std::streamsize>(page.size()));
}

}  // namespace faisceau
