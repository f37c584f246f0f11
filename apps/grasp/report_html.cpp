#include "report_html.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "grasp/core/error.hpp"
#include "grasp/core/file_io.hpp"

extern char** environ;

namespace grasp::cli {
namespace {

namespace fs = std::filesystem;

constexpr char kRawMark = '\x01';

/// The page's look: plain tables, the thesis's columns shaded.
constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; margin: 1.5em auto; max-width: 1100px; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.6em 0 1em; font-size: 0.9em; }
caption { text-align: left; font-weight: bold; padding-bottom: 0.3em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.5em; text-align: right; }
th { background: #eee; } td:first-child, th:first-child { text-align: left; }
tr.thesis td { background: #f4f0e6; } tr.total td { font-weight: bold; }
.note { color: #555; font-size: 0.9em; } code { font-size: 0.9em; }
figure { margin: 0.5em 0 1.2em; } figcaption { font-size: 0.9em; color: #444; }
.view { border: 1px solid #bbb; margin: 0.6em 0 1.4em; }
.view canvas { display: block; }
.view .caption { padding: 0.4em 0.6em; font-size: 0.9em; background: #f7f7f7; }
)css";

/// Before anything else: every uncaught error and console.error is kept in the page (data-errors on <html>), so that
/// a test, and a user, can see that the page ran clean.
constexpr const char* kErrorHook = R"js(
(function () {
  var errors = [];
  function note(text) { errors.push(String(text)); document.documentElement.setAttribute('data-errors', errors.join(' | ')); }
  window.addEventListener('error', function (e) { note(e.message || e); });
  var original = console.error;
  console.error = function () { note(Array.prototype.join.call(arguments, ' ')); original.apply(console, arguments); };
  document.documentElement.setAttribute('data-errors', '');
})();
)js";

/// ?only=ID shows one section alone (a link to one table, figure or 3-D view; the tests' screenshots).
constexpr const char* kOnlyHook = R"js(
(function () {
  var m = /[?&]only=([^&]+)/.exec(window.location.search);
  if (!m) return;
  var id = decodeURIComponent(m[1]);
  var sections = document.querySelectorAll('body > section, body > header');
  for (var i = 0; i < sections.length; ++i) {
    if (sections[i].id !== id && !sections[i].querySelector('[id="' + id + '"]')) sections[i].style.display = 'none';
  }
  var inner = document.getElementById(id);
  if (inner && inner.parentElement && inner.parentElement.tagName === 'SECTION') {
    var siblings = inner.parentElement.children;
    for (var k = 0; k < siblings.length; ++k) if (siblings[k] !== inner) siblings[k].style.display = 'none';
  }
})();
)js";

/// The 3-D views (three.js r111, THREE global). Each view: the cloud the planner planned on (blue points), its merged
/// hull (grey, translucent) with the grasp's facet (orange) and opposite facet (green), the contacts (red), the true
/// object (wire, dark grey), the table (grid at z_w = 0), and the gripper at the approach point (open, pale) and at
/// the grasp (closed to the planned width). Metres, z up. A view sets data-drawn="1" on its element once drawn.
constexpr const char* kViewer = R"js(
(function () {
  var views = JSON.parse(document.getElementById('view-data').textContent);
  function box(group, size, centre, material) {
    var mesh = new THREE.Mesh(new THREE.BoxGeometry(size[0], size[1], size[2]), material);
    mesh.position.set(centre[0], centre[1], centre[2]);
    group.add(mesh);
  }
  function gripper(g, X, opening, material) {
    var group = new THREE.Group();
    var t = g.jaw_thickness, w = g.jaw_width, d = g.jaw_depth, h = g.housing_height, max = g.max_opening;
    box(group, [t, w, d], [opening / 2 + t / 2, 0, -d / 2], material);
    box(group, [t, w, d], [-opening / 2 - t / 2, 0, -d / 2], material);
    box(group, [max + 2 * t, w, h], [0, 0, -d - h / 2], material);
    var m = new THREE.Matrix4();
    m.set(X[0][0], X[0][1], X[0][2], X[0][3], X[1][0], X[1][1], X[1][2], X[1][3],
          X[2][0], X[2][1], X[2][2], X[2][3], 0, 0, 0, 1);
    group.matrixAutoUpdate = false;
    group.matrix.copy(m);
    return group;
  }
  function facetMesh(polygons, material) {
    var positions = [];
    polygons.forEach(function (p) {
      for (var k = 1; k + 1 < p.length / 3; ++k) {
        positions.push(p[0], p[1], p[2], p[3 * k], p[3 * k + 1], p[3 * k + 2], p[3 * k + 3], p[3 * k + 4], p[3 * k + 5]);
      }
    });
    var geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
    geometry.computeVertexNormals();
    return new THREE.Mesh(geometry, material);
  }
  function edges(polygons, color) {
    var positions = [];
    polygons.forEach(function (p) {
      var n = p.length / 3;
      for (var k = 0; k < n; ++k) {
        var j = (k + 1) % n;
        positions.push(p[3 * k], p[3 * k + 1], p[3 * k + 2], p[3 * j], p[3 * j + 1], p[3 * j + 2]);
      }
    });
    var geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
    return new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: color }));
  }
  views.forEach(function (v) {
    var element = document.getElementById('view-canvas-' + v.trial);
    var width = element.clientWidth || 800, height = 520;
    var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(1);
    renderer.setSize(width, height);
    renderer.setClearColor(0xffffff, 1);
    element.appendChild(renderer.domElement);
    var scene = new THREE.Scene();
    scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    var sun = new THREE.DirectionalLight(0xffffff, 0.6);
    sun.position.set(0.3, -0.4, 1.0);
    scene.add(sun);
    var grid = new THREE.GridHelper(0.4, 20, 0x999999, 0xdddddd);
    grid.rotation.x = Math.PI / 2;
    grid.position.set(v.centre[0], v.centre[1], 0);
    scene.add(grid);
    if (v.points.length > 0) {
      var cloud = new THREE.BufferGeometry();
      cloud.setAttribute('position', new THREE.Float32BufferAttribute(v.points, 3));
      scene.add(new THREE.Points(cloud, new THREE.PointsMaterial({ color: 0x2060c0, size: 0.0015 })));
    }
    if (v.object_vertices.length > 0) {
      var object = new THREE.BufferGeometry();
      object.setAttribute('position', new THREE.Float32BufferAttribute(v.object_vertices, 3));
      object.setIndex(v.object_triangles);
      scene.add(new THREE.LineSegments(new THREE.EdgesGeometry(object, 20),
                                       new THREE.LineBasicMaterial({ color: 0x444444 })));
    }
    var others = [], chosen = [], opposite = [];
    v.facets.forEach(function (p, i) {
      (i === v.grasp_facet ? chosen : i === v.opposite_facet ? opposite : others).push(p);
    });
    scene.add(facetMesh(others, new THREE.MeshLambertMaterial({ color: 0xb0b0b0, transparent: true, opacity: 0.25,
                                                                side: THREE.DoubleSide, depthWrite: false })));
    scene.add(edges(v.facets, 0x888888));
    scene.add(facetMesh(chosen, new THREE.MeshLambertMaterial({ color: 0xff8c00, side: THREE.DoubleSide })));
    scene.add(facetMesh(opposite, new THREE.MeshLambertMaterial({ color: 0x30a040, side: THREE.DoubleSide })));
    v.contacts.forEach(function (c) {
      var dot = new THREE.Mesh(new THREE.SphereGeometry(0.0025, 12, 8), new THREE.MeshBasicMaterial({ color: 0xd01010 }));
      dot.position.set(c[0], c[1], c[2]);
      scene.add(dot);
    });
    if (v.gripper) {
      var g = v.gripper;
      scene.add(gripper(g, g.X_W_approach, g.max_opening,
                        new THREE.MeshLambertMaterial({ color: 0x8080ff, transparent: true, opacity: 0.18, depthWrite: false })));
      scene.add(gripper(g, g.X_WG, g.width, new THREE.MeshLambertMaterial({ color: 0x5050c0, transparent: true, opacity: 0.45,
                                                                            depthWrite: false })));
    }
    var camera = new THREE.PerspectiveCamera(35, width / height, 0.005, 10);
    camera.up.set(0, 0, 1);
    var c = v.centre, r = Math.max(v.radius, 0.05);
    camera.position.set(c[0] + 3.0 * r, c[1] - 4.4 * r, c[2] + 3.4 * r);
    var controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.set(c[0], c[1], c[2]);
    function draw() { renderer.render(scene, camera); }
    controls.addEventListener('change', draw);
    controls.update();
    draw();
    element.setAttribute('data-drawn', '1');
  });
})();
)js";

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out.good()) throw FileError(fmt::format("{}: cannot write", path.string()));
}

}  // namespace

