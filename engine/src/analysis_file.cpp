#include "pillar/analysis_file.h"

#include <cmath>
#include <cstdio>

#include "h5_file.h"
#include "pillar/errors.h"
#include "pillar/version.h"

namespace pillar {

struct AnalysisFile::Impl {
  h5::Handle file;
  h5::Handle group(const std::string& g) {
    return h5::exists(file.get(), g) ? h5::open_group(file.get(), g) : h5::create_group(file.get(), g);
  }
};

AnalysisFile::AnalysisFile(const std::string& path, const std::string& trajectory)
    : impl_(std::make_unique<Impl>()) {
  impl_->file = h5::open_file(path, h5::Mode::Create);
  h5::Handle root = impl_->group("/pillarlab");
  h5::write_attr(root.get(), "format", std::string("pillarlab-analysis"));
  h5::write_attr(root.get(), "trajectory", trajectory);
  h5::write_attr(root.get(), "version", std::string(version()));
}

AnalysisFile::~AnalysisFile() = default;

void AnalysisFile::write_table(const std::string& group, const std::vector<Column>& columns) {
  h5::Handle g = impl_->group("/" + group);
  for (const Column& c : columns) {
    if (c.values.size() != columns.front().values.size())
      throw FileError("analysis table " + group + ": columns differ in length");
    h5::Handle d = h5::create_rows(g.get(), c.name, H5T_NATIVE_DOUBLE, {}, 4096, true);
    h5::append_rows(d.get(), H5T_NATIVE_DOUBLE, c.values.data(), c.values.size());
    h5::write_attr(d.get(), "unit", c.unit);
  }
  h5::flush(impl_->file);
}

void AnalysisFile::write_attribute(const std::string& group, const std::string& name, double v) {
  h5::Handle g = impl_->group("/" + group);
  h5::write_attr(g.get(), name, v);
}

void AnalysisFile::write_attribute(const std::string& group, const std::string& name, const std::string& v) {
  h5::Handle g = impl_->group("/" + group);
  h5::write_attr(g.get(), name, v);
}

void write_csv(const std::string& path, const std::vector<Column>& columns) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw FileError("cannot write '" + path + "'");
  for (size_t k = 0; k < columns.size(); ++k)
    std::fprintf(f, "%s%s%s", k ? "," : "", columns[k].name.c_str(),
                 columns[k].unit.empty() ? "" : (" [" + columns[k].unit + "]").c_str());
  std::fprintf(f, "\n");
  const size_t rows = columns.empty() ? 0 : columns.front().values.size();
  for (size_t r = 0; r < rows; ++r) {
    for (size_t k = 0; k < columns.size(); ++k) {
      const double v = columns[k].values[r];
      if (std::isfinite(v)) std::fprintf(f, "%s%.9g", k ? "," : "", v);
      else std::fprintf(f, "%s", k ? "," : "");  // undefined: empty cell
    }
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

}  // namespace pillar
