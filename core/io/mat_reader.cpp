#include "core/io/mat_reader.h"

#include <matio.h>
#include <zlib.h>  // libmatio links it (matio.pc); compressed variables are checked inflated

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

// One element of a v5 file at p (before end): small (data in the tag) or
// regular. False if it does not fit.
struct V5Element {
  std::uint32_t type = 0;
  std::uint64_t bytes = 0;
  const unsigned char* data = nullptr;
  const unsigned char* next = nullptr;
};
bool readV5Element(const unsigned char* p, const unsigned char* end, bool swap, V5Element& e) {
  if (end - p < 8) return false;
  const std::uint32_t tag = u32(p, swap);
  if (tag >> 16) {
    e = {tag & 0xffffu, tag >> 16, p + 4, p + 8};
    return e.bytes <= 4;
  }
  e.type = tag;
  e.bytes = u32(p + 4, swap);
  if (e.bytes > static_cast<std::uint64_t>(end - p - 8)) return false;
  e.data = p + 8;
  const std::uint64_t padded = (e.bytes + 7) / 8 * 8;
  e.next = padded > static_cast<std::uint64_t>(end - p - 8) ? end : p + 8 + padded;
  return true;
}

// The header of a miMATRIX whose contents are [p, end). libmatio reads the
// array flags and dimensions at fixed offsets (it does not follow the tags),
// and allocates from the dimensions before reading data, so the header must
// have the layout it assumes, and the element count must fit in the bytes
// that follow (fuzz/fuzz_mat: a 1 x 4e9 struct made it calloc 68 GB, a
// 1 x 4e9 array malloc 4 GB). Each element of a numeric or char array takes
// at least a byte; each field of each struct element, and each cell, is a
// miMATRIX of at least 8 bytes.
std::string checkV5ArrayHeader(const unsigned char* p, const unsigned char* end, bool swap, std::size_t at) {
  if (p == end) return {};  // an empty miMATRIX: an empty array
  const std::string where = "the array at byte " + std::to_string(at);
  V5Element flags, dims;
  if (end - p < 24 || u32(p, swap) != 6 || u32(p + 4, swap) != 8 || !readV5Element(p, end, swap, flags) ||
      u32(p + 16, swap) != 5 || !readV5Element(p + 16, end, swap, dims) || dims.bytes % 4 != 0 || dims.bytes == 0)
    return where + " has a malformed header (array flags and dimensions)";
  const unsigned cls = u32(flags.data, swap) & 0xffu;
  const long double bytes = static_cast<long double>(end - p);
  long double elements = 1;
  for (std::uint64_t i = 0; i + 4 <= dims.bytes; i += 4) elements *= u32(dims.data + i, swap);
  const std::string too_many = where + " declares more elements than the file holds";
  if (cls == 5) return {};  // sparse: its index arrays are checked as elements
  if (cls != 1 && cls != 2 && cls != 3) return elements > bytes ? too_many : std::string();
  long double fields = 1;
  if (cls != 1) {  // name, (object: class name), field name length, field names
    V5Element name, len, names;
    if (!readV5Element(dims.next, end, swap, name)) return {};
    const unsigned char* q = name.next;
    if (cls == 3 && !readV5Element(q, end, swap, name)) return {};
    if (cls == 3) q = name.next;
    if (!readV5Element(q, end, swap, len) || len.bytes < 4 || !readV5Element(len.next, end, swap, names)) return {};
    const std::uint32_t name_len = u32(len.data, swap);
    fields = name_len ? static_cast<long double>(names.bytes / name_len) : 0;
  }
  return elements * fields > bytes / 8 ? too_many : std::string();
}

// v5: a sequence of tagged elements in [p, end); miMATRIX contents are walked too.
std::string checkV5Elements(const unsigned char* p, const unsigned char* end, bool swap, int depth,
                            std::size_t base, const unsigned char* origin, std::uint64_t limit, bool tail_ok = false);

