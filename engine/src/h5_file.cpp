#include "h5_file.h"

#include <filesystem>
#include <fstream>

#include "file_lock.h"
#include "pillar/errors.h"

namespace pillar::h5 {

namespace {
[[noreturn]] void fail(const std::string& what) { throw FileError(what); }

std::string object_name(hid_t obj) {
  char buf[512];
  buf[0] = 0;
  H5Iget_name(obj, buf, sizeof buf);
  return buf;
}

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) fail("HDF5 error: " + what);
  return id;
}
}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    closer_ = o.closer_;
    o.id_ = -1;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && closer_) closer_(id_);
  id_ = -1;
}

void quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Handle open_file(const std::string& path, Mode mode) {
  quiet();
  namespace fs = std::filesystem;
  if (mode != Mode::Read) refuse_if_open_elsewhere(path);  // before a truncation or an append
  if (mode == Mode::Create || mode == Mode::CreateLog) {
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    // Create: the 1.8 file format, readable by every HDF5 reader (h5py, MDAnalysis, OVITO).
    // CreateLog: the 1.10 format, which single-writer/multiple-reader mode needs (every HDF5
    // library from 1.10 on reads it).
    H5Pset_libver_bounds(fapl, mode == Mode::Create ? H5F_LIBVER_V18 : H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    // Space freed in the file is never reused: appending to a compressed chunk writes the chunk
    // anew elsewhere, and if the old place were handed out again before the chunk index on disk
    // points away from it, a kill in between would damage a frame already complete
    // (tst_crash_safety saw that once). The cost is one abandoned chunk per dataset per frame.
    hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
    H5Pset_file_space_strategy(fcpl, H5F_FSPACE_STRATEGY_NONE, 0, 1);
    hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, fapl);
    H5Pclose(fcpl);
    H5Pclose(fapl);
    if (f < 0) fail("cannot create '" + path + "': check that its folder exists and is writable");
    return Handle(f, H5Fclose);
  }
  std::error_code ec;
  if (!fs::exists(path, ec)) fail("file '" + path + "' does not exist");
  if (fs::is_directory(path, ec)) fail("'" + path + "' is a folder, not an HDF5 file");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) fail("cannot read '" + path + "': permission denied?");
  }
  const htri_t is_h5 = H5Fis_hdf5(path.c_str());
  if (is_h5 <= 0)
    fail("'" + path + "' is not an HDF5 file (no HDF5 signature); PillarLab reads the .h5 "
         "files that pillarlab-cli writes");
  hid_t f = -1;
  if (mode == Mode::Read) {
    f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    // A log still being written, or left by a writer that was killed, carries the writer's
    // marks; a single-writer/multiple-reader read opens it as it is on disk, consistent.
    if (f < 0) f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  } else {
    // Clears the marks a killed writer left, which would refuse the file (what h5clear -s does;
    // the property is the library's own, and where it is missing the open goes on without it).
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    hbool_t clear = 1;
    H5Pset(fapl, "clear_status_flags", &clear);
    f = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl);
    H5Pclose(fapl);
    // Such a writer's superblock may give an end of the allocated space (EOA) short of data it
    // wrote and indexed since (in SWMR mode the superblock is not rewritten at every flush):
    // take the end of the file as the EOA, so that those chunks are read and nothing is
    // allocated over them (what h5clear -i does; no change for a file closed properly).
    if (f >= 0 && H5Fincrement_filesize(f, 0) < 0) {
      H5Fclose(f);
      f = -1;
    }
  }
  if (f < 0)
    fail("'" + path + "' is an HDF5 file but cannot be opened: it is damaged or truncated" +
         std::string(mode == Mode::ReadWrite ? ", read-only, or open in another program" : ""));
  return Handle(f, H5Fclose);
}

bool start_swmr_write(const Handle& file) {
  H5F_info2_t info;
  if (H5Fget_info2(file.get(), &info) < 0) fail("cannot read the file's superblock");
  if (info.super.version < 3) return false;  // the 1.8 format: written as before
  if (H5Fset_libver_bounds(file.get(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST) < 0 || H5Fstart_swmr_write(file.get()) < 0)
    fail("cannot start writing the file in single-writer mode");
  return true;
}

void flush(const Handle& file) {
  if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) fail("cannot flush the HDF5 file (disk full?)");
}

