#include "camimu/report/write_results.hpp"

#include <future>
#include <string>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/report/calibration_yaml.hpp"
#include "camimu/report/exports.hpp"
#include "camimu/report/html_report.hpp"
#include "camimu/report/output_dir.hpp"

namespace camimu {

const std::vector<std::string>& export_formats() {
  return known_export_formats();  // kalibr, openvins, vins-fusion, basalt, orbslam3, json (report/exports.hpp)
}

void check_export_formats(const std::vector<std::string>& formats) {
  for (const auto& f : formats) {
    bool known = false;
    for (const auto& k : export_formats()) known = known || k == f;
    if (!known) {
      std::string list;
      for (const auto& k : export_formats()) list += (list.empty() ? "" : ", ") + k;
      throw UsageError("unknown export format '" + f + "' (available: " + list + ")");
    }
  }
}

std::vector<std::string> write_results(const CalibrationResult& result, const OutputRequest& req) {
  check_export_formats(req.exports);
  CalibrationResult r_copy;
  if (!req.timings) {
    r_copy = result;
    r_copy.solver.timings_recorded = false;
    r_copy.solver.time_s = 0;
    r_copy.solver.stage_times_s.clear();
  }
  const CalibrationResult& r = req.timings ? result : r_copy;
  StagedOutputDir out(req.output_dir);
  std::vector<std::string> files;
  auto put = [&](const std::string& name, const std::string& text) {
    out.write(name, text);
    files.push_back(name);
  };
  // report.html is the largest text (MH_01: 1.1 MB, half of the write): it is built on a thread
  // of its own while the YAML and CSV are written; both only read r.
  std::future<std::string> report;
  if (req.report) report = std::async(std::launch::async, log::carry([&r] { return report_html(r); }));
  put("calibration.yaml", calibration_yaml(r));
  put("camchain-imucam.yaml", camchain_imucam_yaml(r));
  if (req.residuals_csv) put("residuals.csv", residuals_csv(r));
  if (req.report) put("report.html", report.get());
  for (const auto& format : req.exports)
    for (const auto& [name, text] : export_files(r, format)) {
      bool written = false;  // camchain-imucam.yaml (kalibr) is always written; a repeated --export too
      for (const auto& f : files) written = written || f == name;
      if (!written) put(name, text);
    }
  out.commit();
  return files;
}

}  // namespace camimu
