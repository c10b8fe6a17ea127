#include "pipeline/batch_report.h"

#include "pipeline/batch.h"

#include "core/errors.h"
#include "core/io/file_bytes.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace fx::pipeline {

namespace fs = std::filesystem;

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// A small SVG bar chart of `values` in `bins` equal bins over [lo, hi].
std::string histogram_svg(const std::vector<double>& values, const std::string& title, const std::string& unit) {
  const int bins = 12, w = 360, h = 120, pad = 24;
  std::ostringstream svg;
  svg << "<figure><figcaption>" << escape(title) << " (" << values.size() << " targets)</figcaption>";
  if (values.empty()) return svg.str() + "<p>no values</p></figure>";
  const double lo = *std::min_element(values.begin(), values.end());
  double hi = *std::max_element(values.begin(), values.end());
  if (hi <= lo) hi = lo + 1e-9;
  std::vector<int> count(bins, 0);
  for (double v : values) ++count[std::min(bins - 1, static_cast<int>((v - lo) / (hi - lo) * bins))];
  const int most = *std::max_element(count.begin(), count.end());
  svg << "<svg class=\"hist\" width=\"" << w << "\" height=\"" << h + pad << "\">";
  const double bw = static_cast<double>(w) / bins;
  for (int b = 0; b < bins; ++b) {
    const double bh = most ? static_cast<double>(count[b]) / most * h : 0;
    svg << "<rect x=\"" << fixed(b * bw + 1, 1) << "\" y=\"" << fixed(h - bh, 1) << "\" width=\"" << fixed(bw - 2, 1)
        << "\" height=\"" << fixed(bh, 1) << "\"><title>" << count[b] << " in [" << fixed(lo + b * (hi - lo) / bins, 4)
        << ", " << fixed(lo + (b + 1) * (hi - lo) / bins, 4) << ")</title></rect>";
  }
  svg << "<text x=\"0\" y=\"" << h + 16 << "\">" << fixed(lo, 4) << "</text><text x=\"" << w << "\" y=\"" << h + 16
      << "\" text-anchor=\"end\">" << fixed(hi, 4) << " " << escape(unit) << "</text></svg></figure>";
  return svg.str();
}

int status_rank(TargetStatus s) {
  switch (s) {
    case TargetStatus::Failed: return 0;
    case TargetStatus::Flagged: return 1;
    case TargetStatus::Done: return 2;
    case TargetStatus::Skipped: return 3;
  }
  return 4;
}