bool exists(hid_t loc, const std::string& path) {
  // Walk the path so that a missing parent is 'false', not an error.
  size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    const std::string part = path.substr(0, pos);
    if (!part.empty() && part != "/" && H5Lexists(loc, part.c_str(), H5P_DEFAULT) <= 0) return false;
    if (pos == std::string::npos) return true;
  }
}

Handle create_group(hid_t loc, const std::string& path) {
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t g = H5Gcreate2(loc, path.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
  H5Pclose(lcpl);
  return Handle(check(g, "cannot create group " + path), H5Gclose);
}

Handle open_group(hid_t loc, const std::string& path) {
  if (!exists(loc, path)) fail("the file has no group '" + path + "'");
  return Handle(check(H5Gopen2(loc, path.c_str(), H5P_DEFAULT), "cannot open group " + path),
                H5Gclose);
}

Handle open_dataset(hid_t loc, const std::string& path) {
  if (!exists(loc, path)) fail("the file has no dataset '" + path + "'");
  return Handle(check(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), "cannot open dataset " + path),
                H5Dclose);
}

namespace {
void write_attr_raw(hid_t obj, const std::string& name, hid_t type, hid_t space, const void* data) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle a(check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                 "cannot create attribute " + name),
           H5Aclose);
  check(H5Awrite(a.get(), type, data), "cannot write attribute " + name);
}
Handle scalar_space() { return Handle(H5Screate(H5S_SCALAR), H5Sclose); }
Handle vector_space(hsize_t n) { return Handle(H5Screate_simple(1, &n, nullptr), H5Sclose); }
Handle string_type(size_t len) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, std::max<size_t>(len, 1));
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  return Handle(t, H5Tclose);
}
}  // namespace

void write_attr(hid_t obj, const std::string& name, double v) {
  write_attr_raw(obj, name, H5T_NATIVE_DOUBLE, scalar_space().get(), &v);
}
void write_attr(hid_t obj, const std::string& name, std::int64_t v) {
  write_attr_raw(obj, name, H5T_NATIVE_INT64, scalar_space().get(), &v);
}
void write_attr(hid_t obj, const std::string& name, const std::string& v) {
  Handle t = string_type(v.size() + 1);
  write_attr_raw(obj, name, t.get(), scalar_space().get(), v.c_str());
}
void write_attr(hid_t obj, const std::string& name, const std::vector<std::int64_t>& v) {
  write_attr_raw(obj, name, H5T_NATIVE_INT64, vector_space(v.size()).get(), v.data());
}
void write_attr(hid_t obj, const std::string& name, const std::vector<std::string>& v) {
  size_t len = 1;
  for (const auto& s : v) len = std::max(len, s.size() + 1);
  std::vector<char> buf(len * v.size(), 0);
  for (size_t k = 0; k < v.size(); ++k) v[k].copy(buf.data() + k * len, v[k].size());
  Handle t = string_type(len);
  write_attr_raw(obj, name, t.get(), vector_space(v.size()).get(), buf.data());
}

bool has_attr(hid_t obj, const std::string& name) { return H5Aexists(obj, name.c_str()) > 0; }

namespace {
Handle open_attr(hid_t obj, const std::string& name) {
  if (!has_attr(obj, name)) fail("'" + object_name(obj) + "' has no attribute '" + name + "'");
  return Handle(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "cannot open attribute " + name),
                H5Aclose);
}
}  // namespace

double read_attr_double(hid_t obj, const std::string& name) {
  Handle a = open_attr(obj, name);
  double v = 0;
  check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v), "cannot read attribute " + name);
  return v;
}

std::int64_t read_attr_int(hid_t obj, const std::string& name) {
  Handle a = open_attr(obj, name);
  std::int64_t v = 0;
  check(H5Aread(a.get(), H5T_NATIVE_INT64, &v), "cannot read attribute " + name);
  return v;
}

