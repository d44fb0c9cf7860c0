#include "sinter/coupling/hdf5_file.hpp"

#include <stdexcept>

#include "sinter/coupling/atomic_file.hpp"

namespace sinter::coupling {

namespace {
// Before any other HDF5 call: no library clean-up at process exit. A file whose close failed (a full disk)
// stays open inside the library, and the exit-time clean-up then flushes it again and crashes; every file of
// ours is closed by its owner, and a failed one is a temporary that write_atomic removes.
void prepare_library() {
  static const bool prepared = [] {
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // we report errors ourselves
    return true;
  }();
  (void)prepared;
}

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what + " failed");
}
}  // namespace

H5Handle::H5Handle(hid_t id, herr_t (*closer)(hid_t), const char* what) : id_(id), close_(closer) {
  if (id_ < 0) throw std::runtime_error(std::string("HDF5: ") + what + " failed");
}
H5Handle::~H5Handle() {
  if (id_ >= 0 && close_) close_(id_);
}
void H5Handle::close(const char* what) {
  if (id_ < 0 || !close_) return;
  const herr_t status = close_(id_);
  id_ = -1;
  if (status < 0) throw std::runtime_error(std::string("HDF5: ") + what + " failed");
}

H5Handle::H5Handle(H5Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
H5Handle& H5Handle::operator=(H5Handle&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0 && close_) close_(id_);
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
  }
  return *this;
}

H5File H5File::create(const std::filesystem::path& path, std::size_t user_block) {
  prepare_library();
  H5Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "create file-creation properties");
  if (user_block > 0) check(H5Pset_userblock(fcpl.get(), static_cast<hsize_t>(user_block)), "set the user block");
  check(H5Pset_obj_track_times(fcpl.get(), false), "switch off the root group's modification times");
  return H5File(H5Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), H5Fclose,
                         ("create " + path.string()).c_str()),
                path.string());
}

H5File H5File::open_read(const std::filesystem::path& path) {
  prepare_library();
  return H5File(H5Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                         ("open " + path.string()).c_str()),
                path.string());
}

void H5File::close() {
  if (file_.get() < 0) return;
  if (H5Fflush(file_.get(), H5F_SCOPE_GLOBAL) < 0) {
    try {
      file_.close(("close " + path_).c_str());
    } catch (const std::runtime_error&) {  // the flush's failure is the one to report
    }
    throw std::runtime_error("HDF5: flush " + path_ + " failed (disk full or an I/O error)");
  }
  try {
    file_.close(("close " + path_).c_str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) + " (disk full or an I/O error)");
  }
}

void write_h5_atomic(const std::filesystem::path& path, const std::function<void(H5File&)>& fill) {
  write_atomic(path, [&](const std::filesystem::path& tmp) {
    auto f = H5File::create(tmp);
    fill(f);
    f.close();
  });
}

void H5File::create_group(const std::string& name) {
  H5Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "create group-creation properties");
  check(H5Pset_obj_track_times(gcpl.get(), false), "switch off the modification times of " + name);
  H5Handle g(H5Gcreate2(file_.get(), name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose,
             ("create group " + name).c_str());
}

bool H5File::exists(const std::string& name) const { return H5Lexists(file_.get(), name.c_str(), H5P_DEFAULT) > 0; }

bool H5File::has_attribute(const std::string& object, const std::string& name) const {
  const htri_t r = H5Aexists_by_name(file_.get(), object.c_str(), name.c_str(), H5P_DEFAULT);
  check(r, "look up attribute " + name + " of " + object);
  return r > 0;
}

