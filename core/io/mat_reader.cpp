#include "core/io/mat_reader.h"

#include <matio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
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

// Bytes a variable's data would take once read, from its header only; SIZE_MAX
// if the dimensions overflow. Cells and structs count their elements too.
std::size_t declaredBytes(matvar_t* v) {
  std::size_t n = 1;
  for (int i = 0; i < v->rank; ++i) {
    if (v->dims[i] != 0 && n > SIZE_MAX / v->dims[i]) return SIZE_MAX;
    n *= v->dims[i];
  }
  std::size_t each = Mat_SizeOfClass(v->class_type);
  if (v->class_type == MAT_C_STRUCT || v->class_type == MAT_C_CELL) each = sizeof(void*);
  if (each == 0) each = 8;
  if (v->isComplex) each *= 2;
  if (n > SIZE_MAX / each) return SIZE_MAX;
  const std::size_t own = n * each;
  const std::size_t whole = Mat_VarGetSize(v);  // includes fields and cells
  return std::max(own, whole);
}

bool isVector(const matvar_t* v) {
  int non_single = 0;
  for (int i = 0; i < v->rank; ++i)
    if (v->dims[i] != 1) ++non_single;
  return non_single <= 1;
}

// The number of elements of `size` bytes the data buffer really holds: never
// more than libmatio allocated (v->nbytes), whatever the dimensions say.
std::size_t heldElements(const matvar_t* v, std::size_t size) {
  const std::size_t n = elementCount(v);
  const std::size_t held = v->nbytes > 0 ? static_cast<std::size_t>(v->nbytes) / size : 0;
  return std::min(n, held);
}

template <class T>
void copyAs(const matvar_t* v, std::vector<double>& out) {
  const T* p = static_cast<const T*>(v->data);
  out.assign(p, p + heldElements(v, sizeof(T)));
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
  // The data may be shorter than the dimensions claim (a damaged file: found by
  // fuzz/fuzz_mat): read only what libmatio allocated.
  std::string s;
  if (v->data_type == MAT_T_UINT16 || v->data_type == MAT_T_UTF16) {
    const std::size_t n = heldElements(v, 2);
    const auto* p = static_cast<const std::uint16_t*>(v->data);
    for (std::size_t i = 0; i < n; ++i) s += p[i] < 128 ? static_cast<char>(p[i]) : '?';
  } else if (v->data_type == MAT_T_UINT8 || v->data_type == MAT_T_INT8 || v->data_type == MAT_T_UTF8) {
    s.assign(static_cast<const char*>(v->data), heldElements(v, 1));
  }
  return s;
}

struct MatLocator : CellLocator {
  std::pair<std::size_t, std::size_t> locate(std::size_t row, std::size_t col) const override {
    return {row + 1, col + 1};
  }
};


// The element structure of the file, checked before libmatio sees it: every
// declared size must fit in what holds it. libmatio trusts the sizes in the
// headers (it allocates, and memsets, what a header declares, and guesses v4
// for any file without a v5 header), so a damaged file could otherwise make it
// allocate gigabytes or crash. Returns "" if the structure is sound, else why.
// v7.3 (HDF5) files are left to libmatio/libhdf5.
std::uint32_t u32(const unsigned char* p, bool swap) {
  std::uint32_t v = std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
  if (swap) v = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
  return v;
}

// v5: a sequence of tagged elements in [p, end); miMATRIX contents are walked too.
std::string checkV5Elements(const unsigned char* p, const unsigned char* end, bool swap, int depth,
                            std::size_t base, const unsigned char* origin) {
  if (depth > 16) return "elements nested too deeply";
  while (p < end) {
    const std::size_t at = base + static_cast<std::size_t>(p - origin);
    if (end - p < 8) {
      if (depth == 0) return {};  // trailing padding at the end of the file
      return "truncated element tag at byte " + std::to_string(at);
    }
    const std::uint32_t type = u32(p, swap);
    if (type >> 16) {  // small data element: 4 bytes of data in the tag
      if ((type >> 16) > 4) return "bad small element size at byte " + std::to_string(at);
      p += 8;
      continue;
    }
    const std::uint64_t n = u32(p + 4, swap);
    if (type == 0 || type > 18) return "unknown element type " + std::to_string(type) + " at byte " + std::to_string(at);
    if (n > static_cast<std::uint64_t>(end - p - 8))
      return "element at byte " + std::to_string(at) + " declares " + std::to_string(n) + " bytes, only " +
             std::to_string(end - p - 8) + " follow";
    if (type == 14) {  // miMATRIX: array flags, dimensions, name, data... all elements
      const std::string e = checkV5Elements(p + 8, p + 8 + n, swap, depth + 1, base, origin);
      if (!e.empty()) return e;
    }
    if (type == 15) {  // miCOMPRESSED: no padding; contents checked by the header pass
      p += 8 + n;
      continue;
    }
    const std::uint64_t padded = (n + 7) / 8 * 8;
    if (padded > static_cast<std::uint64_t>(end - p - 8)) {
      p = end;
      break;
    }
    p += 8 + padded;
  }
  return {};
}

