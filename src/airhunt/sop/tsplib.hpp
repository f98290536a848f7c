#pragma once
/// @file
/// TSPLIB95 `.sop` files (TYPE: SOP, EDGE_WEIGHT_TYPE: EXPLICIT, EDGE_WEIGHT_FORMAT: FULL_MATRIX).
///
/// Format (see shared/data/sop/README.md): `KEY: value` header lines (NAME, TYPE, COMMENT,
/// DIMENSION, EDGE_WEIGHT_TYPE, EDGE_WEIGHT_FORMAT), then `EDGE_WEIGHT_SECTION`, then a token that
/// repeats the dimension, then n*n numbers in row-major order, then `EOF`. Entry C[i][j] = -1 means
/// node j must be visited before node i. The matrix is read by whitespace tokens (rows need not be
/// one per line), but every error names the file and the line of the offending token.
///
/// Decisions where the format is loose: the trailing `EOF` is optional (a file that ends right after
/// the n*n numbers is accepted), but anything after `EOF`, or any extra token instead of it, is an
/// error; NAME and COMMENT are optional, the other four keys are required and must appear once;
/// unknown keys are errors; numbers may be integers or decimals (so double costs round-trip),
/// negative values other than -1 are errors; DIMENSION must lie in [1, 5000] (memory guard).

#include <string>

#include "airhunt/core/status.hpp"
#include "airhunt/sop/problem.hpp"

namespace airhunt::sop {

/// Parses `.sop` text. `source_name` (normally the file name) prefixes every error message:
/// "sop file 'x.sop' line 7: ...". Errors are ParseError.
Result<SopProblem> ParseSop(const std::string& text, const std::string& source_name);

/// Reads and parses a `.sop` file (NotFound / IoError when it cannot be read).
Result<SopProblem> ReadSopFile(const std::string& path);

/// Writes the problem in TSPLIB SOP format. Every closed precedence (implicit start/end ones
/// included) is written as -1, other entries as their cost (integers without a decimal point, other
/// values with 17 significant digits, so ParseSop gives back the same costs). Requires a feasible
/// problem (the closure of a cyclic relation is not defined); throws std::invalid_argument otherwise.
[[nodiscard]] std::string WriteSop(const SopProblem& problem);

/// Writes WriteSop(problem) to `path`.
Status WriteSopFile(const SopProblem& problem, const std::string& path);

/// A number formatted without noise: integral values as integers ("2125"), others with %.17g.
[[nodiscard]] std::string FormatCost(double value);

}  // namespace airhunt::sop
