#include "core/io/mat_reader.h"

#include <matio.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

namespace jw::io {

namespace {

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};

std::size_t elementCount(const matvar_t* v) {
  std::size_t n = 1;
  for (int i = 0; i < v->rank; ++i) n *= v->dims[i];
  return n;
}

bool isVector(const matvar_t* v) {
  int non_single = 0;
  for (int i = 0; i < v->rank; ++i)
    if (v->dims[i] != 1) ++non_single;
  return non_single <= 1;
}

template <class T>
void copyAs(const matvar_t* v, std::vector<double>& out) {
  const T* p = static_cast<const T*>(v->data);
  out.assign(p, p + elementCount(v));
}

bool toDoubles(const matvar_t* v, std::vector<double>& out) {
  if (v->isComplex || !v->data) return false;
  switch (v->class_type) {
    case MAT_C_DOUBLE: copyAs<double>(v, out); return true;
    case MAT_C_SINGLE: copyAs<float>(v, out); return true;
    case MAT_C_INT8: copyAs<std::int8_t>(v, out); return true;
    case MAT_C_UINT8: copyAs<std::uint8_t>(v, out); return true;
    case MAT_C_INT16: copyAs<std::int16_t>(v, out); return true;
    case MAT_C_UINT16: copyAs<std::uint16_t>(v, out); return true;
    case MAT_C_INT32: copyAs<std::int32_t>(v, out); return true;
    case MAT_C_UINT32: copyAs<std::uint32_t>(v, out); return true;
    default: return false;
  }
}

std::string charText(const matvar_t* v) {
  if (v->class_type != MAT_C_CHAR || !v->data) return {};
  const std::size_t n = elementCount(v);
  std::string s;
  if (v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16) {
    const auto* p = static_cast<const std::uint16_t*>(v->data);
    for (std::size_t i = 0; i < n; ++i) s += p[i] < 128 ? static_cast<char>(p[i]) : '?';
  } else {
    s.assign(static_cast<const char*>(v->data), n);
  }
  return s;
}

struct MatLocator : CellLocator {
  std::pair<std::size_t, std::size_t> locate(std::size_t row, std::size_t col) const override {
    return {row + 1, col + 1};
  }
};

}  // namespace

bool looksLikeMatFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[128] = {};
  in.read(head, sizeof head);
  const std::string h(head, static_cast<std::size_t>(in.gcount()));
  return h.rfind("MATLAB 5.0 MAT-file", 0) == 0 || h.rfind("MATLAB 7.3 MAT-file", 0) == 0 ||
         h.rfind("\x89HDF", 0) == 0;
}

RigRecording readMatFile(const std::string& path, const ReadOptions& options) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw ParseError(path, 0, 0, "cannot read the file: " + ec.message());
  if (size == 0) throw ParseError(path, 1, 1, "empty file");
  if (size > options.max_file_bytes)
    throw ParseError(path, 0, 0, "file of " + std::to_string(size) + " bytes exceeds the memory limit");
  std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw ParseError(path, 0, 0, "not a readable MATLAB .mat file");
  std::vector<std::pair<std::string, std::string>> metadata;
  std::vector<RawColumn> columns;
  std::size_t var_no = 0;
  while (true) {
    std::unique_ptr<matvar_t, VarFreer> v(Mat_VarReadNext(mat.get()));
    if (!v) break;
    ++var_no;
    const std::string name = v->name ? v->name : "";
    if (v->class_type == MAT_C_CHAR) {
      metadata.emplace_back(name, charText(v.get()));
      continue;
    }
    if (v->class_type == MAT_C_STRUCT && name == "metadata") {
      const unsigned nf = Mat_VarGetNumberOfFields(v.get());
      char* const* fields = Mat_VarGetStructFieldnames(v.get());
      for (unsigned f = 0; f < nf; ++f) {
        const matvar_t* fv = Mat_VarGetStructFieldByIndex(v.get(), f, 0);
        if (!fv) continue;
        std::vector<double> num;
        if (fv->class_type == MAT_C_CHAR)
          metadata.emplace_back(fields[f], charText(fv));
        else if (toDoubles(fv, num) && num.size() == 1)
          metadata.emplace_back(fields[f], std::to_string(num[0]));
      }
      continue;
    }
    RawColumn col;
    col.header = name;
    col.header_line = 0;
    col.header_column = var_no;
    if (!toDoubles(v.get(), col.values)) continue;  // cells, sparse, complex: not channels
    if (col.values.size() == 1 && !isVector(v.get())) continue;
    if (!isVector(v.get()))
      throw ParseError(path, 0, var_no, "variable '" + name + "' is a matrix, expected a vector");
    if (col.values.size() == 1) {  // a scalar is metadata (sample_rate_hz = 5000)
      metadata.emplace_back(name, std::to_string(col.values[0]));
      continue;
    }
    for (std::size_t i = 0; i < col.values.size(); ++i)
      if (!std::isfinite(col.values[i]))
        throw ParseError(path, i + 1, var_no, "NaN or infinite value in variable '" + name + "'");
    if (!columns.empty() && col.values.size() != columns.front().values.size())
      throw ParseError(path, 0, var_no,
                       "variable '" + name + "' has " + std::to_string(col.values.size()) + " elements, '" +
                           columns.front().header + "' has " + std::to_string(columns.front().values.size()));
    columns.push_back(std::move(col));
    if (options.progress && !options.progress(0.5)) throw Cancelled();
  }
  if (columns.empty()) throw ParseError(path, 0, 0, "no numeric vector variables in the .mat file");
  RigRecording rec = buildRigRecording(path, std::move(metadata), std::move(columns), MatLocator{});
  rec.format = "MATLAB .mat";
  return rec;
}

}  // namespace jw::io
