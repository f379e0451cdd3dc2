// Assembles the self-contained report page: the embedded viewer template (tools/report/) with the
// CSS, the JavaScript and the data inlined. Nothing refers to another file or to the network.
#include "swarmnav/tools/report.hpp"
#include "swarmnav/tools/report_assets.hpp"

#include <fstream>
#include <stdexcept>

namespace swarmnav::tools::report {
namespace fs = std::filesystem;
namespace {

void replace_once(std::string& page, const std::string& marker, const std::string& text) {
  const auto pos = page.find(marker);
  if (pos == std::string::npos || page.find(marker, pos + 1) != std::string::npos)
    throw std::logic_error("report template: marker " + marker + " must appear exactly once");
  page.replace(pos, marker.size(), text);
}

}  // namespace

std::string render_html(const nlohmann::json& data) {
  std::string json = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  // '<' only occurs inside JSON strings, where \u003c means the same: the data can then never
  // close its <script> element nor open a comment.
  std::string safe;
  safe.reserve(json.size());
  for (char c : json) safe += c == '<' ? std::string("\\u003c") : std::string(1, c);
  const std::string js = assets::k_viewer_js, css = assets::k_viewer_css;
  if (js.find("</script") != std::string::npos || css.find("</style") != std::string::npos)
    throw std::logic_error("report template: viewer.js/viewer.css must not contain a closing tag");
  std::string page = assets::k_viewer_html;
  // Code first, data last: the data may contain the text of a marker, the code does not.
  replace_once(page, "/*@@CSS@@*/", css);
  replace_once(page, "/*@@JS@@*/", js);
  replace_once(page, "@@DATA@@", safe);
  return page;
}

std::string report_html(const fs::path& dir, const ReportLimits& limits, std::vector<std::string>* warnings) {
  if (detect_folder(dir) == FolderKind::Run) {
    const RunData run = load_run(dir);
    if (warnings) warnings->insert(warnings->end(), run.warnings.begin(), run.warnings.end());
    nlohmann::json data = run_report_data(run, limits);
    data["title"] = fs::weakly_canonical(dir).filename().string();
    return render_html(data);
  }
  nlohmann::json data = study_report_data(dir);
  data["title"] = fs::weakly_canonical(dir).filename().string();
  return render_html(data);
}

void write_file(const fs::path& file, const std::string& page) {
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  std::ofstream os(file, std::ios::binary | std::ios::trunc);
  if (!os) throw std::runtime_error(file.string() + ": cannot write");
  os << page;
  os.close();
  if (!os) throw std::runtime_error(file.string() + ": write failed");
}

fs::path write_report(const fs::path& dir, const std::optional<fs::path>& out, const ReportLimits& limits,
                      std::vector<std::string>* warnings) {
  const fs::path file = out ? *out : dir / "report.html";
  write_file(file, report_html(dir, limits, warnings));
  return file;
}

}  // namespace swarmnav::tools::report
