// placeholder: being written
#include "detail/readers.h"

namespace spheremorph::detail {
std::string encode_obj(const Mesh&) { throw Error(ErrorCode::Internal, "not written yet"); }
std::string encode_off(const Mesh&) { throw Error(ErrorCode::Internal, "not written yet"); }
std::string encode_ply(const Mesh&) { throw Error(ErrorCode::Internal, "not written yet"); }
std::string encode_stl(const Mesh&) { throw Error(ErrorCode::Internal, "not written yet"); }
}  // namespace spheremorph::detail