const char* kReportStyle = R"(
body { font: 14px/1.4 system-ui, sans-serif; margin: 1.5em; color: #222; }
table { border-collapse: collapse; } th, td { border-bottom: 1px solid #ddd; padding: 4px 8px; text-align: left; vertical-align: middle; }
th { cursor: pointer; background: #f3f3f3; user-select: none; } th:hover { background: #e6e6e6; }
tr.failed { background: #fde8e8; } tr.flagged { background: #fff6dc; }
td.num { text-align: right; font-variant-numeric: tabular-nums; } img.thumb { width: 220px; display: block; }
.hist rect { fill: #4a7bd0; } .hist text { font-size: 11px; fill: #555; } figure { display: inline-block; margin: 0 2em 1em 0; }
.totals span { margin-right: 1.5em; }
)";

// Sorts the table by a column on click (numbers numerically, blanks last).
const char* kReportScript = R"(
document.querySelectorAll('#targets th').forEach((th, col) => {
  let ascending = true;
  th.addEventListener('click', () => {
    const body = document.querySelector('#targets tbody');
    const rows = Array.from(body.rows);
    const key = r => r.cells[col].dataset.sort ?? r.cells[col].textContent;
    rows.sort((a, b) => {
      const x = key(a), y = key(b), nx = parseFloat(x), ny = parseFloat(y);
      const c = (!isNaN(nx) && !isNaN(ny)) ? nx - ny : x.localeCompare(y);
      return ascending ? c : -c;
    });
    ascending = !ascending;
    rows.forEach(r => body.appendChild(r));
  });
});
document.title = 'facexfer batch report: ' + document.querySelectorAll('#targets tbody tr').length + ' targets';
)";

}  // namespace

extern const char* const kViewerHtml;

namespace {

// three.js next to the report (no network: the classic-script builds work from file://) and the
// viewer page; a note instead when Debian's libjs-three is not there.
ReportResult copy_viewer(const std::string& out_dir, const ReportParams& params) {
  ReportResult rr;
  const fs::path three(params.three_js_dir);
  const std::vector<std::pair<fs::path, std::string>> scripts = {
      {three / "three.min.js", "three.min.js"},
      {three / "examples/js/loaders/GLTFLoader.js", "GLTFLoader.js"},
      {three / "examples/js/controls/OrbitControls.js", "OrbitControls.js"}};
  rr.viewer = std::all_of(scripts.begin(), scripts.end(), [](const auto& s) { return fs::is_regular_file(s.first); });
  if (rr.viewer) {
    fs::create_directories(fs::path(out_dir) / "three");
    for (const auto& [from, name] : scripts)
      write_file_atomic((fs::path(out_dir) / "three" / name).string(), read_file_bytes(from.string()));
    write_file_atomic((fs::path(out_dir) / "viewer.html").string(), kViewerHtml);
  } else {
    rr.note = "three.js not found in " + params.three_js_dir + " (Debian package libjs-three): no 3D viewer";
  }
  return rr;
}

// The totals line and the histograms of the targets that did not fail.
void write_head(std::ostringstream& html, const BatchResult& result, const std::vector<const TargetOutcome*>& rows,
                const ReportResult& rr) {
  std::vector<double> distance, confidence;
  for (const TargetOutcome* o : rows) {
    if (o->status == TargetStatus::Failed) continue;
    distance.push_back(o->surface_distance_mean_iod);
    if (o->landmark_confidence >= 0) confidence.push_back(o->landmark_confidence);
  }
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>facexfer batch report</title><style>"
       << kReportStyle << "</style></head><body>\n<h1>facexfer batch report</h1>\n<p class=\"totals\">"
       << "<span>" << result.outcomes.size() << " targets</span><span>" << result.count(TargetStatus::Done)
       << " done</span><span>" << result.count(TargetStatus::Flagged) << " flagged for review</span><span>"
       << result.count(TargetStatus::Skipped) << " skipped (complete earlier)</span><span>"
       << result.count(TargetStatus::Failed) << " failed</span><span>" << fixed(result.seconds, 1) << " s</span></p>\n";
  if (!rr.viewer) html << "<p><b>" << escape(rr.note) << "</b></p>\n";
  html << histogram_svg(distance, "mean distance of the covered skin to the target", "IOD")
       << histogram_svg(confidence, "landmark confidence (mean over the named points)", "") << "\n";
}

// One table row: thumbnail, name, status, reason, metrics (sortable), links to the files.
void write_row(std::ostringstream& html, const TargetOutcome& o, const std::string& out_dir, bool viewer) {
  const std::string n = escape(o.target.name);
  const bool ok = o.status != TargetStatus::Failed;
  const bool has_preview = ok && fs::exists(fs::path(out_dir) / o.target.name / "preview.png");
  html << "<tr class=\"" << to_string(o.status) << "\"><td data-sort=\"" << n << "\">";
  if (has_preview)
    html << "<a href=\"" << n << "/preview.png\"><img class=\"thumb\" src=\"" << n << "/preview.png\" alt=\"" << n
         << "\"></a>";
  html << "</td><td>" << n << "</td><td data-sort=\"" << status_rank(o.status) << "\">" << to_string(o.status) << "</td>";
  html << "<td class=\"num\" data-sort=\"" << (o.status == TargetStatus::Failed ? "1e300" : fixed(o.severity, 9)) << "\">"
       << (o.severity > 0 ? fixed(o.severity, 2) : "") << "</td><td>" << escape(o.reason) << "</td><td>"
       << escape(o.landmarks_source) << "</td>";
  auto num = [&](double v, int digits, bool show) {
    html << "<td class=\"num\" data-sort=\"" << (show ? fixed(v, 9) : std::string("")) << "\">"
         << (show ? fixed(v, digits) : "") << "</td>";
  };
  num(o.landmark_confidence, 2, ok && o.landmark_confidence >= 0);
  num(o.coverage, 3, ok);
  num(o.surface_distance_mean_iod, 4, ok);
  num(o.on_surface, 3, ok);
  num(o.visible_inside_out_per_10k, 1, ok);
  num(o.landmark_residual_median_iod, 4, ok);
  num(o.folded_triangles, 0, ok);
  num(o.inside_out_triangles, 0, ok);
  num(o.seconds, 1, true);
  html << "<td>";
  if (ok) {
    // The files this batch's --outputs chose.
    const fs::path folder = fs::path(out_dir) / o.target.name;
    for (const std::string& file : std::array<std::string, 3>{"neutral.obj", "neutral.ply", o.target.name + ".glb"})
      if (fs::exists(folder / file)) html << "<a href=\"" << n << "/" << escape(file) << "\">" << escape(file) << "</a> · ";
    html << "<a href=\"" << n << "/report.json\">report</a>";
    if (viewer) html << " · <a href=\"viewer.html?target=" << n << "\">3D viewer</a>";
  } else {
    html << "<span title=\"" << escape(o.target.mesh) << "\">" << escape(fs::path(o.target.mesh).filename().string())
         << "</span>";
  }
  html << "</td></tr>\n";
}

}  // namespace

ReportResult write_batch_report(const BatchResult& result, const std::string& out_dir, const ReportParams& params,
                                const std::string& stem) {
  ReportResult rr = copy_viewer(out_dir, params);
  const std::vector<const TargetOutcome*> rows = by_severity(result.outcomes);
  std::ostringstream html;
  write_head(html, result, rows, rr);
  html << "<table id=\"targets\"><thead><tr><th>preview</th><th>target</th><th>status</th><th>severity</th><th>reason</th>"
          "<th>landmarks</th><th>confidence</th><th>coverage</th><th>surface distance (IOD, covered skin)</th>"
          "<th>on target (covered skin)</th><th>visible inside-out (per 10k px)</th><th>landmark residual (IOD)</th>"
          "<th>folds</th><th>inside-out triangles</th><th>seconds</th><th>files</th></tr></thead><tbody>\n";
  for (const TargetOutcome* o : rows) write_row(html, *o, out_dir, rr.viewer);
  html << "</tbody></table>\n<script>" << kReportScript << "</script>\n</body></html>\n";
  write_file_atomic((fs::path(out_dir) / (stem + ".html")).string(), html.str());
  return rr;
}

}  // namespace fx::pipeline