// v4: a sequence of matrices (type MOPT, rows, columns, imaginary flag, name
// length, name, data).
std::string checkV4(const unsigned char* p, const unsigned char* end) {
  std::size_t index = 0;
  while (p < end) {
    ++index;
    if (end - p < 20) return "truncated v4 header of matrix " + std::to_string(index);
    bool swap = false;
    std::uint32_t type = u32(p, false);
    if (type > 4052) {
      swap = true;
      type = u32(p, true);
    }
    const unsigned m = type / 1000, o = (type / 100) % 10, prec = (type / 10) % 10, t = type % 10;
    if (type > 4052 || m > 4 || o != 0 || prec > 5 || t > 2)
      return "not a MATLAB file (no v5 header, and no valid v4 matrix type at matrix " + std::to_string(index) + ")";
    const std::uint64_t rows = u32(p + 4, swap), cols = u32(p + 8, swap), imag = u32(p + 12, swap),
                        namelen = u32(p + 16, swap);
    static const unsigned sizes[] = {8, 4, 4, 2, 2, 1};
    const std::uint64_t avail = static_cast<std::uint64_t>(end - p - 20);
    if (imag > 1 || namelen == 0 || namelen > avail) return "bad v4 header of matrix " + std::to_string(index);
    const std::uint64_t cells = rows * cols;  // both < 2^32: no overflow
    if (cols != 0 && cells / cols != rows) return "bad v4 dimensions of matrix " + std::to_string(index);
    const long double bytes = static_cast<long double>(cells) * sizes[prec] * (imag ? 2 : 1);
    if (bytes > static_cast<long double>(avail - namelen))
      return "v4 matrix " + std::to_string(index) + " declares more data than the file holds";
    p += 20 + namelen + static_cast<std::uint64_t>(bytes);
  }
  return {};
}

std::string checkMatStructure(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string head(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(b.size(), 20)));
  if (head.rfind("MATLAB 7.3 MAT-file", 0) == 0 || head.rfind("\x89HDF", 0) == 0) return {};
  const bool v5 = b.size() >= 128 && (b[126] == 'I' && b[127] == 'M' || b[126] == 'M' && b[127] == 'I') &&
                  head.rfind("MATLAB", 0) == 0;
  if (v5) {
    if (b.size() >= 520 && std::string(b.begin() + 512, b.begin() + 516) == "\x89HDF") return {};
    return checkV5Elements(b.data() + 128, b.data() + b.size(), b[126] == 'M', 0, 0, b.data());
  }
  if (head.rfind("MATLAB", 0) == 0) return "MATLAB header without a valid version and byte order";
  return checkV4(b.data(), b.data() + b.size());
}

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
  if (const std::string why = checkMatStructure(path); !why.empty())
    throw ParseError(path, 0, 0, "not a readable MATLAB .mat file: " + why);
  std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat) throw ParseError(path, 0, 0, "not a readable MATLAB .mat file");
  // First pass on the headers only: a variable whose data would not fit in the
  // memory limit is refused before libmatio allocates it (a damaged or hostile
  // header can declare gigabytes in a file of a few hundred bytes).
  {
    std::size_t var_no = 0, total = 0;
    while (true) {
      std::unique_ptr<matvar_t, VarFreer> v(Mat_VarReadNextInfo(mat.get()));
      if (!v) break;
      ++var_no;
      const std::size_t bytes = declaredBytes(v.get());
      total = bytes > SIZE_MAX - total ? SIZE_MAX : total + bytes;
      if (bytes > options.max_file_bytes || total > options.max_file_bytes)
        throw ParseError(path, 0, var_no,
                         "variable '" + std::string(v->name ? v->name : "") +
                             "' declares more data than the memory limit allows (damaged file?)");
    }
    if (Mat_Rewind(mat.get()) != 0) throw ParseError(path, 0, 0, "not a readable MATLAB .mat file");
  }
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
      // An empty (0x0) or damaged struct has no field data: libmatio would
      // dereference a null pointer (found by fuzz/fuzz_mat).
      if (!v->data || !fields || elementCount(v.get()) == 0) continue;
      for (unsigned f = 0; f < nf; ++f) {
        if (!fields[f]) continue;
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
