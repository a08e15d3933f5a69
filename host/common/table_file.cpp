#include "host/common/table_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>

namespace walkreach::host {

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw TableFileError(path + ": cannot open: " + std::strerror(errno));
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw TableFileError(path + ": read error");
  return bytes;
}

std::vector<std::uint8_t> read_table_file(const std::string& path) {
  std::vector<std::uint8_t> bytes = read_file(path);
  tables::TableView view;
  if (view.parse(bytes.data(), bytes.size()) == tables::TableStatus::ok && bytes.size() > view.header().total_size)
    throw TableFileError(path + ": " + std::to_string(bytes.size() - view.header().total_size) +
                         " bytes follow the table's declared end (" + std::to_string(view.header().total_size) +
                         " bytes): a table file must hold the table alone");
  return bytes;
}

void write_file_atomic(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw TableFileError(tmp + ": cannot create: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      ::unlink(tmp.c_str());
      throw TableFileError(tmp + ": write failed: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    ::unlink(tmp.c_str());
    throw TableFileError(tmp + ": fsync/close failed: " + std::strerror(errno));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw TableFileError(path + ": rename failed: " + std::strerror(errno));
  }
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

TableBuilder::TableBuilder() : buffer_(capacity::kMaxTableBytes), writer_(buffer_.data(), buffer_.size()) {}

void TableBuilder::check(tables::TableStatus status, std::uint16_t id) {
  if (status != tables::TableStatus::ok)
    throw TableFileError("table section " + std::to_string(id) + ": " + tables::name(status) + ": " +
                         tables::describe(status));
}
void TableBuilder::add_f64(std::uint16_t id, const std::vector<double>& v, std::uint32_t columns) {
  check(writer_.add(id, tables::ElementType::f64, v.data(), static_cast<std::uint32_t>(v.size()), columns), id);
}
void TableBuilder::add_i32(std::uint16_t id, const std::vector<std::int32_t>& v, std::uint32_t columns) {
  check(writer_.add(id, tables::ElementType::i32, v.data(), static_cast<std::uint32_t>(v.size()), columns), id);
}
void TableBuilder::add_u32(std::uint16_t id, const std::vector<std::uint32_t>& v, std::uint32_t columns) {
  check(writer_.add(id, tables::ElementType::u32, v.data(), static_cast<std::uint32_t>(v.size()), columns), id);
}
void TableBuilder::add_u8(std::uint16_t id, const std::vector<std::uint8_t>& v, std::uint32_t columns) {
  check(writer_.add(id, tables::ElementType::u8, v.data(), static_cast<std::uint32_t>(v.size()), columns), id);
}
std::vector<std::uint8_t> TableBuilder::finish(tables::TableKind kind, std::uint16_t kind_version,
                                               std::uint64_t model_hash, const std::string& label) {
  std::size_t size = 0;
  check(writer_.finish(kind, kind_version, model_hash, label.c_str(), size), 0);
  buffer_.resize(size);
  return buffer_;
}

namespace {
std::map<tables::TableKind, TableDescriber>& describers() {
  static std::map<tables::TableKind, TableDescriber> m;
  return m;
}
}  // namespace

bool register_table_describer(tables::TableKind kind, TableDescriber describer) {
  describers()[kind] = describer;
  return true;
}
TableDescriber table_describer(tables::TableKind kind) {
  const auto it = describers().find(kind);
  return it == describers().end() ? nullptr : it->second;
}

}  // namespace walkreach::host