std::string read_attr_string(hid_t obj, const std::string& name) {
  Handle a = open_attr(obj, name);
  Handle file_type(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(file_type.get()) != H5T_STRING) fail("attribute " + name + " is not a string");
  if (H5Tis_variable_str(file_type.get()) > 0) {
    Handle mem = Handle(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.get(), H5T_VARIABLE);
    char* p = nullptr;
    check(H5Aread(a.get(), mem.get(), &p), "cannot read attribute " + name);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  const size_t len = H5Tget_size(file_type.get());
  std::vector<char> buf(len + 1, 0);
  Handle mem = string_type(len + 1);
  check(H5Aread(a.get(), mem.get(), buf.data()), "cannot read attribute " + name);
  return std::string(buf.data());
}

Handle create_rows(hid_t loc, const std::string& path, hid_t type,
                   const std::vector<hsize_t>& row_shape, hsize_t rows_per_chunk, bool compress) {
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED}, chunk{std::max<hsize_t>(rows_per_chunk, 1)};
  for (hsize_t d : row_shape) {
    dims.push_back(d);
    maxdims.push_back(d);
    chunk.push_back(std::max<hsize_t>(d, 1));
  }
  Handle space(H5Screate_simple(int(dims.size()), dims.data(), maxdims.data()), H5Sclose);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(dcpl.get(), int(chunk.size()), chunk.data());
  if (compress) {
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), 1);
  }
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t d = H5Dcreate2(loc, path.c_str(), type, space.get(), lcpl, dcpl.get(), H5P_DEFAULT);
  H5Pclose(lcpl);
  return Handle(check(d, "cannot create dataset " + path), H5Dclose);
}

namespace {
std::vector<hsize_t> dims_of(hid_t dataset) {
  Handle space(H5Dget_space(dataset), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 1) fail("dataset '" + object_name(dataset) + "' is not an array");
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}
}  // namespace

hsize_t row_count(hid_t dataset) { return dims_of(dataset)[0]; }

std::vector<hsize_t> row_shape(hid_t dataset) {
  auto d = dims_of(dataset);
  return std::vector<hsize_t>(d.begin() + 1, d.end());
}

void append_rows(hid_t dataset, hid_t type, const void* data, hsize_t rows) {
  if (rows == 0) return;
  std::vector<hsize_t> dims = dims_of(dataset);
  const hsize_t first = dims[0];
  dims[0] += rows;
  check(H5Dset_extent(dataset, dims.data()), "cannot extend " + object_name(dataset));
  Handle file_space(H5Dget_space(dataset), H5Sclose);
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  start[0] = first;
  count[0] = rows;
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle mem_space(H5Screate_simple(int(count.size()), count.data(), nullptr), H5Sclose);
  check(H5Dwrite(dataset, type, mem_space.get(), file_space.get(), H5P_DEFAULT, data),
        "cannot write " + object_name(dataset) + " (disk full?)");
}

void read_rows(hid_t dataset, hid_t type, void* out, hsize_t first, hsize_t count_rows) {
  std::vector<hsize_t> dims = dims_of(dataset);
  if (first + count_rows > dims[0])
    fail("dataset '" + object_name(dataset) + "' has " + std::to_string(dims[0]) +
         " rows; rows up to " + std::to_string(first + count_rows) + " were asked for");
  if (count_rows == 0) return;
  Handle file_space(H5Dget_space(dataset), H5Sclose);
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  start[0] = first;
  count[0] = count_rows;
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle mem_space(H5Screate_simple(int(count.size()), count.data(), nullptr), H5Sclose);
  check(H5Dread(dataset, type, mem_space.get(), file_space.get(), H5P_DEFAULT, out),
        "cannot read " + object_name(dataset) + ": the file is damaged");
}

void truncate_rows(hid_t dataset, hsize_t rows) {
  std::vector<hsize_t> dims = dims_of(dataset);
  if (dims[0] <= rows) return;
  dims[0] = rows;
  check(H5Dset_extent(dataset, dims.data()), "cannot truncate " + object_name(dataset));
}

}  // namespace pillar::h5