// An miCOMPRESSED element's zlib stream, inflated into `out` up to `limit`
// bytes. False if the stream is damaged or inflates beyond the limit (a zip
// bomb, or a header that libmatio would trust to allocate gigabytes).
bool inflateBounded(const unsigned char* p, std::size_t n, std::uint64_t limit, std::vector<unsigned char>& out,
                    std::string& why) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) {
    why = "zlib failed to start";
    return false;
  }
  z.next_in = const_cast<unsigned char*>(p);
  z.avail_in = static_cast<uInt>(n);
  out.clear();
  int rc = Z_OK;
  unsigned char chunk[16384];
  while (rc == Z_OK) {
    z.next_out = chunk;
    z.avail_out = sizeof chunk;
    rc = inflate(&z, Z_NO_FLUSH);
    out.insert(out.end(), chunk, chunk + (sizeof chunk - z.avail_out));
    if (out.size() > limit) {
      inflateEnd(&z);
      why = "inflates to more than the memory limit";
      return false;
    }
    if (rc == Z_BUF_ERROR && z.avail_in == 0) break;  // stream ends early: libmatio reads what is there
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END && rc != Z_BUF_ERROR) {
    why = "damaged zlib stream";
    return false;
  }
  return true;
}

std::string checkV5Elements(const unsigned char* p, const unsigned char* end, bool swap, int depth,
                            std::size_t base, const unsigned char* origin, std::uint64_t limit, bool tail_ok) {
  if (depth > 16) return "elements nested too deeply";
  while (p < end) {
    const std::size_t at = base + static_cast<std::size_t>(p - origin);
    if (end - p < 8) {
      if (depth == 0 || tail_ok) return {};  // trailing padding at the end of the file or stream
      return "truncated element tag at byte " + std::to_string(at);
    }
    const std::uint32_t type = u32(p, swap);
    if (type >> 16) {  // small data element: 4 bytes of data in the tag
      if ((type >> 16) > 4) return "bad small element size at byte " + std::to_string(at);
      p += 8;
      continue;
    }
    std::uint64_t n = u32(p + 4, swap);
    // libmatio 1.5.23 writes a compressed char variable's size as if UTF-8
    // text were 16-bit (up to 8 bytes too many) and reads it back: tolerated
    // for the variable itself, not inside it.
    if (tail_ok && n > static_cast<std::uint64_t>(end - p - 8) && n - static_cast<std::uint64_t>(end - p - 8) <= 8)
      n = static_cast<std::uint64_t>(end - p - 8);
    if (type == 0 || type > 18) return "unknown element type " + std::to_string(type) + " at byte " + std::to_string(at);
    if (n > static_cast<std::uint64_t>(end - p - 8))
      return "element at byte " + std::to_string(at) + " declares " + std::to_string(n) + " bytes, only " +
             std::to_string(end - p - 8) + " follow";
    if (type == 14) {  // miMATRIX: array flags, dimensions, name, data... all elements
      if (std::string e = checkV5ArrayHeader(p + 8, p + 8 + n, swap, at); !e.empty()) return e;
      const std::string e = checkV5Elements(p + 8, p + 8 + n, swap, depth + 1, base, origin, limit);
      if (!e.empty()) return e;
    }
    if (type == 15) {  // miCOMPRESSED: no padding; the inflated elements are checked like the file's
      std::vector<unsigned char> inner;
      std::string why;
      if (!inflateBounded(p + 8, n, limit, inner, why))
        return "compressed element at byte " + std::to_string(at) + ": " + why;
      const std::string e = checkV5Elements(inner.data(), inner.data() + inner.size(), swap, depth + 1, 0,
                                            inner.data(), limit, true);
      if (!e.empty()) return "in the compressed element at byte " + std::to_string(at) + ": " + e;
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

// Which reader libmatio will use is decided by bytes 124..127 alone (Mat_Open:
// version and byte-order mark), whatever the text header says: 0x0100 with "IM"
// or "MI" is v5, 0x0200 is v7.3 (HDF5), anything else is tried as v4. The
// check follows the same rule, so a file that starts like HDF5 but carries a
// v5 mark is checked as v5 (fuzz/fuzz_mat: such a file made libmatio malloc
// 7.5 GB).
std::string checkMatStructure(const std::string& path, std::uint64_t limit) {
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (b.size() >= 128) {
    const bool little = b[126] == 'I' && b[127] == 'M', big = b[126] == 'M' && b[127] == 'I';
    if (little || big) {
      const unsigned version = little ? (b[124] | b[125] << 8) : (b[124] << 8 | b[125]);
      if (version == 0x0200) return {};  // v7.3: left to libmatio/libhdf5
      if (version == 0x0100) return checkV5Elements(b.data() + 128, b.data() + b.size(), big, 0, 0, b.data(), limit);
    }
  }
  const std::string head(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(b.size(), 20)));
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
  if (const std::string why = checkMatStructure(path, options.max_file_bytes); !why.empty())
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