template <class T>
void H5File::write_impl(const std::string& name, const std::vector<T>& v, hid_t type, const std::string& units) {
  const hsize_t dims[1] = {static_cast<hsize_t>(v.size())};
  H5Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, "create dataspace");
  // No modification times: the same contents give the same bytes (a checkpoint's sealed segment written again
  // keeps the checksum every checkpoint recorded for it).
  H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create dataset-creation properties");
  check(H5Pset_obj_track_times(dcpl.get(), false), "switch off the modification times of " + name);
  H5Handle set(H5Dcreate2(file_.get(), name.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
               H5Dclose, ("create dataset " + name).c_str());
  if (!v.empty() && H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw std::runtime_error("HDF5: write " + name + " to " + path_ + " failed (disk full or an I/O error)");
  attribute(name, "units", units);
}

void H5File::write(const std::string& name, const std::vector<double>& v, const std::string& units) {
  write_impl(name, v, H5T_NATIVE_DOUBLE, units);
}
void H5File::write(const std::string& name, const std::vector<std::int32_t>& v, const std::string& units) {
  write_impl(name, v, H5T_NATIVE_INT32, units);
}
void H5File::write(const std::string& name, const std::vector<std::int64_t>& v, const std::string& units) {
  write_impl(name, v, H5T_NATIVE_INT64, units);
}
void H5File::write_text(const std::string& name, const std::string& text, const std::string& units) {
  write_impl(name, std::vector<unsigned char>(text.begin(), text.end()), H5T_NATIVE_UCHAR, units);
}

template <class T>
std::vector<T> H5File::read_impl(const std::string& name, hid_t type) const {
  H5Handle set(H5Dopen2(file_.get(), name.c_str(), H5P_DEFAULT), H5Dclose, ("open dataset " + name + " in " + path_).c_str());
  H5Handle space(H5Dget_space(set.get()), H5Sclose, "get dataspace");
  hsize_t dims[1] = {0};
  if (H5Sget_simple_extent_ndims(space.get()) != 1) throw std::runtime_error("HDF5: " + name + " is not 1-D");
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  std::vector<T> v(dims[0]);
  if (!v.empty()) check(H5Dread(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + name);
  return v;
}

std::vector<double> H5File::read_doubles(const std::string& name) const { return read_impl<double>(name, H5T_NATIVE_DOUBLE); }
std::vector<std::int32_t> H5File::read_int32(const std::string& name) const {
  return read_impl<std::int32_t>(name, H5T_NATIVE_INT32);
}
std::vector<std::int64_t> H5File::read_int64(const std::string& name) const {
  return read_impl<std::int64_t>(name, H5T_NATIVE_INT64);
}
std::string H5File::read_text(const std::string& name) const {
  const auto bytes = read_impl<unsigned char>(name, H5T_NATIVE_UCHAR);
  return std::string(bytes.begin(), bytes.end());
}

namespace {
H5Handle make_attribute(hid_t file, const std::string& object, const std::string& name, hid_t type) {
  H5Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create scalar dataspace");
  return H5Handle(H5Acreate_by_name(file, object.c_str(), name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                                    H5P_DEFAULT),
                  H5Aclose, ("create attribute " + name).c_str());
}
H5Handle open_attribute(hid_t file, const std::string& object, const std::string& name) {
  return H5Handle(H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                  ("open attribute " + object + ":" + name).c_str());
}
}  // namespace

void H5File::attribute(const std::string& object, const std::string& name, double v) {
  auto a = make_attribute(file_.get(), object, name, H5T_NATIVE_DOUBLE);
  check(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &v), "write attribute " + name);
}
void H5File::attribute(const std::string& object, const std::string& name, std::int64_t v) {
  auto a = make_attribute(file_.get(), object, name, H5T_NATIVE_INT64);
  check(H5Awrite(a.get(), H5T_NATIVE_INT64, &v), "write attribute " + name);
}
void H5File::attribute(const std::string& object, const std::string& name, const std::string& v) {
  H5Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check(H5Tset_size(type.get(), v.empty() ? 1 : v.size()), "set string size");
  check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), "set string padding");
  auto a = make_attribute(file_.get(), object, name, type.get());
  check(H5Awrite(a.get(), type.get(), v.empty() ? "" : v.data()), "write attribute " + name);
}
double H5File::attribute_double(const std::string& object, const std::string& name) const {
  auto a = open_attribute(file_.get(), object, name);
  double v = 0.0;
  check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v), "read attribute " + name);
  return v;
}
std::int64_t H5File::attribute_int(const std::string& object, const std::string& name) const {
  auto a = open_attribute(file_.get(), object, name);
  std::int64_t v = 0;
  check(H5Aread(a.get(), H5T_NATIVE_INT64, &v), "read attribute " + name);
  return v;
}
std::string H5File::attribute_string(const std::string& object, const std::string& name) const {
  auto a = open_attribute(file_.get(), object, name);
  H5Handle type(H5Aget_type(a.get()), H5Tclose, "get attribute type");
  const std::size_t n = H5Tget_size(type.get());
  std::string v(n, '\0');
  check(H5Aread(a.get(), type.get(), v.data()), "read attribute " + name);
  while (!v.empty() && v.back() == '\0') v.pop_back();
  return v;
}

}  // namespace sinter::coupling
