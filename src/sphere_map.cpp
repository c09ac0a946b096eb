// sphere_map.cpp: placeholder.
#include "spheremorph/errors.h"
#include "spheremorph/sphere_map.h"
namespace spheremorph {
const char* sphere_init_name(SphereInit i) { return i == SphereInit::Laplace ? "laplace" : i == SphereInit::Thermal ? "thermal" : "tutte"; }
std::optional<SphereInit> parse_sphere_init(std::string_view n) { if (n == "laplace") return SphereInit::Laplace; if (n == "thermal") return SphereInit::Thermal; if (n == "tutte") return SphereInit::Tutte; return std::nullopt; }
const char* sphere_objective_name(SphereObjective o) { return o == SphereObjective::Paper ? "paper" : "area"; }
std::optional<SphereObjective> parse_sphere_objective(std::string_view n) { if (n == "paper") return SphereObjective::Paper; if (n == "area") return SphereObjective::Area; return std::nullopt; }
SphereMap map_to_sphere(const Mesh&, const SphereMapOptions&) { throw Error(ErrorCode::Internal, "map: not yet"); }
}
