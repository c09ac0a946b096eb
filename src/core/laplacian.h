// laplacian.h: sparse Laplace operators of a triangle mesh, and its edge list.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <vector>

namespace spheremorph::detail {

using SparseMatrix = Eigen::SparseMatrix<double>;

/// Each undirected edge once, as (i, j) with i < j, sorted.
std::vector<std::array<int, 2>> unique_edges(const Eigen::MatrixX3i& F);

/// The uniform graph Laplacian of the mesh's edges: L(i,i) = degree, L(i,j) = -1 per edge.
/// Symmetric positive semidefinite, #V x #V.
SparseMatrix uniform_laplacian(const Eigen::MatrixX3i& F, std::int64_t vertex_count);

/// The cotangent Laplacian: L(i,j) = -(cot α + cot β) / 2 over the two angles opposite edge ij,
/// L(i,i) = -Σ_j L(i,j). Symmetric positive semidefinite when every weight is positive.
SparseMatrix cotangent_laplacian(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

}  // namespace spheremorph::detail
