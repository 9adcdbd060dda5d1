// Reading and writing 2-D float arrays as NumPy .npy (format 1.0-3.0; dtype <f4 or <f8; C or
// Fortran order) or as CSV (comma-separated numbers, one row per line, an optional header line
// of non-numbers). Errors name the file and what is wrong. Pure functions.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "core/status.h"

namespace clrvis {

// By extension: ".npy" is NumPy, anything else CSV.
StatusOr<Eigen::MatrixXd> ReadMatrix(const std::string& path);
// float32 .npy unless `float64`; CSV with 9 significant digits.
Status WriteMatrix(const std::string& path, const Eigen::MatrixXd& m, bool float64 = false);

StatusOr<Eigen::MatrixXd> ReadNpy(const std::string& path);
Status WriteNpy(const std::string& path, const Eigen::MatrixXd& m, bool float64);
StatusOr<Eigen::MatrixXd> ReadCsv(const std::string& path);
Status WriteCsv(const std::string& path, const Eigen::MatrixXd& m);

}  // namespace clrvis
