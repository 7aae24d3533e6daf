// A thin RAII layer over the HDF5 C API: handles that close themselves, and the few operations
// the trajectory and packing files need (attributes, extendible datasets with row append).
// Every failure becomes a FileError naming the file and the object.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pillar::h5 {

class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*closer)(hid_t)) : id_(id), closer_(closer) {}
  Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  void reset();
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*closer_)(hid_t) = nullptr;
};

// Silences HDF5's own error printing; our messages replace it.
void quiet();

// CreateLog: a file that grows while a run writes it (trajectories), in the HDF5 1.10 format so
// that start_swmr_write can keep it consistent at every moment (see there). Create: every other
// file, in the 1.8 format that every current reader opens.
enum class Mode { Read, ReadWrite, Create, CreateLog };
// Opens or creates a file; on failure explains whether it is missing, not HDF5, or damaged.
// Read also opens a log that a writer has open or left behind when it was killed (SWMR read);
// ReadWrite clears the marks such a writer left.
Handle open_file(const std::string& path, Mode mode);
// From here on HDF5 writes the file's metadata in dependency order (single-writer/multiple-
// reader mode), so that a kill at any moment, even inside a flush, leaves a file whose complete
// frames all read back; without it a kill inside a flush can leave a dataset's chunk index half
// written (tst_crash_safety kills runs at random moments). Needs a CreateLog file, or one
// reopened from it; returns false (and changes nothing) for a file of the 1.8 format.
bool start_swmr_write(const Handle& file);
void flush(const Handle& file);

bool exists(hid_t loc, const std::string& path);
Handle create_group(hid_t loc, const std::string& path);  // creates missing parents too
Handle open_group(hid_t loc, const std::string& path);
Handle open_dataset(hid_t loc, const std::string& path);

void write_attr(hid_t obj, const std::string& name, double v);
void write_attr(hid_t obj, const std::string& name, std::int64_t v);
void write_attr(hid_t obj, const std::string& name, const std::string& v);
void write_attr(hid_t obj, const std::string& name, const std::vector<std::int64_t>& v);
void write_attr(hid_t obj, const std::string& name, const std::vector<std::string>& v);
bool has_attr(hid_t obj, const std::string& name);
double read_attr_double(hid_t obj, const std::string& name);
std::int64_t read_attr_int(hid_t obj, const std::string& name);
std::string read_attr_string(hid_t obj, const std::string& name);

// A dataset of rows: shape [rows][row_shape...], extendible along rows, chunked by
// `rows_per_chunk`, deflate-compressed when `compress`. type: H5T_NATIVE_DOUBLE, ..._INT64,
// ..._INT32 or ..._UINT8.
Handle create_rows(hid_t loc, const std::string& path, hid_t type,
                   const std::vector<hsize_t>& row_shape, hsize_t rows_per_chunk, bool compress);
hsize_t row_count(hid_t dataset);
std::vector<hsize_t> row_shape(hid_t dataset);
// Appends `rows` rows whose values are contiguous in `data`.
void append_rows(hid_t dataset, hid_t type, const void* data, hsize_t rows);
// Reads rows [first, first+count) into `out` (size = count * row size).
void read_rows(hid_t dataset, hid_t type, void* out, hsize_t first, hsize_t count);
// Shrinks the row count (drops an incomplete last frame before appending again).
void truncate_rows(hid_t dataset, hsize_t rows);

template <class T>
std::vector<T> read_all(hid_t dataset, hid_t type) {
  hsize_t rows = row_count(dataset), per_row = 1;
  for (hsize_t d : row_shape(dataset)) per_row *= d;
  std::vector<T> out(rows * per_row);
  if (rows) read_rows(dataset, type, out.data(), 0, rows);
  return out;
}

}  // namespace pillar::h5
