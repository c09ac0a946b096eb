// Reading the input and writing the result, shared by repair and convert.
#include "commands.h"
#include "describe.h"
#include "exit_codes.h"
#include "spheremorph/io/io.h"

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
  try {
    write_mesh(path, to_mesh(prepared.soup), format);
  } catch (const Error& e) {
    log.error(e.what());
    return e.code() == ErrorCode::Internal ? kInternal : kWriteFailed;
  }
  log.info("wrote " + path + ": " + describe_counts(prepared.after));
  return kOk;
}

}  // namespace spheremorph::cli