std::string HtmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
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

std::string RawCell(const std::string& html) { return std::string(1, kRawMark) + html; }

HtmlTable::HtmlTable(std::string caption, std::vector<std::string> header)
    : caption_(std::move(caption)), header_(std::move(header)) {}

void HtmlTable::Row(std::vector<std::string> cells, const std::string& css_class) {
  rows_.emplace_back(std::move(cells), css_class);
}

std::string HtmlTable::Html() const {
  auto cell = [](const std::string& text) { return !text.empty() && text[0] == kRawMark ? text.substr(1) : HtmlEscape(text); };
  std::string html = "<table>\n";
  if (!caption_.empty()) html += "<caption>" + cell(caption_) + "</caption>\n";
  html += "<tr>";
  for (const std::string& h : header_) html += "<th>" + cell(h) + "</th>";
  html += "</tr>\n";
  for (const auto& [cells, css] : rows_) {
    html += css.empty() ? "<tr>" : "<tr class=\"" + HtmlEscape(css) + "\">";
    for (const std::string& c : cells) html += "<td>" + cell(c) + "</td>";
    html += "</tr>\n";
  }
  return html + "</table>\n";
}

std::string FindGnuplot() {
  if (const char* env = std::getenv("GRASP_GNUPLOT"); env != nullptr && *env != '\0') return env;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / "gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

std::string RunGnuplot(const std::string& gnuplot, const fs::path& folder, const GnuplotFigure& figure) {
  for (const auto& [name, contents] : figure.data) WriteText(folder / name, contents);
  const fs::path svg = folder / (figure.name + ".svg");
  const fs::path script = folder / (figure.name + ".gp");
  const fs::path log = folder / (figure.name + ".log");
  // Paths in the script are relative: gnuplot runs in `folder` (cd first, in the script itself).
  std::string quoted;
  for (const char c : folder.string()) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  std::string text = fmt::format("cd '{}'\nset terminal svg size {},{} font 'DejaVu Sans,12' background '#ffffff'\n"
                                 "set output '{}'\n",
                                 quoted, figure.width_px, figure.height_px, svg.filename().string());
  text += figure.commands;
  text += "\nunset output\n";
  WriteText(script, text);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string program = gnuplot, script_arg = script.string();
  char* argv[] = {program.data(), script_arg.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw FileError(fmt::format("{}: cannot run gnuplot (Debian: gnuplot-nox)", gnuplot));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  FileReadLimits limits;
  limits.max_bytes = kMaxTextFileBytes;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !fs::exists(svg)) {
    std::string first;
    if (fs::exists(log)) {
      std::stringstream lines(ReadFileBytes(log, "gnuplot log", limits));
      for (std::string line; std::getline(lines, line);) {
        if (line.find_first_not_of(" \t^") != std::string::npos) first = line;  // the message is the last line
      }
    }
    throw FileError(fmt::format("gnuplot failed on {}: {}", script.string(), first.empty() ? "no output" : first));
  }
  std::error_code ec;
  if (fs::file_size(log, ec) == 0) fs::remove(log, ec);  // kept only when gnuplot had something to say
  std::string svg_text = ReadFileBytes(svg, "figure", limits);
  // Inline: the XML prolog and DOCTYPE are not allowed inside HTML.
  if (const std::size_t at = svg_text.find("<svg"); at != std::string::npos) svg_text.erase(0, at);
  return svg_text;
}

ThreeJs LoadThreeJs() {
  const char* env = std::getenv("GRASP_THREE_JS_DIR");
  const fs::path dir = env != nullptr && *env != '\0' ? fs::path(env) : fs::path("/usr/share/javascript/three");
  FileReadLimits limits;
  limits.max_bytes = kMaxTextFileBytes;
  limits.text = true;
  auto read = [&](const fs::path& file) {
    std::error_code ec;
    if (!fs::exists(file, ec)) {
      throw FileError(fmt::format("{}: not found; the 3-D views need three.js (Debian: libjs-three), or give --view none",
                                  file.string()));
    }
    return ReadFileBytes(file, "three.js", limits);
  };
  return {read(dir / "three.min.js"), read(dir / "examples/js/controls/OrbitControls.js")};
}

std::string ReportPageHtml(const ReportPage& page, const std::optional<ThreeJs>& three) {
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                     HtmlEscape(page.title) + "</title>\n<style>" + kStyle + "</style>\n<script>" + kErrorHook +
                     "</script>\n</head>\n<body>\n<header id=\"top\">\n<h1>" + HtmlEscape(page.title) + "</h1>\n" +
                     page.lead_html + "</header>\n";
  for (const auto& [id, body] : page.sections) {
    html += "<section id=\"" + HtmlEscape(id) + "\">\n" + body + "</section>\n";
  }
  html += std::string("<script>") + kOnlyHook + "</script>\n";
  if (!page.views_json.empty() && three) {
    // JSON inside <script type="application/json">: "</" would end the element early.
    std::string json = page.views_json;
    for (std::size_t at = 0; (at = json.find("</", at)) != std::string::npos; at += 3) json.replace(at, 2, "<\\/");
    html += "<script type=\"application/json\" id=\"view-data\">" + json + "</script>\n";
    html += "<script>" + three->three + "\n</script>\n<script>" + three->orbit_controls + "\n</script>\n";
    html += std::string("<script>") + kViewer + "</script>\n";
  }
  return html + "</body>\n</html>\n";
}

}  // namespace grasp::cli
