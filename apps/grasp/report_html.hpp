#pragma once
// The building blocks of `grasp report`'s page (docs/experiments.md): HTML
// text and tables, figures drawn by gnuplot (Debian's gnuplot-nox: its svg
// terminal), and the one self-contained page with three.js (Debian's
// libjs-three, r111) inlined for the 3-D views. Nothing here knows trials.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace grasp::cli {

/// `text` with & < > " ' as HTML entities.
std::string HtmlEscape(std::string_view text);

/// A table of text cells (escaped when written); a cell starting with "\x01" is HTML already (the mark is dropped).
class HtmlTable {
 public:
  HtmlTable(std::string caption, std::vector<std::string> header);
  void Row(std::vector<std::string> cells, const std::string& css_class = "");
  [[nodiscard]] bool empty() const { return rows_.empty(); }
  [[nodiscard]] std::string Html() const;

 private:
  std::string caption_;
  std::vector<std::string> header_;
  std::vector<std::pair<std::vector<std::string>, std::string>> rows_;
};
/// A cell that is HTML already.
std::string RawCell(const std::string& html);

/// One figure for gnuplot: its commands (after the terminal and output lines, which Gnuplot writes) and the data
/// files they read by name ('NAME.dat' in the same folder).
struct GnuplotFigure {
  std::string name;  ///< file stem: figures/NAME.svg
  int width_px = 900, height_px = 420;
  std::string commands;
  std::vector<std::pair<std::string, std::string>> data;  ///< file name, contents
};
/// The gnuplot program found on PATH (GRASP_GNUPLOT overrides), or empty.
std::string FindGnuplot();
/// Runs gnuplot on the figure in `folder` (its script and data files are written there) and returns the SVG's
/// text; throws FileError with gnuplot's first error line when it fails.
std::string RunGnuplot(const std::string& gnuplot, const std::filesystem::path& folder, const GnuplotFigure& figure);

/// Where libjs-three's three.min.js and OrbitControls.js are (GRASP_THREE_JS_DIR overrides
/// /usr/share/javascript/three); throws FileError naming the file and the Debian package when missing.
struct ThreeJs {
  std::string three;
  std::string orbit_controls;
};
ThreeJs LoadThreeJs();

struct ReportPage {
  std::string title;
  /// Under the title: what the run is.
  std::string lead_html;
  /// In order; each becomes <section id=ID> (the page shows only one with ?only=ID).
  std::vector<std::pair<std::string, std::string>> sections;
  /// The 3-D views' data (a JSON array, see report_html.cpp's viewer); empty: no views, no three.js.
  std::string views_json;
};
/// The whole page: one file, no external reference (styles, scripts and figures inline).
std::string ReportPageHtml(const ReportPage& page, const std::optional<ThreeJs>& three);

}  // namespace grasp::cli
