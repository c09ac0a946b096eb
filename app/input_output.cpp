// Reading the input and writing the result, shared by repair and convert.
#include "commands.h"
#include "describe.h"
#include "exit_codes.h"
#include "report_file.h"
#include "spheremorph/io/io.h"
#include "spheremorph/io/output_files.h"

namespace spheremorph::cli {

bool read_input(const std::string& path, const ReadOptions& read, const Log& log,
                PolygonSoup& soup) {
  try {
    soup = read_soup(path, read);
    return true;
  } catch (const Error& e) {
    log.error(e.what());
    return false;
  }
}

int write_result(const std::string& path, const PrepareResult& prepared, Format format,
                 const Log& log) {
  return write_result_and_report(path, prepared, format, log, "", Json(nullptr));
}

int write_result_and_report(const std::string& path, const PrepareResult& prepared, Format format,
                            const Log& log, const std::string& report_path, const Json& report) {
  try {
    StagedOutputs out;
    stage_mesh(out, path, to_mesh(prepared.soup), format);
    if (!report_path.empty()) out.stage(report_path, report_text(report));
    out.commit();
  } catch (const Error& e) {
    log.error(e.what());
    return e.code() == ErrorCode::Internal ? kInternal : kWriteFailed;
  }
  log.info("wrote " + path + ": " + describe_counts(prepared.after));
  return kOk;
}

}  // namespace spheremorph::cli
