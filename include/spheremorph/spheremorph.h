// spheremorph.h: the whole public API in one include, stage by stage in pipeline order
// (docs/architecture.md). Including single headers builds faster; this one is for convenience.
#pragma once

// core: the error vocabulary, name tables, progress, plain data and exact predicates
#include "spheremorph/core/errors.h"
#include "spheremorph/core/mesh.h"
#include "spheremorph/core/names.h"
#include "spheremorph/core/predicates.h"
#include "spheremorph/core/progress.h"
#include "spheremorph/core/soup.h"
#include "spheremorph/core/subdivide.h"
// io: reading and writing files
#include "spheremorph/io/io.h"
// prepare: validation, lossless fixes and repairs
#include "spheremorph/prepare/repair.h"
#include "spheremorph/prepare/validate.h"
// sphere: the bijective sphere maps (paper §3)
#include "spheremorph/sphere/certificate.h"
#include "spheremorph/sphere/normalise.h"
#include "spheremorph/sphere/sphere_init.h"
#include "spheremorph/sphere/sphere_map.h"
#include "spheremorph/sphere/sphere_optimise.h"
// features: concavity, feature regions, region graph, feature points (paper §5)
#include "spheremorph/features/correspondence.h"
#include "spheremorph/features/feature_map.h"
#include "spheremorph/features/features.h"
#include "spheremorph/features/geodesic.h"
#include "spheremorph/features/registration.h"
#include "spheremorph/features/remap.h"
// overlay: the merged mesh of two sphere maps (paper §4)
#include "spheremorph/overlay/merged_check.h"
#include "spheremorph/overlay/merged_mesh.h"
#include "spheremorph/overlay/overlay.h"
// morph: the whole morph, interpolation and export
#include "spheremorph/morph/interpolate.h"
#include "spheremorph/morph/morph.h"
#include "spheremorph/morph/morph_export.h"
#include "spheremorph/morph/self_intersections.h"
// report: JSON values of every report
#include "spheremorph/render/image_files.h"
#include "spheremorph/render/render.h"
#include "spheremorph/render/render_input.h"
#include "spheremorph/report/check_json.h"
#include "spheremorph/report/features_json.h"
#include "spheremorph/report/json.h"
#include "spheremorph/report/morph_json.h"
#include "spheremorph/report/sphere_map_json.h"
