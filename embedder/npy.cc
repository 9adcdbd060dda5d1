#include "embedder/npy.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace clrvis {
namespace {

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// the value of 'key' in a .npy header dict, as written by numpy
std::string HeaderField(const std::string& header, const std::string& key) {
  const size_t at = header.find("'" + key + "'");
  if (at == std::string::npos) return {};
  size_t colon = header.find(':', at);
  if (colon == std::string::npos) return {};
  size_t start = header.find_first_not_of(' ', colon + 1);
  if (start == std::string::npos) return {};
  size_t end;
  if (header[start] == '(') {
    end = header.find(')', start);
    return end == std::string::npos ? std::string() : header.substr(start, end - start + 1);
  }
  if (header[start] == '\'') {
    end = header.find('\'', start + 1);
    return end == std::string::npos ? std::string() : header.substr(start + 1, end - start - 1);
  }
  end = header.find_first_of(",}", start);
  return header.substr(start, end - start);
}

}  // namespace

StatusOr<Eigen::MatrixXd> ReadNpy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound("cannot open '" + path + "'");
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0) {
    return InvalidArgument("'" + path + "' is not a .npy file (bad magic)");
  }
  const int major = static_cast<unsigned char>(magic[6]);
  uint32_t header_len = 0;
  if (major == 1) {
    uint16_t len16 = 0;
    in.read(reinterpret_cast<char*>(&len16), 2);
    header_len = len16;
  } else if (major == 2 || major == 3) {
    in.read(reinterpret_cast<char*>(&header_len), 4);
  } else {
    return InvalidArgument("'" + path + "': unsupported .npy version " + std::to_string(major));
  }
  if (!in || header_len > (1u << 20)) return InvalidArgument("'" + path + "': bad .npy header");
  std::string header(header_len, '\0');
  if (!in.read(header.data(), header_len))
    return InvalidArgument("'" + path + "': truncated header");
  const std::string descr = HeaderField(header, "descr");
  const std::string order = HeaderField(header, "fortran_order");
  const std::string shape = HeaderField(header, "shape");
  size_t item = 0;
  if (descr == "<f4")
    item = 4;
  else if (descr == "<f8")
    item = 8;
  else {
    return InvalidArgument("'" + path + "': dtype '" + descr +
                           "' is not supported (expected float32 '<f4' or float64 '<f8')");
  }
  // shape "(N, D)"
  std::vector<long long> dims;
  {
    std::string inner = shape.size() >= 2 ? shape.substr(1, shape.size() - 2) : "";
    std::stringstream ss(inner);
    std::string part;
    while (std::getline(ss, part, ',')) {
      if (part.find_first_not_of(' ') == std::string::npos) continue;
      try {
        dims.push_back(std::stoll(part));
      } catch (...) {
        return InvalidArgument("'" + path + "': bad shape " + shape);
      }
    }
  }
  if (dims.size() != 2 || dims[0] < 1 || dims[1] < 1) {
    return InvalidArgument("'" + path +
                           "': expected a 2-D array (points x dimensions), got shape " + shape);
  }
  const long long rows = dims[0], cols = dims[1];
  if (rows > (1LL << 26) || cols > (1LL << 20) || rows * cols > (1LL << 31)) {
    return InvalidArgument("'" + path + "': array of shape " + shape + " is too large");
  }
  // the data the shape asks for must be in the file before anything of its size is allocated
  const uint64_t need = static_cast<uint64_t>(rows * cols) * item;
  const std::streamoff data_start = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff file_end = in.tellg();
  if (data_start < 0 || file_end < data_start ||
      static_cast<uint64_t>(file_end - data_start) < need) {
    return InvalidArgument("'" + path + "': data shorter than shape " + shape + " says (" +
                           std::to_string(need) + " bytes needed, " +
                           std::to_string(file_end > data_start ? file_end - data_start : 0) +
                           " there)");
  }
  in.seekg(data_start);
  std::vector<char> raw(static_cast<size_t>(need));
  if (!in.read(raw.data(), static_cast<std::streamsize>(raw.size()))) {
    return InvalidArgument("'" + path + "': cannot read its data");
  }
  Eigen::MatrixXd m(rows, cols);
  const bool fortran = order == "True";
  for (long long k = 0; k < rows * cols; ++k) {
    double v;
    if (item == 4) {
      float f;
      std::memcpy(&f, raw.data() + k * 4, 4);
      v = f;
    } else {
      std::memcpy(&v, raw.data() + k * 8, 8);
    }
    if (fortran)
      m(k % rows, k / rows) = v;
    else
      m(k / cols, k % cols) = v;
  }
  return m;
}

Status WriteNpy(const std::string& path, const Eigen::MatrixXd& m, bool float64) {
  std::string header = std::string("{'descr': '") + (float64 ? "<f8" : "<f4") +
                       "', 'fortran_order': False, 'shape': (" + std::to_string(m.rows()) + ", " +
                       std::to_string(m.cols()) + "), }";
  // pad so that magic + length + header is a multiple of 64, ending in '\n'
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::ofstream out(path, std::ios::binary);
  if (!out) return IoError("cannot write '" + path + "'");
  out.write("\x93NUMPY\x01\x00", 8);
  const uint16_t len = static_cast<uint16_t>(header.size());
  out.write(reinterpret_cast<const char*>(&len), 2);
  out << header;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (float64) {
        const double v = m(i, j);
        out.write(reinterpret_cast<const char*>(&v), 8);
      } else {
        const float v = static_cast<float>(m(i, j));
        out.write(reinterpret_cast<const char*>(&v), 4);
      }
    }
  }
  if (!out) return IoError("cannot write '" + path + "'");
  return Status::Ok();
}

StatusOr<Eigen::MatrixXd> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) return NotFound("cannot open '" + path + "'");
  std::vector<std::vector<double>> rows;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    bool numeric = true;
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() ||
          cell.find_first_not_of(" \t\r", end - cell.c_str()) != std::string::npos) {
        numeric = false;
        break;
      }
      row.push_back(v);
    }
    if (!numeric) {
      if (rows.empty() && line_no == 1) continue;  // a header line
      return InvalidArgument(path + ":" + std::to_string(line_no) + ": not a row of numbers");
    }
    if (!rows.empty() && row.size() != rows[0].size()) {
      return InvalidArgument(path + ":" + std::to_string(line_no) + ": " +
                             std::to_string(row.size()) + " columns, the first row has " +
                             std::to_string(rows[0].size()));
    }
    rows.push_back(std::move(row));
  }
  if (rows.empty()) return InvalidArgument("'" + path + "' holds no rows of numbers");
  Eigen::MatrixXd m(rows.size(), rows[0].size());
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < rows[0].size(); ++j) m(i, j) = rows[i][j];
  return m;
}

Status WriteCsv(const std::string& path, const Eigen::MatrixXd& m) {
  std::ofstream out(path);
  if (!out) return IoError("cannot write '" + path + "'");
  out.precision(9);
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out << (j ? "," : "") << m(i, j);
    out << "\n";
  }
  if (!out) return IoError("cannot write '" + path + "'");
  return Status::Ok();
}

StatusOr<Eigen::MatrixXd> ReadMatrix(const std::string& path) {
  return EndsWith(path, ".npy") ? ReadNpy(path) : ReadCsv(path);
}

Status WriteMatrix(const std::string& path, const Eigen::MatrixXd& m, bool float64) {
  return EndsWith(path, ".npy") ? WriteNpy(path, m, float64) : WriteCsv(path, m);
}

}  // namespace clrvis
