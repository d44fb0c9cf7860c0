#pragma once
// Small RAII layer over the HDF5 C API: every handle is closed by a
// destructor and every return code is checked.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sinter::coupling {

class H5Handle {
public:
  H5Handle() = default;
  H5Handle(hid_t id, herr_t (*close)(hid_t), const char* what);
  ~H5Handle();
  H5Handle(H5Handle&& o) noexcept;
  H5Handle& operator=(H5Handle&& o) noexcept;
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  hid_t get() const { return id_; }

private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

class H5File {
public:
  static H5File create(const std::filesystem::path& path);
  static H5File open_read(const std::filesystem::path& path);

  void create_group(const std::string& name);
  void write(const std::string& name, const std::vector<double>& v, const std::string& units);
  void write(const std::string& name, const std::vector<std::int32_t>& v, const std::string& units);
  void write(const std::string& name, const std::vector<std::int64_t>& v, const std::string& units);
  // Text of any length (JSON records) as a byte dataset; attributes are limited to 64 KiB.
  void write_text(const std::string& name, const std::string& text, const std::string& units);
  std::string read_text(const std::string& name) const;
  std::vector<double> read_doubles(const std::string& name) const;
  std::vector<std::int32_t> read_int32(const std::string& name) const;
  std::vector<std::int64_t> read_int64(const std::string& name) const;
  bool exists(const std::string& name) const;
  bool has_attribute(const std::string& object, const std::string& name) const;

  // Attributes on an object ("/" for the file).
  void attribute(const std::string& object, const std::string& name, double v);
  void attribute(const std::string& object, const std::string& name, std::int64_t v);
  void attribute(const std::string& object, const std::string& name, const std::string& v);
  double attribute_double(const std::string& object, const std::string& name) const;
  std::int64_t attribute_int(const std::string& object, const std::string& name) const;
  std::string attribute_string(const std::string& object, const std::string& name) const;

private:
  explicit H5File(H5Handle h, std::string path) : file_(std::move(h)), path_(std::move(path)) {}
  template <class T>
  void write_impl(const std::string& name, const std::vector<T>& v, hid_t type, const std::string& units);
  template <class T>
  std::vector<T> read_impl(const std::string& name, hid_t type) const;
  H5Handle file_;
  std::string path_;
};

}  // namespace sinter::coupling
